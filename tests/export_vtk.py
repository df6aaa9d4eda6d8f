"""export_vtk.py RUN_DIR EXPORT_DIR EVERY [rigid] - reads a `hookswim export` with VTK's own
readers (python3-vtk9) and checks it against the run: the collection's times against
trajectory.csv (every EVERY-th row and the last), the point and cell counts of every
surface file against the BEM mesh (summary.json's nodes; 2 (n - 2) flat triangles per
part of n nodes, closed surfaces of 6-node triangles split in 4) and the hook tube, the
arrays' names, types and components, the velocity of every body point against
U + Omega x (x - x^B) of its row, the flagellum's velocity as a rigid motion (with
`rigid`: U + (Omega + omega_M e^B) x (x - x^B)), the path ending at x^B, the wall.
Prints PASS/FAIL lines and exits 1 on a failure.  Used by export_vtk.sh."""
import configparser
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk

run, out, every = sys.argv[1], sys.argv[2], int(sys.argv[3])
rigid = len(sys.argv) > 4 and sys.argv[4] == "rigid"
fails = 0


def check(ok, what):
    global fails
    print(("PASS: " if ok else "FAIL: ") + what)
    if not ok:
        fails += 1


def tuples(a):
    return [a.GetTuple(i) for i in range(a.GetNumberOfTuples())]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def norm(a):
    return math.sqrt(dot(a, a))


rows = list(csv.DictReader(open(os.path.join(run, "trajectory.csv"))))
nodes = json.load(open(os.path.join(run, "summary.json")))["nodes"]
ini = configparser.ConfigParser(inline_comment_prefixes=(";", "#"), strict=False)
ini.read(os.path.join(out, "scene.ini"))
wall = ini.get("wall", "enabled", fallback="0") == "1"
want = [i for i in range(len(rows)) if i % every == 0 or i == len(rows) - 1]

# the collection: plain XML
coll = ET.parse(os.path.join(out, "run.pvd")).getroot()
check(coll.get("type") == "Collection", "run.pvd is a VTK Collection")
sets = coll.find("Collection").findall("DataSet")
by_part = {}
for d in sets:
    by_part.setdefault(int(d.get("part")), []).append(d)
parts = sorted(by_part)
check(parts == ([0, 1, 2] if wall else [0, 1]), "parts %s (0 swimmer, 1 path%s)" % (parts, ", 2 wall" if wall else ""))
times = [float(d.get("timestep")) for d in by_part[0]]
check(times == [float(rows[i]["t"]) for i in want],
      "%d times = trajectory.csv's t of rows %s (every %d and the last)" % (len(times), want[:6], every))
check(all([float(d.get("timestep")) for d in by_part[p]] == times for p in parts), "every part at every time")

sides, rings = 12, 17
reader = vtk.vtkXMLPolyDataReader()
worst_body = worst_rigid = worst_flag = worst_force = worst_torque = 0.0
FORCE_TOL = 0.02  # 5 times the largest measured (4e-3 at 300 nodes)
for k, (d, i) in enumerate(zip(by_part[0], want)):
    reader.SetFileName(os.path.join(out, d.get("file")))
    reader.Update()
    pd = reader.GetOutput()
    r = rows[i]
    xB = (float(r["x"]), float(r["y"]), float(r["z"]))
    U = (float(r["U_x"]), float(r["U_y"]), float(r["U_z"]))
    W = (float(r["Omega_x"]), float(r["Omega_y"]), float(r["Omega_z"]))
    eB = (float(r["eB_x"]), float(r["eB_y"]), float(r["eB_z"]))
    eB = tuple(c / norm(eB) for c in eB)
    wM = float(r["omega_M"])
    pts = tuples(pd.GetPoints().GetData())
    vel_a, part_a, cpart_a = pd.GetPointData().GetArray("velocity"), pd.GetPointData().GetArray("part"), \
        pd.GetCellData().GetArray("part")
    if k == 0:
        names = sorted(pd.GetPointData().GetArrayName(j) for j in range(pd.GetPointData().GetNumberOfArrays()))
        check(names == ["part", "traction", "velocity"], "point data arrays %s" % names)
        check(vel_a.GetNumberOfComponents() == 3 and vel_a.GetDataTypeAsString() == "double",
              "velocity: 3 components, %s" % vel_a.GetDataTypeAsString())
        check(part_a.GetNumberOfComponents() == 1 and part_a.GetDataTypeAsString() == "int",
              "part: 1 component, %s" % part_a.GetDataTypeAsString())
        check(cpart_a is not None and cpart_a.GetNumberOfComponents() == 1, "cell data part")
    vel = tuples(vel_a)
    part = [int(p[0]) for p in tuples(part_a)]
    cpart = [int(p[0]) for p in tuples(cpart_a)]
    # the traction: finite at the BEM nodes, NaN on the hook; the swimmer is force-free, so
    # its integral over the surfaces (flat triangles, the mean of their corners) nearly
    # vanishes against the integral of its size
    q = tuples(pd.GetPointData().GetArray("traction"))
    finite = all(all(math.isfinite(c) for c in q[j]) for j in range(len(part)) if part[j] != 2)
    nan_hook = all(all(math.isnan(c) for c in q[j]) for j in range(len(part)) if part[j] == 2)
    F, size, T, size_t = (0.0, 0.0, 0.0), 0.0, (0.0, 0.0, 0.0), 0.0
    ids = vtk.vtkIdList()
    for c in range(pd.GetNumberOfCells()):
        if cpart[c] == 2:
            continue
        pd.GetCellPoints(c, ids)
        v = [ids.GetId(a) for a in range(3)]
        area = 0.5 * norm(cross(sub(pts[v[1]], pts[v[0]]), sub(pts[v[2]], pts[v[0]])))
        mean = tuple(sum(q[a][b] for a in v) / 3 for b in range(3))
        F = add(F, tuple(area * m for m in mean))
        size += area * norm(mean)
        r_c = sub(tuple(sum(pts[a][b] for a in v) / 3 for b in range(3)), xB)
        T = add(T, tuple(area * m for m in cross(r_c, mean)))
        size_t += area * norm(r_c) * norm(mean)
    worst_force = max(worst_force, norm(F) / size)
    worst_torque = max(worst_torque, norm(T) / size_t)
    if k == 0:
        check(finite and nan_hook, "traction: finite at the %d BEM nodes, NaN on the hook's points" % sum(1 for p in part if p != 2))
    nb, nf, nh = part.count(0), part.count(1), part.count(2)
    counts_ok = (nb + nf == nodes and nh == rings * sides + 2 and pd.GetNumberOfPoints() == nodes + nh and
                 cpart.count(0) == 2 * (nb - 2) and cpart.count(1) == 2 * (nf - 2) and
                 cpart.count(2) == 2 * sides * rings and pd.GetNumberOfPolys() == pd.GetNumberOfCells() and
                 all(pd.GetCellType(c) == vtk.VTK_TRIANGLE for c in range(0, pd.GetNumberOfCells(), 97)))
    if k == 0 or not counts_ok:
        check(counts_ok, "%s: %d points = %d BEM nodes (summary.json: %d; body %d, flagellum %d) + %d hook; "
              "triangles %d body, %d flagellum, %d hook" % (d.get("file"), pd.GetNumberOfPoints(), nb + nf, nodes,
                                                             nb, nf, nh, cpart.count(0), cpart.count(1),
                                                             cpart.count(2)))
    scale = norm(U) + norm(W) * 3
    for j in range(nb):
        ref = add(U, cross(W, sub(pts[j], xB)))
        worst_body = max(worst_body, norm(sub(vel[j], ref)) / scale)
    fl = [j for j in range(len(part)) if part[j] == 1]
    if rigid:
        Wt = add(W, tuple(wM * c for c in eB))
        for j in fl:
            ref = add(U, cross(Wt, sub(pts[j], xB)))
            worst_rigid = max(worst_rigid, norm(sub(vel[j], ref)) / (norm(U) + norm(Wt) * 3))
    for a, b in zip(fl[::7], fl[3::7]):  # a rigid motion keeps distances: (u_a - u_b).(x_a - x_b) = 0
        dx, du = sub(pts[a], pts[b]), sub(vel[a], vel[b])
        worst_flag = max(worst_flag, abs(dot(du, dx)) / (norm(du) * norm(dx) + 1e-300))
check(worst_force < FORCE_TOL and worst_torque < FORCE_TOL,
      "traction: the net force and torque on the swimmer, |int q dS| / int |q| dS and |int r x q dS| / "
      "int |r| |q| dS, at most %.2e and %.2e (force- and torque-free; flat triangles)" % (worst_force, worst_torque))
check(worst_body < 1e-12, "body points: velocity = U + Omega x (x - x^B) of the row, worst %.2e of |U| + 3|Omega|"
      % worst_body)
check(worst_flag < 1e-6, "flagellum velocity a rigid motion: worst |du.dx|/(|du||dx|) = %.2e" % worst_flag)
if rigid:
    check(worst_rigid < 1e-7, "rigid hook: flagellum velocity = U + (Omega + omega_M e^B) x (x - x^B), worst %.2e"
          % worst_rigid)

# the path: one polyline ending at x^B, point data t
for d, i in zip(by_part[1], want):
    reader.SetFileName(os.path.join(out, d.get("file")))
    reader.Update()
    pd = reader.GetOutput()
    r = rows[i]
    last = pd.GetPoint(pd.GetNumberOfPoints() - 1)
    t = pd.GetPointData().GetArray("t")
    ok = (norm(sub(last, (float(r["x"]), float(r["y"]), float(r["z"])))) == 0 and t is not None and
          t.GetTuple1(pd.GetNumberOfPoints() - 1) == float(r["t"]) and pd.GetNumberOfLines() == (i > 0))
    if not ok or i == want[-1]:
        check(ok, "%s: %d path points, %d polyline, ends at x^B of row %d, t = %s" %
              (d.get("file"), pd.GetNumberOfPoints(), pd.GetNumberOfLines(), i, t.GetTuple1(pd.GetNumberOfPoints() - 1)
               if t else None))
if wall:
    reader.SetFileName(os.path.join(out, by_part[2][0].get("file")))
    reader.Update()
    pd = reader.GetOutput()
    zs = [pd.GetPoint(j)[2] for j in range(pd.GetNumberOfPoints())]
    check(pd.GetNumberOfPoints() == 4 and pd.GetNumberOfPolys() == 2 and zs == [0.0] * 4,
          "wall.vtp: a square of 2 triangles in z = 0")
print("%s: %d surface files read" % (out, len(by_part[0])))
sys.exit(1 if fails else 0)
