#!/usr/bin/env python3
"""per_tau.py - near-wall runs side by side, one line per interval of tau-bar: the least
gap between swimmer and wall, the mean height h of x^B and the mean e^B_z, then each run's
verdict (summary.json).  Used to compare time steps, schemes and meshes of one point
(scenes/README.md, "The time step near the wall").
Usage: per_tau.py [--every T] [--csv] RUN [RUN ...]
  RUN: a run's folder, or LABEL=FOLDER to name it; --csv: one row per interval and run
  (t at the interval's middle, gap_min, h_mean, eB_z_mean, run) for `hookswim plot FILE
  --x t --y h_mean --by run`"""
import argparse
import csv
import json
import os
import sys


def per_interval(path, every):
    """[(t0, least gap, mean h, mean eB_z)] per interval of length every; the means weighted
    by each row's step (rows are steps, and steps need not be even: a ramp, adaptive ones)."""
    out, acc, t0 = [], [], 0.0

    def close():
        w = sum(a[3] for a in acc) or 1.0
        out.append((t0, min(a[0] for a in acc), sum(a[1] * a[3] for a in acc) / w, sum(a[2] * a[3] for a in acc) / w))

    with open(os.path.join(path, "trajectory.csv")) as f:
        for r in csv.DictReader(f):
            t = float(r["t"])
            while t > t0 + every + 1e-9:
                if acc:
                    close()
                acc, t0 = [], t0 + every
            acc.append((float(r["gap"]), float(r["h"]), float(r["eB_z"]), float(r["dt"])))
    if acc:
        close()
    return out


def verdict(path):
    try:
        with open(os.path.join(path, "summary.json")) as f:
            s = json.load(f)
        return "%s at t = %.4g" % (s.get("outcome") or s.get("status"), s.get("t_end", float("nan")))
    except (OSError, ValueError):
        return "running (no summary)"


def main(argv):
    ap = argparse.ArgumentParser(usage=__doc__)
    ap.add_argument("--every", type=float, default=1.0)
    ap.add_argument("--csv", action="store_true")
    ap.add_argument("runs", nargs="+")
    o = ap.parse_args(argv[1:])
    if not o.every > 0:
        ap.error("--every must be > 0")
    named = [a.partition("=") if "=" in a else (os.path.basename(os.path.normpath(a)), "", a) for a in o.runs]
    labels, runs, every = [n[0] for n in named], [n[2] for n in named], o.every
    cols = [per_interval(r, every) for r in runs]
    if o.csv:
        w = csv.writer(sys.stdout, lineterminator="\n")
        w.writerow(["t", "gap_min", "h_mean", "eB_z_mean", "run"])
        for label, c in zip(labels, cols):
            for t0, g, h, e in c:
                w.writerow(["%.6g" % (t0 + 0.5 * every), "%.5f" % g, "%.5f" % h, "%.5f" % e, label])
        return
    print("interval | " + " | ".join(label + ": gap, h, eB_z" for label in labels))
    for i in range(max(len(c) for c in cols)):
        cells = []
        for c in cols:
            cells.append("%.3f %.4f %+.4f" % c[i][1:] if i < len(c) else "-")
        print("%g-%g | %s" % (i * every, (i + 1) * every, " | ".join(cells)))
    for r in runs:
        print("%s: %s" % (r, verdict(r)))


if __name__ == "__main__":
    main(sys.argv)
