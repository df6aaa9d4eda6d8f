#!/bin/bash
# readme_commands.sh HOOKSWIM README.md SOURCE_DIR - every hookswim command line shown in
# README.md's code blocks parses: each is run as `hookswim --dry-run ...` from SOURCE_DIR
# (so that scenes/... resolve) and must exit 0, else the test fails naming the line.
#
# Which lines: inside ``` blocks, each part (split at `&&` and `;`, a trailing `# comment`
# cut) that starts with `hookswim ` or `build/hookswim `.  Skipped: synopsis lines with
# placeholders ([...], A|B, ..., $VAR, upper-case DIR/NAME/SCENE words), said as skipped.
# `run` lines are checked only once `hookswim --dry-run run` writes nothing (probed first);
# until then they are reported as pending.
set -u
hs=$1 readme=$2 src=$3
name=$(basename "$readme")
[ -x "$hs" ] || { echo "readme_commands: no executable $hs"; exit 2; }
[ -r "$readme" ] || { echo "readme_commands: cannot read $readme"; exit 2; }
scratch=$(mktemp -d) || exit 2
trap 'rm -rf "$scratch"' EXIT

# Does `--dry-run run` stop before writing?  (A run that ignores it would create X.)
run_ok=0
"$hs" --dry-run run --set time.duration=1 --out "$scratch/X" >/dev/null 2>&1 &
probe=$!
for _ in $(seq 200); do # up to 20 s: it returns at once, or creates X and starts stepping
    kill -0 $probe 2>/dev/null || break
    [ -e "$scratch/X" ] && break
    sleep 0.1
done
kill $probe 2>/dev/null
wait $probe 2>/dev/null
[ -e "$scratch/X" ] || run_ok=1
[ $run_ok = 1 ] || echo "readme_commands: 'hookswim --dry-run run' still runs: README's run lines pending"

checked=0 failed=0 skipped=0 pending=0 lineno=0 inblock=0
while IFS= read -r line || [ -n "$line" ]; do
    lineno=$((lineno + 1))
    case $line in '```'*) inblock=$((1 - inblock)); continue ;; esac
    [ $inblock = 1 ] || continue
    # cut a trailing comment (a # after whitespace, outside quotes: README keeps them simple)
    code=$(printf '%s\n' "$line" | sed -E 's/[[:space:]]+#.*$//')
    # the parts of a compound line
    while IFS= read -r part; do
        part=$(printf '%s' "$part" | sed -E 's/^[[:space:]]+//; s/[[:space:]]+$//')
        case $part in hookswim\ *|build/hookswim\ *|hookswim|build/hookswim) ;; *) continue ;; esac
        args=${part#build/}
        args=${args#hookswim}
        if printf '%s' "$args" | grep -Eq '\[|\||\.\.\.|…|\$|\b(DIR|NAME|SCENE|FILE|KEY|COLUMN|OUT)\b'; then
            echo "skipped (placeholders), $name:$lineno: $part"
            skipped=$((skipped + 1))
            continue
        fi
        eval "set -- $args" 2>/dev/null || { echo "FAIL $name:$lineno: cannot split: $part"; failed=$((failed + 1)); continue; }
        if [ "${1:-}" = run ] && [ $run_ok = 0 ]; then
            echo "pending (run has no --dry-run yet), $name:$lineno: $part"
            pending=$((pending + 1))
            continue
        fi
        out=$(cd "$src" && "$hs" --dry-run "$@" 2>&1 >/dev/null)
        rc=$?
        checked=$((checked + 1))
        if [ $rc != 0 ]; then
            echo "FAIL $name:$lineno (exit $rc): $part"
            printf '  %s\n' "$out"
            failed=$((failed + 1))
        fi
    done < <(printf '%s\n' "$code" | sed -E 's/[[:space:]]*(&&|;)[[:space:]]*/\n/g')
done < "$readme"

echo "readme_commands: $checked command lines checked, $failed failed, $skipped skipped (placeholders), $pending pending (run)"
[ $checked -gt 0 ] || { echo "readme_commands: no command lines found in $readme"; exit 1; }
[ $failed = 0 ]
