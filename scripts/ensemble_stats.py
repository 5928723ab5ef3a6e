#!/usr/bin/python3
"""Ensemble statistics of finished sweep runs over a window of cycles.

Single trajectories of a packing under cyclic load diverge chaotically (any
change of step, integrator or law gives a different sample of the same
process after a few cycles; docs/accuracy.md section 3), so what can be
compared between configurations is the distribution over packings. Per run
this takes, over cycles A..B of its cycles.csv: the least-squares slope of
gamma_P against N (the strain per cycle), the mean M_R and the mean zeta.
Per group (a label given on the command line, times the tangential law):
the mean over runs, its standard error, the standard deviation and every
run's value. --compare LABEL_A LABEL_B adds, per law, the difference of the
two groups' means with its standard error (Welch) and the seeds' paired
differences where both groups ran the same seed. --exponent KEY[:LO:HI]
adds the power-law exponent of each quantity against a row's key: fitted
per packing (mean +- standard error over packings) and, robust to one
packing's burst, fitted to the median over packings at each value of the
key (+- its bootstrap standard error, packings resampled, fixed seed).

usage: scripts/ensemble_stats.py [--window A B] [--out DIR] [--compare A B]
                                 [--exponent KEY[:LO:HI]] LABEL=SWEEP_DIR [LABEL=SWEEP_DIR ...]
writes DIR/ensemble_runs.csv, DIR/ensemble_groups.csv, DIR/ensemble.md and
DIR/ensemble_gamma_p.png (gamma_P(N) of every run; the window shaded).
A run with fewer than B cycles is skipped (listed); with --partial it is used
over A..(its last cycle) if that is at least 5 cycles, and marked partial.
"""
import argparse
import csv
import json
import math
import os
import random
import sys


def fail(message):
    """Bad input: the message on stderr and exit code 2, as `ratchet` does."""
    print(message, file=sys.stderr)
    sys.exit(2)


def read_cycles(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def slope(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def mean_se_sd(v):
    n = len(v)
    m = sum(v) / n
    if n < 2:
        return m, float("nan"), float("nan")
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m, sd / math.sqrt(n), sd


def median(v):
    v = sorted(v)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def medians_slope(packings):
    """log-log slope of the median over packings at each value of the key."""
    at = {}
    for pts in packings:
        for x, y in pts:
            at.setdefault(x, []).append(y)
    if len(at) < 2:
        return float("nan")
    xs = sorted(at)
    return slope([math.log(x) for x in xs], [math.log(median(at[x])) for x in xs])


def median_exponent(packings, resamples=1000):
    """The medians' exponent and its bootstrap standard error over packings
    (each resample draws as many packings as there are, with replacement;
    a fixed generator seed keeps the figure reproducible)."""
    m = medians_slope(packings)
    if len(packings) < 2:
        return m, float("nan")
    rng = random.Random(0)
    boot = [medians_slope([rng.choice(packings) for _ in packings]) for _ in range(resamples)]
    boot = [b for b in boot if not math.isnan(b)]
    return m, mean_se_sd(boot)[2] if len(boot) > 1 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--window", nargs=2, type=int, default=[10, 30], metavar=("A", "B"))
    ap.add_argument("--out", default=".")
    ap.add_argument("--compare", nargs=2, metavar=("LABEL_A", "LABEL_B"))
    ap.add_argument("--partial", action="store_true", help="use runs still short of B (over A..last)")
    ap.add_argument("--exponent", action="append", default=[], metavar="KEY[:LO:HI]",
                    help="power-law exponent of each quantity against scene KEY (e.g. contact.mu), per packing; "
                         "with :LO:HI over the key's values from LO to HI alone (e.g. contact.mu:0.05:0.2); "
                         "repeat for several keys or ranges")
    ap.add_argument("sweeps", nargs="+", metavar="LABEL=SWEEP_DIR")
    a = ap.parse_args()
    lo, hi = a.window
    if lo < 1 or hi < lo + 1:
        fail("error: --window A B needs 1 <= A < B (cycles, counted from 1)")
    exponents = []  # (key, lo, hi, as given)
    for spec in a.exponent:
        parts = spec.split(":")
        try:
            if len(parts) == 1:
                exponents.append((parts[0], -math.inf, math.inf, spec))
            elif len(parts) == 3 and float(parts[1]) < float(parts[2]):
                exponents.append((parts[0], float(parts[1]), float(parts[2]), spec))
            else:
                raise ValueError
        except ValueError:
            fail(f"error: --exponent '{spec}': give KEY or KEY:LO:HI with numbers LO < HI "
                 "(for example contact.mu:0.05:0.2)")
    runs, skipped = [], []
    for spec in a.sweeps:
        if "=" not in spec:
            fail(f"error: '{spec}': give LABEL=SWEEP_DIR (for example dt0.5=out/ensemble)")
        label, d = spec.split("=", 1)
        rdir = os.path.join(d, "runs")
        if not os.path.isdir(rdir):
            fail(f"error: {d} is not a sweep directory (no runs/): run `ratchet sweep` into it first")
        for name in sorted(os.listdir(rdir)):
            cyc = os.path.join(rdir, name, "cycles.csv")
            if not os.path.isfile(cyc):
                continue
            scene = json.load(open(os.path.join(rdir, name + ".json")))
            rows = read_cycles(cyc)
            last = int(rows[-1]["cycle"]) if rows else 0
            end = min(hi, last)
            if end - lo + 1 < 5 or (end < hi and not a.partial):
                skipped.append(f"{label}:{name} ({last} cycles)")
                continue
            win = [r for r in rows if lo <= r["cycle"] <= end]
            flat = {f"{sec}.{k}": v for sec, body in scene.items() if isinstance(body, dict) for k, v in body.items()}
            runs.append({
                "label": label, "run": name, "flat": flat, "law": scene["contact"]["tangential"],
                "seed": scene["particles"]["seed"], "integrator": scene["integration"]["integrator"],
                "dt_fraction": scene["integration"]["dt_fraction"], "t0": scene["loading"]["t0"],
                "cycles_from": lo, "cycles_to": end, "partial": end < hi,
                "rate": slope([r["cycle"] for r in win], [r["gamma_p"] for r in win]),
                "m_r": sum(r["m_r"] for r in win) / len(win),
                "zeta": sum(r["zeta"] for r in win) / len(win),
                "gamma_p": [(r["cycle"], r["gamma_p"]) for r in rows],
            })
    if not runs:
        fail("error: no run has enough cycles in the window yet")
    os.makedirs(a.out, exist_ok=True)
    # Within a label, the scene keys that differ between runs (other than the
    # packing and the law) name the condition: a sweep of several conditions
    # gives one group per condition and law.
    ignore = {"particles.seed", "particles.packing", "contact.tangential"}
    for label in {r["label"] for r in runs}:
        rs = [r for r in runs if r["label"] == label]
        varying = sorted(k for k in set().union(*(r["flat"] for r in rs))
                         if k not in ignore and len({json.dumps(r["flat"].get(k)) for r in rs}) > 1)
        for r in rs:
            r["group"] = label + "".join(f", {k.split('.', 1)[1]}={r['flat'].get(k)}" for k in varying)
    keys = ["label", "group", "run", "law", "seed", "integrator", "dt_fraction", "t0", "cycles_from", "cycles_to",
            "partial", "rate", "m_r", "zeta"]
    with open(os.path.join(a.out, "ensemble_runs.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in runs:
            w.writerow([r[k] for k in keys])
    groups = {}
    for r in runs:
        groups.setdefault((r["group"], r["law"]), []).append(r)
    md = [f"Cycles {lo}-{hi}: per run the least-squares slope of gamma_P against N, mean M_R and zeta; "
          "per group mean +- standard error over the runs (sd in brackets). "
          "A group is meant to hold one condition, its runs differing only in the packing.", "",
          "| group | law | runs | partial | dγ_P/dN | M_R / P0 | ζ | per-run dγ_P/dN |",
          "|---|---|---|---|---|---|---|---|"]
    gkeys = ["group", "law", "runs", "partial", "rate_mean", "rate_se", "rate_sd", "m_r_mean", "m_r_se",
             "m_r_sd", "zeta_mean", "zeta_se", "zeta_sd", "rates"]
    with open(os.path.join(a.out, "ensemble_groups.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(gkeys)
        for (label, law), rs in sorted(groups.items(), key=lambda kv: (kv[0][0].split(",")[0], kv[0][0], kv[0][1])):
            rate, m_r, zeta = (mean_se_sd([r[k] for r in rs]) for k in ("rate", "m_r", "zeta"))
            npart = sum(r["partial"] for r in rs)
            w.writerow([label, law, len(rs), npart, *rate, *m_r, *zeta,
                        " ".join(f"{r['rate']:.3e}" for r in rs)])
            md.append(f"| {label} | {law} | {len(rs)} | {npart} | {rate[0]:.3g} ± {rate[1]:.2g} ({rate[2]:.2g}) | "
                      f"{m_r[0]:.1f} ± {m_r[1]:.1f} ({m_r[2]:.1f}) | {zeta[0]:.3f} ± {zeta[1]:.3f} ({zeta[2]:.3f}) | "
                      + " ".join(f"{r['rate']:.2e}" for r in sorted(rs, key=lambda r: r["seed"])) + " |")
    if a.compare:
        ga, gb = a.compare
        md += ["", f"{gb} against {ga}, per law: difference of the means ± its standard error (Welch), "
               "and the mean ± standard error of the paired differences over the seeds both ran.", "",
               "| law | quantity | Δ of means | Welch t | paired Δ (seeds) |", "|---|---|---|---|---|"]
        for law in sorted({k[1] for k in groups}):
            A, B = groups.get((ga, law)), groups.get((gb, law))
            if not A or not B:
                continue
            for q in ("rate", "m_r", "zeta"):
                ma, sa, _ = mean_se_sd([r[q] for r in A])
                mb, sb, _ = mean_se_sd([r[q] for r in B])
                se = math.hypot(sa, sb)
                sa_by_seed = {r["seed"]: r[q] for r in A}
                unique = len(sa_by_seed) == len(A) and len({r["seed"] for r in B}) == len(B)
                pd = [r[q] - sa_by_seed[r["seed"]] for r in B if r["seed"] in sa_by_seed] if unique else []
                pm, pse, _ = mean_se_sd(pd) if pd else (float("nan"),) * 3
                md.append(f"| {law} | {q} | {mb - ma:.3g} ± {se:.2g} | {(mb - ma) / se if se > 0 else float('nan'):.2f} | "
                          f"{pm:.3g} ± {pse:.2g} ({len(pd)}) |")
    # Exponents: the runs where every other row parameter is at its base
    # value (the most common one), per law and packing the least-squares
    # slope of log(quantity) against log(KEY), then mean +- standard error
    # over the packings. Fitting per packing cancels the packing's own
    # factor (the rate differs 10x between packings) if it is multiplicative.
    row_keys = ["loading.p0", "loading.delta_sigma", "contact.mu", "contact.kt_over_kn"]
    if a.exponent:
        md += ["", "Power-law exponents per packing (log-log least squares over the row's values, "
               "the other row parameters at their base), mean ± standard error over packings; beside it the "
               "exponent of the per-value medians over packings, which one burst-ridden sample cannot swing, "
               "± its bootstrap standard error (packings resampled):", "",
               "| against | law | quantity | exponent | medians' exponent | per packing | values of the key |",
               "|---|---|---|---|---|---|---|"]
    for key, xlo, xhi, spec in exponents:
        base = {}
        for k in row_keys:
            vals = [json.dumps(r["flat"].get(k)) for r in runs]
            base[k] = max(set(vals), key=vals.count)
        sel = [r for r in runs if all(json.dumps(r["flat"].get(k)) == base[k] for k in row_keys if k != key)]
        for law in sorted({r["law"] for r in sel}):
            for q in ("rate", "m_r", "zeta"):
                per = []
                xs_all = set()
                for seed in sorted({r["seed"] for r in sel}):
                    pts = [(r["flat"][key], r[q]) for r in sel if r["law"] == law and r["seed"] == seed]
                    pts = [(x, y) for x, y in pts if x > 0 and y > 0 and xlo <= x <= xhi]
                    if len({x for x, _ in pts}) < 2:
                        continue
                    xs_all |= {x for x, _ in pts}
                    per.append(slope([math.log(x) for x, _ in pts], [math.log(y) for _, y in pts]))
                if not per:
                    continue
                m, se, _ = mean_se_sd(per)
                by_seed = {}
                for r in sel:
                    if r["law"] == law and r[q] > 0 and xlo <= r["flat"][key] <= xhi and r["flat"][key] > 0:
                        by_seed.setdefault(r["seed"], []).append((r["flat"][key], r[q]))
                med, med_se = median_exponent(list(by_seed.values()))
                md.append(f"| {spec} | {law} | {q} | {m:.2f} ± {se:.2f} | {med:.2f} ± {med_se:.2f} | "
                          + " ".join(f"{p:.2f}" for p in per) +
                          " | " + " ".join(f"{x:g}" for x in sorted(xs_all)) + " |")
    if skipped:
        md += ["", "Skipped (short of the window; --partial uses them): " + ", ".join(skipped)]
    open(os.path.join(a.out, "ensemble.md"), "w").write("\n".join(md) + "\n")
    print("\n".join(md))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing (apt-get install python3-matplotlib): no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    colours = {}
    palette = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    for r in runs:
        key = (r["group"], r["law"])
        c = colours.setdefault(key, palette[len(colours) % len(palette)])
        n, g = zip(*r["gamma_p"])
        ax.plot(n, g, color=c, lw=1, label=f"{key[0]}, {key[1]}" if key not in ax.get_legend_handles_labels()[1] else None)
    handles, labels = [], []
    for key, c in colours.items():
        handles.append(plt.Line2D([], [], color=c))
        labels.append(f"{key[0]}, {key[1]}")
    ax.legend(handles, labels, fontsize=8)
    ax.axvspan(lo, hi, color="0.92", zorder=0)
    ax.set_xlabel("cycle N")
    ax.set_ylabel("γ_P")
    ax.set_title(f"γ_P(N) of every run; cycles {lo}-{hi} shaded")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "ensemble_gamma_p.png"), dpi=110)


if __name__ == "__main__":
    main()
