#!/usr/bin/env python3
"""traj_diff.py - how far a run's trajectory is from a reference run's: the largest
difference in h (x^B's height), psi and e^B_z over the times both cover, the reference
linearly interpolated to the run's times (use a reference with short steps), and the
run's step count.  Usage: traj_diff.py RUN/trajectory.csv REF/trajectory.csv [T_END]"""
import csv
import sys


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def interp(ref, t, key, j):
    while j + 1 < len(ref) and ref[j + 1]["t"] < t:
        j += 1
    a, b = ref[j], ref[min(j + 1, len(ref) - 1)]
    if b["t"] == a["t"]:
        return a[key], j
    w = (t - a["t"]) / (b["t"] - a["t"])
    return a[key] + w * (b[key] - a[key]), j


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    run, ref = read(sys.argv[1]), read(sys.argv[2])
    t_end = float(sys.argv[3]) if len(sys.argv) > 3 else min(run[-1]["t"], ref[-1]["t"])
    worst = {"h": 0.0, "psi": 0.0, "eB_z": 0.0}
    j = {k: 0 for k in worst}
    for r in run:
        if r["t"] > t_end * (1 + 1e-12):
            break
        for k in worst:
            v, j[k] = interp(ref, r["t"], k, j[k])
            worst[k] = max(worst[k], abs(r[k] - v))
    steps = sum(1 for r in run if 0 < r["t"] <= t_end * (1 + 1e-12))
    print("t_end %g steps %d max|dh| %.3e max|dpsi| %.3e max|deB_z| %.3e" %
          (t_end, steps, worst["h"], worst["psi"], worst["eB_z"]))


if __name__ == "__main__":
    main()
