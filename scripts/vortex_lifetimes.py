#!/usr/bin/python3
"""The lag-correlation curve and the cells' lifetime distribution of runs made
with output.fields (docs/model.md §8.7, §8.9), from their own files:

  - persistence.csv: C_u(k) and C_omega(k), the rattler-free correlations of
    the non-affine field and of the vorticity between cycles N and N - k;
    averaged over the cycles N >= FROM of each run, then over the runs (the
    standard error is over the runs' means, so it needs two runs or more);
  - vortex_lives.csv (cells that ended, with their lifetimes) and the last
    fields/cells_NNNNNN.csv (the cells alive at the last cycle, with their
    ages so far: lifetimes cut by the run's end, "censored").

    scripts/vortex_lifetimes.py [--from N] [--to N] [--out DIR] RUN_DIR [RUN_DIR ...]

Writes DIR/persistence_curve.csv (lag, runs, c_u, c_u_se, c_omega, c_omega_se),
DIR/lifetimes.csv (lifetime, ended, alive_at_end) and DIR/vortex_lifetimes.png
and .svg (the two panels), and prints a summary. DIR defaults to the current
directory.
"""
import argparse
import csv
import os
import sys

import numpy as np


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="first", type=int, default=1, help="first cycle N of the averages")
    ap.add_argument("--to", dest="last", type=int, default=None,
                    help="last cycle N (default: each run's last): the analysis as the runs stood at cycle N, "
                         "so that it reproduces after the runs are continued")
    ap.add_argument("--out", default=".")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    per_run = []   # {lag: (c_u, c_omega)} per run
    ended, alive = [], []
    cycles = []
    for d in a.runs:
        for need in ("persistence.csv", "vortex_lives.csv"):
            if not os.path.exists(os.path.join(d, need)):
                fail(f"error: {d} has no {need}: run it with output.fields = true "
                     "(and analysis.persistence_lags > 0)")
        end = int(read_rows(os.path.join(d, "cycles.csv"))[-1]["cycle"])
        if a.last is not None:
            if a.last > end:
                fail(f"error: {d} has {end} cycles, fewer than --to {a.last}: run it further "
                     f"(ratchet resume {d} --cycles {a.last - end}) or lower --to")
            end = a.last
        rows = [r for r in read_rows(os.path.join(d, "persistence.csv"))
                if a.first <= int(r["cycle"]) <= end]
        lags = {}
        for r in rows:
            lags.setdefault(int(r["lag"]), []).append((float(r["c_nonaffine"]), float(r["c_vorticity"])))
        per_run.append({k: np.mean(v, axis=0) for k, v in lags.items()})
        # A cell whose last cycle is before the end had ended by then; the
        # cells alive at the end are in that cycle's cells file, with their ages.
        ended += [int(r["lifetime"]) for r in read_rows(os.path.join(d, "vortex_lives.csv"))
                  if int(r["last"]) < end]
        cells = os.path.join(d, "fields", f"cells_{end:06d}.csv")
        if os.path.exists(cells):
            alive += [int(r["age"]) for r in read_rows(cells)]
        cycles.append(end)
    lags = sorted(set().union(*[set(p) for p in per_run]))
    curve = []
    for k in lags:
        v = np.array([p[k] for p in per_run if k in p])
        se = v.std(axis=0, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else np.full(2, np.nan)
        curve.append((k, len(v), *v.mean(axis=0), *se))
    with open(os.path.join(a.out, "persistence_curve.csv"), "w") as f:
        f.write("lag,runs,c_u,c_u_se,c_omega,c_omega_se\n")
        for k, n, cu, cw, su, sw in curve:
            f.write(f"{k},{n},{cu:.6g},{su:.3g},{cw:.6g},{sw:.3g}\n")
    top = max(ended + alive + [1])
    with open(os.path.join(a.out, "lifetimes.csv"), "w") as f:
        f.write("lifetime,ended,alive_at_end\n")
        for t in range(1, top + 1):
            e, l = ended.count(t), alive.count(t)
            if e or l:
                f.write(f"{t},{e},{l}\n")

    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "ratchet"
    import matplotlib.pyplot as plt
    fig, (p1, p2) = plt.subplots(1, 2, figsize=(11, 4.2))
    k = np.array([c[0] for c in curve])
    for col, se, name in ((2, 4, "C_u (non-affine field)"), (3, 5, "C_omega (vorticity)")):
        y = np.array([c[col] for c in curve])
        e = np.array([c[se] for c in curve])
        p1.plot(k, y, marker=".", label=name)
        if np.isfinite(e).all():
            p1.fill_between(k, y - e, y + e, alpha=0.25)
    p1.set_xlabel("lag k (cycles)")
    p1.set_ylabel(f"correlation of cycles N and N - k (N >= {a.first})")
    p1.set_ylim(0, 1.02)
    p1.axhline(0, color="grey", lw=0.5)
    p1.legend()
    p1.set_title(f"{len(a.runs)} run(s), rattlers left out")
    bins = np.arange(0.5, top + 1.5, max(1, top // 40))
    p2.hist([ended, alive], bins=bins, stacked=True, label=["ended", "alive at the run's end (censored)"])
    p2.set_yscale("log")
    p2.set_xlabel("lifetime (cycles)")
    p2.set_ylabel("cells")
    span = f"{min(cycles)}" if min(cycles) == max(cycles) else f"{min(cycles)}-{max(cycles)}"
    p2.set_title(f"cell lifetimes over {span} cycles ({len(a.runs)} run(s))")
    p2.legend()
    fig.tight_layout()
    for ext in ("png", "svg"):
        # No date and fixed ids in the SVG: the same runs give the same file.
        fig.savefig(os.path.join(a.out, f"vortex_lifetimes.{ext}"), dpi=110, metadata={"Date": None} if ext == "svg" else None)
    at = {c[0]: c for c in curve}
    pick = [x for x in (1, 5, 10, 20, 50, 100) if x in at]
    print("lag " + " ".join(f"{x:>6}" for x in pick))
    print("C_u " + " ".join(f"{at[x][2]:6.3f}" for x in pick))
    print("C_w " + " ".join(f"{at[x][3]:6.3f}" for x in pick))
    print(f"cells ended: {len(ended)}, median lifetime {np.median(ended) if ended else float('nan'):.0f}, "
          f"mean {np.mean(ended) if ended else float('nan'):.1f}, longest {max(ended) if ended else 0}; "
          f"alive at the end: {len(alive)}, ages {min(alive) if alive else 0}-{max(alive) if alive else 0}")


if __name__ == "__main__":
    main()
