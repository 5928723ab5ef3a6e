#!/usr/bin/python3
"""One row per finished run of a sweep: its conditions, its prepared sample
and its means over a window of cycles, as CSV on stdout.

Per run (SWEEP_DIR/runs/NNNN with summary.json): delta_sigma and seed (from
its scene.json), the preparation's phi, z and z_nr (summary.json
`preparation`), the regime the run reported, the least-squares slope of
gamma_P against N over cycles A..B of its cycles.csv (the strain per cycle)
and the means over the same cycles of m_r, zeta, sliding_mean and the
fabric columns a_c_peak, a_c_end, a_n_peak, a_n_end (docs/model.md §8.12;
over the window's cycles that have them, nan when none has: runs written
before those columns). A run with fewer than B cycles is left out.

usage: scripts/run_table.py [--window A B] SWEEP_DIR > runs.csv
"""
import argparse
import csv
import json
import math
import os
import sys

MEANS = ["m_r", "zeta", "sliding_mean", "a_c_peak", "a_c_end", "a_n_peak", "a_n_end"]


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--window", nargs=2, type=int, default=[51, 100], metavar=("A", "B"))
    ap.add_argument("sweep")
    a = ap.parse_args()
    lo, hi = a.window
    if lo < 1 or hi - lo < 1:
        fail(f"error: --window {lo} {hi}: give two cycles A < B, from 1")
    runs = os.path.join(a.sweep, "runs")
    if not os.path.isdir(runs):
        fail(f"error: {runs} is missing: give a sweep's output directory (ratchet sweep FILE --out DIR)")
    w = csv.writer(sys.stdout, lineterminator="\n")
    w.writerow(["run", "delta_sigma", "seed", "phi", "z", "z_nr", "regime", "rate"] + MEANS)
    for name in sorted(os.listdir(runs)):
        d = os.path.join(runs, name)
        if not os.path.isfile(os.path.join(d, "summary.json")):
            continue
        try:
            s = json.load(open(os.path.join(d, "summary.json")))
            sc = json.load(open(os.path.join(d, "scene.json")))
            rows = list(csv.DictReader(open(os.path.join(d, "cycles.csv"))))
        except (OSError, ValueError) as e:
            fail(f"error: {d}: {e}")
        win = [r for r in rows if lo <= number(r.get("cycle")) <= hi]
        if len(win) < hi - lo + 1:
            continue
        n = [number(r["cycle"]) for r in win]
        g = [number(r["gamma_p"]) for r in win]
        mn, mg = sum(n) / len(n), sum(g) / len(g)
        rate = sum((x - mn) * (y - mg) for x, y in zip(n, g)) / sum((x - mn) ** 2 for x in n)
        means = []
        for k in MEANS:
            v = [number(r.get(k)) for r in win]
            v = [x for x in v if math.isfinite(x)]
            means.append(f"{sum(v) / len(v):.6g}" if v else "nan")
        p = s.get("preparation", {})
        w.writerow([name, sc.get("loading", {}).get("delta_sigma"), sc.get("particles", {}).get("seed"),
                    f"{p.get('phi', math.nan):.5g}", f"{p.get('z', math.nan):.5g}", f"{p.get('z_nr', math.nan):.5g}",
                    s.get("regime", {}).get("name", "?"), f"{rate:.4g}"] + means)


if __name__ == "__main__":
    main()
