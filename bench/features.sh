#!/usr/bin/env bash
# Runs bench/features_bench.cpp (each optional measurement on, one at a
# time, against a baseline with all off) with repetitions in random
# interleaved order, and prints each case's median CPU time per cycle and its
# ratio to the baseline's. CPU time, not wall: the machine may be shared.
# usage: bench/features.sh [BUILD_DIR=build] [REPETITIONS=7]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD=${1:-$ROOT/build}; REPS=${2:-7}
out=$(mktemp)
"$BUILD/bench/ratchet-features-bench" --benchmark_repetitions="$REPS" --benchmark_enable_random_interleaving=true \
  --benchmark_format=json --benchmark_out="$out" --benchmark_out_format=json > /dev/null
python3 - "$out" <<'PY'
import json, statistics, sys
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"] if b.get("run_type") == "iteration"]
by = {}
for b in runs:
    by.setdefault(b["run_name"].split("/")[0], []).append(b)
base = statistics.median(b["cpu_time"] for b in by["BM_Baseline"])
print(f"{'case':32s} {'median CPU ms/cycle':>20s} {'ns/particle-step':>17s} {'ratio':>7s} {'min-max ratio':>15s}")
for name, bs in by.items():
    t = [b["cpu_time"] for b in bs]
    ns = 1e9 * statistics.median(b["ns_per_particle_step"] for b in bs)  # the counter is in s
    print(f"{name:32s} {statistics.median(t):20.1f} {ns:17.1f} {statistics.median(t) / base:7.3f} "
          f"{min(t) / base:7.3f}-{max(t) / base:.3f}")
PY
rm -f "$out"
