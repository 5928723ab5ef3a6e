#!/usr/bin/env bash
# Are both cores free? Times one one-thread `ratchet bench` alone on core 0,
# then two at once pinned to cores 0 and 1. On free cores the pair each run
# as fast as the one alone; when a virtual machine's host gives its second core (or its
# memory) to someone else, one or both slow down, and a two-thread figure
# measured then says more about the host than about the engine. Run it
# beside bench/threads.sh and quote it with the figure (docs/performance.md).
# build/bench/ratchet-core-share tells which shared resource it is (the
# cores' FMA units, L2, L3, memory, or the cache-line round trip between them).
# usage: bench/core_probe.sh [PACKING.xyr] [STEPS=5000]   (default: LAMMPS's settled 4000 disks)
#   env: RATCHET (default ./build/headless/ratchet), WARMUP (default 2000)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
P=${1:-/tmp/walled_4000.xyr}; STEPS=${2:-5000}; WARMUP=${WARMUP:-2000}
one() {
  taskset -c "$1" "$RATCHET" bench n400 --packing "$P" --set integration.integrator=verlet --threads 1 \
    --steps "$STEPS" --repeats 1 --warmup "$WARMUP" | sed -n 's/^MEDIAN.* steps\/s=\([0-9.e+]*\).*/\1/p'
}
alone=$(one 0)
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
one 1 > "$tmp" & b=$(one 0); wait; a=$(cat "$tmp")
echo "PROBE $(date -u +%H:%M:%S) steps/s: core 0 alone $alone; together: core 0 $b, core 1 $a" \
  "(together/alone: $(awk -v x="$b" -v y="$alone" 'BEGIN{printf "%.2f", x/y}'), $(awk -v x="$a" -v y="$alone" 'BEGIN{printf "%.2f", x/y}'))"
