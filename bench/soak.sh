#!/usr/bin/env bash
# 1000 cycles of the shipped 400-disk packing (scene n400) (t0 = 100 t_s,
# 1.9 10^6 steps of cyclic loading) with every invariant checked after every cycle
# (bench/soak.cpp); per-cycle RSS, contact-history size, ledger and box in
# SOAK_CSV. Numbers in docs/reliability.md come from this command.
#   bench/soak.sh [cycles] [t0]     (build/ must hold a Release build)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CYCLES=${1:-1000} T0=${2:-100}
CSV=${SOAK_CSV:-$ROOT/build/soak_${CYCLES}.csv}
/usr/bin/time -v "$ROOT/build/bench/ratchet-soak" --cycles "$CYCLES" --t0 "$T0" --csv "$CSV" 2> >(grep -v "^cycle " | \
  grep -E "FAIL|Maximum resident|Elapsed|Command" >&2)
echo "per-cycle log: $CSV"
