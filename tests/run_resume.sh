#!/usr/bin/env bash
# End to end: a run above the wall stopped by SIGTERM ends cleanly (status interrupted,
# every file complete and readable, a checkpoint), and `run --resume DIR` then gives the
# uninterrupted run's trajectory byte for byte; after kill -9 the files still parse, at
# most one checkpoint interval is lost and the resumed run is again identical; a run
# pointed at the wall ends collided, one pointed away ends escaped; bad --resume input
# exits 2; a continuation may change time.geometry, and its scene says so; a run from
# before time.geometry and solver.method goes on implicit and direct.  Both hook
# models, the elastic one with adaptive steps and the GMRES solver (time.adaptive,
# solver.method), and with the third-order scheme and the start's ramp (time.scheme =
# bdf3, time.ramp), stopped within the ramp; a run kept without its trajectory goes on
# with --new-trajectory.  Usage: run_resume.sh HOOKSWIM
set -u
exe=$1
export OPENBLAS_NUM_THREADS=1
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
wall=(--set wall.enabled=1 --set mesh.nodes=300 --set initial.height=1.6 --set initial.angle=5)

for model in rigid kirchhoff adaptive bdf3; do
    # stopped after about a fifth of the run: by rows written, not by seconds (a loaded
    # machine may take its time to start); bdf3 with the ramp, stopped within the ramp's
    # 88 steps
    if [ $model = rigid ]; then dur=1.2; kill_rows=25; else dur=0.6; kill_rows=12; fi
    [ $model = bdf3 ] && kill_rows=40
    hm=$model; [ $model = adaptive ] || [ $model = bdf3 ] && hm=kirchhoff
    base=(--set hook.model=$hm --set time.duration=$dur "${wall[@]}")
    [ $hm = kirchhoff ] && base+=(--set initial.hook=steady)
    [ $model = adaptive ] && base+=(--set time.adaptive=1 --set time.rtol=1e-3 --set solver.method=gmres)
    [ $model = bdf3 ] && base+=(--set time.scheme=bdf3 --set time.ramp=10)
    rm -rf rr_full_$model rr_term_$model rr_kill_$model
    "$exe" run "${base[@]}" --out rr_full_$model 2>/dev/null
    [ "$(field rr_full_$model/summary.json status)" = completed ] && ok "$model: uninterrupted run completed" ||
        bad "$model: uninterrupted run: $(field rr_full_$model/summary.json status)"
    if [ $model = adaptive ]; then # the steps are the controller's, not time.dt's
        nd=$(python3 -c "import csv,sys; print(len({r['dt'] for r in csv.DictReader(open(sys.argv[1]))}))" \
             rr_full_$model/trajectory.csv 2>/dev/null)
        rj=$(field rr_full_$model/summary.json steps_rejected)
        [ -n "$nd" ] && [ "$nd" -gt 5 ] && [ -n "$rj" ] && ok "$model: $nd different steps, $rj rejected" ||
            bad "$model: adaptive steps not taken (different steps '$nd', rejected '$rj')"
    fi

    # SIGTERM part-way
    "$exe" run "${base[@]}" --out rr_term_$model 2>/dev/null &
    pid=$!
    wait_rows $pid rr_term_$model/trajectory.csv $kill_rows
    kill -TERM $pid
    wait $pid
    rc=$?
    st=$(field rr_term_$model/summary.json status)
    n=$(rows_ok rr_term_$model/trajectory.csv)
    if [ $rc = 143 ] && [ "$st" = interrupted ] && [ -n "$n" ] && [ -f rr_term_$model/checkpoint ] &&
       [ ! -e rr_term_$model/checkpoint.tmp ]; then
        ok "$model: SIGTERM: exit 143, status interrupted, $n whole rows, a checkpoint"
    else
        bad "$model: SIGTERM: exit $rc, status '$st', rows '$n'"
    fi
    if [ $model = kirchhoff ]; then
        # a checkpoint written before the stepper kept its history for the cubic
        # extrapolation (no mem_n_hist, mem_zprev2, mem_zprev3) resumes with none: the
        # next three placings start from the linear one, and the run stays on the straight
        # run's course to about the Newton tolerance (1e-5 of the hook's scale)
        rm -rf rr_oldck && cp -r rr_term_$model rr_oldck
        nh=$(grep -c "^mem_n_hist 3$" rr_oldck/checkpoint)
        sed -i '/^mem_n_hist\|^mem_zprev2\|^mem_zprev3/d' rr_oldck/checkpoint
        "$exe" run --resume rr_oldck 2>/dev/null; rc=$?
        dev=$(python3 -c "
import csv,sys
a=list(csv.reader(open(sys.argv[1]))); b=list(csv.reader(open(sys.argv[2])))
assert len(a)==len(b) and a[0]==b[0]
print('%.1e' % max(abs(float(x)-float(y)) for i,(x,y) in enumerate(zip(a[-1],b[-1])) if a[0][i] in ('x','y','z','eB_x','eB_y','eB_z','psi','h')))" \
            rr_full_$model/trajectory.csv rr_oldck/trajectory.csv 2>/dev/null)
        if [ $rc = 0 ] && [ "$nh" = 1 ] && [ -n "$dev" ] && python3 -c "import sys; sys.exit(not float(sys.argv[1]) < 1e-4)" "$dev"; then
            ok "$model: a checkpoint without the extrapolation's history resumes, within $dev of the straight run at its end"
        else
            bad "$model: resume of a checkpoint without the history: exit $rc, history in the original '$nh', deviation '$dev'"
        fi
    fi
    "$exe" run --resume rr_term_$model 2>/dev/null
    if cmp -s rr_full_$model/trajectory.csv rr_term_$model/trajectory.csv; then
        ok "$model: resumed after SIGTERM = uninterrupted, byte for byte ($(rows_ok rr_term_$model/trajectory.csv) rows)"
    else
        bad "$model: resumed after SIGTERM differs from the uninterrupted run"
    fi

    # a finished run extended by --resume --set time.duration: its last step was a whole
    # step (t reaches the old end only up to rounding), so BDF2 goes on as in one run
    # straight through, byte for byte (fixed steps only: an adaptive run's last step is cut
    # to end at its time.duration, so the continuation starts from there)
    rm -rf rr_ext
    [ $model = adaptive ] || {
    half=$(python3 -c "print($dur / 2)")
    "$exe" run "${base[@]}" --set time.duration=$half --out rr_ext 2>/dev/null
    "$exe" run --resume rr_ext --set time.duration=$dur 2>/dev/null
    cmp -s rr_full_$model/trajectory.csv rr_ext/trajectory.csv &&
        ok "$model: a finished run (to $half) extended by --resume = the longer run, byte for byte" ||
        bad "$model: a finished run extended by --resume differs from the longer run"
    }

    # a run kept without its trajectory (a study's point in a repository: scene, summary,
    # checkpoint) goes on with --new-trajectory: its rows are the longer run's after the
    # checkpoint, its verdict and near-wall numbers the longer run's (last_tau aside)
    if [ $model = bdf3 ]; then
        rm -rf rr_nt
        "$exe" run "${base[@]}" --set time.duration=$half --out rr_nt 2>/dev/null
        n_half=$(($(wc -l < rr_nt/trajectory.csv) - 1))
        rm rr_nt/trajectory.csv
        out=$("$exe" run --resume rr_nt --set time.duration=$dur 2>&1); rc=$?
        [ $rc = 2 ] && echo "$out" | grep -q -- "--new-trajectory" && [ ! -e rr_nt/trajectory.csv ] &&
            ok "$model: --resume without the trajectory: exit 2, --new-trajectory named, nothing written" ||
            bad "$model: --resume without the trajectory: exit $rc: $out"
        "$exe" run --resume rr_nt --set time.duration=$dur --new-trajectory 2>/dev/null; rc=$?
        same=$(python3 -c "
import json,sys
a,b=(json.load(open(f)) for f in sys.argv[1:3])
na,nb=a['near_wall'],b['near_wall']
na.pop('last_tau',None); nb.pop('last_tau',None)
print(int(a['outcome']==b['outcome'] and na==nb and abs(b.get('trajectory_from',-1)-float(sys.argv[3]))<1e-9))" \
            rr_full_$model/summary.json rr_nt/summary.json $half 2>/dev/null)
        if [ $rc = 0 ] && cmp -s <(head -1 rr_full_$model/trajectory.csv; tail -n +$((n_half + 2)) rr_full_$model/trajectory.csv) \
               rr_nt/trajectory.csv && [ "$same" = 1 ] &&
           grep -q "^; resumed at t = $half with a new trajectory.csv" rr_nt/scene.ini; then
            ok "$model: --resume --new-trajectory: the rows after t = $half the longer run's byte for byte, the same verdict and near-wall numbers, noted in scene and summary"
        else
            bad "$model: --resume --new-trajectory: exit $rc, summaries alike '$same', $(grep '^; resumed' rr_nt/scene.ini)"
        fi
        cp rr_nt/trajectory.csv rr_nt/before.csv
        out=$("$exe" run --resume rr_nt --set time.duration=1 --new-trajectory 2>&1); rc=$?
        [ $rc = 2 ] && echo "$out" | grep -q "exists" && cmp -s rr_nt/trajectory.csv rr_nt/before.csv &&
            ok "$model: --new-trajectory where the trajectory is there: exit 2, it stays ($out)" ||
            bad "$model: --new-trajectory over a trajectory: exit $rc: $out"
        out=$("$exe" run --new-trajectory --set time.duration=0.01 --out rr_nt2 2>&1); rc=$?
        [ $rc = 2 ] && [ ! -e rr_nt2 ] && ok "--new-trajectory without --resume: exit 2, nothing made" ||
            bad "--new-trajectory without --resume: exit $rc: $out"
    fi

    # kill -9 with a checkpoint every second
    "$exe" run "${base[@]}" --set run.checkpoint_every=1 --out rr_kill_$model 2>/dev/null &
    pid=$!
    for _ in $(seq 1 1500); do [ -f rr_kill_$model/checkpoint ] || ! kill -0 $pid 2>/dev/null && break; sleep 0.2; done
    wait_rows $pid rr_kill_$model/trajectory.csv $(($(rows rr_kill_$model/trajectory.csv) + 3))
    kill -KILL $pid
    wait $pid 2>/dev/null
    n=$(rows_ok rr_kill_$model/trajectory.csv)
    ck=$(python3 -c "
import sys
L=open(sys.argv[1]).read().split('\n')
assert L[0].startswith('hookswim-checkpoint') and 'end' in L
print([l.split()[1] for l in L if l.startswith('t ')][0])" rr_kill_$model/checkpoint 2>/dev/null)
    [ -n "$n" ] && [ -n "$ck" ] && ok "$model: kill -9: $n whole rows, a whole checkpoint (t = $ck)" ||
        bad "$model: kill -9: rows '$n', checkpoint '$ck'"
    "$exe" run --resume rr_kill_$model 2>/dev/null
    cmp -s rr_full_$model/trajectory.csv rr_kill_$model/trajectory.csv &&
        ok "$model: resumed after kill -9 = uninterrupted, byte for byte" ||
        bad "$model: resumed after kill -9 differs from the uninterrupted run"
done

# outcomes: heading into the wall, and away from it (rigid hook, coarse mesh)
rm -rf rr_hit rr_away
"$exe" run --set hook.model=rigid "${wall[@]}" --set initial.height=2.2 --set initial.angle=30 \
    --set run.collide_gap=0.05 --set time.duration=5 --out rr_hit 2>/dev/null
o=$(field rr_hit/summary.json outcome)
[ "$o" = collided ] && ok "heading into the wall: collided at t = $(field rr_hit/summary.json t_end)" ||
    bad "heading into the wall: outcome '$o'"
"$exe" run --set hook.model=rigid "${wall[@]}" --set initial.height=6 --set initial.angle=-30 --set run.escape_height=7 \
    --set time.duration=5 --out rr_away 2>/dev/null
o=$(field rr_away/summary.json outcome)
[ "$o" = escaped ] && ok "heading away: escaped at t = $(field rr_away/summary.json t_end)" ||
    bad "heading away: outcome '$o'"

# bad input (and the directories of the runs below, from an earlier run of this test:
# a new run does not go into a run's directory without --force)
rm -rf rr_in rr_old rr_gfull rr_g
out=$("$exe" run --set wall.enabled=1 --set initial.height=1.2 --set initial.angle=40 --out rr_in 2>&1)
[ $? = 2 ] && echo "$out" | grep -q "raise initial.height" && ok "starting through the wall: exit 2 ($out)" ||
    bad "starting through the wall: $out"
out=$("$exe" run --resume no_such_dir 2>&1)
[ $? = 2 ] && echo "$out" | grep -q "no_such_dir" && ok "--resume of a missing directory: exit 2, named" ||
    bad "--resume missing: $out"
mkdir -p rr_bad && cp rr_full_rigid/scene.ini rr_bad/ && cp rr_full_rigid/trajectory.csv rr_bad/ &&
    head -c 200 rr_full_rigid/checkpoint > rr_bad/checkpoint
out=$("$exe" run --resume rr_bad 2>&1)
[ $? = 2 ] && echo "$out" | grep -q "checkpoint" && ok "--resume of a cut checkpoint: exit 2 ($out)" ||
    bad "--resume cut checkpoint: $out"
sed 's/^Q .*/Q nan 0 0 0 1 0 0 0 1/' rr_full_rigid/checkpoint > rr_bad/checkpoint
out=$("$exe" run --resume rr_bad 2>&1)
[ $? = 2 ] && echo "$out" | grep -q "Q" && ok "--resume of a whole checkpoint with a NaN: exit 2 ($out)" ||
    bad "--resume NaN checkpoint: $out"
(cat rr_full_rigid/checkpoint | sed -n '1,3p'; cat rr_full_rigid/checkpoint | sed '1d') > rr_bad/checkpoint
out=$("$exe" run --resume rr_bad 2>&1)
[ $? = 2 ] && ok "--resume of a checkpoint with a record twice: exit 2 ($out)" || bad "--resume duplicate: $out"
out=$("$exe" run --resume rr_full_rigid --set hook.model=kirchhoff 2>&1)
[ $? = 2 ] && echo "$out" | grep -q "only time.duration" && ok "--resume --set of a physics key: exit 2 ($out)" ||
    bad "--resume --set hook.model: $out"
# a run saved before time.geometry existed (no such line in its scene) goes on implicit
"$exe" run --set mesh.nodes=200 --set time.duration=0.02 --out rr_old > /dev/null 2>&1
sed -i '/^geometry/d; /^method/d' rr_old/scene.ini
sed -i '/^scene solver.method/d' rr_old/checkpoint # as a checkpoint written before the key
"$exe" run --resume rr_old --set time.duration=0.04 > /dev/null 2>&1 && grep -q "^geometry = implicit" rr_old/scene.ini &&
    grep -q "^method = direct" rr_old/scene.ini &&
    ok "--resume of a run without time.geometry and solver.method: continued implicit and direct, and its scene says so" ||
    bad "--resume of a run without time.geometry and solver.method: $(grep -E 'geometry|method' rr_old/scene.ini)"
# a continuation may change the scheme that holds the geometry (not the model): it says so
# in its scene, later continuations keep the note, and it stays on the straight run's course
g=(--set mesh.nodes=200 --set initial.hook=steady --set time.geometry=implicit)
"$exe" run "${g[@]}" --set time.duration=0.04 --out rr_gfull > /dev/null 2>&1
"$exe" run "${g[@]}" --set time.duration=0.02 --out rr_g > /dev/null 2>&1
"$exe" run --resume rr_g --set time.duration=0.04 --set time.geometry=corrected > /dev/null 2>&1; rc=$?
"$exe" run --resume rr_g --set time.duration=0.05 > /dev/null 2>&1
dev=$(python3 -c "
import csv,sys
a=list(csv.reader(open('rr_gfull/trajectory.csv')))[1:]; b=list(csv.reader(open('rr_g/trajectory.csv')))[1:6]
print(max(abs(float(x)-float(y)) for p,q in zip(a,b) for x,y in zip(p[1:11],q[1:11])) if len(a)==len(b)==5 else 'rows')" 2>&1)
[ $rc = 0 ] && grep -q "^geometry = corrected" rr_g/scene.ini &&
    grep -q "^; resumed at t = 0.02 with time.geometry = corrected (it was implicit before)" rr_g/scene.ini &&
    python3 -c "import sys; sys.exit(not float(sys.argv[1]) < 1e-4)" "$dev" 2>/dev/null &&
    ok "--resume --set time.geometry=corrected: noted in the scene (kept by the next --resume); pose and psi within $dev of the implicit run" ||
    bad "--resume with another geometry: exit $rc, deviation $dev, $(grep -E '^geometry|^; resumed' rr_g/scene.ini)"
cp rr_g/scene.ini rr_g/scene.before
out=$("$exe" run --resume rr_g --set time.geometry=bogus 2>&1)
[ $? = 2 ] && echo "$out" | grep -q "time.geometry" && cmp -s rr_g/scene.ini rr_g/scene.before &&
    ok "--resume --set time.geometry=bogus: exit 2, the scene untouched ($out)" || bad "--resume geometry=bogus: $out"
summary
