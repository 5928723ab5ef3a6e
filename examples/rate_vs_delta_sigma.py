#!/usr/bin/env python3
"""A short sweep over the load amplitude delta_sigma, from Python: for each
value a fresh Simulation of the same sample, its per-cycle strain rate, and a
figure of the fitted rate d gamma_P / dN against delta_sigma (matplotlib,
without a display) with the rate table beside it.

    PYTHONPATH=build/python /usr/bin/python3 examples/rate_vs_delta_sigma.py --out out/rate_vs_ds
    ... --quick   # 100 disks from scratch, t0 = 1000 t_s, 4 cycles: seconds (what ctest python_example runs)

The default runs the shipped scene `n400` (400 disks, the packing
assets/packings/n400.xyr, t0 = 4e4 t_s) for 10 cycles per amplitude. Writes
OUT/rate_vs_delta_sigma.png and OUT/rates.csv."""
import argparse
import os
import time

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ratchet  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
ap.add_argument("--out", default="out/rate_vs_delta_sigma")
ap.add_argument("--quick", action="store_true", help="a tiny sample and a few cycles (CI)")
ap.add_argument("--delta-sigma", type=float, nargs="+", default=[0.05, 0.1, 0.2, 0.3, 0.4])
args = ap.parse_args()
os.makedirs(args.out, exist_ok=True)

if args.quick:
    base = ratchet.Scene("base_n400", {"particles.count": 100, "loading.t0": 1000.0, "loading.cycles": 4,
                                       "integration.integrator": "verlet"})
else:
    base = ratchet.Scene("n400", {"loading.cycles": 10})

rows = []
for ds in args.delta_sigma:
    scene = base.copy().set("loading.delta_sigma", ds)
    sim = ratchet.Simulation(scene)
    t = time.time()
    sim.prepare()
    for rec in sim.iter_cycles():  # one record per cycle as it finishes
        pass
    reg = sim.regime             # the fit over the second half of the cycles (docs/model.md#regime)
    cycles = sim.cycles          # a DataFrame; units(cycles)["rate"] == "1/cycle"
    rows.append((ds, reg["rate"], reg["rate_error"], cycles.m_r.iloc[len(cycles) // 2:].mean(), reg["name"]))
    print(f"delta_sigma = {ds:.3g}: rate {reg['rate']:.3e} +- {reg['rate_error']:.1e} per cycle, "
          f"M_R {rows[-1][3]:.4g} P0, {reg['name']} ({time.time() - t:.1f} s)")

ds, rate, err, m_r, _ = (np.array(c) for c in zip(*rows))
with open(os.path.join(args.out, "rates.csv"), "w") as f:
    f.write("delta_sigma,rate,rate_error,m_r,regime\n")
    for r in rows:
        f.write(f"{r[0]!r},{r[1]!r},{r[2]!r},{r[3]!r},{r[4]}\n")

# The sign is the sample's: a falling gamma_P is "relaxing" (docs/model.md §12), so the rate is plotted signed.
fig, ax = plt.subplots(figsize=(5.5, 4))
ax.axhline(0.0, color="0.6", lw=0.8)
ax.errorbar(ds, rate, yerr=err, fmt="o-", capsize=3)
ax.set_xlabel(r"$\Delta\sigma$ / $P_0$")
ax.set_ylabel(r"$d\gamma_P/dN$ per cycle (fit over the second half)")
ax.set_title(f"{base.name}: {base['particles.count']} disks, $t_0$ = {base['loading.t0']:g} $t_s$, "
             f"{base['loading.cycles']} cycles", fontsize=9)
fig.tight_layout()
png = os.path.join(args.out, "rate_vs_delta_sigma.png")
fig.savefig(png, dpi=120)
print(f"wrote {png} and {os.path.join(args.out, 'rates.csv')}")
