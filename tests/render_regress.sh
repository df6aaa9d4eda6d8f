#!/bin/bash
# The regression suite and its command: the canonical frames match tests/regress/ (pixel
# for pixel when the renderer's identity is the references'); with another identity the
# tolerant comparison decides; a changed or missing reference is a mismatch with a diff
# picture; `update` replaces the references and their identity.
# Then `hookswim imgdiff`: exit 0 match, 1 differ (with count, largest difference, box),
# 2 for bad input with a message, no diff picture written then.
set -u
regress=$1 refs=$2 hookswim=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
check() { # name expected-status command...
  local name=$1 want=$2; shift 2
  "$@" > "$dir/out" 2>&1
  local rc=$?
  if [ $rc -eq "$want" ]; then echo "PASS: $name (exit $rc)"; else echo "FAIL: $name: exit $rc, expected $want"; cat "$dir/out"; fail=1; fi
}
check "the frames match the references in tests/regress" 0 "$regress" check "$refs" "$dir/o1"
cat "$dir/out"

cp -r "$refs" "$dir/other"
printf 'renderer: another rasteriser\nversion: 0\nsamples: 4\n' > "$dir/other/identity.txt"
check "another renderer identity: the tolerant comparison decides, and matches" 0 "$regress" check "$dir/other" "$dir/o2"
grep -q "tolerant comparison decides" "$dir/out" || { echo "FAIL: the tolerant mode was not announced"; fail=1; }

cp -r "$refs" "$dir/swapped"
cp "$refs/free_follow_bent.png" "$dir/swapped/free_follow_straight.png"
check "a changed reference (bent hook for straight) is a mismatch" 1 "$regress" check "$dir/swapped" "$dir/o3"
grep "free_follow_straight" "$dir/out"
[ -s "$dir/o3/free_follow_straight.diff.png" ] || { echo "FAIL: no diff picture for the mismatch"; fail=1; }

cp -r "$refs" "$dir/missing"
rm "$dir/missing/wall_top_bent.png"
check "a missing reference is a mismatch" 1 "$regress" check "$dir/missing" "$dir/o4"
grep -q "wall_top_bent .*no usable reference" "$dir/out" || { echo "FAIL: the missing reference is not named"; fail=1; }

check "update replaces the references" 0 "$regress" update "$dir/swapped" "$dir/o5"
cmp -s "$dir/swapped/free_follow_straight.png" "$dir/o5/free_follow_straight.png" &&
  cmp -s "$dir/swapped/identity.txt" "$dir/o5/identity.txt" || { echo "FAIL: update did not install the new frames"; fail=1; }
check "after update, check matches pixel for pixel" 0 "$regress" check "$dir/swapped" "$dir/o6"
grep -q "identical pixels required" "$dir/out" || { echo "FAIL: exact mode not used after update"; fail=1; }
check "bad use exits 2" 2 "$regress" check

a=$refs/free_follow_bent.png b=$refs/free_follow_straight.png
check "imgdiff: an image against itself matches" 0 "$hookswim" imgdiff "$a" "$a"
grep -q "^match" "$dir/out" || { echo "FAIL: imgdiff did not say match"; fail=1; }
check "imgdiff: bent against straight hook differs" 1 "$hookswim" imgdiff "$a" "$b" --diff "$dir/d.png"
cat "$dir/out"
grep -q "pixels differ" "$dir/out" && grep -q "largest difference" "$dir/out" && grep -q "within x" "$dir/out" &&
  [ -s "$dir/d.png" ] || { echo "FAIL: imgdiff's report or diff picture incomplete"; fail=1; }
check "imgdiff: --max-pixels large enough makes it a match" 0 "$hookswim" imgdiff "$a" "$b" --max-pixels 100000
printf 'not a png' > "$dir/text.png"
for bad in "missing.png:No such file" "text.png:not a PNG" "small:sizes must agree"; do
  f=${bad%%:*} says=${bad#*:}
  [ "$f" = small ] && f=$refs/../../media/still_kh1_t1.png || f=$dir/$f
  check "imgdiff: bad input ($says) exits 2" 2 "$hookswim" imgdiff "$a" "$f" --diff "$dir/never.png"
  grep -q "$says" "$dir/out" || { echo "FAIL: message lacks '$says': $(cat "$dir/out")"; fail=1; }
  [ ! -e "$dir/never.png" ] || { echo "FAIL: a diff picture was written for bad input"; fail=1; }
done
check "imgdiff: --threshold 2 exits 2" 2 "$hookswim" imgdiff "$a" "$a" --threshold 2
check "imgdiff: one image only exits 2" 2 "$hookswim" imgdiff "$a"
exit $fail
