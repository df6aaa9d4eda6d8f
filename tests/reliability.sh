#!/usr/bin/env bash
# Faults a long run must survive (issue 17), each against the uninterrupted run's files:
#  - a full disk: the run stops with the trajectory's file and errno first, keeps a whole
#    checkpoint, leaves no summary saying "completed"; once there is room, --resume gives
#    the uninterrupted trajectory byte for byte (also for a completed run extended on a
#    disk that fills);
#  - a kill -9 soak: killed at several random moments, resumed each time, the end result
#    byte-identical;
#  - two writers: a second `run` into a running run's directory, and a second `study` on
#    a running study, are refused or share the points (each point computed once);
#  - resume trusts no edited scene or implausible checkpoint;
#  - a movie.mp4.part left by kill -9 is removed by --resume, and summary.json says the
#    movie is not whole; a render into a running run's directory is refused; SIGTERM stops
#    a run inside one long feed of movie frames, and one during its set-up (at once, the
#    directory untouched).
# The full disk is a tiny tmpfs where mount works (root), else a file-size limit (ulimit
# -f: writes fail with EFBIG the same way; HS_TEST_NO_MOUNT=1 forces it).  Usage:
# reliability.sh HOOKSWIM
set -u
exe=$(realpath "$1")
export OPENBLAS_NUM_THREADS=1
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
work=$(mktemp -d)
mounted=()
cleanup() { for m in "${mounted[@]}"; do umount "$m" 2>/dev/null; done; rm -rf "$work"; }
trap cleanup EXIT
cd "$work" || exit 1
small=(--set mesh.nodes=100 --set run.checkpoint_every=0)
"$exe" run "${small[@]}" --set time.duration=1 --out ref 2>/dev/null
[ "$(field ref/summary.json status)" = completed ] && ok "reference run completed ($(rows ref/trajectory.csv) rows)" ||
    bad "reference run: $(field ref/summary.json status)"

# ---- a full disk ----------------------------------------------------------------------
# small_fs DIR KB: a file system of about KB kilobytes at DIR (tmpfs), or "" and a
# file-size limit of KB for the commands run through in_small
limit=""
small_fs() {
    mkdir -p "$1"
    if [ -z "${HS_TEST_NO_MOUNT:-}" ] && mount -t tmpfs -o size="$2"k tmpfs "$1" 2>/dev/null; then mounted+=("$1"); limit=""; else limit=$2; fi
}
in_small() { if [ -n "$limit" ]; then (trap '' XFSZ; ulimit -f "$limit"; "$@"); else "$@"; fi; }
small_fs full 40
in_small "$exe" run "${small[@]}" --set time.duration=1 --out full/r 2> full.err
rc=$?
if [ $rc = 1 ] && grep -q "trajectory.csv: \(No space left on device\|File too large\)" full.err &&
   [ "$(head -1 full.err | grep -c trajectory.csv)" = 1 ] && [ -f full/r/checkpoint ] &&
   [ "$(field full/r/summary.json status)" != completed ]; then
    ok "full disk: exit 1, the trajectory's error first ($(head -1 full.err)), a checkpoint, no 'completed'"
else
    bad "full disk: exit $rc, $(cat full.err), summary '$(field full/r/summary.json status)'"
fi
cp -r full/r full_copy
"$exe" run --resume full_copy 2>/dev/null
cmp -s ref/trajectory.csv full_copy/trajectory.csv && [ "$(field full_copy/summary.json status)" = completed ] &&
    ok "full disk: resumed with room, the trajectory is the uninterrupted one byte for byte" ||
    bad "full disk: the resumed trajectory differs from the reference"
# a completed run extended on a disk that fills: its old summary must not stay "completed"
small_fs ext 48
"$exe" run "${small[@]}" --set time.duration=0.05 --out ext/r 2>/dev/null
in_small "$exe" run --resume ext/r --set time.duration=1 2> ext.err
rc=$?
st=$(field ext/r/summary.json status)
[ $rc = 1 ] && [ "$st" != completed ] && ok "full disk while extending a completed run: exit 1, summary '${st:-none}'" ||
    bad "full disk while extending: exit $rc, summary '$st' beside $(rows ext/r/trajectory.csv) rows"

# ---- kill -9 at random moments, resumed each time --------------------------------------
"$exe" run "${small[@]}" --set run.checkpoint_every=0.2 --set time.duration=1 --out soak 2>/dev/null &
pid=$!
kills=0
for k in 1 2 3 4; do
    sleep "0.$((RANDOM % 8 + 2))"
    kill -0 $pid 2>/dev/null || break
    kill -9 $pid
    wait $pid 2>/dev/null
    kills=$((kills + 1))
    "$exe" run --resume soak 2>/dev/null &
    pid=$!
done
wait $pid
for _ in 1 2 3; do # a kill right after the start may leave no checkpoint yet to resume
    [ "$(field soak/summary.json status)" = completed ] && break
    [ -f soak/checkpoint ] && "$exe" run --resume soak 2>/dev/null ||
        "$exe" run "${small[@]}" --set run.checkpoint_every=0.2 --set time.duration=1 --out soak --force 2>/dev/null
done
cmp -s ref/trajectory.csv soak/trajectory.csv && ok "kill -9 soak: $kills kills, each resumed, byte-identical" ||
    bad "kill -9 soak: $kills kills, the trajectory differs ($(rows soak/trajectory.csv) rows)"

# ---- two writers -------------------------------------------------------------------------
"$exe" run "${small[@]}" --set time.duration=20 --out two 2>/dev/null &
pid=$!
wait_rows $pid two/trajectory.csv 2 120
"$exe" run "${small[@]}" --set time.duration=0.05 --out two --force 2> two.err
rc=$?
"$exe" run --resume two 2> two_resume.err
rc2=$?
"$exe" run "${small[@]}" --set time.duration=0.05 --out two 2> two_plain.err
rc3=$?
kill -TERM $pid
wait $pid
if [ $rc = 2 ] && grep -q "in use by another process (pid $pid)" two.err && [ $rc2 = 2 ] &&
   grep -q "pid $pid" two_resume.err && [ $rc3 = 2 ] && grep -q "holds a run already" two_plain.err &&
   [ -n "$(rows_ok two/trajectory.csv)" ]; then
    ok "two writers: a second run --force and a --resume exit 2 naming pid $pid, one without --force is refused, the trajectory whole"
else
    bad "two writers: exit $rc, $rc2 and $rc3: $(cat two.err two_resume.err two_plain.err)"
fi
"$exe" run "${small[@]}" --set time.duration=20 --out two_r 2>/dev/null &
pid=$!
wait_rows $pid two_r/trajectory.csv 2 120
"$exe" render two_r --set render.width=64 --set render.height=48 2> two_render.err
rc=$?
kill -TERM $pid
wait $pid
[ $rc = 2 ] && grep -q "in use by another process (pid $pid)" two_render.err && [ ! -e two_r/movie.mp4.part ] &&
    ok "a render into a running run's directory exits 2 naming pid $pid" || bad "render beside a run: exit $rc, $(cat two_render.err)"
mkdir st
printf '[study]\nvary = hook.stiffness\nvalues = 1, 1.5, 2, 2.5\nset = mesh.nodes=100\nset = time.duration=0.2\n' > st/study.ini
"$exe" study st --jobs 1 > st1.out 2>&1 &
pid=$!
sleep 0.3
"$exe" study st --jobs 1 > st2.out 2>&1
wait $pid
runs=$(cat st/points/*.log | grep -c "steps to t =")
done_n=$(grep -c ",done," st/index.csv)
[ "$runs" = 4 ] && [ "$done_n" = 4 ] && ok "two studies at once: 4 points done, each computed once" ||
    bad "two studies at once: $runs runs for 4 points, $done_n done: $(cat st1.out st2.out)"

# ---- resume trusts no edited scene, no implausible checkpoint -----------------------------
"$exe" run "${small[@]}" --set time.duration=0.05 --out ed 2>/dev/null
cp ed/scene.ini ed.ini
cp ed/checkpoint ed.ckpt
resume_refused() { # name, expected text
    "$exe" run --resume ed --set time.duration=0.1 2> ed.err
    local rc=$?
    [ $rc = 2 ] && grep -qF -- "$2" ed.err && [ "$(field ed/summary.json status)" = completed ] &&
        ok "resume refuses $1 (exit 2: $(cat ed.err))" || bad "resume of $1: exit $rc, $(cat ed.err)"
    cp ed.ini ed/scene.ini
    cp ed.ckpt ed/checkpoint
}
sed -i 's/^stiffness = 1$/stiffness = 0.6/' ed/scene.ini
resume_refused "an edited hook.stiffness" "hook.stiffness = 0.6, but the checkpoint's run had hook.stiffness = 1"
sed -i 's/^nodes = 100$/nodes = 120/' ed/scene.ini
resume_refused "an edited mesh.nodes" "mesh.nodes = 120, but the checkpoint's run had mesh.nodes = 100"
sed -i 's/^t .*/t 0x1p+40/' ed/checkpoint
resume_refused "t = 2^40" "is past the time.duration"
sed -i 's/^hook_m \(\S*\) \(\S*\) -/hook_m \1 \2 /' ed/checkpoint
resume_refused "m_3 of the wrong sign" "the hook's m_3 = 1, not -tau^M"

# ---- a movie.mp4.part left by kill -9 ------------------------------------------------------
mv=(--set render.movie=1 --set render.width=64 --set render.height=48 --set render.time_per_second=0.05)
"$exe" run "${small[@]}" "${mv[@]}" --set time.duration=1 --out mp 2>/dev/null &
pid=$!
wait_rows $pid mp/trajectory.csv 15 120
kill -9 $pid
wait $pid 2>/dev/null
had_part=$([ -f mp/movie.mp4.part ] && echo 1 || echo 0)
"$exe" run --resume mp 2>/dev/null
whole=$(python3 -c "import json;print(json.load(open('mp/summary.json'))['movie']['whole'])" 2>/dev/null)
[ "$had_part" = 1 ] && [ ! -e mp/movie.mp4.part ] && [ "$whole" = False ] &&
    ok "kill -9 with a movie: --resume removes movie.mp4.part, summary: movie not whole" ||
    bad "kill -9 with a movie: part before $had_part, after $([ -e mp/movie.mp4.part ] && echo 1 || echo 0), whole '$whole'"
"$exe" run "${small[@]}" "${mv[@]}" --set time.duration=0.3 --out mw 2>/dev/null
whole=$(python3 -c "import json;print(json.load(open('mw/summary.json'))['movie']['whole'])" 2>/dev/null)
[ "$whole" = True ] && ok "a completed run's movie is whole" || bad "a completed run's movie: whole '$whole'"

# a signal stops a run inside one long feed of movie frames (about 980,000 frames due in
# the first step): exit 143, interrupted, within seconds (signalled directly: timeout(1)
# would send a second SIGTERM, which kills at once by design)
"$exe" run --set mesh.nodes=100 --set time.duration=0.02 --set render.movie=1 --set render.width=16 \
    --set render.height=16 --set render.time_per_second=6.1e-7 --out long_feed 2>/dev/null &
pid=$!
sleep 2.5
kill -TERM $pid
t0=$(date +%s.%N)
for _ in $(seq 1 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
hung=0
kill -0 $pid 2>/dev/null && { kill -9 $pid; hung=1; }
wait $pid
rc=$?
dt=$(python3 -c "import time;print('%.1f' % (time.time() - $t0))")
[ $rc = 143 ] && [ "$(field long_feed/summary.json status)" = interrupted ] && [ -f long_feed/movie.mp4 ] &&
    ok "SIGTERM inside a long feed of movie frames: exit 143 after ${dt} s, interrupted, movie.mp4 kept" ||
    bad "SIGTERM inside a long feed of frames: exit $rc$([ $hung = 1 ] && echo ' (still running 10 s later: killed)'), status '$(field long_feed/summary.json status)'"

# with standard input closed the lock may get descriptor 0: still the run's own
"$exe" run "${small[@]}" --set time.duration=0.02 --out stdin_closed 0<&- 2> stdin_closed.err
rc=$?
[ $rc = 0 ] && [ "$(field stdin_closed/summary.json status)" = completed ] && ok "a run with standard input closed" ||
    bad "a run with standard input closed: exit $rc, $(cat stdin_closed.err)"

# a signal during the set-up (the BEM of 2000 nodes, the steady hook) ends the process at
# once, the directory's earlier run untouched, even by --force (it clears when the run starts)
"$exe" run "${small[@]}" --set time.duration=0.02 --out setup 2>/dev/null
sums=$(md5sum setup/summary.json setup/scene.ini setup/trajectory.csv)
"$exe" run --set mesh.nodes=2000 --set initial.hook=steady --out setup --force 2>/dev/null &
pid=$!
sleep 1
kill -TERM $pid
for _ in $(seq 1 50); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
kill -0 $pid 2>/dev/null && kill -9 $pid
wait $pid
rc=$?
[ $rc = 143 ] && [ "$(md5sum setup/summary.json setup/scene.ini setup/trajectory.csv)" = "$sums" ] &&
    ok "SIGTERM during the set-up: exit 143 at once, the earlier run untouched" ||
    bad "SIGTERM during the set-up: exit $rc, the earlier run's files $( [ "$(md5sum setup/summary.json setup/scene.ini setup/trajectory.csv 2>/dev/null)" = "$sums" ] && echo kept || echo changed)"

summary
