#!/usr/bin/python3
"""The tangential laws (or any branch) compared on one state, window by window.
For each run directory: its tangential law (scene.json), where it branched
from (branch.json, docs/model.md §7.6), and over each window A..B of cycles
the least-squares rate dgamma_P/dN with the slope's standard error, and the
means of M_R, zeta, the sliding fraction (sliding_mean), the mean overlap
(overlap_mean), the friction work per cycle and the change of the elastic
energy per cycle (d_elastic; negative: stored energy released), from its
cycles.csv. Then, for each branch whose source is also listed, the ratio of
the branch's rate to its source's over the same window.

    scripts/branch_windows.py --window 301 350 --window 351 400 [--plot DIR] RUN_DIR [RUN_DIR ...]

Prints CSV (run, tangential, branched_from, cycle_of_branch, first, last,
cycles, rate, rate_se, m_r, zeta, sliding_mean, overlap_mean, friction,
d_elastic; a branch's source named as given when it is listed), then a
blank line and the ratios (branch, source, first, last, ratio). --plot DIR also draws DIR/branches.png and .svg: for each branch and
its source, the per-cycle increment |dgamma_P| from the branch's cycle on
(log scale, a 5-cycle running mean), the source solid and the branch dashed
in one colour.
"""
import argparse
import csv
import json
import os
import sys

import numpy as np


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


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
            fail(f"error: {run} has {k} of the cycles {a}..{b}: continue it "
                 f"(ratchet resume {run} --cycles {b - n.max()}) or choose another --window")
        x, y = n[m].astype(float), col("gamma_p")[m]
        p, cov = np.polyfit(x, y, 1, cov=True)
        out.append(dict(run=run, tangential=law, branched_from=branch.get("from", ""),
                        cycle_of_branch=branch.get("cycle", ""), first=a, last=b, cycles=k,
                        rate=p[0], rate_se=float(np.sqrt(cov[0, 0])),
                        m_r=col("m_r")[m].mean(), zeta=col("zeta")[m].mean(),
                        sliding_mean=col("sliding_mean")[m].mean(),
                        overlap_mean=col("overlap_mean")[m].mean() if "overlap_mean" in rows[0] else float("nan"),
                        friction=col("friction")[m].mean(),
                        d_elastic=col("d_elastic")[m].mean() if "d_elastic" in rows[0] else float("nan")))
    return out


def plot(pairs, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "ratchet"
    import matplotlib.pyplot as plt
    os.makedirs(out_dir, exist_ok=True)
    # Left: the per-cycle increment (how fast); right: gamma_P gained since
    # the branch (whether it adds up or wanders back and forth).
    fig, (ax, cum) = plt.subplots(1, 2, figsize=(14, 4.6))
    for k, (src, br) in enumerate(pairs):
        at = int(json.load(open(os.path.join(br, "branch.json")))["cycle"])
        colour = f"C{k % 10}"
        for run, style in ((src, "-"), (br, "--")):
            rows = list(csv.DictReader(open(os.path.join(run, "cycles.csv"))))
            n = np.array([int(r["cycle"]) for r in rows])
            g = np.array([float(r["gamma_p"]) for r in rows])
            m = n >= at
            sc = json.load(open(os.path.join(run, "scene.json")))
            law = sc.get("contact", {}).get("tangential", "classic")
            ld, ct = sc.get("loading", {}), sc.get("contact", {})
            name = (f"P0 {ld.get('p0', float('nan')):g}, Δσ {ld.get('delta_sigma', float('nan')):g}, "
                    f"μ {ct.get('mu', float('nan')):g}, k_t/k_n {ct.get('kt_over_kn', float('nan')):g}, "
                    f"seed {sc.get('particles', {}).get('seed', '?')}: {law}")
            inc = np.abs(np.diff(g[m]))
            if len(inc) >= 5:
                smooth = np.convolve(inc, np.ones(5) / 5, mode="valid")
                ax.semilogy(np.arange(len(smooth)) + 3, np.maximum(smooth, 1e-12), style, color=colour, lw=1.3,
                            label=name)
            if m.any():
                cum.plot(n[m] - at, g[m] - g[m][0], style, color=colour, lw=1.3)
    ax.set_xlabel("cycles since the branch")
    ax.set_ylabel("|d gamma_P| per cycle (5-cycle mean)")
    ax.set_title("source (solid) and branch (dashed) from the same state")
    cum.set_xlabel("cycles since the branch")
    cum.set_ylabel("gamma_P gained since the branch")
    cum.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
    cum.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    for ext in ("png", "svg"):
        # No date and fixed ids in the SVG: the same runs give the same file.
        fig.savefig(os.path.join(out_dir, f"branches.{ext}"), dpi=110, metadata={"Date": None} if ext == "svg" else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", nargs=2, type=int, action="append", required=True, metavar=("FIRST", "LAST"))
    ap.add_argument("--plot", metavar="DIR", help="also draw DIR/branches.png and .svg")
    a = ap.parse_args()
    res = [w for r in a.runs for w in windows_of(r, a.window)]
    # A source among the listed runs is named as it was given (not by the
    # absolute path branch.json holds), so that the table reads the same
    # from any checkout.
    real = {os.path.realpath(w["run"]): w["run"] for w in res}
    for w in res:
        if w["branched_from"]:
            w["branched_from"] = real.get(os.path.realpath(w["branched_from"]), w["branched_from"])
    keys = list(res[0].keys())
    print(",".join(keys))
    for w in res:
        print(",".join(f"{w[k]:.4g}" if isinstance(w[k], float) else str(w[k]) for k in keys))
    print()
    print("branch,source,first,last,ratio")
    pairs = []
    for w in res:
        src = real.get(os.path.realpath(w["branched_from"])) if w["branched_from"] else None
        if src is None:
            continue
        if (src, w["run"]) not in pairs:
            pairs.append((src, w["run"]))
        s = next(v for v in res if v["run"] == src and v["first"] == w["first"] and v["last"] == w["last"])
        print(f"{w['run']},{src},{w['first']},{w['last']},{w['rate'] / s['rate']:.3g}")
    if a.plot:
        if not pairs:
            fail("error: --plot needs a branch and its source among the runs (branch.json names the source)")
        plot(pairs, a.plot)


if __name__ == "__main__":
    main()
