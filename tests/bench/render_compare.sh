#!/bin/bash
# render_compare.sh - two builds' bench_render side by side: alternated runs (old, new,
# old, new, ...), each figure the median over the runs, the load average before and after.
#   tests/bench/render_compare.sh OLD/bench_render NEW/bench_render [frames] [runs] [label=ENV ...]
# Each label=ENV (e.g. serial=BENCH_SERIAL=1, "nocull=BENCH_CULL=0 BENCH_SERIAL=1") adds a
# column: the new build run with that environment, in the same alternation.  The "before"
# build is the base commit built apart, e.g.
#   git archive BASE | tar -x -C /tmp/base && cp tests/bench/bench_render.c /tmp/base/tests/bench/ &&
#   cmake -S /tmp/base -B /tmp/base/build -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/base/build --target bench_render
# (this bench_render.c builds against the old library too: it measures the same way).
set -u
old=$(realpath "$1") new=$(realpath "$2") frames=${3:-40} runs=${4:-5}
shift $(( $# < 4 ? $# : 4 ))
labels=(before after) envs=("" "")
for x in "$@"; do labels+=("${x%%=*}"); envs+=("${x#*=}"); done
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cd "$dir" || exit 2
echo "load before: $(uptime)"
for ((k = 0; k < runs; k++)); do
  for ((c = 0; c < ${#labels[@]}; c++)); do
    bin=$new; [ "$c" -eq 0 ] && bin=$old
    env BENCH_PNG=0 ${envs[$c]} "$bin" "$frames" > out 2>&1 || { cat out; exit 1; }
    grep '^bench_render:' out >> "col$c"
  done
done
echo "load after:  $(uptime)"
echo "1280x720, 4x MSAA, $frames frames a run (the first not counted), median of $runs alternated runs"
{
  printf '%-22s' "ms a frame"; for l in "${labels[@]}"; do printf ' %12s' "$l"; done; echo
  for key in render geometry draw resolve readback convert encode cpu fps; do
    case $key in
      render) name="render (draw call)";; geometry) name="  geometry (CPU)";; draw) name="  draw (llvmpipe)";;
      resolve) name="  MSAA resolve";; readback) name="  readback+overlay";; convert) name="RGBA->yuv420p";;
      encode) name="encode (x264 calls)";; cpu) name="CPU, all threads";; fps) name="end to end, fps";;
    esac
    printf '%-22s' "$name"
    for ((c = 0; c < ${#labels[@]}; c++)); do
      awk -v k="$key" '{for (i = 2; i < NF; i += 2) if ($i == k) print $(i + 1)}' "col$c" | sort -g |
        awk '{v[NR] = $1} END {m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf " %12.1f", m}'
    done
    echo
  done
}
