#!/usr/bin/env bash
# End to end: `hookswim run` with render.movie = 1 writes DIR/movie.mp4 of
# fps * duration / time_per_second frames while it runs, and stills every png_every;
# `hookswim render DIR` re-renders it (another fps, camera; the same stills as the run's,
# byte for byte, from the saved trajectory; -o FILE.mp4 elsewhere, DIR/movie.mp4 untouched;
# --from/--to a window of the run); `--frame T OUT.png` writes a
# still of the size asked; bad input exits 2 with a message and writes nothing; SIGINT
# during render and during run leaves a movie that plays the frames so far.
# Frame counts are decoded by ffprobe (-count_frames); without ffprobe the test is
# skipped (exit 77).  Usage: render_e2e.sh HOOKSWIM
set -u
exe=$1
export OPENBLAS_NUM_THREADS=1
if ! command -v ffprobe >/dev/null; then
    echo "SKIP: ffprobe not installed (apt-get install ffmpeg): cannot count decoded frames"
    exit 77
fi
pass=0
fail=0
ok() { echo "PASS: $*"; pass=$((pass + 1)); }
bad() { echo "FAIL: $*"; fail=$((fail + 1)); }
# decoded frame count, width, height of an MP4
probe() { ffprobe -v error -count_frames -select_streams v:0 \
              -show_entries stream=nb_read_frames,width,height -of csv=p=0 "$1" 2>&1; }
png_size() { python3 -c "import struct,sys;d=open(sys.argv[1],'rb').read(24);assert d[:8]==b'\x89PNG\r\n\x1a\n';print('%d,%d'%struct.unpack('>II',d[16:24]))" "$1" 2>/dev/null; }

dir=render_e2e_run
rm -rf "$dir"
small=(--set mesh.nodes=300 --set initial.hook=steady --set render.width=160 --set render.height=90)

# 1. the run writes the movie while stepping: 0.05 tau at 0.05 tau/s and 10 fps = 10 frames
"$exe" run "${small[@]}" --set time.duration=0.05 --set render.movie=1 --set render.fps=10 \
    --set render.time_per_second=0.05 --set render.png_every=0.025 --out "$dir" 2>run.err
rc=$?
[ $rc -eq 0 ] && ok "run with render.movie=1 exits 0" || bad "run exit $rc: $(cat run.err)"
p=$(probe "$dir/movie.mp4")
[ "$p" = "160,90,10" ] && ok "run: movie.mp4 decodes to 10 frames of 160x90 (width,height,frames = $p)" \
                       || bad "run: movie.mp4: '$p' (expected 160,90,10)"
[ ! -e "$dir/movie.mp4.part" ] && ok "no movie.mp4.part left" || bad "movie.mp4.part left behind"
n=$(ls "$dir"/frames/still_*.png 2>/dev/null | wc -l)
[ "$n" -eq 3 ] && ok "3 stills at t = 0, 0.025, 0.05 (png_every = 0.025)" || bad "$n stills (expected 3)"
s=$(png_size "$dir/frames/still_00001.png")
[ "$s" = "160,90" ] && ok "still is 160x90" || bad "still size '$s'"
rm -rf run_stills && mkdir run_stills && cp "$dir"/frames/still_*.png run_stills/ # for 2b
f=$(python3 -c "import json;m=json.load(open('$dir/summary.json'))['movie'];print(m['frames'],m['frames_expected'],m['stills'])")
[ "$f" = "10 10 3" ] && ok "summary.json movie: frames, frames_expected, stills = $f" || bad "summary.json movie: '$f'"

# 2. render re-renders without simulating (the stills too: png_every is in scene.ini): 20 fps from above = 20 frames
before=$(stat -c %Y "$dir/trajectory.csv")
"$exe" render "$dir" --set render.fps=20 --set render.camera=top 2>render.err
rc=$?
p=$(probe "$dir/movie.mp4")
[ $rc -eq 0 ] && [ "$p" = "160,90,20" ] && ok "render --set render.fps=20: 20 frames ($p)" \
                                       || bad "render: exit $rc, '$p' (expected 160,90,20): $(cat render.err)"
[ "$(stat -c %Y "$dir/trajectory.csv")" = "$before" ] && ok "render leaves the trajectory alone" || bad "trajectory touched"

# 2b. the trajectory holds all a frame needs: re-rendered from the CSV (12 digits), the
# stills equal the run's (drawn from the stepper's states) byte for byte
"$exe" render "$dir" --set render.fps=10 2>/dev/null
same=0
for f in run_stills/still_*.png; do cmp -s "$f" "$dir/frames/${f##*/}" && same=$((same + 1)); done
[ "$same" -eq 3 ] && ok "render's stills from trajectory.csv equal the run's: $same of 3 identical" \
                  || bad "render's stills differ from the run's: $same of 3 identical"

# 2c. --from/--to: a window of the run.  --to 0.03: the frames at 0 ... 0.025 and the stills
# at 0 and 0.025, byte for byte the run's (nothing past 0.03 drawn); --from 0.02 --to 0.04:
# frames at 0.02 ... 0.035 (0.005 apart, t_end excluded) and the one still at 0.025 (the
# camera's distance is the window's first frame's, so that still is not the run's)
rm -rf "$dir/frames"
"$exe" render "$dir" --to 0.03 --set render.fps=10 -o win.mp4 2>win.err
rc=$?
p=$(probe win.mp4)
same=0
for f in run_stills/still_0000[01].png; do cmp -s "$f" "$dir/frames/${f##*/}" && same=$((same + 1)); done
n=$(ls "$dir"/frames/still_*.png 2>/dev/null | wc -l)
[ $rc -eq 0 ] && [ "$p" = "160,90,6" ] && [ "$n" -eq 2 ] && [ "$same" -eq 2 ] &&
    ok "render --to 0.03: 6 frames ($p), the stills at 0 and 0.025 the run's byte for byte" ||
    bad "render --to 0.03: exit $rc, '$p' (expected 160,90,6), $n stills, $same of 2 the run's: $(cat win.err)"
rm -rf "$dir/frames"
"$exe" render "$dir" --from 0.02 --to 0.04 --set render.fps=10 -o win.mp4 2>win.err
rc=$?
p=$(probe win.mp4)
n=$(ls "$dir"/frames/still_*.png 2>/dev/null | wc -l)
[ $rc -eq 0 ] && [ "$p" = "160,90,4" ] && [ "$n" -eq 1 ] && [ -e "$dir/frames/still_00001.png" ] &&
    ok "render --from 0.02 --to 0.04: 4 frames ($p), the one still at 0.025" ||
    bad "render --from/--to: exit $rc, '$p' (expected 160,90,4), $n stills: $(cat win.err)"
grep -qF "for 0.02 tau (t = 0.02 to 0.04)" win.err && ok "render reports the window's span" ||
    bad "render's report: $(cat win.err)"

# 3. a still at an interpolated time, another size
rm -f still.png
"$exe" render "$dir" --frame 0.033 still.png --set render.width=320 --set render.height=180 2>frame.err
rc=$?
s=$(png_size still.png)
[ $rc -eq 0 ] && [ "$s" = "320,180" ] && ok "--frame 0.033 still.png: 320x180 PNG" \
                                     || bad "--frame: exit $rc, size '$s': $(cat frame.err)"

# 4. bad input: exit 2, a message, nothing written
check() { # name expected-text command...
    local name=$1 text=$2
    shift 2
    local out rc err
    out=$("$@" 2>e2e.err)
    rc=$?
    err=$(cat e2e.err)
    if [ $rc -eq 2 ] && grep -qF -- "$text" <<<"$err" && [ -z "$out" ]; then ok "$name (exit 2: $err)"
    else bad "$name: exit $rc, stderr '$err' (expected exit 2 and '$text')"; fi
}
sum=$(md5sum < "$dir/movie.mp4")
check "render: missing DIR" "render no_such_dir: No such file" "$exe" render no_such_dir
check "render: T after the run" "--frame 0.5: outside the run's times [0, 0.05]" \
    "$exe" render "$dir" --frame 0.5 never.png
check "render: T not a number" "--frame: expected a time in tau" "$exe" render "$dir" --frame soon never.png
check "render: --from after --to" "render --from 0.04 --to 0.02: the window's start must come before its end" \
    "$exe" render "$dir" --from 0.04 --to 0.02 -o never.mp4
check "render: --to after the run" "render --to 0.5: outside the run's times [0, 0.05]" \
    "$exe" render "$dir" --to 0.5 -o never.mp4
check "render: --from not a number" "render --from: expected a time in tau, got: soon" \
    "$exe" render "$dir" --from soon -o never.mp4
check "render: --from with --frame" "--from is not taken with it" \
    "$exe" render "$dir" --from 0.01 --frame 0.02 never.png
[ ! -e never.mp4 ] && ok "no movie written after a bad window" || bad "never.mp4 written"
check "render: odd width" "render.width = 161: expected an even number" \
    "$exe" render "$dir" --set render.width=161
[ ! -e never.png ] && ok "no PNG written after bad input" || bad "never.png written"
[ "$(md5sum < "$dir/movie.mp4")" = "$sum" ] && ok "movie.mp4 untouched by the failed renders" || bad "movie.mp4 changed"
# issue 18: -o FILE.mp4 writes the movie there (through FILE.mp4.part), DIR/movie.mp4 untouched
check "render -o not .mp4" "render -o: the movie must be a .mp4 file, got: other.avi" "$exe" render "$dir" -o other.avi
check "render -o into a missing folder" "render -o no_such_dir/m.mp4: its folder no_such_dir: No such file" \
    "$exe" render "$dir" -o no_such_dir/m.mp4
check "render -o with --frame" "-o is not taken with it; got -o: other.mp4" \
    "$exe" render "$dir" --frame 0.01 never.png -o other.mp4
[ ! -e other.avi ] && [ ! -e never.png ] && [ ! -e other.mp4 ] && ok "the refused -o wrote nothing" || bad "a refused -o wrote a file"
rm -rf e2e_out && mkdir e2e_out
"$exe" render "$dir" --out e2e_out/other.mp4 --set render.fps=10 2>o.err
rc=$?
p=$(probe e2e_out/other.mp4)
[ $rc -eq 0 ] && [ "$p" = "160,90,10" ] && [ ! -e e2e_out/other.mp4.part ] &&
    ok "render --out e2e_out/other.mp4: 10 frames there ($p), no .part left" || bad "render --out: exit $rc, '$p': $(cat o.err)"
"$exe" render "$dir" -o e2e_out/again.mp4 --set render.fps=5 2>o.err
p=$(probe e2e_out/again.mp4)
[ "$p" = "160,90,5" ] && ok "render -o e2e_out/again.mp4: 5 frames ($p)" || bad "render -o: '$p': $(cat o.err)"
[ "$(md5sum < "$dir/movie.mp4")" = "$sum" ] && ok "DIR/movie.mp4 untouched by render -o (same checksum)" ||
    bad "render -o changed DIR/movie.mp4"
rm -rf e2e_bad && mkdir e2e_bad && cp "$dir/scene.ini" e2e_bad/
check "render: no trajectory.csv" "e2e_bad/trajectory.csv: cannot open" "$exe" render e2e_bad
head -3 "$dir/trajectory.csv" > e2e_bad/trajectory.csv
echo "0.03,1,2,oops" >> e2e_bad/trajectory.csv
check "render: malformed row names file:line" "e2e_bad/trajectory.csv:4: field 4" "$exe" render e2e_bad
echo "t,x,y" > e2e_bad/trajectory.csv
check "render: header without the hook state" "e2e_bad/trajectory.csv:1: no column 'z'" "$exe" render e2e_bad
[ ! -e e2e_bad/movie.mp4 ] && [ ! -e e2e_bad/movie.mp4.part ] && ok "nothing written into e2e_bad" \
                                                               || bad "e2e_bad holds a movie"

# 5. SIGINT during render: 7500 frames asked, stopped after a second: the movie plays the frames so far
"$exe" render "$dir" --set render.time_per_second=0.0002 --set render.fps=30 --set render.overlay=0 2>int.err &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid
rc=$?
p=$(probe "$dir/movie.mp4")
nf=${p##*,}
said=$(sed -n 's/.*after \([0-9]*\) of 7500 frames.*/\1/p' int.err)
if [ $rc -eq 130 ] && [ -n "$said" ] && [ "$nf" = "$said" ] && [ "$nf" -gt 0 ] && [ "$nf" -lt 7500 ]; then
    ok "SIGINT during render: exit 130, movie.mp4 decodes to the $nf frames done"
else
    bad "SIGINT during render: exit $rc, decoded '$p', said '$said': $(cat int.err)"
fi

# 6. SIGINT during run: the movie of the frames so far plays, summary.json says interrupted
rm -rf render_e2e_int
"$exe" run "${small[@]}" --set time.duration=20 --set render.movie=1 --set render.fps=10 \
    --set render.time_per_second=0.05 --out render_e2e_int 2>runint.err &
pid=$!
for i in $(seq 1 100); do [ -s render_e2e_int/trajectory.csv ] && [ "$(wc -l < render_e2e_int/trajectory.csv)" -gt 12 ] && break; sleep 0.2; done
kill -INT $pid
wait $pid
p=$(probe render_e2e_int/movie.mp4)
nf=${p##*,}
f=$(python3 -c "import json;m=json.load(open('render_e2e_int/summary.json'));print(m['status'],m['movie']['frames'])" 2>&1)
if [ "$f" = "interrupted $nf" ] && [ "$nf" -gt 0 ]; then ok "SIGINT during run: summary '$f', movie.mp4 decodes to $nf frames"
else bad "SIGINT during run: summary '$f', decoded '$p': $(cat runint.err)"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
