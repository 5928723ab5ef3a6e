#!/usr/bin/env bash
# Cost per particle-step against N, 400 to ~10^5 disks, one thread: the
# shipped 400-disk packing at rest (assets/packings/n400.xyr) tiled K x K
# (bench/tile_packing.py; near rest, not prepared), timed with `ratchet bench`
# (n400 scene: the paper's model). Prints ns per particle-step from
# wall time and from CPU time (the one to read on a shared machine).
# usage: bench/scaling.sh [K ...]   (default: 1 2 3 5 8 11 16 -> N = 400 ... 102400)
#   env: RATCHET (default ./build/headless/ratchet), INTEGRATOR (gear5), REPEATS (3),
#        WORK (/tmp/ratchet-scaling), WORK_PER_REPEAT (particle-steps per repeat, 1e7)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
INTEGRATOR=${INTEGRATOR:-gear5}; REPEATS=${REPEATS:-3}; WORK=${WORK:-/tmp/ratchet-scaling}
WORK_PER_REPEAT=${WORK_PER_REPEAT:-10000000}
ks=("$@"); [ ${#ks[@]} -gt 0 ] || ks=(1 2 3 5 8 11 16)
mkdir -p "$WORK"
printf '%-7s %-7s %10s %16s %16s %9s\n' K N steps ns/pstep_wall ns/pstep_cpu rebuilds
for k in "${ks[@]}"; do
  f="$WORK/n400_x$k.xyr"
  [ -f "$f" ] || python3 "$ROOT/bench/tile_packing.py" "$ROOT/assets/packings/n400.xyr" "$k" "$f"
  n=$(( 400 * k * k ))
  steps=$(( WORK_PER_REPEAT / n )); [ "$steps" -ge 50 ] || steps=50
  out=$("$RATCHET" bench n400 --packing "$f" --set integration.integrator="$INTEGRATOR" \
        --steps "$steps" --repeats "$REPEATS" --threads 1)
  line=$(grep '^MEDIAN' <<<"$out")
  w=$(sed -n 's/.* particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
  c=$(sed -n 's/.*cpu-particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
  rb=$(sed -n 's/.*rebuilds=\([0-9]*\).*/\1/p' <<<"$out" | paste -sd+ | bc)
  printf '%-7s %-7s %10s %16.1f %16.1f %9s\n' "$k" "$n" "$steps" "$(awk -v r="$w" 'BEGIN{print 1e9/r}')" \
    "$(awk -v r="$c" 'BEGIN{print 1e9/r}')" "$rb"
done
