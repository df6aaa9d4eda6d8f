#!/bin/bash
# The comparator across rasterisers: the canonical regression frames rendered by llvmpipe
# and by softpipe (GALLIUM_DRIVER=softpipe; both without MSAA, which softpipe lacks)
# differ in a few edge pixels in place and must match under `hookswim imgdiff`'s
# default tolerance.  Skips (77) when softpipe is not available.
set -u
regress=$1 hookswim=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$regress" render "$dir/llvmpipe" --samples 1 > "$dir/l.log" 2>&1 || { cat "$dir/l.log"; exit 1; }
if ! GALLIUM_DRIVER=softpipe "$regress" render "$dir/softpipe" --samples 1 > "$dir/s.log" 2>&1 ||
   ! grep -q softpipe "$dir/softpipe/identity.txt"; then
  cat "$dir/s.log"
  echo "SKIP: softpipe is not available"
  exit 77
fi
head -2 "$dir/llvmpipe/identity.txt" "$dir/softpipe/identity.txt"
fail=0 changed=0
for a in "$dir"/llvmpipe/*.png; do
  name=$(basename "$a")
  out=$("$hookswim" imgdiff "$a" "$dir/softpipe/$name")
  rc=$?
  echo "$name: $(echo "$out" | head -1 | sed 's/.*: //')"
  [ $rc -eq 0 ] || { echo "FAIL: $name: llvmpipe and softpipe differ beyond the tolerance"; echo "$out"; fail=1; }
  n=$(echo "$out" | sed -n 's/.*; \([0-9]*\) changed in place.*/\1/p' | head -1)
  changed=$((changed + ${n:-0}))
done
echo "pixels changed in place between the rasterisers, all frames: $changed"
[ "$changed" -gt 0 ] || { echo "FAIL: llvmpipe and softpipe frames are identical: this test proves nothing"; fail=1; }
[ $fail -eq 0 ] && echo "PASS: llvmpipe and softpipe frames match under the tolerance"
exit $fail
