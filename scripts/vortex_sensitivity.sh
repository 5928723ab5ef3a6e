#!/usr/bin/env bash
# How the vortex-cell counts and lifetimes of a sweep's runs depend on the
# detection and tracking parameters (docs/reproduction.md, "Vortex cells"):
# `ratchet vortex` on every finished run with fields, for each coarse-graining
# width (mean disk spacings; 0 = the run's default, one grid spacing),
# Okubo-Weiss threshold and tracking jump; one row per setting, pooled over
# the runs: cells per cycle, cells tracked, mean and longest lifetime (cycles).
# usage: scripts/vortex_sensitivity.sh SWEEP_DIR [RATCHET]
#   env: KERNELS ("0 2 3 5"), THRESHOLDS ("0.2 0.5"), JUMPS ("1 2 4")
set -euo pipefail
dir=${1:?usage: scripts/vortex_sensitivity.sh SWEEP_DIR [RATCHET]}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${2:-$ROOT/build/headless/ratchet}
KERNELS=${KERNELS:-"0 2 3 5"}; THRESHOLDS=${THRESHOLDS:-"0.2 0.5"}; JUMPS=${JUMPS:-"1 2 4"}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
echo "kernel,threshold,max_jump,runs,cycles,cells_per_cycle,cells_tracked,mean_lifetime,max_lifetime"
for k in $KERNELS; do for t in $THRESHOLDS; do for j in $JUMPS; do
  n=0; : > "$tmp/rows"
  for run in "$dir"/runs/[0-9][0-9][0-9][0-9]; do
    [ -f "$run/vortex.csv" ] && [ -f "$run/summary.json" ] || continue
    o="$tmp/$(basename "$run")_${k}_${t}_${j}"
    "$RATCHET" vortex "$run" --kernel "$k" --threshold "$t" --max-jump "$j" --out "$o" --quiet
    # per run: cycles, sum of cells, lifetimes (ended and open) from its summary and files
    /usr/bin/python3 - "$o" >> "$tmp/rows" <<'PY'
import csv, json, sys
o = sys.argv[1]
s = json.load(open(o + "/summary.json"))
cyc = list(csv.DictReader(open(o + "/vortex.csv")))
print(len(cyc), sum(int(r["cells"]) for r in cyc), s["cells_tracked"], s["mean_lifetime"] * s["cells_tracked"], s["max_lifetime"])
PY
    n=$((n + 1)); rm -rf "$o"
  done
  awk -v k="$k" -v t="$t" -v j="$j" -v n="$n" '{c+=$1; cells+=$2; tr+=$3; life+=$4; if ($5>mx) mx=$5}
    END {printf "%s,%s,%s,%d,%d,%.2f,%d,%.2f,%d\n", k, t, j, n, c, cells/c, tr, (tr ? life/tr : 0), mx}' "$tmp/rows"
done; done; done
