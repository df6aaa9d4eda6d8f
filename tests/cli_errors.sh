#!/usr/bin/env bash
# Bad input gets a clear message naming the file, line and key, and exit status 2;
# nothing is written to standard output.  Usage: cli_errors.sh HOOKSWIM DATA_DIR
set -u
exe=$1
data=$2
pass=0
fail=0
check() { # name expected-status expected-text command...
    local name=$1 want=$2 text=$3
    shift 3
    local out err rc
    out=$("$@" 2>/tmp/hs_cli_err.$$)
    rc=$?
    err=$(cat /tmp/hs_cli_err.$$)
    rm -f /tmp/hs_cli_err.$$
    if [ "$rc" -eq "$want" ] && grep -qF -- "$text" <<<"$err" && [ -z "$out" ]; then
        echo "PASS: $name (exit $rc: $err)"
        pass=$((pass + 1))
    else
        echo "FAIL: $name: exit $rc (expected $want), stderr '$err' (expected to contain '$text'), stdout '${out:0:80}'"
        fail=$((fail + 1))
    fi
}
check "unknown key" 2 "bad_unknown_key.ini:4: unknown key 'hook.lenght'" \
    "$exe" steady "$data/bad_unknown_key.ini"
check "non-number" 2 "bad_number.ini:4: flagellum.pitch = 'two': expected a number" \
    "$exe" steady "$data/bad_number.ini"
check "negative length" 2 "bad_negative.ini:3: hook.length = -0.2: expected a number in (0, 10]" \
    "$exe" steady "$data/bad_negative.ini"
check "helix intersecting the body" 2 "the flagellum would intersect the cell body" \
    "$exe" steady "$data/bad_intersect.ini"
check "INI syntax" 2 "bad_syntax.ini:1: not an INI line" \
    "$exe" steady "$data/bad_syntax.ini"
check "key given twice" 2 "bad_duplicate.ini:4: hook.length given twice (first at" \
    "$exe" steady "$data/bad_duplicate.ini"
check "missing scene file" 2 "no_such_scene.ini: cannot open" \
    "$exe" steady "$data/no_such_scene.ini"
check "--set unknown key" 2 "--set: unknown key 'body.colour'" \
    "$exe" steady --set body.colour=red
check "--set bad value" 2 "--set: mesh.nodes = 'many': expected an integer" \
    "$exe" resistance --set mesh.nodes=many
check "--set without =" 2 "--set 'hook.length': expected SECTION.KEY=VALUE" \
    "$exe" steady --set hook.length
check "pitch too small for the radius" 2 "neighbouring turns of the tube would overlap" \
    "$exe" steady --set flagellum.pitch=0.08
check "bad height" 2 "--height: expected a positive number" \
    "$exe" resistance --height -1
check "height inside the body" 2 "would touch or cross the wall" \
    "$exe" resistance --height 0.5
check "unknown option" 2 "unknown option: --frobnicate" \
    "$exe" steady --frobnicate
check "unknown command" 2 "unknown command: fly" \
    "$exe" fly
check "malformed sweep" 2 "--sweep: expected KEY=START:STOP:STEP" \
    "$exe" steady --sweep hook.stiffness=1:2
check "sweep of an unknown key" 2 "unknown key 'hook.colour'" \
    "$exe" steady --sweep hook.colour=1:2:0.5
check "resume with a scene file" 2 "no scene file is taken" \
    "$exe" run --resume "${TMPDIR:-/tmp}/hs_cli_resume" scene.ini
check "initial.angle out of range" 2 "initial.angle" \
    "$exe" run --set wall.enabled=1 --set initial.angle=100
check "bad vector value" 2 "initial.force = '1, 2': expected 3 numbers" \
    "$exe" run --set "initial.force=1, 2"
# and good input works
if "$exe" steady --set mesh.nodes=300 | grep -q '"U_star"'; then
    echo "PASS: steady prints U_star"; pass=$((pass + 1))
else
    echo "FAIL: steady prints U_star"; fail=$((fail + 1))
fi
if "$exe" --version | grep -q '^hookswim '; then
    echo "PASS: --version"; pass=$((pass + 1))
else
    echo "FAIL: --version"; fail=$((fail + 1))
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
