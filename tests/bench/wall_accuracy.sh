#!/usr/bin/env bash
# wall_accuracy.sh - cost against accuracy near the wall: scenes/wall_kh1_a.ini (shape A,
# k^H = 1, 548 nodes, from 1 abar) run for T tau-bar with fixed steps (bdf2, the default,
# with and without the start's ramp, and bdf3) and with adaptive steps, each compared with
# a reference run (bdf3 at dt = 0.00125, a quarter of the scene's dt; traj_diff.py:
# the largest difference in h, psi and e^B_z over the run); prints CPU-seconds per tau-bar
# beside the difference.  Runs are kept in OUT and reused when complete (delete OUT to
# measure again).  One core each (OPENBLAS_NUM_THREADS=1), JOBS runs at a time.
# Usage: tests/bench/wall_accuracy.sh [T (3)] [OUT (wall_accuracy)] [JOBS (1)]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
hookswim=${HOOKSWIM:-$root/build/hookswim}
T=${1:-3}
out=${2:-wall_accuracy}
jobs=${3:-1}
mkdir -p "$out"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# name and settings of each run; the first is the reference
runs=(
  "ref_bdf3_dt0.00125|--set time.dt=0.00125 --set time.scheme=bdf3 --set time.ramp=10"
  "bdf2_dt0.005|--set time.dt=0.005"
  "bdf2_dt0.005_ramp|--set time.dt=0.005 --set time.ramp=10"
  "bdf3_dt0.005|--set time.dt=0.005 --set time.scheme=bdf3 --set time.ramp=10"
  "bdf3_dt0.0075|--set time.dt=0.0075 --set time.scheme=bdf3 --set time.ramp=10"
  "bdf3_dt0.01|--set time.dt=0.01 --set time.scheme=bdf3 --set time.ramp=10"
  "adaptive_rtol1e-4|--set time.adaptive=1 --set time.rtol=1e-4"
)
one() {
  local name=${1%%|*} sets=${1#*|}
  local dir=$out/$name
  if [ -f "$dir/summary.json" ] && grep -q '"status": "completed"' "$dir/summary.json"; then return 0; fi
  # shellcheck disable=SC2086
  /usr/bin/time -f "%U %S" -o "$dir.cpu" "$hookswim" run "$root/scenes/wall_kh1_a.ini" --out "$dir" --force \
    --set time.duration="$T" --set run.checkpoint_every=0 $sets > "$dir.log" 2>&1 || true
}
export -f one
export out T hookswim root
printf '%s\n' "${runs[@]}" | xargs -P "$jobs" -I{} bash -c 'one "$@"' _ {}
ref=$out/${runs[0]%%|*}/trajectory.csv
printf '%-24s %8s %10s %11s %11s %11s\n' run steps "CPU-s/tau" "max|dh|" "max|dpsi|" "max|deB_z|"
for r in "${runs[@]}"; do
  name=${r%%|*}
  [ -f "$out/$name.cpu" ] || continue
  cpu=$(awk '{print $1 + $2}' "$out/$name.cpu")
  t_end=$(tail -1 "$out/$name/trajectory.csv" | cut -d, -f1)
  d=$(python3 "$here/traj_diff.py" "$out/$name/trajectory.csv" "$ref" "$T")
  steps=$(echo "$d" | awk '{print $4}')
  printf '%-24s %8s %10.1f %11s %11s %11s\n' "$name" "$steps" "$(echo "$cpu / $t_end" | bc -l)" \
    "$(echo "$d" | awk '{print $6}')" "$(echo "$d" | awk '{print $8}')" "$(echo "$d" | awk '{print $10}')"
done
