#!/usr/bin/python3
"""The tangential laws (or any branch) compared on one state, window by window.
For each run directory: its tangential law (scene.json), where it branched
from (branch.json, docs/model.md §7.6), and over each window A..B of cycles
the least-squares rate dgamma_P/dN with the slope's standard error, and the
means of M_R, zeta, the sliding fraction (sliding_mean), the mean overlap
(overlap_mean) and the friction work per cycle, from its cycles.csv. Then,
for each branch whose source is also listed, the ratio of the branch's rate
to its source's over the same window.

    scripts/branch_windows.py --window 301 350 --window 351 400 RUN_DIR [RUN_DIR ...]

Prints CSV (run, tangential, branched_from, cycle_of_branch, first, last,
cycles, rate, rate_se, m_r, zeta, sliding_mean, overlap_mean, friction),
then a blank line and the ratios (branch, source, first, last, ratio).
"""
import argparse
import csv
import json
import os
import sys

import numpy as np


def windows_of(run, windows):
    rows = list(csv.DictReader(open(os.path.join(run, "cycles.csv"))))
    scene = json.load(open(os.path.join(run, "scene.json")))
    branch = {}
    if os.path.exists(os.path.join(run, "branch.json")):
        branch = json.load(open(os.path.join(run, "branch.json")))
    law = scene.get("contact", {}).get("tangential", "classic")
    n = np.array([int(r["cycle"]) for r in rows])
    col = lambda k: np.array([float(r[k]) for r in rows])
    out = []
    for a, b in windows:
        m = (n >= a) & (n <= b)
        k = int(m.sum())
        if k < b - a + 1:
            sys.exit(f"error: {run} has {k} of the cycles {a}..{b}: continue it "
                     f"(ratchet resume {run} --cycles {b - n.max()}) or choose another --window")
        x, y = n[m].astype(float), col("gamma_p")[m]
        p, cov = np.polyfit(x, y, 1, cov=True)
        out.append(dict(run=run, tangential=law, branched_from=branch.get("from", ""),
                        cycle_of_branch=branch.get("cycle", ""), first=a, last=b, cycles=k,
                        rate=p[0], rate_se=float(np.sqrt(cov[0, 0])),
                        m_r=col("m_r")[m].mean(), zeta=col("zeta")[m].mean(),
                        sliding_mean=col("sliding_mean")[m].mean(),
                        overlap_mean=col("overlap_mean")[m].mean() if "overlap_mean" in rows[0] else float("nan"),
                        friction=col("friction")[m].mean()))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", nargs=2, type=int, action="append", required=True, metavar=("FIRST", "LAST"))
    a = ap.parse_args()
    res = [w for r in a.runs for w in windows_of(r, a.window)]
    keys = list(res[0].keys())
    print(",".join(keys))
    for w in res:
        print(",".join(f"{w[k]:.4g}" if isinstance(w[k], float) else str(w[k]) for k in keys))
    print()
    print("branch,source,first,last,ratio")
    real = {os.path.realpath(w["run"]): w["run"] for w in res}
    for w in res:
        src = real.get(os.path.realpath(w["branched_from"])) if w["branched_from"] else None
        if src is None:
            continue
        s = next(v for v in res if v["run"] == src and v["first"] == w["first"] and v["last"] == w["last"])
        print(f"{w['run']},{src},{w['first']},{w['last']},{w['rate'] / s['rate']:.3g}")


if __name__ == "__main__":
    main()
