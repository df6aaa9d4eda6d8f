#!/bin/bash
# Studies whose points continue from their neighbours (study.ini: continue), above the
# wall: with `continue = nearest` and values 1, 0.9, 1.1 both later points start from
# point 0's final state (their first trajectory row is point 0's last: the pose, the
# flagellum's axis e^T and the gap to the wall; the hook state is the one of the new
# stiffness that puts the flagellum there), index.csv says so, and their scenes hold that
# state as initial.* keys; a point whose source collided continues from the source's own
# source; a point whose source is not done exits 2 under --point; --slurm runs the points
# one at a time; 2 MPI ranks give the same bytes as one process.
# Usage: study_continue.sh HOOKSWIM
set -u
exe=$1
. "$(dirname "$0")/lib.sh"
export OPENBLAS_NUM_THREADS=1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
make_study() { # DIR MODE VALUES
  mkdir -p "$1"
  cat > "$1/study.ini" <<INI
[study]
vary = hook.stiffness
values = $3
continue = $2
set = mesh.nodes=300
set = initial.hook=steady
set = wall.enabled=1
set = initial.height=1.2
set = time.duration=0.05
INI
}
# the largest difference between the placing columns (x^B, e^B, e^perp, e^T, the gap) of
# two trajectory rows, relative to 1 + |value|
state_diff() { # FILE_A ROW_A FILE_B ROW_B (ROW: a line number, or "last")
  awk -F, -v ra="$2" -v rb="$4" '
    FNR == 1 { n = 0; for (c = 1; c <= NF; c++) if ($c ~ /^(x|y|z|eB_.|eP_.|eT_.|gap)$/) col[++n] = c; next }
    { last[FILENAME] = $0 }
    FILENAME == ARGV[1] && FNR == ra { a = $0 }
    FILENAME == ARGV[2] && FNR == rb { b = $0 }
    END {
      if (ra == "last") a = last[ARGV[1]]; if (rb == "last") b = last[ARGV[2]]
      split(a, A, ","); split(b, B, ","); m = 0
      for (k = 1; k <= n; k++) { d = A[col[k]] - B[col[k]]; if (d < 0) d = -d; d /= 1 + (A[col[k]] < 0 ? -A[col[k]] : A[col[k]]); if (d > m) m = d }
      printf "%.3g\n", (a == "" || b == "") ? 1 : m
    }' "$1" "$3"
}

make_study "$dir/near" nearest "1, 0.9, 1.1"
"$exe" study "$dir/near" --jobs 2 > "$dir/near.out" 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "3 of 3 points done" "$dir/near.out" && ok "continue = nearest: 3 of 3 done" \
  || bad "continue = nearest: exit $rc: $(cat "$dir/near.out")"
for p in 001 002; do
  d=$(state_diff "$dir/near/points/000/trajectory.csv" last "$dir/near/points/$p/trajectory.csv" 2)
  awk -v d="$d" 'BEGIN { exit !(d < 1e-9) }' && ok "point $p starts where point 000 ended: pose, e^T, gap (largest difference $d)" \
    || bad "point $p's first row differs from point 000's last by $d"
  grep -q "^; continued from point 0 " "$dir/near/points/$p.ini" && grep -q "^hook = given" "$dir/near/points/$p.ini" \
    && ok "points/$p.ini says where it continued from and holds the state" || bad "points/$p.ini: $(head -3 "$dir/near/points/$p.ini")"
done
awk -F, 'NR == 1 { ok = $NF == "from" } NR == 2 { ok = ok && $NF == "" } NR > 2 { ok = ok && $NF == "0" } END { exit !ok }' \
  "$dir/near/index.csv" && ok "index.csv: points 1 and 2 from point 0" || bad "index.csv: $(cat "$dir/near/index.csv")"
d=$(state_diff "$dir/near/points/000/trajectory.csv" 2 "$dir/near/points/001/trajectory.csv" 2)
awk -v d="$d" 'BEGIN { exit !(d > 1e-6) }' && ok "a continued start is not the scene's start (differs by $d)" \
  || bad "point 001 started where point 000 did ($d)"

# a source that collided: point 2 continues from point 0 (its summary says accumulating)
make_study "$dir/skip" previous "1, 1.05, 1.1"
mkdir -p "$dir/skip/points/000" "$dir/skip/points/001"
cp "$dir/near/points/000/checkpoint" "$dir/skip/points/000/"
echo '{"status": "completed", "outcome": "accumulating", "t_end": 0.1}' > "$dir/skip/points/000/summary.json"
echo '{"status": "completed", "outcome": "collided", "t_end": 0.05}' > "$dir/skip/points/001/summary.json"
"$exe" study "$dir/skip" --point 2 > "$dir/skip.out" 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "^; continued from point 0 " "$dir/skip/points/002.ini" &&
  awk -v d="$(state_diff "$dir/near/points/000/trajectory.csv" last "$dir/skip/points/002/trajectory.csv" 2)" 'BEGIN { exit !(d < 1e-9) }' \
  && ok "source collided: point 2 continues from point 0" || bad "collided source: exit $rc: $(cat "$dir/skip.out"; head -2 "$dir/skip/points/002.ini")"

make_study "$dir/wait" previous "1, 1.05, 1.1"
out=$("$exe" study "$dir/wait" --point 2 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "point 2 continues from point 1, which is not done" && ok "--point 2 before its source: exit 2: $out" \
  || bad "--point 2 before its source: exit $rc: $out"
[ ! -e "$dir/wait/points/002/trajectory.csv" ] && ok "... and nothing run" || bad "point 2 ran without its source"

"$exe" study "$dir/near" --slurm > /dev/null 2>&1 && grep -q -- "--array=0-2%1" "$dir/near/study.slurm" \
  && ok "--slurm: one task at a time (%1)" || bad "--slurm: $(grep array "$dir/near/study.slurm")"
make_study "$dir/bad" sideways "1, 2"
out=$("$exe" study "$dir/bad" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "study.ini:4: continue = 'sideways'" && ok "continue = sideways: exit 2: $out" \
  || bad "continue = sideways: exit $rc: $out"

if [ -n "${LSAN_OPTIONS:-}" ]; then # the sanitizer build: Open MPI's own leaks would fail it (study_e2e is left out there)
  echo "SKIP: MPI under LeakSanitizer (Open MPI leaks on its own); the other checks ran"
elif command -v mpirun > /dev/null; then
  make_study "$dir/mpi" nearest "1, 0.9, 1.1"
  mpi_opts=(--oversubscribe)
  [ "$(id -u)" -eq 0 ] && mpi_opts+=(--allow-run-as-root)
  mpirun "${mpi_opts[@]}" -np 2 "$exe" study "$dir/mpi" > "$dir/mpi.out" 2>&1; rc=$?
  same=1
  for p in 000 001 002; do cmp -s "$dir/near/points/$p/trajectory.csv" "$dir/mpi/points/$p/trajectory.csv" || same=0; done
  [ $rc -eq 0 ] && [ $same -eq 1 ] && ok "2 MPI ranks = one process, byte for byte (rank 1 waits for point 0)" \
    || bad "MPI: exit $rc: $(tail -5 "$dir/mpi.out")"
else
  echo "SKIP: mpirun not installed (apt-get install openmpi-bin)"
fi

summary
