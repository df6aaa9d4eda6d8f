#!/usr/bin/env bash
# End to end: `hookswim field DIR` on a tiny run (300 nodes, 2 steps), free and above the
# wall, and `field --steady`: OUT.csv has NX x NY rows of 8 finite columns, the swimmer's inside masked (1) and,
# above the wall, the points below it (2) and u = 0 on it; the three planes; OUT.ini
# reads back as a scene; bad input exits 2 naming the option and writes nothing; render.flow
# = plane in a still of render and of run (it shows, and the two agree).
# Usage: field_e2e.sh HOOKSWIM
set -u
exe=$1
export OPENBLAS_NUM_THREADS=1
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tiny=(--set mesh.nodes=300 --set initial.hook=steady --set time.duration=0.02)
rm -rf field_free field_wall
"$exe" run "${tiny[@]}" --out field_free 2>run.err || bad "free run: $(cat run.err)"
"$exe" run "${tiny[@]}" --set wall.enabled=1 --set initial.height=1.5 --out field_wall 2>run.err ||
    bad "wall run: $(cat run.err)"

# check CSV NX*NY: rows, columns, finite numbers, and the masks' counts (fluid,inside,below)
check() {
    python3 - "$1" "$2" <<'EOF'
import csv, math, sys
rows = list(csv.reader(open(sys.argv[1])))
assert rows[0] == ['x', 'y', 'z', 'ux', 'uy', 'uz', 'speed', 'mask'], rows[0]
body = rows[1:]
assert len(body) == int(sys.argv[2]), (len(body), sys.argv[2])
v = [[float(c) for c in r] for r in body]
assert all(math.isfinite(c) for r in v for c in r)
m = [int(r[7]) for r in v]
assert all(r[3] == r[4] == r[5] == 0 for r in v if r[7] != 0)
print('%d,%d,%d' % (m.count(0), m.count(1), m.count(2)))
EOF
}

out=$("$exe" field field_free --resolution 40,20 2>field.err)
rc=$?
c=$(check field_free/field.csv 800)
[ $rc -eq 0 ] && [ -z "$out" ] && [ -n "$c" ] && [ "${c#*,}" != "0,0" ] && [ "${c##*,}" = 0 ] &&
    ok "free: field DIR writes DIR/field.csv, 40 x 20 rows, finite, the swimmer masked (fluid,inside,below = $c): $(cat field.err)" ||
    bad "free: exit $rc, masks '$c', stderr $(cat field.err)"
if "$exe" --version | grep -q "PLplot (cairo): yes"; then
    python3 -c "
import struct,sys
d=open('field_free/field.png','rb').read(24)
assert d[:8]==b'\x89PNG\r\n\x1a\n'
w,h=struct.unpack('>II',d[16:24]); assert w==1200 and 300<h<1200, (w,h)" &&
        ok "field.png: a PNG 1200 wide" || bad "field.png missing or not a PNG"
fi
# OUT.vti: the same points as VTK image data, the plane's axes as its Direction, the arrays named
head -c 400 field_free/field.vti | grep -q '<ImageData WholeExtent="0 39 0 19 0 0" Origin=' &&
    head -c 400 field_free/field.vti | grep -q 'Direction="' &&
    grep -a -c 'Name="velocity" NumberOfComponents="3"\|Name="speed"\|Name="mask"' field_free/field.vti | grep -q '^3$' &&
    ok "field.vti: image data 40 x 20 with its Direction, velocity, speed, mask" || bad "field.vti: $(head -c 300 field_free/field.vti)"
"$exe" --dry-run steady field_free/field.ini >/dev/null 2>&1 && grep -q '^; hookswim field: symmetry plane' field_free/field.ini &&
    ok "field.ini: the resolved scene (it loads), the field's parameters first" || bad "field.ini does not load as a scene"
for plane in horizontal across; do
    "$exe" field field_free --plane $plane --resolution 12,10 --time 0.01 -o field_free/$plane.csv 2>field.err &&
        c=$(check field_free/$plane.csv 120) && [ -f field_free/$plane.ini ] &&
        ok "--plane $plane --time 0.01 (between rows) -o OUT.csv: 120 rows (masks $c)" ||
        bad "--plane $plane: $(cat field.err)"
done
"$exe" field field_wall --resolution 30,30 --size 6,6 -o field_wall/side 2>field.err
c=$(check field_wall/side.csv 900)
[ -n "$c" ] && [ "${c##*,}" != 0 ] && ok "wall: points below the wall masked (fluid,inside,below = $c)" ||
    bad "wall: '$c' $(cat field.err)"
"$exe" field field_wall --plane horizontal --height 0 --resolution 10,10 -o field_wall/on 2>field.err &&
    python3 -c "
import csv,sys
r=list(csv.DictReader(open('field_wall/on.csv')))
assert len(r)==100 and all(abs(float(x['z']))==0 and float(x['speed'])<1e-12 and x['mask']=='0' for x in r)" &&
    ok "wall: --plane horizontal --height 0: u = 0 on the wall (100 points, < 1e-12)" ||
    bad "wall: u on the wall: $(cat field.err)"

"$exe" field --steady --set mesh.nodes=300 --resolution 20,10 -o field_free/steady 2>field.err &&
    c=$(check field_free/steady.csv 200) && grep -q "^; at the steady state" field_free/steady.ini &&
    ok "--steady (300 nodes): 20 x 10 rows (masks $c): $(cat field.err)" || bad "--steady: $(cat field.err)"

"$exe" field field_wall --box --resolution 6,5,4 -o field_wall/box 2>field.err &&
    c=$(check field_wall/box.csv 120) && [ ! -e field_wall/box.png ] &&
    ok "--box 6,5,4 above the wall: 120 rows (masks $c), no picture" || bad "--box: $(cat field.err)"

# bad input: exit 2, the option named, nothing written
bad_input() { # name text args...
    local name=$1 text=$2
    shift 2
    local out rc
    out=$("$exe" field field_free -o field_free/bad "$@" 2>field.err)
    rc=$?
    if [ $rc -eq 2 ] && grep -qF -- "$text" field.err && [ -z "$out" ] && [ ! -e field_free/bad.csv ]; then
        ok "$name: exit 2 ($(head -1 field.err))"
    else
        bad "$name: exit $rc, stderr '$(cat field.err)' (expected '$text'), stdout '$out'"
    fi
}
# render.flow = plane (issue 20): a still with the flow differs from one without, render prints
# the flow's cost; hookswim run's stills with the flow are render's (the same state, the same
# plane), and differ from the stills without it
if "$exe" --version | grep -q "renderer: .*yes"; then
    px=(--set render.width=320 --set render.height=180)
    "$exe" render field_wall --frame 0.01 field_wall/plain.png "${px[@]}" 2>field.err &&
        "$exe" render field_wall --frame 0.01 field_wall/flow.png "${px[@]}" --set render.flow=plane 2>field.err &&
        grep -q "render.flow: 1 frames, .* s a frame (the BEM solve" field.err &&
        ! "$exe" imgdiff field_wall/plain.png field_wall/flow.png >/dev/null 2>&1 &&
        ok "render --frame with render.flow=plane: the still differs from the one without ($(grep render.flow field.err))" ||
        bad "render.flow still: $(cat field.err)"
    "$exe" render field_wall --frame 0.01 field_wall/flow_wall.png "${px[@]}" --set render.flow=wall 2>field.err &&
        ! "$exe" imgdiff field_wall/plain.png field_wall/flow_wall.png >/dev/null 2>&1 &&
        ! "$exe" imgdiff field_wall/flow.png field_wall/flow_wall.png >/dev/null 2>&1 &&
        ok "render --frame with render.flow=wall: the near-wall speed, another still than the plain and the plane's" ||
        bad "render.flow=wall still: $(cat field.err)"
    # a frame with a node on the wall (the collision) is drawn without the flow, not a failure
    rm -rf field_crash && cp -r field_wall field_crash && rm -f field_crash/run.lock
    awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "z") c = i } NR > 2 { $c = 0.3 } 1' \
        field_wall/trajectory.csv >field_crash/trajectory.csv
    "$exe" render field_crash "${px[@]}" --set render.flow=plane --set render.time_per_second=0.1 2>field.err &&
        grep -q "frames drawn without the flow: a node of the swimmer on the wall" field.err &&
        ok "render.flow through the collision: the frames with a node on the wall drawn without the flow" ||
        bad "render.flow through the collision: $(cat field.err)"
    rm -rf field_flow_run
    "$exe" run "${tiny[@]}" --set wall.enabled=1 --set initial.height=1.5 --set render.png_every=0.01 \
        --set render.flow=plane --set render.flow_resolution=32 "${px[@]}" --out field_flow_run 2>field.err &&
        "$exe" render field_flow_run --frame 0 field_flow_run/r0.png "${px[@]}" --set render.flow=off 2>/dev/null &&
        "$exe" render field_flow_run --frame 0 field_flow_run/f0.png "${px[@]}" --set render.flow=plane \
            --set render.flow_resolution=32 2>field.err &&
        "$exe" imgdiff field_flow_run/frames/still_00000.png field_flow_run/f0.png >/dev/null 2>&1 &&
        ! "$exe" imgdiff field_flow_run/frames/still_00000.png field_flow_run/r0.png >/dev/null 2>&1 &&
        ok "run with render.flow=plane: its still at t = 0 is render's with the flow, not the one without" ||
        bad "run with render.flow: $(cat field.err)"
fi
bad_input "unknown plane" "--plane: expected symmetry, horizontal or across, got: sideways" --plane sideways
bad_input "resolution of 1" "--resolution: expected NX,NY" --resolution 1,5
bad_input "size not a pair" "--size: expected W,H" --size 4
bad_input "time outside the run" "--time 5: outside the run's times [0, 0.02] tau" --time 5
bad_input "height on the symmetry plane" "--height sets the horizontal plane's height" --height 1
r=$("$exe" field field_wall --plane horizontal --height -1 -o field_wall/bad 2>&1)
[ $? -eq 2 ] && grep -qF "below the wall" <<<"$r" && [ ! -e field_wall/bad.csv ] &&
    ok "height below the wall: exit 2 ($r)" || bad "height below the wall: '$r'"
bad_input "a box with two numbers" "--box takes --size W,D,H" --box --size 3,3
bad_input "--box and --plane" "--box or --plane, not both" --box --plane across
bad_input "--time with --steady" "--steady has no time" --steady --time 1
bad_input "--set with a run" "--set goes with --steady" --set hook.length=1
r=$("$exe" field --steady --set wall.enabled=1 -o field_free/bad 2>&1)
[ $? -eq 2 ] && grep -qF "steady states are the free swimmer's" <<<"$r" && [ ! -e field_free/bad.csv ] &&
    ok "--steady above the wall: exit 2" || bad "--steady above the wall: '$r'"
r=$("$exe" field no_such_run 2>&1)
[ $? -eq 2 ] && grep -qF "no_such_run" <<<"$r" && ok "a missing run directory: exit 2" || bad "missing DIR: '$r'"
"$exe" --dry-run field not_yet_run --plane across --resolution 8,8 2>/dev/null &&
    ok "--dry-run of a run not made yet checks the arguments only" || bad "--dry-run field"
summary
