#!/usr/bin/env bash
# A/B wall-clock comparison of two `ratchet` binaries on the same workload,
# interleaved (A B A B ...) so that both see the same machine load; prints
# each run's steps/s and the ratio of the medians (B / A).
# usage: bench/compare_builds.sh RATCHET_A RATCHET_B [ROUNDS=5] -- BENCH_ARGS...
#   e.g. bench/compare_builds.sh /tmp/base/ratchet build/headless/ratchet 5 -- \
#          n400 --packing /tmp/lammps-anchor/dense_4000.xyr --steps 2000 --repeats 1 --threads 1
#   env: METRIC=cpu compares CPU-time rates (cpu-particle-steps/s; both builds
#        must print it), which depend less on what else the machine runs;
#        METRIC=user compares 1 / (user CPU seconds of the whole process), for
#        builds that do not print CPU rates (includes start-up: use long runs).
set -euo pipefail
A=$1; B=$2; shift 2
METRIC=${METRIC:-wall}
ROUNDS=5
if [ "${1:-}" != "--" ]; then ROUNDS=$1; shift; fi
[ "${1:-}" = "--" ] && shift
rate() {
  if [ "$METRIC" = user ]; then
    local t; t=$( { /usr/bin/time -f '%U' "$1" bench "${@:2}" > /dev/null; } 2>&1 | tail -1)
    awk -v t="$t" 'BEGIN{printf "%.6g\n", 1/t}'
  elif [ "$METRIC" = cpu ]; then "$1" bench "${@:2}" | sed -n 's/^MEDIAN.*cpu-particle-steps\/s=\([0-9.e+]*\).*/\1/p'
  else "$1" bench "${@:2}" | sed -n 's/^MEDIAN.* steps\/s=\([0-9.e+]*\).*/\1/p'; fi
}
ra=(); rb=()
for k in $(seq "$ROUNDS"); do
  a=$(rate "$A" "$@"); b=$(rate "$B" "$@")
  echo "round $k: A $METRIC rate=$a B $METRIC rate=$b"
  ra+=("$a"); rb+=("$b")
done
med() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}'; }
ma=$(med "${ra[@]}"); mb=$(med "${rb[@]}")
echo "MEDIAN ($METRIC) A=$ma B=$mb ratio B/A=$(awk -v a="$ma" -v b="$mb" 'BEGIN{printf "%.3f", b/a}')"
