#!/bin/bash
# Studies: a study of 4 points run straight through (--jobs 1); the same study stopped by
# SIGTERM part-way (--jobs 2: exit 143, points partial) and started again finishes with
# trajectories byte for byte those of the straight run; with 2 MPI ranks (when mpirun is
# installed) the same again; --slurm writes a job array; --point K,K runs those points
# alone; a bad study.ini or --point exits 2, and so does a study.ini changed after its
# points ran (points/study.ini keeps the one they ran with); a study moved without its
# trajectories keeps its done points and runs the rest afresh.
# Usage: study_e2e.sh HOOKSWIM
set -u
exe=$1
export OPENBLAS_NUM_THREADS=1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
pass=0 fail=0
ok() { echo "PASS: $*"; pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
make_study() {
  mkdir -p "$1"
  cat > "$1/study.ini" <<INI
[study]
vary = hook.stiffness
values = 0.8, 1, 1.2, 1.5
set = mesh.nodes=300
set = initial.hook=steady
set = time.duration=0.15
INI
}
same_as_ref() { # study dir: every point's trajectory equals the reference's
  for i in 000 001 002 003; do cmp -s "$dir/ref/points/$i/trajectory.csv" "$1/points/$i/trajectory.csv" || return 1; done
}

make_study "$dir/ref"
t0=$(date +%s.%N)
"$exe" study "$dir/ref" --jobs 1 > "$dir/ref.out" 2>&1; rc=$?
t1=$(date +%s.%N)
grep -q "4 of 4 points done" "$dir/ref.out" && [ $rc -eq 0 ] && ok "straight through, --jobs 1: 4 of 4 done" \
  || bad "straight run: exit $rc: $(cat "$dir/ref.out")"
[ "$(grep -c ',done,' "$dir/ref/index.csv")" -eq 4 ] && ok "index.csv: 4 points done" || bad "index.csv: $(cat "$dir/ref/index.csv")"

make_study "$dir/int"
"$exe" study "$dir/int" --jobs 2 > "$dir/int1.out" 2>&1 &
pid=$!
for k in $(seq 1 100); do
  [ -s "$dir/int/points/000/trajectory.csv" ] && [ "$(wc -l < "$dir/int/points/000/trajectory.csv")" -gt 4 ] && break
  sleep 0.1
done
kill -TERM $pid
wait $pid; rc=$?
left=$(grep -c -v ',done,' "$dir/int/index.csv")
[ $rc -eq 143 ] && [ "$left" -gt 1 ] && ok "SIGTERM: exit 143, $((left - 1)) points not done ($(grep -c ',partial,' "$dir/int/index.csv") partial)" \
  || bad "SIGTERM: exit $rc, index: $(cat "$dir/int/index.csv")"
# the stopped study moved without its trajectories (as the repository keeps the outcome
# map's studies): its done points stay done, its partial ones start again (a checkpoint
# resumes only with the trajectory it continues) and end as the straight run's
cp -r "$dir/int" "$dir/moved"
rm -f "$dir"/moved/points/*/trajectory.csv "$dir"/moved/points/*/run.lock
was_done=$(grep -c ',done,' "$dir/moved/index.csv")
was_partial=$(grep -c ',partial,' "$dir/moved/index.csv")
"$exe" study "$dir/int" --jobs 2 > "$dir/int2.out" 2>&1; rc=$?
[ $rc -eq 0 ] && grep -q "4 of 4 points done" "$dir/int2.out" && ok "restarted: 4 of 4 done" || bad "restart: exit $rc: $(cat "$dir/int2.out")"
same_as_ref "$dir/int" && ok "stopped and restarted = straight through, byte for byte" || bad "the restarted study's trajectories differ"
"$exe" study "$dir/moved" --jobs 2 > "$dir/moved.out" 2>&1; rc=$?
rerun=0 kept=0
for i in 000 001 002 003; do
  if [ -f "$dir/moved/points/$i/trajectory.csv" ]; then
    cmp -s "$dir/ref/points/$i/trajectory.csv" "$dir/moved/points/$i/trajectory.csv" && rerun=$((rerun + 1))
  else
    kept=$((kept + 1))
  fi
done
[ $rc -eq 0 ] && grep -q "4 of 4 points done" "$dir/moved.out" && [ $kept -eq "$was_done" ] && [ $((rerun + kept)) -eq 4 ] \
  && ok "moved without trajectories ($was_done done, $was_partial partial): the done kept, the $rerun others run afresh = straight" \
  || bad "moved study: exit $rc, $kept kept (of $was_done done), $rerun equal to the straight run: $(cat "$dir/moved.out")"
"$exe" study "$dir/int" > "$dir/int3.out" 2>&1; rc=$?
[ $rc -eq 0 ] && ok "a finished study runs nothing again" || bad "re-run of a finished study: exit $rc"
sed 's/time.duration=0.15/time.duration=0.2/' "$dir/int/study.ini" > "$dir/changed.ini"
cp "$dir/int/study.ini" "$dir/kept.ini" && cp "$dir/changed.ini" "$dir/int/study.ini"
idx=$(cat "$dir/int/index.csv")
"$exe" study "$dir/int" > "$dir/int4.out" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "not the settings its points were run with" "$dir/int4.out" && [ "$(cat "$dir/int/index.csv")" = "$idx" ] \
  && ok "study.ini changed after its points ran: exit 2, named, nothing run" || bad "changed study.ini: exit $rc: $(cat "$dir/int4.out")"
cp "$dir/kept.ini" "$dir/int/study.ini"

if command -v mpirun > /dev/null; then
  make_study "$dir/mpi"
  mpi_opts=(--oversubscribe)
  [ "$(id -u)" -eq 0 ] && mpi_opts+=(--allow-run-as-root)
  mpirun "${mpi_opts[@]}" -np 2 "$exe" study "$dir/mpi" > "$dir/mpi.out" 2>&1; rc=$?
  [ $rc -eq 0 ] && same_as_ref "$dir/mpi" && ok "2 MPI ranks = --jobs 1, byte for byte" \
    || bad "MPI: exit $rc: $(tail -5 "$dir/mpi.out")"
else
  echo "SKIP: mpirun not installed (apt-get install openmpi-bin)"
fi

"$exe" study "$dir/ref" --slurm > /dev/null 2>&1 && grep -q -- "--array=0-3" "$dir/ref/study.slurm" &&
  grep -q -- "--point" "$dir/ref/study.slurm" && ok "--slurm: a job array of 4 tasks" || bad "--slurm: $(cat "$dir/ref/study.slurm" 2>&1)"
"$exe" study "$dir/ref" --point 2 > /dev/null 2>&1 && ok "--point 2 of a finished study: nothing to do, exit 0" || bad "--point 2 failed"
make_study "$dir/some"
"$exe" study "$dir/some" --point 3,1 --jobs 2 > "$dir/some.out" 2>&1; rc=$?
[ $rc -eq 0 ] && [ "$(grep -c ',done,' "$dir/some/index.csv")" -eq 2 ] && grep -q '^1,.*,done,' "$dir/some/index.csv" &&
  grep -q '^3,.*,done,' "$dir/some/index.csv" && cmp -s "$dir/ref/points/003/trajectory.csv" "$dir/some/points/003/trajectory.csv" &&
  ok "--point 3,1: those two done (= the straight run's), 0 and 2 not run" || bad "--point 3,1: exit $rc: $(cat "$dir/some/index.csv")"
for v in 1,x 7 ""; do
  out=$("$exe" study "$dir/some" --point "$v" 2>&1); rc=$?
  [ $rc -eq 2 ] && echo "$out" | grep -q -- "--point" && ok "--point '$v': exit 2: $out" || bad "--point '$v': exit $rc: $out"
done

mkdir -p "$dir/bad"
printf '[study]\nvary = hook.stiffness\nvalues = 1, x\n' > "$dir/bad/study.ini"
out=$("$exe" study "$dir/bad" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "values" && ok "bad values: exit 2: $out" || bad "bad values: exit $rc: $out"
printf '[study]\nvary = hook.stiffnes\nvalues = 1\n' > "$dir/bad/study.ini"
out=$("$exe" study "$dir/bad" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "study.ini:2: vary = .hook.stiffnes.: not a scene key" && ok "unknown key: exit 2: $out" || bad "unknown key: exit $rc: $out"
"$exe" study "$dir/nothere" > /dev/null 2>&1; rc=$?
[ $rc -eq 2 ] && ok "no study.ini: exit 2" || bad "no study.ini: exit $rc"
echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
