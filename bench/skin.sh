#!/usr/bin/env bash
# The Verlet list's skin against whole runs: user CPU seconds of `ratchet run`
# on shipped scenes (a small skin means fewer candidate pairs per step, more
# rebuilds) and of `ratchet prepare` (compression from a loose gas, where the
# disks move far and rebuilds dominate), one thread, skins interleaved round
# by round so every skin sees the same machine load; prints each run and the
# median per skin.
# usage: bench/skin.sh [ROUNDS=3] [SKINS="0.2 0.1 0.05 0.02"]
#   env: RATCHET (default ./build/headless/ratchet), CYCLES (loading cycles per run, default 2),
#        SCENES (default "n400 collapse"), PREP_COUNT (disks prepared, default 300)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
ROUNDS=${1:-3}; SKINS=${2:-"0.2 0.1 0.05 0.02"}
CYCLES=${CYCLES:-2}; SCENES=${SCENES:-"n400 collapse"}; PREP_COUNT=${PREP_COUNT:-300}
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
user_s() { { /usr/bin/time -f '%U' "$@" > /dev/null 2> "$TMP/err"; } 2>&1; tail -1 "$TMP/err"; }
declare -A t
for r in $(seq "$ROUNDS"); do
  for s in $SKINS; do
    for sc in $SCENES; do
      u=$(user_s "$RATCHET" run "$sc" --out "$TMP/run" --force --threads 1 --set loading.cycles="$CYCLES" \
            --set integration.skin="$s")
      echo "round $r skin $s run $sc ($CYCLES cycles): $u s"
      t["$sc $s"]+="$u "
    done
    u=$(user_s "$RATCHET" prepare "$ROOT/bench/accuracy_n1000.json" --set particles.count="$PREP_COUNT" \
          --set integration.skin="$s" --out "$TMP/prep.xyr")
    echo "round $r skin $s prepare ($PREP_COUNT disks): $u s"
    t["prepare $s"]+="$u "
  done
done
med() { printf '%s\n' $1 | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}'; }
for w in $SCENES prepare; do
  base=""
  for s in $SKINS; do
    m=$(med "${t["$w $s"]}")
    [ -z "$base" ] && base=$m
    echo "MEDIAN $w skin $s: $m s user (speed against skin $(echo $SKINS | cut -d' ' -f1): $(awk -v a="$base" -v b="$m" 'BEGIN{printf "%.3f", a/b}'))"
  done
done
