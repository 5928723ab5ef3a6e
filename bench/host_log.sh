#!/usr/bin/env bash
# What the host gives the two-thread step, over time: every INTERVAL seconds,
# one line with the cache line round trip between the two cores
# (bench/core_share.cpp's pingpong) and one 1-thread and one 2-thread
# `ratchet bench` on the same packing, with their ratio. The two-thread
# speed-up at N = 4000 moves with the round trip (docs/performance.md,
# "Threads"); a log over an hour shows which round trip a figure was taken at.
# usage: bench/host_log.sh PACKING.xyr [SAMPLES=12] [INTERVAL=300] [STEPS=3000]
#   env: RATCHET (default ./build/headless/ratchet), SHARE_BIN (default ./build/bench/ratchet-core-share),
#        INTEGRATOR (verlet), WARMUP (20000), OMP_WAIT_POLICY (active),
#        PAUSE (a pgrep -f pattern: processes stopped with SIGSTOP for each sample and
#        continued after it, e.g. a background study; default none)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
SHARE_BIN=${SHARE_BIN:-$ROOT/build/bench/ratchet-core-share}
P=$1; SAMPLES=${2:-12}; INTERVAL=${3:-300}; STEPS=${4:-3000}
INTEGRATOR=${INTEGRATOR:-verlet}; WARMUP=${WARMUP:-20000}; PAUSE=${PAUSE:-}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}
for f in "$RATCHET" "$SHARE_BIN"; do
  [ -x "$f" ] || { echo "error: $f missing: build it first (cmake --build build)" >&2; exit 1; }
done
[ -r "$P" ] || { echo "error: cannot read the packing '$P'" >&2; exit 1; }
resume() { if [ -n "$PAUSE" ]; then pkill -CONT -f "$PAUSE" || true; fi; }
trap resume EXIT
rate() {
  "$RATCHET" bench n400 --packing "$P" --set integration.integrator="$INTEGRATOR" --steps "$STEPS" \
    --repeats 1 --warmup "$WARMUP" --threads "$1" | sed -n 's/^MEDIAN.* steps\/s=\([0-9.e+]*\).*/\1/p'
}
for s in $(seq "$SAMPLES"); do
  if [ -n "$PAUSE" ]; then pkill -STOP -f "$PAUSE" || true; sleep 1; fi
  rt=$("$SHARE_BIN" 3 pingpong | sed -n 's/.* in \([0-9]*\) ns/\1/p')
  r1=$(rate 1); r2=$(rate 2)
  resume
  echo "HOST $(date -u +%H:%M:%S) pingpong_ns=$rt steps/s: 1 thread $r1, 2 threads $r2," \
    "speed-up $(awk -v a="$r1" -v b="$r2" 'BEGIN{printf "%.2f", b/a}')"
  [ "$s" -lt "$SAMPLES" ] && sleep "$INTERVAL"
done
