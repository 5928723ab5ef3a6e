#!/usr/bin/python3
"""The reproduction scripts against run directories built here with known
contents: scripts/vortex_lifetimes.py (averages over cycles FROM..TO, cells
ended or alive at TO) scripts/window_halves.py (the MSER cut of a step,
the quarters' fitted rates of a straight gamma_P) and scripts/branch_windows.py
(a branch's rate against its source's over the same window) and
scripts/stiffness_table.py (the tangent-stiffness ratio of a run's overlap)
and scripts/ensemble_stats.py (groups, per-packing and medians' exponents)
and scripts/run_table.py (per run: the sample, the rate and the means over a window);
their bad input exits 2, as `ratchet`'s does.

    tests/tools/analysis_scripts.py REPO_ROOT WORK_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys

ROOT, WORK = sys.argv[1], sys.argv[2]
failures = []


def check(what, ok):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def write_csv(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(str(x) for x in r) + "\n")


def script(name, *args):
    return subprocess.run([sys.executable, os.path.join(ROOT, "scripts", name), *args],
                          capture_output=True, text=True)


# A vortex run of 10 cycles: C(lag 1) at cycle N is N/100, C(lag 2) is N/200;
# cells (id, born, last): 1 lives 1..3, 2 lives 2..6, 3 lives 4..9.
run = os.path.join(WORK, "vortex_run")
write_csv(os.path.join(run, "cycles.csv"), ["cycle", "gamma_p"], [(n, 0) for n in range(1, 11)])
write_csv(os.path.join(run, "persistence.csv"),
          ["cycle", "lag", "disks", "c_nonaffine", "c_nonaffine_all", "vorticity_disks", "c_vorticity"],
          [(n, k, 100, n / (100 * k), 0, 100, n / (100 * k) / 2) for n in range(2, 11) for k in (1, 2) if n > k])
lives = [(1, 1, 1, 3), (2, -1, 2, 6), (3, 1, 4, 9)]
write_csv(os.path.join(run, "vortex_lives.csv"), ["id", "sense", "born", "last", "lifetime", "mean_radius"],
          [(i, s, b, l, l - b + 1, 0.03) for i, s, b, l in lives])
head = ["id", "sense", "cx", "cy", "nodes", "area", "radius", "circulation", "rotation", "peak", "born", "age",
        "radius_sum"]
for n in range(1, 11):
    alive = [(i, s, b) for i, s, b, l in lives if b <= n <= l]
    write_csv(os.path.join(run, "fields", f"cells_{n:06d}.csv"), head,
              [(i, s, 0.5, 0.5, 6, 0.002, 0.03, 1e-6, 1e-4, 3e-4, b, n - b + 1) for i, s, b in alive])

out = os.path.join(WORK, "vortex_to6")
r = script("vortex_lifetimes.py", "--from", "3", "--to", "6", "--out", out, run)
check("vortex_lifetimes --to 6 runs", r.returncode == 0)
curve = {int(x["lag"]): x for x in csv.DictReader(open(os.path.join(out, "persistence_curve.csv")))}
check("C_u(1) is the mean over cycles 3..6", abs(float(curve[1]["c_u"]) - 0.045) < 1e-9)
check("C_omega(2) is the mean over cycles 3..6", abs(float(curve[2]["c_omega"]) - 0.045 / 4) < 1e-9)
lt = {int(x["lifetime"]): (int(x["ended"]), int(x["alive_at_end"]))
      for x in csv.DictReader(open(os.path.join(out, "lifetimes.csv")))}
# At cycle 6: cell 1 had ended (3 cycles); cell 2 (age 5) and cell 3 (age 3) alive.
check("at cycle 6: one ended, two alive with their ages", lt == {3: (1, 1), 5: (0, 1)})

out = os.path.join(WORK, "vortex_all")
r = script("vortex_lifetimes.py", "--from", "3", "--out", out, run)
lt = {int(x["lifetime"]): (int(x["ended"]), int(x["alive_at_end"]))
      for x in csv.DictReader(open(os.path.join(out, "lifetimes.csv")))}
check("at the last cycle (10): all three ended", r.returncode == 0 and lt == {3: (1, 0), 5: (1, 0), 6: (1, 0)})
curve = {int(x["lag"]): x for x in csv.DictReader(open(os.path.join(out, "persistence_curve.csv")))}
check("C_u(1) is the mean over cycles 3..10", abs(float(curve[1]["c_u"]) - 0.065) < 1e-9)

r = script("vortex_lifetimes.py", "--to", "11", "--out", os.path.join(WORK, "vortex_bad"), run)
check("--to beyond the run is refused, naming the fix",
      r.returncode == 2 and "fewer than --to 11" in r.stderr and "ratchet resume" in r.stderr)

# A sweep of one finished run of 40 cycles: M_R steps down after cycle 10
# (the MSER cut is 10), gamma_P grows by 2e-5 per cycle (both quarters' rate).
sweep = os.path.join(WORK, "sweep")
d = os.path.join(sweep, "runs", "0000")
os.makedirs(d, exist_ok=True)
with open(os.path.join(d, "scene.json"), "w") as f:
    json.dump({"loading": {"cycles": 40, "delta_sigma": 0.2, "p0": 0.003}, "contact": {"mu": 0.4},
               "particles": {"seed": 3}}, f)
write_csv(os.path.join(d, "cycles.csv"), ["cycle", "gamma_p", "rate", "m_r", "friction", "viscous"],
          [(n, 2e-5 * n, 2e-5, 120.0 if n <= 10 else 100.0, 0.01, 0.002) for n in range(1, 41)])
r = script("window_halves.py", sweep)
rows = list(csv.DictReader(r.stdout.splitlines()))
check("window_halves reads the one finished run", r.returncode == 0 and len(rows) == 1)
if rows:
    x = rows[0]
    check("the MSER cut of M_R is the step", int(x["cut_m_r"]) == 10)
    check("M_R over both quarters is the level after the step",
          float(x["m_r_q3"]) == 100.0 and float(x["m_r_q4"]) == 100.0)
    check("both quarters' rates are the slope",
          abs(float(x["rate_q3"]) - 2e-5) < 1e-9 and abs(float(x["rate_q4"]) - 2e-5) < 1e-9)
    check("the conditions from scene.json",
          x["seed"] == "3" and x["delta_sigma"] == "0.2" and x["p0"] == "0.003" and x["mu"] == "0.4"
          and x["kt_over_kn"] == "")

# A run of 20 cycles at 3e-5 per cycle and its branch from cycle 10 under the
# objective law at 1e-5 per cycle from there.
src, br = os.path.join(WORK, "src_run"), os.path.join(WORK, "branch_run")
cols = ["cycle", "gamma_p", "m_r", "zeta", "sliding_mean", "overlap_mean", "friction"]
write_csv(os.path.join(src, "cycles.csv"), cols, [(n, 3e-5 * n, 300, 0.3, 0.08, 0.004, 1e-3) for n in range(1, 21)])
write_csv(os.path.join(br, "cycles.csv"), cols,
          [(n, 3e-5 * min(n, 10) + 1e-5 * max(n - 10, 0), 310, 0.3, 0.06, 0.004, 1e-3) for n in range(1, 21)])
with open(os.path.join(src, "scene.json"), "w") as f:
    json.dump({"contact": {"tangential": "classic"}}, f)
with open(os.path.join(br, "scene.json"), "w") as f:
    json.dump({"contact": {"tangential": "objective"}}, f)
with open(os.path.join(br, "branch.json"), "w") as f:
    json.dump({"from": os.path.abspath(src), "cycle": 10, "set": ["contact.tangential=objective"]}, f)
# The source given relative to the working directory: branch.json holds it absolute.
r = script("branch_windows.py", "--window", "11", "20", os.path.relpath(src), br)
table, _, ratios = r.stdout.partition("\n\n")
rows = list(csv.DictReader(table.splitlines()))
check("branch_windows reads both runs", r.returncode == 0 and len(rows) == 2)
if len(rows) == 2:
    check("each run's law and rate", rows[0]["tangential"] == "classic" and rows[1]["tangential"] == "objective"
          and abs(float(rows[0]["rate"]) - 3e-5) < 1e-9 and abs(float(rows[1]["rate"]) - 1e-5) < 1e-9)
    check("the branch's means over the window", float(rows[1]["sliding_mean"]) == 0.06 and float(rows[1]["m_r"]) == 310)
    check("the branch's source named as given, not by branch.json's absolute path",
          rows[1]["branched_from"] == os.path.relpath(src) and rows[0]["branched_from"] == "")
ratio = list(csv.DictReader(ratios.strip().splitlines()))
check("the branch's rate over its source's", len(ratio) == 1 and abs(float(ratio[0]["ratio"]) - 1 / 3) < 1e-3)
r = script("branch_windows.py", "--window", "11", "20", "--plot", os.path.join(WORK, "plot"), src, br)
check("--plot draws the pair", r.returncode == 0 and all(
    os.path.getsize(os.path.join(WORK, "plot", f"branches.{e}")) > 2000 for e in ("png", "svg")))
r = script("branch_windows.py", "--window", "11", "20", "--plot", os.path.join(WORK, "plot2"), src)
check("--plot without a pair is refused, naming why", r.returncode == 2 and "branch.json" in r.stderr)
r = script("branch_windows.py", "--window", "11", "30", src)
check("a window beyond the run is refused, naming the fix", r.returncode == 2 and "ratchet resume" in r.stderr)

# A collected stiffness sweep: one finished run at mean overlap 0.04 R (tangent
# stiffness k_n sqrt(0.04 - 0.0004) = 0.19900 k_n), one not finished.
sw = os.path.join(WORK, "stiff")
write_csv(os.path.join(sw, "table.csv"),
          ["run", "dir", "particles.seed", "loading.p0", "contact.kt_over_kn", "loading.delta_sigma", "status",
           "regime", "m_r", "zeta", "sliding_mean"],
          [(0, "runs/0000", 1, 6e-4, 0.066, 0.05, "finished", "shakedown", 104.5, 0.32, 0.01),
           (1, "runs/0001", 1, 6e-4, 0.066, 0.1, "running", "", "", "", "")])
write_csv(os.path.join(sw, "runs", "0000", "cycles.csv"), ["cycle", "overlap_mean"], [(1, 0.05), (2, 0.04)])
r = script("stiffness_table.py", sw)
rows = list(csv.DictReader(r.stdout.splitlines()))
check("stiffness_table lists the finished run only", r.returncode == 0 and len(rows) == 1)
if rows:
    check("r from the last cycle's overlap", abs(float(rows[0]["r"]) - 0.066 / 0.19900) < 2e-3
          and rows[0]["m_r"] == "104.5" and rows[0]["zeta"] == "0.32")
r = script("stiffness_table.py", os.path.join(WORK, "no_sweep"))
check("a directory without table.csv is refused, naming the fix", r.returncode == 2 and "--collect" in r.stderr)
r = script("stiffness_table.py", "--window", sw)
check("an option is refused as an option, not read as a directory",
      r.returncode == 2 and "unknown option --window" in r.stderr and "table.csv" not in r.stderr)

# A mu row of 3 packings x mu = 0.05, 0.1, 0.2, 20 cycles each: the rate is
# 1e-5 (mu/0.1)^-1.5 and M_R 100 (mu/0.1)^0.5 in every packing, except that
# packing 3 has a burst at mu = 0.2 (its rate 1000x). Per packing the rate's
# exponent is -1.5 in two and (log 1000 / log 4 - 1.5) higher in the third;
# the per-value medians do not see the burst. A fourth run has 8 cycles.
ens = os.path.join(WORK, "ens")
n_run = 0
for seed in (1, 2, 3):
    for mu in (0.05, 0.1, 0.2):
        rate = 1e-5 * (mu / 0.1) ** -1.5 * (1000 if (seed, mu) == (3, 0.2) else 1)
        name = f"{n_run:04d}"
        write_csv(os.path.join(ens, "runs", name, "cycles.csv"), ["cycle", "gamma_p", "m_r", "zeta"],
                  [(n, rate * n, 100 * (mu / 0.1) ** 0.5, 0.3) for n in range(1, 21)])
        with open(os.path.join(ens, "runs", name + ".json"), "w") as f:
            json.dump({"contact": {"mu": mu, "tangential": "classic"}, "particles": {"seed": seed},
                       "integration": {"integrator": "gear5", "dt_fraction": 0.5},
                       "loading": {"t0": 40000, "p0": 0.001}}, f)
        n_run += 1
write_csv(os.path.join(ens, "runs", "0009", "cycles.csv"), ["cycle", "gamma_p", "m_r", "zeta"],
          [(n, 1e-5 * n, 100, 0.3) for n in range(1, 9)])
with open(os.path.join(ens, "runs", "0009.json"), "w") as f:
    json.dump({"contact": {"mu": 0.1, "tangential": "classic"}, "particles": {"seed": 4},
               "integration": {"integrator": "gear5", "dt_fraction": 0.5}, "loading": {"t0": 40000, "p0": 0.001}}, f)
out = os.path.join(WORK, "ens_out")
r = script("ensemble_stats.py", "--window", "11", "20", "--exponent", "contact.mu", "--exponent",
           "contact.mu:0.05:0.1", "--out", out, "mu=" + ens)
check("ensemble_stats runs", r.returncode == 0)
groups = {x["group"]: x for x in csv.DictReader(open(os.path.join(out, "ensemble_groups.csv")))}
check("one group per mu, three runs each; the short run skipped",
      sorted(groups) == ["mu, mu=0.05", "mu, mu=0.1", "mu, mu=0.2"] and all(x["runs"] == "3" for x in groups.values())
      and "mu:0009 (8 cycles)" in r.stdout)
check("a group's rate is the mean of its runs' slopes",
      abs(float(groups["mu, mu=0.1"]["rate_mean"]) - 1e-5) < 1e-12 and float(groups["mu, mu=0.1"]["rate_se"]) < 1e-15)
exps = {}
for line in r.stdout.splitlines():
    c = [x.strip() for x in line.strip("|").split("|")]
    if len(c) == 7 and c[0].startswith("contact.mu"):
        exps[(c[0], c[2])] = c
burst = math.log(1000) / math.log(4) / 3  # packing 3's excess, over 3 packings
check("the rate's exponent per packing, burst included",
      exps[("contact.mu", "rate")][3].startswith(f"{-1.5 + burst:.2f} ± ")
      and exps[("contact.mu", "rate")][5].split() == ["-1.50", "-1.50", f"{-1.5 + 3 * burst:.2f}"])
check("the medians' exponent is the burst-free -1.5, with a bootstrap error the burst makes nonzero",
      exps[("contact.mu", "rate")][4].startswith("-1.50 ± ") and exps[("contact.mu", "rate")][4] != "-1.50 ± 0.00")
check("M_R's exponents are 0.5 exactly", exps[("contact.mu", "m_r")][3:5] == ["0.50 ± 0.00", "0.50 ± 0.00"])
check("KEY:LO:HI fits over that range alone (the burst is outside it)",
      exps[("contact.mu:0.05:0.1", "rate")][3] == "-1.50 ± 0.00" and exps[("contact.mu:0.05:0.1", "rate")][6] == "0.05 0.1")
r = script("ensemble_stats.py", "--exponent", "contact.mu:0.2:0.1", "mu=" + ens)
check("a range with LO >= HI is bad input (exit 2), naming the form",
      r.returncode == 2 and "KEY:LO:HI" in r.stderr)
r = script("ensemble_stats.py", "mu=" + os.path.join(WORK, "no_sweep"))
check("a directory without runs/ is bad input (exit 2), naming the fix",
      r.returncode == 2 and "ratchet sweep" in r.stderr)
r = script("window_halves.py")
check("window_halves without its argument prints its usage, exit 2", r.returncode == 2 and "scripts/window_halves.py out/" in r.stderr)

# scripts/run_table.py: a sweep of three runs. 0000 has 10 cycles, gamma_P
# = 0.001 N, M_R = 100 + N, the fabric measured from cycle 8 on (a_c_peak
# = N / 100); 0001 has 5 cycles (short of the window: left out); 0002 was
# written before the fabric columns.
tab = os.path.join(WORK, "table_sweep")
fab = ["a_c_peak", "a_c_end", "a_n_peak", "a_n_end"]
for name, cycles, fabric in (("0000", 10, True), ("0001", 5, True), ("0002", 10, False)):
    d = os.path.join(tab, "runs", name)
    head = ["cycle", "gamma_p", "m_r", "zeta", "sliding_mean"] + (fab if fabric else [])
    write_csv(os.path.join(d, "cycles.csv"), head,
              [[n, 0.001 * n, 100 + n, 0.3, 0.05] + ([n / 100 if n >= 8 else "nan", 0.01, 0.2, "nan"] if fabric else [])
               for n in range(1, cycles + 1)])
    json.dump({"loading": {"delta_sigma": 0.2}, "particles": {"seed": int(name) + 1}}, open(os.path.join(d, "scene.json"), "w"))
    json.dump({"preparation": {"phi": 0.83, "z": 3.9, "z_nr": 4.0}, "regime": {"name": "ratcheting"}},
              open(os.path.join(d, "summary.json"), "w"))
r = script("run_table.py", "--window", "6", "10", tab)
rows = list(csv.DictReader(r.stdout.splitlines()))
check("run_table: the runs with the whole window, in order", r.returncode == 0 and [x["run"] for x in rows] == ["0000", "0002"])
check("run_table: the slope of gamma_P, the means over cycles 6-10, the sample and the conditions",
      abs(float(rows[0]["rate"]) - 0.001) < 1e-12 and float(rows[0]["m_r"]) == 108 and rows[0]["seed"] == "1"
      and rows[0]["delta_sigma"] == "0.2" and rows[0]["z_nr"] == "4" and rows[0]["regime"] == "ratcheting")
check("run_table: the fabric over the window's cycles that have it, nan where none has",
      abs(float(rows[0]["a_c_peak"]) - 0.09) < 1e-12 and float(rows[0]["a_n_peak"]) == 0.2
      and rows[0]["a_n_end"] == "nan" and all(rows[1][k] == "nan" for k in fab))
r = script("run_table.py", "--window", "6", "6", tab)
check("run_table: a window of one cycle is bad input (exit 2)", r.returncode == 2 and "A < B" in r.stderr)
r = script("run_table.py", os.path.join(WORK, "no_sweep"))
check("run_table: a directory without runs/ is bad input (exit 2), naming the fix",
      r.returncode == 2 and "ratchet sweep" in r.stderr)

sys.exit(1 if failures else 0)
