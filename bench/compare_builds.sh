#!/usr/bin/env bash
# A/B wall-clock comparison of two `ratchet` binaries on the same workload,
# interleaved (A B A B ...) so that both see the same machine load; prints
# each run's steps/s and the ratio of the medians (B / A).
# usage: bench/compare_builds.sh RATCHET_A RATCHET_B [ROUNDS=5] -- BENCH_ARGS...
#   e.g. bench/compare_builds.sh /tmp/base/ratchet build/headless/ratchet 5 -- \
#          ratcheting --packing /tmp/lammps-anchor/dense_4000.xyr --steps 2000 --repeats 1 --threads 1
set -euo pipefail
A=$1; B=$2; shift 2
ROUNDS=5
if [ "${1:-}" != "--" ]; then ROUNDS=$1; shift; fi
[ "${1:-}" = "--" ] && shift
rate() { "$1" bench "${@:2}" | sed -n 's/^MEDIAN.* steps\/s=\([0-9.e+]*\).*/\1/p'; }
ra=(); rb=()
for k in $(seq "$ROUNDS"); do
  a=$(rate "$A" "$@"); b=$(rate "$B" "$@")
  echo "round $k: A steps/s=$a B steps/s=$b"
  ra+=("$a"); rb+=("$b")
done
med() { printf '%s\n' "$@" | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}'; }
ma=$(med "${ra[@]}"); mb=$(med "${rb[@]}")
echo "MEDIAN A steps/s=$ma B steps/s=$mb ratio B/A=$(awk -v a="$ma" -v b="$mb" 'BEGIN{printf "%.3f", b/a}')"
