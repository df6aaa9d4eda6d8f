#!/usr/bin/env bash
# Movies, stills and images that cannot run away (issue 17): render.* values implying
# more movie frames or stills than movie.h's bounds are refused (exit 2, the bound and
# the numbers in the message) by run and by render, before anything is drawn; a signal
# stops render inside one long feed of frames; a movie spanning less than one frame
# interval is refused (run and render alike); render takes only render.* keys; a
# decompression bomb is refused from its header (png.h's pixel limit, --max-image-pixels);
# out of memory and a full disk make imgdiff exit 1 with the file and the reason.
# Every command runs under a timeout, so a regression fails instead of hanging.
# Usage: media_limits.sh HOOKSWIM
set -u
exe=$1
export OPENBLAS_NUM_THREADS=1
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# check NAME STATUS TEXT COMMAND...: exit STATUS within 20 s, TEXT on stderr, stdout empty
check() {
    local name=$1 want=$2 text=$3
    shift 3
    local out rc err
    out=$(timeout -k 2 20 "$@" 2>lim.err)
    rc=$?
    err=$(cat lim.err)
    if [ $rc -eq "$want" ] && grep -qF -- "$text" <<<"$err" && [ -z "$out" ]; then ok "$name (exit $rc: $err)"
    else bad "$name: exit $rc, stderr '$err', stdout '${out:0:100}' (expected exit $want and '$text')"; fi
}
# mkpng FILE W H [gray1|rgb]: a well-formed PNG of zeros (1-bit grey: tiny to write)
mkpng() {
    python3 - "$@" <<'EOF'
import struct, sys, zlib
path, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
kind = sys.argv[4] if len(sys.argv) > 4 else "gray1"
depth, ctype, rowbytes = (1, 0, (w + 7) // 8) if kind == "gray1" else (8, 2, 3 * w)
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
z = zlib.compressobj(9)
row = bytes(1 + rowbytes)
idat = b"".join(z.compress(row) for _ in range(h)) + z.flush()
with open(path, "wb") as f:
    f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, ctype, 0, 0, 0))
            + chunk(b"IDAT", idat) + chunk(b"IEND", b""))
EOF
}

# AddressSanitizer reserves terabytes of address space: no `ulimit -v` under it
asan=0
{ ldd "$exe" 2>/dev/null | grep -q libasan || grep -qa AddressSanitizer "$exe"; } && asan=1
vlimit() { [ $asan -eq 1 ] && echo "ulimit -v unlimited" || echo "ulimit -v $1"; }

small=(--set mesh.nodes=100 --set render.width=16 --set render.height=16)
rm -rf lim_* && mkdir -p lim_base
"$exe" run "${small[@]}" --set time.duration=0.02 --out lim_base 2>/dev/null \
    || { echo "FAIL: the base run failed"; exit 1; }

# 1. counts that would not fit: refused before the first step or frame
check "run: render.time_per_second=1e-300 refused" 2 "at most 1000000 frames" \
    "$exe" run "${small[@]}" --set time.duration=0.02 --set render.movie=1 --set render.time_per_second=1e-300 \
    --out lim_tps
[ ! -e lim_tps/movie.mp4.part ] && [ ! -e lim_tps/movie.mp4 ] && ok "no movie written for the refused run" \
                                                                || bad "lim_tps holds a movie"
check "run: render.png_every=1e-300 refused" 2 "at most 100000 stills" \
    "$exe" run "${small[@]}" --set time.duration=0.02 --set render.png_every=1e-300 --out lim_png
n=$(ls lim_png/frames 2>/dev/null | wc -l)
[ "$n" -eq 0 ] && ok "no stills written for the refused run" || bad "$n stills written for the refused run"
check "run: render.drop_every=1e-300 refused" 2 "at most 100000 drop-lines" \
    "$exe" run "${small[@]}" --set time.duration=0.02 --set wall.enabled=1 --set render.movie=1 \
    --set render.drop_every=1e-300 --out lim_drop
# a trajectory ending at t = 1e5: 6e6 frames at the default 0.5 tau/s and 30 fps
mkdir -p lim_long && cp lim_base/scene.ini lim_long/
python3 - lim_base/trajectory.csv lim_long/trajectory.csv <<'EOF'
import sys
rows = open(sys.argv[1]).read().splitlines()
last = rows[-1].split(","); last[0] = "1e5"
open(sys.argv[2], "w").write("\n".join([rows[0], rows[1], ",".join(last)]) + "\n")
EOF
check "render: a trajectory to t = 1e5 refused" 2 "larger render.time_per_second" "$exe" render lim_long
grep -qF "at most 1000000 frames" lim.err && ok "render's refusal names the bound" || bad "no bound in '$(cat lim.err)'"
[ ! -e lim_long/movie.mp4.part ] && [ ! -e lim_long/movie.mp4 ] && ok "nothing written into lim_long" \
                                                                  || bad "lim_long holds a movie"

# 1b. a signal stops render inside one feed: ~900000 frames, 450000 of them between the
# first two rows (the first step is 0.01 of 0.02 tau)
"$exe" render lim_base --set render.time_per_second=6.7e-7 --set render.overlay=0 2>lim_int.err &
pid=$! # (not under timeout(1): it would pass the signal on twice)
sleep 1.5
t0=$(date +%s.%N)
kill -TERM $pid
for i in $(seq 1 50); do kill -0 $pid 2>/dev/null || break; sleep 0.2; done
kill -KILL $pid 2>/dev/null # still running 10 s after SIGTERM: a failure
wait $pid
rc=$?
dt=$(python3 -c "import time;print('%.1f'%(time.time()-$t0))")
if [ $rc -eq 143 ] && python3 -c "import sys;sys.exit(not $dt < 5)" && grep -q "interrupted (SIGTERM)" lim_int.err &&
   [ -s lim_base/movie.mp4 ]; then
    ok "SIGTERM inside a long feed: render stops in $dt s, exit 143, movie.mp4 kept"
else
    bad "SIGTERM inside a long feed: exit $rc after $dt s: $(cat lim_int.err)"
fi

# 2. less than one frame interval: no movie (an MP4 of no frames is not a movie)
mkdir -p lim_short && cp lim_base/scene.ini lim_short/
python3 - lim_base/trajectory.csv lim_short/trajectory.csv <<'EOF'
import sys
rows = open(sys.argv[1]).read().splitlines()
out = [rows[0]]
for t, r in (("0.501", rows[1]), ("0.502", rows[2])):
    f = r.split(","); f[0] = t; out.append(",".join(f))
open(sys.argv[2], "w").write("\n".join(out) + "\n")
EOF
check "render: a trajectory spanning 0.001 tau refused" 2 "less than one frame interval" "$exe" render lim_short
grep -qF "0.001 tau" lim.err && grep -qF "0.01667 tau" lim.err && ok "the message names the span and the interval" \
                                                             || bad "span or interval missing: $(cat lim.err)"
[ ! -e lim_short/movie.mp4 ] && [ ! -e lim_short/movie.mp4.part ] && ok "no movie.mp4 for the short trajectory" \
                                                                   || bad "lim_short holds a movie"
check "run: time.duration shorter than a frame refused with render.movie=1" 2 "less than one frame interval" \
    "$exe" run "${small[@]}" --set time.duration=0.01 --set render.movie=1 --out lim_shortrun
[ ! -e lim_shortrun/movie.mp4 ] && ok "no movie.mp4 for the short run" || bad "lim_shortrun holds a movie"

# 3. render redraws the saved run's physics: only render.* keys may be set
sum=$(md5sum < lim_base/trajectory.csv)
check "render --set body.aspect refused" 2 "body.aspect" "$exe" render lim_base --set body.aspect=5
check "render --set hook.stiffness refused" 2 "hook.stiffness" \
    "$exe" render lim_base --set render.fps=10 --set hook.stiffness=3
check "render --frame with flagellum.amplitude refused" 2 "flagellum.amplitude" \
    "$exe" render lim_base --frame 0.01 lim_never.png --set flagellum.amplitude=1
[ ! -e lim_never.png ] && ok "no still for a refused key" || bad "lim_never.png written"
grep -qF "only render.* keys" lim.err && ok "the message says only render.* keys" || bad "message: $(cat lim.err)"

# 4. a decompression bomb: 32768 x 32768 (3.2 GB as RGB) from a file of ~130 kB
mkpng lim_bomb.png 32768 32768
mkpng lim_a.png 64 32 rgb
check "imgdiff: a 32768x32768 PNG refused from its header" 2 "exceeds the limit of 67108864" \
    bash -c "$(vlimit 2000000); exec \"$exe\" imgdiff lim_a.png lim_bomb.png"
grep -qF "lim_bomb.png" lim.err && grep -qF -- "--max-image-pixels" lim.err && ok "names the file and the way out" \
                                                                           || bad "message: $(cat lim.err)"
check "imgdiff --max-image-pixels 1000: a 64x32 image refused" 2 "2048 pixels" \
    "$exe" imgdiff lim_a.png lim_a.png --max-image-pixels 1000
check "imgdiff --max-image-pixels 0 refused" 2 "--max-image-pixels" "$exe" imgdiff lim_a.png lim_a.png --max-image-pixels 0

# 5. failures, not bad input: exit 1 naming the file and the reason
ln -sf /dev/full lim_full.png
check "imgdiff --diff onto a full disk (/dev/full) exits 1" 1 "No space left on device" \
    "$exe" imgdiff lim_a.png lim_a.png --diff lim_full.png
grep -qF "lim_full.png" lim.err && ok "the full disk's message names the file" || bad "message: $(cat lim.err)"
[ -L lim_full.png ] && ok "the device is written, not replaced" || bad "lim_full.png replaced"
check "imgdiff --diff past the file size limit exits 1" 1 "File too large" \
    bash -c "(ulimit -f 0; trap '' XFSZ; exec \"$exe\" imgdiff lim_a.png lim_a.png --diff lim_fsize.png) 2>&1 |
             cat >&2; exit \${PIPESTATUS[0]}" # (stderr through a pipe: a file would be limited too)
[ ! -e lim_fsize.png ] && ok "no half-written diff picture" || bad "lim_fsize.png left"
# out of memory: two 8000x8000 images (64 Mpixel, allowed) need ~2.6 GB to compare
if [ $asan -eq 0 ]; then
    mkpng lim_big.png 8000 8000
    check "imgdiff out of memory exits 1" 1 "out of memory" \
        bash -c "$(vlimit 1200000); exec \"$exe\" imgdiff lim_big.png lim_big.png --diff lim_bigdiff.png"
else
    echo "info: AddressSanitizer build: the out-of-memory case (ulimit -v) is skipped"
fi

summary
