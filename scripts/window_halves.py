#!/usr/bin/python3
"""Is a sweep's run steady over its second half? For each finished run of
SWEEP_DIR/runs/ (an independent numpy implementation of): the MSER cuts (docs/model.md §8.11) of M_R, the dissipation
per cycle and the gamma_P increment, and M_R, the dissipation and the fitted
rate over the two quarters of the second half (cycles n/2+1..3n/4 and
3n/4+1..n), beside the run's conditions (delta_sigma, p0, mu, kt_over_kn,
seed). A steady run has cuts below n/2 and quarters that agree.

    scripts/window_halves.py out/paper_rate_vs_ds
"""
import csv
import glob
import json
import sys

import numpy as np


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


def mser(y):
    n = len(y)
    best, bv = 0, np.inf
    for d in range(n // 2 + 1):
        t = np.asarray(y[d:])
        v = ((t - t.mean()) ** 2).sum() / len(t) ** 2
        if v < bv * (1 - 1e-12):
            bv, best = v, d
    return best


def main(sweep):
    print("run,delta_sigma,p0,mu,kt_over_kn,seed,cycles,cut_m_r,cut_dissipation,cut_increment,m_r_q3,m_r_q4,"
          "dissipation_q3,dissipation_q4,rate_q3,rate_q4")
    for d in sorted(glob.glob(sweep + "/runs/[0-9][0-9][0-9][0-9]")):
        try:
            rows = list(csv.DictReader(open(d + "/cycles.csv")))
            sc = json.load(open(d + "/scene.json"))
        except OSError:
            continue
        n = len(rows)
        if n < max(8, sc["loading"]["cycles"]):  # not finished
            continue
        col = lambda k: np.array([float(r[k]) for r in rows])
        m, g, inc = col("m_r"), col("gamma_p"), col("rate")
        dis = col("friction") + col("viscous")
        N = col("cycle")
        h, q = n // 2, n // 2 + n // 4
        slope = lambda a, b: np.polyfit(N[a:b], g[a:b], 1)[0]
        ld, ct = sc["loading"], sc.get("contact", {})
        print(f"{d[-4:]},{ld['delta_sigma']},{ld.get('p0', '')},{ct.get('mu', '')},{ct.get('kt_over_kn', '')},"
              f"{sc['particles']['seed']},{n},{mser(m)},{mser(dis)},"
              f"{mser(inc)},{m[h:q].mean():.4g},{m[q:].mean():.4g},{dis[h:q].mean():.4g},{dis[q:].mean():.4g},"
              f"{slope(h, q):.3e},{slope(q, n):.3e}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        fail(__doc__)
    main(sys.argv[1])
