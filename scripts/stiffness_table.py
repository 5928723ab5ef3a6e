#!/usr/bin/python3
"""M_R and zeta of stiffness sweeps against the tangent-stiffness ratio.

With the lens-area normal force f_n = k_n A / (R_i + R_j) (docs/model.md
§3.2) the normal contact's tangent stiffness is df_n/d(delta) = k_n c /
(R_i + R_j), c the chord, which for two disks of the mean radius at the
mean overlap delta (in mean radii) is k_n sqrt(delta - delta^2 / 4). This
prints, for each finished run of each SWEEP_DIR (its table.csv, from
`ratchet sweep FILE --out SWEEP_DIR --collect`), P0/k_n, k_t/k_n, Delta
sigma, the mean overlap at the last cycle (cycles.csv overlap_mean),
r = k_t / (k_n sqrt(delta - delta^2/4)), M_R / P0 and zeta (the run's
window), as CSV sorted by P0, r and Delta sigma.

    scripts/stiffness_table.py out/paper_stiffness_small_ds out/paper_stiffness_tangent
"""
import csv
import math
import os
import sys


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


def main(dirs):
    rows = []
    for d in dirs:
        table = os.path.join(d, "table.csv")
        if not os.path.exists(table):
            fail(f"error: {table} is missing: collect the sweep first "
                 f"(ratchet sweep FILE --out {d} --collect)")
        for r in csv.DictReader(open(table)):
            if r["status"] != "finished":
                continue
            cycles = list(csv.DictReader(open(os.path.join(d, r["dir"], "cycles.csv"))))
            delta = float(cycles[-1]["overlap_mean"])
            kt = float(r["contact.kt_over_kn"])
            rows.append((float(r["loading.p0"]), kt, float(r["loading.delta_sigma"]), int(r["particles.seed"]),
                         delta, kt / math.sqrt(delta - delta * delta / 4), float(r["m_r"]), float(r["zeta"]),
                         float(r["sliding_mean"]), r["regime"], os.path.join(d, r["dir"])))
    rows.sort(key=lambda x: (-x[0], x[5], x[2], x[3]))
    print("p0,kt_over_kn,delta_sigma,seed,overlap_mean,r,m_r,zeta,sliding_mean,regime,run")
    for x in rows:
        print(f"{x[0]:g},{x[1]:g},{x[2]:g},{x[3]},{x[4]:.4g},{x[5]:.3g},{x[6]:.4g},{x[7]:.4g},{x[8]:.3g},{x[9]},{x[10]}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        fail(__doc__)
    if sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0)
    if any(a.startswith("-") for a in sys.argv[1:]):
        fail(f"error: unknown option {[a for a in sys.argv[1:] if a.startswith('-')][0]}: "
             "the arguments are sweep output directories (scripts/stiffness_table.py --help)")
    main(sys.argv[1:])
