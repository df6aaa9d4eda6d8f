#!/usr/bin/env bash
# `study --slurm` writes a job script that runs from wherever it is submitted: the study's
# directory and the executable as absolute paths (written from a relative path), each
# array task running its own point.  Slurm is faked: `srun` on the PATH runs its
# arguments, SLURM_ARRAY_TASK_ID picks the task, and the script is run by bash from
# another directory.  A study's path that #SBATCH lines cannot carry (a space) is refused
# with exit 2, no script written.  The progress lines of run, study and render give an
# ETA that is "?", or a number of s/min/h, never negative.  Usage: study_slurm.sh HOOKSWIM
set -u
exe=$(realpath "$1")
export OPENBLAS_NUM_THREADS=1
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
make_study() {
  mkdir -p "$1"
  cat > "$1/study.ini" <<INI
[study]
vary = hook.stiffness
values = 1, 1.2
set = mesh.nodes=100
set = initial.hook=steady
set = time.duration=0.02
INI
}

make_study st
"$exe" study st --slurm > slurm.out 2>&1; rc=$?
script=$work/st/study.slurm
[ $rc -eq 0 ] && [ -f "$script" ] && ok "--slurm from a relative path: $(cat slurm.out)" || bad "--slurm: exit $rc: $(cat slurm.out)"
grep -q -- "--output=$work/st/points/slurm-%a.out" "$script" && ok "#SBATCH --output is absolute" ||
  bad "output line: $(grep -- --output "$script")"
grep -q "^srun $exe study $work/st --point" "$script" && ok "srun line: absolute executable and study" ||
  bad "srun line: $(grep srun "$script")"

# the fake Slurm: srun runs its arguments; the task's index in the environment
mkdir -p fakebin elsewhere
printf '#!/bin/sh\nexec "$@"\n' > fakebin/srun
chmod +x fakebin/srun
(cd elsewhere && PATH="$work/fakebin:$PATH" SLURM_ARRAY_TASK_ID=1 bash "$script") > task1.out 2>&1; rc=$?
[ $rc -eq 0 ] && [ "$(field st/points/001/summary.json status)" = completed ] && [ ! -e st/points/000/summary.json ] &&
  ok "task 1, submitted from another directory, ran point 1 alone" || bad "task 1: exit $rc: $(tail -3 task1.out)"
(cd / && PATH="$work/fakebin:$PATH" SLURM_ARRAY_TASK_ID=0 bash "$script") > task0.out 2>&1; rc=$?
[ $rc -eq 0 ] && [ "$(field st/points/000/summary.json status)" = completed ] &&
  ok "task 0, submitted from /, ran point 0" || bad "task 0: exit $rc: $(tail -3 task0.out)"
"$exe" study st --jobs 1 > again.out 2>&1
grep -q "2 of 2 points done" again.out && ok "the study then has both points: $(tail -1 again.out)" ||
  bad "after the tasks: $(cat again.out)"

make_study "with space"
"$exe" study "with space" --slurm > space.out 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "cannot carry" space.out && [ ! -e "with space/study.slurm" ] &&
  ok "a path with a space is refused: $(cat space.out)" || bad "path with a space: exit $rc: $(cat space.out)"

# progress lines: every ETA is ?, or a number of s, min or h (never "-0 s")
eta_ok() { # FILE: the ETAs of its progress lines
  local etas
  etas=$(tr '\r' '\n' < "$1" | grep -o 'ETA [^ ]* [a-z]*\|ETA ?' | sort -u)
  [ -n "$etas" ] && ! grep -qv -E '^ETA (\?|[0-9]+ (s|min)|[0-9]+\.[0-9] h)' <<<"$etas" && echo "$etas" | tr '\n' ';'
}
"$exe" run --set mesh.nodes=100 --set time.duration=0.05 --out r --progress 2> run.err > /dev/null
e=$(eta_ok run.err) && ok "run --progress: ETAs $e" || bad "run --progress: $(tr '\r' '\n' < run.err | tail -3)"
make_study st2
"$exe" study st2 --jobs 1 --progress 2> study.err > /dev/null
e=$(eta_ok study.err) && ok "study --progress: ETAs $e" || bad "study --progress: $(tr '\r' '\n' < study.err | tail -3)"
if "$exe" render r --set render.width=160 --set render.height=90 --progress -o r/small.mp4 2> render.err > /dev/null; then
  e=$(eta_ok render.err) && ok "render --progress: ETAs $e" || bad "render --progress: $(tr '\r' '\n' < render.err | tail -3)"
else
  grep -q -i 'render' render.err && echo "SKIP: render: built without the renderer: $(tail -1 render.err)" ||
    bad "render: $(tail -3 render.err)"
fi
summary
