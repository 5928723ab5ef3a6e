#!/usr/bin/env python3
"""Turns the runs of scripts/accuracy.sh into docs/accuracy/*.csv and *.png and
fills docs/accuracy.md from docs/accuracy/report.md.in ({{name}} placeholders
are replaced by the tables made here). Needs python3-numpy, python3-matplotlib."""
import argparse
import csv
import glob
import json
import math
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--work", required=True, help="the quick study's work folder")
ap.add_argument("--full-work", default="", help="the full study's work folder (its sections are filled if it has runs)")
ap.add_argument("--root", required=True)
args = ap.parse_args()
RUNS = os.path.join(args.work, "runs")
FULL_RUNS = os.path.join(args.full_work, "runs") if args.full_work else ""
OUT = os.path.join(args.root, "docs", "accuracy")
CMD = "scripts/accuracy.sh"
os.makedirs(OUT, exist_ok=True)
tables = {}


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def run(name, runs=RUNS):
    """(meta, cycles, series) of a finished run in the folder `runs`, or None."""
    p = os.path.join(runs, name)
    if not os.path.exists(p + "_run.json"):
        return None
    meta = json.load(open(p + "_run.json"))
    cyc = read_csv(p + "_cycles.csv")
    ser = read_csv(p + "_series.csv")
    return meta, cyc, ser


def t_test_p(diffs):
    """Two-sided p of a paired t test that the mean of `diffs` is zero (n - 1
    degrees of freedom): the t density integrated by Simpson's rule, without
    scipy."""
    n = len(diffs)
    if n < 2:
        return float("nan")
    sd = float(np.std(diffs, ddof=1))
    if sd == 0.0:
        return 0.0 if float(np.mean(diffs)) != 0.0 else 1.0
    t, nu = abs(float(np.mean(diffs))) / (sd / math.sqrt(n)), n - 1
    c = math.gamma((nu + 1) / 2) / (math.sqrt(nu * math.pi) * math.gamma(nu / 2))
    x = np.linspace(0.0, t, 2001)
    f = c * (1.0 + x * x / nu) ** (-(nu + 1) / 2)
    inner = (x[1] - x[0]) / 3.0 * (f[0] + f[-1] + 4.0 * f[1:-1:2].sum() + 2.0 * f[2:-1:2].sum())
    return max(0.0, 1.0 - 2.0 * inner)


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    if v == 0:
        return "0"
    a = abs(v)
    if 1e-3 <= a < 1e4:
        return f"{v:.{digits}g}"
    return f"{v:.{max(digits - 1, 1)}e}".replace("e-0", "e-").replace("e+0", "e")


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        out.append("| " + " | ".join(str(c) for c in r) + " |")
    return "\n".join(out)


def footer(ax_or_fig, text):
    fig = ax_or_fig if hasattr(ax_or_fig, "text") and not hasattr(ax_or_fig, "plot") else ax_or_fig.figure
    fig.text(0.01, 0.005, text, fontsize=7, color="0.35", ha="left", va="bottom")


# ------------------------------------------------------------ per-step cost
# CPU s per particle-step of each integrator, from the 1000-disk first-cycle
# runs (median over step sizes): the cost axis of the impact front.
def load_first_runs(runs):
    out = {}
    for p in sorted(glob.glob(os.path.join(runs, "first_*_run.json"))):
        name = os.path.basename(p)[: -len("_run.json")]
        r = run(name, runs)
        if r and r[1]:
            out[name] = r
    return out


step_cost = {}
first_runs = load_first_runs(RUNS)
for integ in ("gear5", "verlet"):
    c = [float(cy[0]["cpu_s"]) / (m["steps_per_cycle"] * m["disks"])
         for n, (m, cy, _) in first_runs.items() if m["integrator"] == integ and cy]
    if c:
        step_cost[integ] = float(np.median(c))
tables["step_cost"] = md_table(
    ["integrator", "CPU per particle-step (median, 1000 disks)"],
    [[k, f"{v * 1e9:.0f} ns"] for k, v in step_cost.items()])

# ------------------------------------------------------------------ impact
imp = read_csv(os.path.join(OUT, "impact.csv"))
fig, axes = plt.subplots(1, 3, figsize=(13, 4))
for ax, (key, label) in zip(axes, [("err_restitution", "|e − e_ref|"), ("err_duration", "contact duration, rel. error"),
                                   ("err_peak", "peak overlap, rel. error")]):
    for case, ls in (("scene", "-"), ("damped", "--"), ("fast", ":")):
        for integ, col in (("gear5", "C0"), ("verlet", "C3")):
            rows = [r for r in imp if r["case"] == case and r["integrator"] == integ]
            if not rows:
                continue
            x = [float(r["steps_per_ts"]) * step_cost.get(integ, 1.0) * 1000 for r in rows]
            y = [max(float(r[key]), 1e-9) for r in rows]
            ax.loglog(x, y, ls, color=col, marker="o", ms=3, label=f"{integ} {case}")
    ax.set_xlabel("CPU s per t_s for 1000 disks" if step_cost else "steps per t_s")
    ax.set_ylabel(label)
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend(fontsize=7)
fig.suptitle("Two-disk impact against RK4 (points: dt = 0.02 … 1.0 of each integrator's bound)")
fig.tight_layout(rect=(0, 0.03, 1, 1))
footer(fig, f"{CMD}  (build/bench/ratchet-accuracy impact; cost axis: steps per t_s x measured CPU per step)")
fig.savefig(os.path.join(OUT, "impact.png"), dpi=110)
plt.close(fig)
rows = []
for r in imp:
    if r["case"] != "scene" and float(r["dt_fraction"]) not in (0.5,):
        continue
    rows.append([r["case"], r["integrator"], r["dt_fraction"], fmt(float(r["dt_over_ts"])), fmt(float(r["restitution"]), 7),
                 fmt(float(r["err_restitution"])), fmt(float(r["err_duration"])), fmt(float(r["err_peak"]))])
tables["impact"] = md_table(["case", "integrator", "dt / bound", "dt / t_s", "e", "|Δe|", "Δτ/τ", "Δδ/δ"], rows)
ref_rows = {r["case"]: r for r in imp}
tables["impact_ref"] = md_table(
    ["case", "v0 (m/s)", "1/γ_n (t_s)", "e (RK4)", "duration (t_s)", "peak overlap / R"],
    [[c, r["v0"], r["inv_gamma_n"], fmt(float(r["ref_restitution"]), 8), fmt(float(r["ref_duration_ts"]), 6),
      fmt(float(r["ref_peak_overlap_R"]), 4)] for c, r in ref_rows.items()])

def packing_sections(runs, tag, cmd):
    """The first-cycle, ensemble and loading-rate sections from the runs in
    `runs`; their files and tables are named with the prefix `tag` ("" for
    the quick study, "full_" for the full one)."""
    first_runs = load_first_runs(runs)
    # ------------------------------------------------------------- first cycle
    ref = first_runs.get("first_gear5_ref")
    first_rows = []
    if ref:
        mref, cref, sref = ref
        g_ref = np.array([float(s["gamma"]) for s in sref])
        t_ref = np.array([float(s["t_ts"]) for s in sref])
        mr_ref = float(cref[0]["m_r"])
        gp_ref = float(cref[0]["gamma_p"])
        zeta_ref = float(cref[0]["zeta"])
        scale = np.max(np.abs(g_ref))
        for name, (m, cy, ser) in sorted(first_runs.items(), key=lambda kv: (kv[1][0]["integrator"], kv[1][0]["dt_fraction"])):
            if name == "first_gear5_ref" or not cy:
                continue
            g = np.array([float(s["gamma"]) for s in ser])
            n = min(len(g), len(g_ref))
            err_traj = float(np.max(np.abs(g[:n] - g_ref[:n])) / scale)
            cpu = float(cy[0]["cpu_s"])
            first_rows.append(dict(run=name, integrator=m["integrator"], dt_fraction=m["dt_fraction"],
                                   dt_ts=m["dt"] / m["t_s"], steps_per_cycle=m["steps_per_cycle"], cpu_s=cpu,
                                   cpu_per_ts=cpu / m["t0_ts"], err_gamma_traj=err_traj,
                                   err_gamma_p=abs(float(cy[0]["gamma_p"]) / gp_ref - 1),
                                   err_m_r=abs(float(cy[0]["m_r"]) / mr_ref - 1),
                                   err_zeta=abs(float(cy[0]["zeta"]) / zeta_ref - 1)))
        with open(os.path.join(OUT, tag + "first_cycle.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(first_rows[0].keys()))
            w.writeheader()
            w.writerows(first_rows)
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        for integ, col in (("gear5", "C0"), ("verlet", "C3")):
            rs = [r for r in first_rows if r["integrator"] == integ]
            x = [r["cpu_per_ts"] for r in rs]
            axes[0].loglog(x, [max(r["err_gamma_traj"], 1e-9) for r in rs], "-o", color=col, ms=4, label=f"{integ}: γ(t)")
            axes[0].loglog(x, [max(r["err_gamma_p"], 1e-9) for r in rs], "--s", color=col, ms=3, label=f"{integ}: γ_P")
            axes[1].loglog(x, [max(r["err_m_r"], 1e-9) for r in rs], "-o", color=col, ms=4, label=f"{integ}: M_R")
            for r in rs:
                axes[0].annotate(f"{r['dt_fraction']:.2g}", (r["cpu_per_ts"], max(r["err_gamma_traj"], 1e-9)), fontsize=6)
        axes[0].set_ylabel("max |γ − γ_ref| / max |γ_ref|  and  |γ_P/γ_P,ref − 1|")
        axes[1].set_ylabel("|M_R / M_R,ref − 1|")
        for ax in axes:
            ax.set_xlabel("CPU s per simulated t_s (1000 disks, 1 core)")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle(f"First loading cycle, 1000 disks, t0 = {mref['t0_ts']:g} t_s, against Gear-5 at "
                     f"{mref['dt_fraction']:.3g} of its bound (labels: dt / bound)")
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        footer(fig, f"{cmd}  (build/bench/ratchet-accuracy cycles --from <prepared 1000-disk checkpoint>)")
        fig.savefig(os.path.join(OUT, tag + "first_cycle.png"), dpi=110)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(7, 4))
        ax.plot(t_ref / mref["t0_ts"], g_ref, "k-", lw=2, label="Gear-5 reference")
        for name in ("first_gear5_0.9", "first_verlet_0.9", "first_verlet_0.5"):
            if name in first_runs:
                m, _, ser = first_runs[name]
                ax.plot([float(s["t_ts"]) / m["t0_ts"] for s in ser], [float(s["gamma"]) for s in ser], lw=1,
                        label=f"{m['integrator']} {m['dt_fraction']:.2f}")
        ax.set_xlabel("t / t0")
        ax.set_ylabel("γ = ε2 − ε1")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout(rect=(0, 0.04, 1, 1))
        footer(fig, f"{cmd}")
        fig.savefig(os.path.join(OUT, tag + "first_cycle_gamma.png"), dpi=110)
        plt.close(fig)
        # The floor: pairs of runs whose steps differ by 1 % (the same truncation
        # error to 1-5 %), so their difference is the trajectory's sensitivity.
        def diff(a, b):
            ma, ca, sa = a
            mb, cb, sb = b
            ga = np.array([float(x["gamma"]) for x in sa])
            gb = np.array([float(x["gamma"]) for x in sb])
            n = min(len(ga), len(gb))
            return (float(np.max(np.abs(ga[:n] - gb[:n])) / scale),
                    abs(float(ca[0]["gamma_p"]) / float(cb[0]["gamma_p"]) - 1),
                    abs(float(ca[0]["m_r"]) / float(cb[0]["m_r"]) - 1), abs(float(ca[0]["zeta"]) / float(cb[0]["zeta"]) - 1))
        floor_rows = []
        for a, b in (("perturb_gear5_0.505", "first_gear5_0.5"), ("perturb_verlet_0.505", "first_verlet_0.5"),
                     ("perturb_verlet_0.0505", "first_verlet_0.05")):
            ra, rb = run(a, runs), run(b, runs)
            if ra and rb and ra[1] and rb[1]:
                floor_rows.append([f"{ra[0]['integrator']} {ra[0]['dt_fraction']:.4g} against {rb[0]['dt_fraction']:.4g}"]
                                  + [fmt(v) for v in diff(ra, rb)])
        tables[tag + "first_floor"] = md_table(["pair (dt / bound)", "γ(t)", "γ_P", "M_R", "ζ"], floor_rows)
        tables[tag + "first_ref"] = (f"Reference: Gear-5, dt = {mref['dt_fraction']:.3g} of its bound "
                               f"({mref['steps_per_cycle']} steps per cycle, {float(cref[0]['cpu_s']):.1f} s CPU): "
                               f"γ_P = {gp_ref:.6e}, M_R = {mr_ref:.2f} P0, ζ = {zeta_ref:.4f}.")
        tables[tag + "first_cycle"] = md_table(
            ["integrator", "dt / bound", "dt / t_s", "CPU s per cycle", "CPU s per t_s", "γ(t) error", "γ_P error",
             "M_R error", "ζ error"],
            [[r["integrator"], f"{r['dt_fraction']:.3g}", f"{r['dt_ts']:.3g}", f"{r['cpu_s']:.2f}",
              f"{r['cpu_per_ts'] * 1e3:.2f}e-3", fmt(r["err_gamma_traj"]), fmt(r["err_gamma_p"]), fmt(r["err_m_r"]),
              fmt(r["err_zeta"])] for r in first_rows])

    # ----------------------------------------------------------------- ensembles
    ens = {}
    for p in sorted(glob.glob(os.path.join(runs, "ens_*_run.json"))):
        name = os.path.basename(p)[: -len("_run.json")]
        mt = re.match(r"ens_(\w+?)_(gear5|verlet)_([\d.]+)_s(\d+)$", name)
        r = run(name, runs)
        if not mt or not r:
            continue
        ens.setdefault((mt.group(1), mt.group(2), float(mt.group(3))), {})[int(mt.group(4))] = r
    if ens:
        ncyc = max(len(r[1]) for d in ens.values() for r in d.values())
        lo = 10 if ncyc >= 30 else max(2, ncyc // 2)  # quick: the second half
        window = (lo, ncyc)
        stats = {}
        se = lambda a: float(np.std(a, ddof=1) / math.sqrt(len(a))) if len(a) > 1 else float("nan")  # noqa: E731
        for key, seeds in sorted(ens.items()):
            rates, mrs, gps, cpus, used = [], [], [], [], []
            for seed, (m, cy, _) in sorted(seeds.items()):
                cyc = [c for c in cy if window[0] <= int(c["cycle"]) <= window[1]]
                if len(cyc) < 2:
                    continue
                n = np.array([int(c["cycle"]) for c in cyc])
                g = np.array([float(c["gamma_p"]) for c in cyc])
                rates.append(np.polyfit(n, g, 1)[0])
                # M_R from the mean resilient strain: per cycle Delta sigma / gamma_R
                # is wild when gamma_R comes near zero in a 200-disk sample.
                dsig = float(cyc[0]["m_r"]) * float(cyc[0]["gamma_r"])
                mrs.append(dsig / np.mean([float(c["gamma_r"]) for c in cyc]))
                gps.append(float(cy[-1]["gamma_p"]))
                cpus.append(np.mean([float(c["cpu_s"]) for c in cy]))
                used.append(seed)
            if not rates:
                continue
            k = len(rates)
            stats[key] = dict(law=key[0], integrator=key[1], dt_fraction=key[2], seeds=k,
                              rate_mean=float(np.mean(rates)), rate_se=se(rates), m_r_mean=float(np.mean(mrs)),
                              m_r_se=se(mrs), cpu_per_cycle=float(np.mean(cpus)), rates=rates, gps=gps,
                              by_seed={sd: (rt, mr) for sd, rt, mr in zip(used, rates, mrs)})
        with open(os.path.join(OUT, tag + "ensemble.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["law", "integrator", "dt_fraction", "seeds", "cycles_from", "cycles_to", "rate_mean", "rate_se",
                        "m_r_mean", "m_r_se", "cpu_s_per_cycle", "rates_per_seed", "gamma_p_end_per_seed"])
            for s in stats.values():
                w.writerow([s["law"], s["integrator"], s["dt_fraction"], s["seeds"], window[0], window[1], s["rate_mean"],
                            s["rate_se"], s["m_r_mean"], s["m_r_se"], s["cpu_per_cycle"],
                            " ".join(f"{v:.4e}" for v in s["rates"]), " ".join(f"{v:.4e}" for v in s["gps"])])
        # Single trajectories: |gamma_P(N) - gamma_P,ref(N)| for the same seed,
        # against the spread between seeds (the ensemble's own scatter).
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
        refs = {}
        for law, ls in (("classic", "-"), ("objective", "--")):
            # The reference: the Gear-5 step run on the most packings, the
            # smaller on a tie (0.25 of its bound in the quick study; 0.5 in
            # the full one, where 0.25 ran on fewer packings and is compared
            # with it on those).
            gear = sorted((k for k in ens if k[0] == law and k[1] == "gear5"), key=lambda k: (-len(ens[k]), k[2]))
            if not gear:
                continue
            refk = refs[law] = gear[0]
            for key, seeds in ens.items():
                if key[0] != law or key == refk:
                    continue
                for seed, (m, cy, _) in seeds.items():
                    if seed not in ens[refk]:
                        continue
                    cr = ens[refk][seed][1]
                    n = min(len(cy), len(cr))
                    d = [abs(float(cy[i]["gamma_p"]) - float(cr[i]["gamma_p"])) for i in range(n)]
                    axes[0].semilogy(range(1, n + 1), np.maximum(d, 1e-12), ls, lw=0.8,
                                     color="C0" if key[1] == "gear5" else "C3",
                                     label=f"{law} {key[1]} {key[2]}" if seed == min(seeds) else None)
            # seed-to-seed spread of gamma_P(N) under the reference
            cys = [ens[refk][s][1] for s in ens[refk]]
            n = min(len(c) for c in cys)
            spread = [np.std([float(c[i]["gamma_p"]) for c in cys]) for i in range(n)]
            axes[0].semilogy(range(1, n + 1), spread, ls, color="k", lw=2, label=f"{law}: spread between seeds")
        axes[0].set_xlabel("cycle N")
        axes[0].set_ylabel("|γ_P − γ_P,ref| (same seed; ref: "
                           + ", ".join(sorted({f"Gear-5 at {k[2]:g}" for k in refs.values()})) + ")", fontsize=8)
        axes[0].legend(fontsize=6)
        axes[0].grid(alpha=0.3)
        labels, x = [], 0
        for s in stats.values():
            col = "C0" if s["integrator"] == "gear5" else "C3"
            mk = "o" if s["law"] == "classic" else "s"
            fin = lambda v: v if math.isfinite(v) else 0.0  # noqa: E731
            axes[1].errorbar([x], [s["rate_mean"]], yerr=[fin(s["rate_se"])], fmt=mk, color=col, capsize=3)
            axes[1].plot([x] * len(s["rates"]), s["rates"], ".", color="0.6")
            axes[2].errorbar([x], [s["m_r_mean"]], yerr=[fin(s["m_r_se"])], fmt=mk, color=col, capsize=3)
            labels.append(f"{s['law'][:4]}\n{s['integrator']}\n{s['dt_fraction']}")
            x += 1
        for ax, yl in ((axes[1], f"dγ_P/dN, cycles {window[0]}–{window[1]} (mean ± s.e.; dots: seeds)"),
                       (axes[2], f"M_R = Δσ / mean γ_R, cycles {window[0]}–{window[1]}")):
            ax.set_xticks(range(len(labels)))
            ax.set_xticklabels(labels, fontsize=7)
            ax.set_ylabel(yl, fontsize=8)
            ax.grid(alpha=0.3)
        m0 = next(iter(next(iter(ens.values())).values()))[0]
        counts = sorted({len(v) for v in ens.values()})
        nseeds = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"
        fig.suptitle(f"Ensembles: {m0['disks']} disks, t0 = {m0['t0_ts']:g} t_s, {nseeds} seeds per configuration")
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        footer(fig, f"{cmd}  (ens_* runs: build/bench/ratchet-accuracy cycles --from <seed checkpoint>)")
        fig.savefig(os.path.join(OUT, tag + "ensemble.png"), dpi=110)
        plt.close(fig)
        # Paired: each configuration against its law's reference on the seeds
        # both ran. Both start from the same state, so the difference per seed
        # is the step's and integrator's effect plus the trajectories'
        # divergence, without the spread between samples.
        paired = []
        for key, st in stats.items():
            refk = refs.get(key[0])
            if refk is None or key == refk or refk not in stats:
                continue
            rs = stats[refk]["by_seed"]
            common = sorted(set(st["by_seed"]) & set(rs))
            if not common:
                continue
            dr = [st["by_seed"][sd][0] - rs[sd][0] for sd in common]
            dm = [100.0 * (st["by_seed"][sd][1] / rs[sd][1] - 1.0) for sd in common]
            paired.append([key[0], f"{key[1]} {key[2]:g}", f"Gear-5 {refk[2]:g}", len(common),
                           f"{fmt(float(np.mean(dr)))} ± {fmt(se(dr), 2)}", f"{t_test_p(dr):.2f}",
                           f"{fmt(stats[refk]['rate_se'], 2)}",
                           f"{np.mean(dm):+.2f} ± {se(dm):.2f} %", f"{t_test_p(dm):.2f}"])
        tables[tag + "ensemble_paired"] = md_table(
            ["law", "configuration", "against", "seeds (both ran)", "Δ dγ_P/dN, mean ± s.e. over seeds", "p",
             "s.e. of the reference's own mean", "Δ M_R, mean ± s.e.", "p"], paired) if paired else "(no pairs run)"
        # The two laws on the same packings (each seed's runs of both laws
        # start from the same checkpoint), per integrator and step.
        laws = []
        for key, st in stats.items():
            other = ("objective",) + key[1:]
            if key[0] != "classic" or other not in stats:
                continue
            cs, os_ = st["by_seed"], stats[other]["by_seed"]
            common = sorted(set(cs) & set(os_))
            if not common:
                continue
            dr = [os_[sd][0] - cs[sd][0] for sd in common]
            dm = [100.0 * (os_[sd][1] / cs[sd][1] - 1.0) for sd in common]
            laws.append([f"{key[1]} {key[2]:g}", len(common), f"{fmt(st['rate_mean'])} ± {fmt(st['rate_se'], 2)}",
                         f"{fmt(stats[other]['rate_mean'])} ± {fmt(stats[other]['rate_se'], 2)}",
                         f"{fmt(float(np.mean(dr)))} ± {fmt(se(dr), 2)}", f"{t_test_p(dr):.2f}",
                         f"{np.mean(dm):+.2f} ± {se(dm):.2f} %", f"{t_test_p(dm):.2f}"])
        tables[tag + "ensemble_laws"] = md_table(
            ["configuration", "seeds (both laws)", "classic dγ_P/dN", "objective dγ_P/dN",
             "objective − classic, paired", "p", "Δ M_R, paired", "p"], laws) if laws else "(no pairs run)"
        tables[tag + "ensemble"] = md_table(
            ["law", "integrator", "dt / bound", "seeds", f"dγ_P/dN (cycles {window[0]}–{window[1]})", "Δσ/⟨γ_R⟩ (P0)",
             "CPU s per cycle"],
            [[s["law"], s["integrator"], s["dt_fraction"], s["seeds"], f"{fmt(s['rate_mean'])} ± {fmt(s['rate_se'], 2)}",
              f"{s['m_r_mean']:.1f} ± {s['m_r_se']:.1f}", f"{s['cpu_per_cycle']:.2f}"] for s in stats.values()])

    # ---------------------------------------------------------- loading rate
    # Every run starts from the same prepared state, so cycle 1 differs only by
    # t0 (no accumulated divergence); the last cycle is shown as well.
    def rate_series(prefix):
        out = []
        for p in glob.glob(os.path.join(runs, prefix + "*_run.json")):
            r = run(os.path.basename(p)[: -len("_run.json")], runs)
            if r and r[1]:
                out.append(r)
        out.sort(key=lambda r: r[0]["t0_ts"])
        rows = []
        for m, cy, _ in out:
            c1, last = cy[0], cy[-1]
            rows.append(dict(t0_ts=m["t0_ts"], integrator=m["integrator"], dt_fraction=m["dt_fraction"], cycles=len(cy),
                             m_r_1=float(c1["m_r"]), zeta_1=float(c1["zeta"]), dgamma_1=float(c1["rate"]),
                             m_r_last=float(last["m_r"]), zeta_last=float(last["zeta"]), dgamma_last=float(last["rate"]),
                             cpu_per_cycle=float(np.mean([float(c["cpu_s"]) for c in cy]))))
        return rows


    rate_sets = [(lab, rate_series(pre)) for pre, lab in (("rate_t0_", "Gear-5 0.5"), ("ratev_t0_", "Verlet 0.5"))]
    rate_sets = [(lab, rows) for lab, rows in rate_sets if rows]


    def front(rows, key, tol=0.05):
        """Smallest t0 from which every value is within tol of the largest t0's."""
        ref = rows[-1][key]
        t = rows[-1]["t0_ts"]
        for r in reversed(rows):
            if abs(r[key] / ref - 1) > tol:
                break
            t = r["t0_ts"]
        return t


    if rate_sets:
        with open(os.path.join(OUT, tag + "loading_rate.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rate_sets[0][1][0].keys()))
            w.writeheader()
            for _, rows in rate_sets:
                w.writerows(rows)
        fig, axes = plt.subplots(1, 3, figsize=(13, 4))
        for (lab, rows), col in zip(rate_sets, ("C0", "C3")):
            for ax, key, yl in ((axes[0], "m_r", "M_R / P0"), (axes[1], "zeta", "ζ"), (axes[2], "dgamma", "Δγ_P per cycle")):
                ax.semilogx([r["t0_ts"] for r in rows], [r[key + "_1"] for r in rows], "-o", color=col, label=f"{lab}, cycle 1")
                ax.semilogx([r["t0_ts"] for r in rows], [r[key + "_last"] for r in rows], ":", marker=".", color=col,
                            label=f"{lab}, cycle {rows[0]['cycles']}")
                ax.set_xlabel("t0 (t_s)")
                ax.set_ylabel(yl)
                ax.grid(True, which="both", alpha=0.3)
        axes[0].legend(fontsize=7)
        fig.suptitle("Loading rate: 400 disks (assets/packings/n400.xyr), Δσ = 0.2, every run from the same prepared state")
        fig.tight_layout(rect=(0, 0.03, 1, 1))
        footer(fig, f"{cmd}  (rate_t0_*, ratev_t0_* runs: build/bench/ratchet-accuracy cycles --from <prepared n400 "
                    "checkpoint> --set loading.t0=...)")
        fig.savefig(os.path.join(OUT, tag + "loading_rate.png"), dpi=110)
        plt.close(fig)
        trows = []
        for lab, rows in rate_sets:
            top = rows[-1]
            for r in rows:
                trows.append([lab, f"{r['t0_ts']:g}", f"{r['m_r_1']:.1f}", fmt(r["m_r_1"] / top["m_r_1"] - 1, 2),
                              f"{r['zeta_1']:.3f}", fmt(r["zeta_1"] / top["zeta_1"] - 1, 2), fmt(r["dgamma_1"]),
                              fmt(r["dgamma_1"] / top["dgamma_1"] - 1, 2), f"{r['m_r_last']:.1f}", f"{r['zeta_last']:.3f}",
                              fmt(r["dgamma_last"]), f"{r['cpu_per_cycle']:.2f}"])
        tables[tag + "loading_rate"] = md_table(
            ["integrator", "t0 (t_s)", "M_R (cycle 1)", "rel. to largest t0", "ζ (1)", "rel.", "Δγ_P (1)", "rel.",
             "M_R (last)", "ζ (last)", "Δγ_P (last)", "CPU s per cycle"], trows)
        tables[tag + "rate_front"] = md_table(
            ["integrator", "largest t0", "M_R within 5 % from", "ζ within 5 % from", "Δγ_P within 5 % from"],
            [[lab, f"{rows[-1]['t0_ts']:g}", f"{front(rows, 'm_r_1'):g}", f"{front(rows, 'zeta_1'):g}",
              f"{front(rows, 'dgamma_1'):g}"] for lab, rows in rate_sets])



packing_sections(RUNS, "", CMD)
if FULL_RUNS and os.path.isdir(FULL_RUNS):
    packing_sections(FULL_RUNS, "full_", "scripts/accuracy.sh --full")


# -------------------------------------------------------------------- lens
le = read_csv(os.path.join(OUT, "lens_error.csv"))
u = [float(r["u"]) for r in le]
fig, ax = plt.subplots(figsize=(7, 4.2))
for key, lab in (("rel_err_series10", "10-term series"), ("rel_err_series12", "12-term series"),
                 ("rel_err_angle", "angle formula (x − sin x)/2"),
                 ("rel_err_contact_law", "segment() in contact_law.h (10 terms below u = 0.15)")):
    ax.loglog(u, [max(float(r[key]), 1e-19) for r in le], label=lab)
ax.axvline(0.15, color="0.5", ls=":")
ax.axvline(0.25, color="0.5", ls="--")
ax.set_xlabel("u = h / R (half chord over radius)")
ax.set_ylabel("relative error of the segment area")
ax.legend(fontsize=8)
ax.grid(True, which="both", alpha=0.3)
fig.tight_layout(rect=(0, 0.04, 1, 1))
footer(fig, f"{CMD}  (build/bench/ratchet-accuracy lens; reference: 200-term series in long double)")
fig.savefig(os.path.join(OUT, "lens.png"), dpi=110)
plt.close(fig)
cost = read_csv(os.path.join(OUT, "lens_cost.csv"))
tables["lens_cost"] = md_table(["u band", "10-term series", "12-term series", "angle formula", "segment() as built"],
                               [[c["band"], c["ns_series10"], c["ns_series12"], c["ns_angle"], c["ns_contact_law"]]
                                for c in cost])
dist = read_csv(os.path.join(OUT, "lens_u.csv"))


def shown_path(p):
    """A shipped packing by its path in the repository, wherever the study ran."""
    k = p.find("/assets/")
    return p[k + 1:] if k >= 0 else os.path.relpath(p, args.root)


tables["lens_u"] = md_table(["packing", "contacts", "median u", "99th pct u", "max u", "share u < 0.15",
                             "share u < 0.25"],
                            [[shown_path(d["packing"]), d["contacts"], d["u_median"], d["u_p99"],
                              d["u_max"], d["frac_below_0.15"], d["frac_below_0.25"]] for d in dist])


def max_err(key, lo, hi):
    v = [float(r[key]) for r in le if lo <= float(r["u"]) <= hi]
    return max(v) if v else float("nan")


tables["lens_err"] = md_table(
    ["formula", "u ≤ 0.15", "0.15 < u < 0.25", "0.25 ≤ u ≤ 0.6"],
    [[lab, fmt(max_err(key, 0, 0.15)), fmt(max_err(key, 0.15, 0.2499)), fmt(max_err(key, 0.25, 0.6))]
     for key, lab in (("rel_err_series10", "10-term series"), ("rel_err_series12", "12-term series"),
                      ("rel_err_angle", "angle formula"), ("rel_err_contact_law", "segment() as built"))])

# ----------------------------------------------------------------- report
tmpl_path = os.path.join(OUT, "report.md.in")
text = open(tmpl_path).read()


def fill(m):
    return tables.get(m.group(1), f"*(no data for `{m.group(1)}`: run `{CMD}`)*")


text = re.sub(r"\{\{(\w+)\}\}", fill, text)
with open(os.path.join(args.root, "docs", "accuracy.md"), "w") as f:
    f.write(text)
print("wrote docs/accuracy.md and docs/accuracy/*.png, *.csv")
