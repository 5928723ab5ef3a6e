#!/usr/bin/env bash
# Thread scaling of the force loops: `ratchet bench` with 1 and 2 threads,
# interleaved, on the same packing; prints wall-clock and CPU-time rates and
# the ratios. On a machine others share, the wall ratio understates what two
# free cores give; the CPU ratio (CPU seconds per step with 2 threads over
# 1 thread) is the parallel overhead: with two free cores the speed-up is at
# most 2 / that ratio. State the machine's load with any figure from here.
# usage: bench/threads.sh PACKING.xyr [ROUNDS=5] [STEPS=1000]
#   env: RATCHET (default ./build/headless/ratchet), INTEGRATOR (gear5), CPUS (taskset list, default 0,1),
#        WARMUP (untimed steps before each timed run, default 200; e.g. 20000 for LAMMPS's packings,
#        see bench/engine_vs_lammps.sh),
#        OMP_WAIT_POLICY (default passive here: waiting threads sleep instead of spinning, so the CPU
#        time is the work's, not a spinning barrier's; active: threads spin at barriers;
#        default: unset, libgomp's own choice, which spins a while before sleeping),
#        PHASES=1 (also print each run's `ratchet phases` and `ratchet team` lines, with the time:
#        where a slow round's time went),
#        SHARE=1 (before each round, print bench/core_share.cpp's fma, l2 and pingpong lines: whether
#        the two cores shared one physical core, and what a cache line's round trip between them
#        cost, just then; needs build/bench/ratchet-core-share)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
[ "$OMP_WAIT_POLICY" = default ] && unset OMP_WAIT_POLICY
P=$1; ROUNDS=${2:-5}; STEPS=${3:-1000}; INTEGRATOR=${INTEGRATOR:-gear5}; CPUS=${CPUS:-0,1}; WARMUP=${WARMUP:-200}
PHASES=${PHASES:-0}; SHARE=${SHARE:-0}
SHARE_BIN=${SHARE_BIN:-$ROOT/build/bench/ratchet-core-share}
if [ "$SHARE" = 1 ] && [ ! -x "$SHARE_BIN" ]; then
  echo "error: SHARE=1 needs $SHARE_BIN (cmake --build build --target ratchet-core-share)" >&2; exit 1
fi
one() {
  local out
  out=$(taskset -c "$CPUS" "$RATCHET" bench n400 --packing "$P" --set integration.integrator="$INTEGRATOR" \
    --steps "$STEPS" --repeats 1 --warmup "$WARMUP" --threads "$1")
  if [ "$PHASES" = 1 ]; then grep -E '^ratchet (phases|team)' <<<"$out" | sed "s/^/$(date -u +%H:%M:%S) threads $1 /" >&2; fi
  grep '^MEDIAN' <<<"$out"
}
w1=(); w2=(); c1=(); c2=()
for r in $(seq "$ROUNDS"); do
  if [ "$SHARE" = 1 ]; then "$SHARE_BIN" 1 fma,l2,pingpong | sed "s/^/round $r /" >&2; fi
  for t in 1 2; do
    line=$(one "$t")
    w=$(sed -n 's/.* particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
    c=$(sed -n 's/.*cpu-particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
    echo "round $r threads $t wall particle-steps/s=$w cpu particle-steps/s=$c"
    if [ "$t" = 1 ]; then w1+=("$w"); c1+=("$c"); else w2+=("$w"); c2+=("$c"); fi
  done
done
med() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}'; }
W1=$(med "${w1[@]}"); W2=$(med "${w2[@]}"); C1=$(med "${c1[@]}"); C2=$(med "${c2[@]}")
echo "MEDIAN wall 1 thread=$W1 2 threads=$W2 speed-up=$(awk -v a="$W1" -v b="$W2" 'BEGIN{printf "%.2f", b/a}')"
echo "MEDIAN cpu  1 thread=$C1 2 threads=$C2 cpu-per-step ratio (2T/1T)=$(awk -v a="$C1" -v b="$C2" 'BEGIN{printf "%.2f", a/b}') bound on speed-up with 2 free cores=$(awk -v a="$C1" -v b="$C2" 'BEGIN{printf "%.2f", 2*b/a}')"
