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
    out=$(timeout -k 2 30 "$@" 2>/tmp/hs_cli_err.$$) # a regression that hangs fails, after 30 s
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
check "a misspelt key in a file: the key meant" 2 "bad_unknown_key.ini:4: unknown key 'hook.lenght' (did you mean 'hook.length'?" \
    "$exe" steady "$data/bad_unknown_key.ini"
check "a misspelt --set key: the key meant" 2 "--set: unknown key 'hook.stifness' (did you mean 'hook.stiffness'?" \
    "$exe" steady --set hook.stifness=2
check "two letters swapped: the key meant" 2 "unknown key 'time.tdt' (did you mean 'time.dt'?" \
    "$exe" steady --set time.tdt=0.1
check "a misspelt --sweep key: the key meant" 2 "--sweep: unknown key 'hook.stifnes' (did you mean 'hook.stiffness'?" \
    "$exe" steady --sweep hook.stifnes=1:2:0.5
check "nothing near: no guess" 2 "unknown key 'body.colour' (\`hookswim keys\` lists them all)" \
    "$exe" steady --set body.colour=red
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
check "export of no run" 2 "export $data/no_such_run: No such file or directory" \
    "$exe" export "$data/no_such_run"
check "export --every 0" 2 "export --every: expected a whole number of rows >= 1, got: 0" \
    "$exe" export "$data/no_such_run" --every 0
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
# issue 17: what used to be cut, parsed on, or read for ever
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 -c "print('[time]\n; ' + 'a long comment ' * 14 + 'duration = 0.07')" > "$tmp/long_comment.ini"
check "a comment line too long is refused, not cut and parsed" 2 \
    "long_comment.ini:2: a line of 227 characters, longer than the 198 a line may have" \
    "$exe" steady "$tmp/long_comment.ini"
check "a value too long is refused, not cut" 2 "flagellum.pitch: a value of 306 characters, longer than the 255" \
    "$exe" steady --set "flagellum.pitch=3.$(printf '0%.0s' {1..300})junk"
check "/dev/zero is refused, not read for ever" 2 "/dev/zero:1: a NUL byte: not a text file" \
    "$exe" resistance /dev/zero
head -c 2000000 /dev/urandom | tr -d '\000' > "$tmp/random.ini"
check "a binary file is refused at its first bad line" 2 "random.ini:" "$exe" resistance "$tmp/random.ini"
python3 -c "print('; a comment line of some ninety characters, repeated until the file is larger than 1 MiB\n' * 12000, end='')" > "$tmp/big.ini"
check "a file over 1 MiB is refused" 2 "larger than 1048576 bytes" "$exe" steady "$tmp/big.ini"
python3 -c "
print('[body]')
for i in range(100000): print('k%d = 1' % i)" > "$tmp/many_keys.ini"
check "100,000 unknown keys: the first one is the error" 2 "many_keys.ini:2: unknown key 'body.k0'" \
    "$exe" resistance "$tmp/many_keys.ini"
printf '[flagellum]\nhandedness = 0\n' > "$tmp/hand0.ini"
check "handedness 0 names its line" 2 "hand0.ini:2: flagellum.handedness = 0" "$exe" steady "$tmp/hand0.ini"
check "an unknown --sweep key is the sweep's" 2 "--sweep: unknown key 'hook.colour'" \
    "$exe" steady --sweep hook.colour=1:2:0.5
check "vector separated by spaces" 2 "initial.force = '1 2 3': expected 3 numbers separated by commas" \
    "$exe" run --set "initial.force=1 2 3" --set mesh.nodes=100 --set time.duration=0.01 --out "$tmp/never"
check "vector with empty fields" 2 "initial.force = '1,,,2,3': expected 3 numbers" \
    "$exe" run --set "initial.force=1,,,2,3" --set mesh.nodes=100 --set time.duration=0.01 --out "$tmp/never"
[ ! -e "$tmp/never" ] && { echo "PASS: refused runs wrote nothing"; pass=$((pass + 1)); } ||
    { echo "FAIL: a refused run created its --out"; fail=$((fail + 1)); }
# a newline in a scene file's name stays inside the resolved scene's first (comment) line
nl_ini="$tmp/new
line.ini"
printf '[time]\nduration = 0.01\n' > "$nl_ini"
if "$exe" run "$nl_ini" --set mesh.nodes=100 --out "$tmp/nl" 2>/dev/null && [ "$(head -c 1 "$tmp/nl/scene.ini")" = ";" ] &&
   "$exe" steady "$tmp/nl/scene.ini" --set mesh.nodes=100 > /dev/null 2>&1 &&
   head -1 "$tmp/nl/scene.ini" | grep -qF 'new\x0aline.ini'; then
    echo "PASS: a newline in the scene's name: DIR/scene.ini reads back"; pass=$((pass + 1))
else
    echo "FAIL: a newline in the scene's name: $(head -2 "$tmp/nl/scene.ini" 2>&1)"; fail=$((fail + 1))
fi
# an --out that cannot be written: exit 2 and the reason, whether it exists or not
if mkdir -p "$tmp/ro" && mount -t tmpfs -o ro,size=64k tmpfs "$tmp/ro" 2>/dev/null; then
    check "an existing --out that cannot be written" 2 "Read-only file system" "$exe" run --out "$tmp/ro"
    check "an --out that cannot be created" 2 "Read-only file system" "$exe" run --out "$tmp/ro/sub"
    umount "$tmp/ro"
elif [ "$(id -u)" -ne 0 ]; then
    mkdir -p "$tmp/ro2" && chmod 555 "$tmp/ro2"
    check "an existing --out that cannot be written" 2 "Permission denied" "$exe" run --out "$tmp/ro2"
    check "an --out that cannot be created" 2 "Permission denied" "$exe" run --out "$tmp/ro2/sub"
else
    echo "SKIP: unwritable --out (root without mount)"
fi

# issue 18: commands that surprised.  render redraws the saved run's physics: another
# physics is refused by name, with what to do instead
tiny=(--set mesh.nodes=100 --set time.duration=0.01)
"$exe" run "${tiny[@]}" --out "$tmp/r1" 2>/dev/null
if "$exe" --version | grep -q "renderer: .*yes"; then
    check "render --set of a physics key" 2 "render --set hook.stiffness: only render.* keys may be set here" \
        "$exe" render "$tmp/r1" --set render.fps=10 --set hook.stiffness=3
    check "render --set says what to do instead" 2 "run a new run: hookswim run $tmp/r1/scene.ini --set body.aspect=5" \
        "$exe" render "$tmp/r1" --frame 0.01 "$tmp/never.png" --set body.aspect=5
    # issue 20: the flow's keys (render.flow = off | plane | wall)
    check "render.flow = sideways" 2 "render.flow = 'sideways': expected one of off|plane|wall" \
        "$exe" render "$tmp/r1" --frame 0.01 "$tmp/never.png" --set render.flow=sideways
    check "render.flow = wall without the wall" 2 "render.flow = wall needs wall.enabled = 1" \
        "$exe" render "$tmp/r1" --frame 0.01 "$tmp/never.png" --set render.flow=wall
    check "render.flow_resolution below 4" 2 "render.flow_resolution = 2: expected an integer in [4, 1024]" \
        "$exe" render "$tmp/r1" --frame 0.01 "$tmp/never.png" --set render.flow=plane --set render.flow_resolution=2
    check "render.flow_resolution not whole" 2 "render.flow_resolution = '64.5': expected an integer" \
        "$exe" run "${tiny[@]}" --set render.flow=plane --set render.flow_resolution=64.5 --out "$tmp/never_run"
    [ ! -e "$tmp/never.png" ] && [ ! -e "$tmp/r1/movie.mp4" ] && { echo "PASS: refused renders wrote nothing"; pass=$((pass + 1)); } ||
        { echo "FAIL: a refused render wrote a picture or movie"; fail=$((fail + 1)); }
fi
# a new run into a directory that holds a run: refused (nothing written) unless --force
listing() { (cd "$1" && find . -exec md5sum {} + 2>/dev/null; find . | sort); }
before=$(listing "$tmp/r1")
check "run --out into a run" 2 "run --out $tmp/r1: holds a run already (scene.ini, trajectory.csv, checkpoint, summary.json)" \
    "$exe" run "${tiny[@]}" --out "$tmp/r1"
check "the refusal says how to proceed" 2 "hookswim run --resume $tmp/r1 continues it, --force replaces it" \
    "$exe" run "${tiny[@]}" --out "$tmp/r1"
check "--dry-run refuses it too" 2 "holds a run already" "$exe" --dry-run run "${tiny[@]}" --out "$tmp/r1"
[ "$(listing "$tmp/r1")" = "$before" ] && { echo "PASS: the refused runs changed nothing in the run"; pass=$((pass + 1)); } ||
    { echo "FAIL: a refused run changed $tmp/r1"; fail=$((fail + 1)); }
mkdir -p "$tmp/m1" && echo movie > "$tmp/m1/movie.mp4"
check "a directory holding only a movie is a run's" 2 "holds a run already (movie.mp4)" "$exe" run "${tiny[@]}" --out "$tmp/m1"
[ ! -e "$tmp/m1/run.lock" ] && [ "$(ls "$tmp/m1")" = movie.mp4 ] && { echo "PASS: refused before the lock: nothing written"; pass=$((pass + 1)); } ||
    { echo "FAIL: the refusal wrote into $tmp/m1: $(ls "$tmp/m1")"; fail=$((fail + 1)); }
check "--resume with --force" 2 "--force (a new run over it) is not taken" "$exe" run --resume "$tmp/r1" --force
# --force: the old run's outputs go (a movie and stills it never wrote here too), a user's files stay
mkdir -p "$tmp/r1/frames"
echo old movie > "$tmp/r1/movie.mp4"
echo old still > "$tmp/r1/frames/still_00000.png"
echo old still > "$tmp/r1/frames/still_00007.png"
echo notes > "$tmp/r1/notes.txt"
echo plot > "$tmp/r1/plot.png"
old_traj=$(md5sum < "$tmp/r1/trajectory.csv")
"$exe" run "${tiny[@]}" --set time.duration=0.005 --out "$tmp/r1" --force 2>"$tmp/force.err"
rc=$?
if [ $rc -eq 0 ] && [ ! -e "$tmp/r1/movie.mp4" ] && [ ! -e "$tmp/r1/frames" ] && [ ! -e "$tmp/r1/plot.png" ] &&
   [ "$(cat "$tmp/r1/notes.txt")" = notes ] && [ "$(md5sum < "$tmp/r1/trajectory.csv")" != "$old_traj" ] &&
   grep -q '"completed"' "$tmp/r1/summary.json"; then
    echo "PASS: --force removed the old movie.mp4, frames/ and plot.png, kept notes.txt, ran"; pass=$((pass + 1))
else
    echo "FAIL: --force: exit $rc ($(cat "$tmp/force.err")), left: $(cd "$tmp/r1" && find . | sort | tr '\n' ' ')"; fail=$((fail + 1))
fi
mkdir -p "$tmp/r1/frames" && echo old still > "$tmp/r1/frames/still_00003.png" && echo mine > "$tmp/r1/frames/mine.txt"
"$exe" run "${tiny[@]}" --out "$tmp/r1" --force 2>"$tmp/force.err"
rc=$?
[ $rc -eq 0 ] && [ "$(ls "$tmp/r1/frames")" = mine.txt ] && grep -qF "frames kept: it holds files other than" "$tmp/force.err" &&
    { echo "PASS: --force removed the stills only, a user's file in frames/ kept and said"; pass=$((pass + 1)); } ||
    { echo "FAIL: --force with a user's file in frames/: exit $rc, frames/: $(ls "$tmp/r1/frames" 2>&1 | tr '\n' ' ')"; fail=$((fail + 1)); }
# what is not a run's runs as before: a folder of other files, a folder holding only the scene given
mkdir -p "$tmp/u1" "$tmp/s1" && echo notes > "$tmp/u1/notes.txt" && cp "$tmp/r1/scene.ini" "$tmp/s1/scene.ini"
"$exe" run "${tiny[@]}" --out "$tmp/u1" 2>/dev/null && [ "$(cat "$tmp/u1/notes.txt")" = notes ] &&
    "$exe" run "$tmp/s1/scene.ini" --out "$tmp/s1" 2>/dev/null && [ -s "$tmp/s1/trajectory.csv" ] &&
    { echo "PASS: runs into a folder of other files and beside their own scene.ini"; pass=$((pass + 1)); } ||
    { echo "FAIL: a run into a folder without a run was refused"; fail=$((fail + 1)); }

# issue 18: every command answers --help (and -h) on stdout, exit 0, doing nothing else
help_dir=$(mktemp -d)
for c in steady run render export field resistance imgdiff plot figure study keys; do
    out=$(cd "$help_dir" && "$exe" $c --help 2>&1 >/dev/null); rc=$?   # stderr
    std=$(cd "$help_dir" && "$exe" $c -h 2>/dev/null)
    [ $rc -eq 0 ] && [ -z "$out" ] && head -1 <<<"$std" | grep -q "^usage: hookswim $c\b" &&
        { echo "PASS: $c --help and -h: exit 0, its usage line"; pass=$((pass + 1)); } ||
        { echo "FAIL: $c --help: exit $rc, stderr '$out', stdout '$(head -1 <<<"$std")'"; fail=$((fail + 1)); }
done
[ -z "$(ls -A "$help_dir")" ] && { echo "PASS: --help wrote nothing"; pass=$((pass + 1)); } ||
    { echo "FAIL: --help wrote $(ls -A "$help_dir")"; fail=$((fail + 1)); }
out=$(cd "$help_dir" && "$exe" run --set time.duration=0.01 --out "$help_dir/r" --help 2>&1); rc=$?
[ $rc -eq 0 ] && head -1 <<<"$out" | grep -q "^usage: hookswim run" && [ ! -e "$help_dir/r" ] &&
    { echo "PASS: --help after other arguments: help, no run"; pass=$((pass + 1)); } ||
    { echo "FAIL: run ... --help: exit $rc, '$(head -1 <<<"$out")'"; fail=$((fail + 1)); }
"$exe" help render | cmp -s - <("$exe" render --help) && "$exe" --help | grep -qF "$("$exe" help field | sed -n 3p)" &&
    { echo "PASS: help CMD = CMD --help, and in hookswim --help"; pass=$((pass + 1)); } ||
    { echo "FAIL: help render differs from render --help, or field's text not in --help"; fail=$((fail + 1)); }
check "help of no command" 2 "help: unknown command: fly" "$exe" help fly
check "the value of a --set is not --help" 2 "--set '--help': expected SECTION.KEY=VALUE" "$exe" steady --set --help
# the keys run --resume --help names are those the code takes, and the README's
keys=$("$exe" run --help | sed -n 's/^ *\(time\.duration.*\) only$/\1/p')
refused=$("$exe" --dry-run run --resume "$help_dir/none" --set hook.stiffness=2 2>&1)
ok_keys=1
read -ra key_list <<<"$(sed 's/, / /g; s/ and / /' <<<"$keys")" # (no glob: render.* stays as it is)
for k in "${key_list[@]}"; do
    kv="${k/\*/fps}=1"
    "$exe" --dry-run run --resume "$help_dir/none" --set "$kv" 2>/dev/null || ok_keys=0
    grep -qF "\`$k\`" "$data/../../README.md" || ok_keys=0
done
[ -n "$keys" ] && [ $ok_keys -eq 1 ] && grep -qF "only $keys may change" <<<"$refused" &&
    { echo "PASS: run --help's resume keys ($keys) are taken, others refused with the same list, README names them"; pass=$((pass + 1)); } ||
    { echo "FAIL: resume keys: help '$keys', refusal '$refused', each taken/in README: $ok_keys"; fail=$((fail + 1)); }
rm -rf "$help_dir"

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
