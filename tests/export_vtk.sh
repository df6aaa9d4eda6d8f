#!/usr/bin/env bash
# End to end: `hookswim export` of short runs (elastic hook in free space, rigid hook, above
# a wall), read back by VTK's own XML readers (export_vtk.py: counts against the mesh,
# arrays, times against trajectory.csv, velocities against the rows' rates); --every and
# -o; re-export replaces an earlier export whole; bad input (no DIR, bad --every,
# unwritable or foreign OUT, a malformed trajectory) exits 2 with a message and writes
# nothing.  Usage: export_vtk.sh HOOKSWIM PYTHON SCRIPT_DIR; PYTHON is an interpreter that
# imports vtk (Debian python3-vtk9), found at configure time, or "" when none was: the
# test is then skipped (exit 77).
set -u
exe=$1 py=$2 here=$3
export OPENBLAS_NUM_THREADS=1
if [ -z "$py" ] || ! "$py" -c 'import vtk' 2>/dev/null; then
    echo "SKIP: no python3 with VTK at configure time (apt-get install python3-vtk9; .ci/setup installs it)"
    exit 77
fi
. "$here/lib.sh"
small=(--set mesh.nodes=300 --set initial.hook=steady)
rm -rf ex_kh ex_rigid ex_wall ex_out ex_bad ex_file

# 1. elastic hook: every 2nd row and the last, read by VTK
"$exe" run "${small[@]}" --set time.duration=0.05 --out ex_kh 2>/dev/null
"$exe" export ex_kh --every 2 2>export.err && ok "export ex_kh --every 2 exits 0: $(cat export.err)" \
                                          || bad "export ex_kh: $(cat export.err)"
[ -z "$(ls -d ex_kh/export.*.part 2>/dev/null)" ] && ok "no export.PID.part left" || bad "a .part folder left"
[ -f ex_kh/export/scene.ini ] && cmp -s <(grep -v '^;' ex_kh/export/scene.ini) <(grep -v '^;' ex_kh/scene.ini) \
    && ok "the resolved scene beside the export, the run's" || bad "export/scene.ini missing or not the run's"
"$py" "$here/export_vtk.py" ex_kh ex_kh/export 2 > py.out 2>&1
rc=$?
cat py.out
[ $rc -eq 0 ] && ok "VTK reads the elastic-hook export as the run has it" || bad "export_vtk.py: exit $rc"

# 2. rigid hook, every row, into -o: the flagellum turns at Omega + omega_M e^B
"$exe" run --set mesh.nodes=300 --set hook.model=rigid --set time.duration=0.05 --out ex_rigid 2>/dev/null
"$exe" export ex_rigid -o ex_out 2>export.err && ok "export -o ex_out exits 0" || bad "export -o: $(cat export.err)"
"$py" "$here/export_vtk.py" ex_rigid ex_out 1 rigid > py.out 2>&1
rc=$?
cat py.out
[ $rc -eq 0 ] && ok "VTK reads the rigid-hook export" || bad "export_vtk.py rigid: exit $rc"

# 3. re-export into it with fewer frames: replaced whole, no frame of the first left
n1=$(ls ex_out/swimmer_*.vtp | wc -l)
"$exe" export ex_rigid -o ex_out --every 10 2>/dev/null
n2=$(ls ex_out/swimmer_*.vtp | wc -l)
[ "$n1" -eq 6 ] && [ "$n2" -eq 2 ] && [ -z "$(ls -d ex_out.* 2>/dev/null)" ] \
    && ok "re-export replaces the earlier export whole ($n1 frames, then $n2: rows 0 and the last)" \
    || bad "re-export: $n1 then $n2 frames (expected 6, 2), left: $(ls -d ex_out.* 2>/dev/null)"

# 4. above the wall: the wall as part 2
"$exe" run "${small[@]}" --set time.duration=0.02 --set wall.enabled=1 --set initial.height=3 --out ex_wall 2>/dev/null
"$exe" export ex_wall 2>/dev/null && "$py" "$here/export_vtk.py" ex_wall ex_wall/export 1 > py.out 2>&1
rc=$?
cat py.out
[ $rc -eq 0 ] && ok "VTK reads the export above the wall, wall.vtp included" || bad "wall export: exit $rc"

# 4b. where ParaView itself is installed (package paraview python3-paraview; not in CI): its
# PVD reader opens run.pvd as one multiblock time series, blocks swimmer, path, wall
pvbatch=$(command -v pvbatch pvbatch3.11 2>/dev/null | head -1)
if [ -n "$pvbatch" ]; then # with its Python (python3-paraview, which Debian does not install beside python3-vtk9)
    echo "import paraview.simple" > pv_probe.py
    env -i PATH=/usr/bin:/bin HOME="$PWD" timeout -k 2 120 "$pvbatch" pv_probe.py > /dev/null 2>&1 || pvbatch=
fi
if [ -n "$pvbatch" ]; then
    cat > pv_check.py <<'PY'
import sys
from paraview.simple import OpenDataFile, servermanager
r = OpenDataFile(sys.argv[1])
ts = r.TimestepValues
r.UpdatePipeline(ts[-1])
d = servermanager.Fetch(r)
names = [d.GetMetaData(b).Get(d.NAME()) for b in range(d.GetNumberOfBlocks())]
leaf = d.GetBlock(0).GetBlock(0)
print(r.GetXMLName(), len(ts), d.GetClassName(), ",".join(names), leaf.GetNumberOfPoints(),
      leaf.GetPointData().GetArray("velocity").GetNumberOfComponents())
PY
    got=$(env -i PATH=/usr/bin:/bin HOME="$PWD" timeout -k 2 120 "$pvbatch" pv_check.py ex_wall/export/run.pvd 2>/dev/null | tail -1)
    np=$("$py" -c "import json;print(json.load(open('ex_wall/summary.json'))['nodes'] + 12 * 17 + 2)")
    nt=$(($(wc -l < ex_wall/trajectory.csv) - 1))
    [ "$got" = "PVDReader $nt vtkMultiBlockDataSet swimmer,path,wall $np 3" ] \
        && ok "ParaView ($pvbatch) opens run.pvd as one time series: $got" \
        || bad "ParaView: '$got' (expected 'PVDReader $nt vtkMultiBlockDataSet swimmer,path,wall $np 3')"
else
    echo "(ParaView with its Python (python3-paraview) not installed: its own reader not tried; VTK's readers above are)"
fi

# 5. bad input: exit 2, a message, nothing written
expect2() { # name text command...
    local name=$1 text=$2
    shift 2
    "$@" >out.txt 2>err.txt
    local rc=$?
    if [ $rc -eq 2 ] && grep -qF -- "$text" err.txt && [ ! -s out.txt ]; then ok "$name (exit 2: $(head -1 err.txt))"
    else bad "$name: exit $rc, stderr '$(cat err.txt)' (expected 2 and '$text')"; fi
}
expect2 "no such run directory" "export ex_none: No such file or directory" "$exe" export ex_none
expect2 "export without DIR" "export needs the directory of a run" "$exe" export
expect2 "--every 0" "export --every: expected a whole number of rows >= 1, got: 0" "$exe" export ex_kh --every 0
expect2 "--every 1.5" "export --every: expected a whole number of rows >= 1, got: 1.5" "$exe" export ex_kh --every 1.5
expect2 "--set refused" "export takes no --set" "$exe" export ex_kh --set hook.stiffness=2
echo x > ex_file
expect2 "-o below a file" "export -o ex_file/export: Not a directory" "$exe" export ex_kh -o ex_file/export
expect2 "-o where no folder can be made" "export -o /proc/hs_export: cannot create /proc/hs_export." \
    "$exe" export ex_kh -o /proc/hs_export
[ -z "$(ls -d ex_file.* ex_file/* 2>/dev/null)" ] && ok "nothing written for an unwritable -o" || bad "written: $(ls -d ex_file.*)"
mkdir -p ex_bad && echo keep > ex_bad/notes.txt
expect2 "-o holding other files" "holds notes.txt, which is not an export's file" "$exe" export ex_kh -o ex_bad
[ "$(ls ex_bad)" = "notes.txt" ] && ok "a foreign -o folder untouched" || bad "ex_bad now holds: $(ls ex_bad)"
cp -r ex_kh ex_mal && rm -rf ex_mal/export
sed -i '4s/^\([^,]*\),[^,]*,/\1,oops,/' ex_mal/trajectory.csv
expect2 "malformed trajectory" "ex_mal/trajectory.csv:4" "$exe" export ex_mal
[ ! -e ex_mal/export ] && [ -z "$(ls -d ex_mal/export.* 2>/dev/null)" ] && ok "nothing written for a malformed trajectory" \
                                                                      || bad "a malformed trajectory left $(ls -d ex_mal/export*)"
"$exe" --dry-run export ex_kh -o ex_dry 2>/dev/null && [ ! -e ex_dry ] && ok "--dry-run export writes nothing" \
                                                                       || bad "--dry-run export wrote or failed"
# 6. SIGINT between two frames: exit 130, the .part folder removed, nothing in its place
mkdir -p ex_long && cp ex_kh/scene.ini ex_long/
"$py" -c "
import sys
L = open('ex_kh/trajectory.csv').read().split(chr(10))
rows = [r for r in L[1:] if r]
out = [L[0]]
for k in range(2000):  # the run again and again, later: 10000 rows, several seconds to export
    for r in rows[1:]:
        f = r.split(','); f[0] = repr(float(f[0]) + 0.05 * k); out.append(','.join(f))
open('ex_long/trajectory.csv', 'w').write(chr(10).join(out) + chr(10))"
"$exe" export ex_long 2>long.err &
pid=$!
for _ in $(seq 100); do [ -n "$(ls ex_long/export.*.part/swimmer_00010.vtp 2>/dev/null)" ] && break; sleep 0.05; done
kill -INT $pid
wait $pid
rc=$?
[ $rc -eq 130 ] && [ -z "$(ls -d ex_long/export* 2>/dev/null)" ] && grep -q "interrupted (SIGINT)" long.err \
    && ok "SIGINT: exit 130, nothing left ($(cat long.err))" \
    || bad "SIGINT: exit $rc, left: $(ls -d ex_long/export* 2>/dev/null), $(cat long.err)"
rm -rf ex_mal ex_long
summary
