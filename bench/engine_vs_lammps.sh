#!/usr/bin/env bash
# Times LAMMPS (shared/anchors/lammps/run.sh) and this engine on the same dense
# packing, back to back in one run, and prints the ratio of their median
# particle-steps/s. Needs the Debian package lammps and a built ./build.
# usage: bench/engine_vs_lammps.sh [N ...]        (default: 1000 4000 16000)
#   env: STEPS (LAMMPS steps per repeat, default 20000), REPEATS (3),
#        ANCHORS (default ../shared/anchors), LAMMPS_WORK (/tmp/lammps-anchor)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
ANCHORS=${ANCHORS:-$ROOT/../shared/anchors}
STEPS=${STEPS:-20000}; REPEATS=${REPEATS:-3}
export LAMMPS_WORK=${LAMMPS_WORK:-/tmp/lammps-anchor}
command -v lmp >/dev/null || { echo "error: LAMMPS not found: apt-get install -y lammps" >&2; exit 1; }
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(1000 4000 16000)
printf '%-6s %-8s %14s %14s %8s\n' N integr lammps_pss ratchet_pss ratio
for n in "${sizes[@]}"; do
  lam=$(bash "$ANCHORS/lammps/run.sh" "$n" 1 "$STEPS" "$REPEATS" | sed -n 's/^MEDIAN.*particle-steps\/s=\([0-9.e+]*\).*/\1/p')
  # Our steps per repeat: enough for ~2 s of work at ~10 M particle-steps/s.
  ours_steps=$(( 20000000 / n )); [ "$ours_steps" -ge 100 ] || ours_steps=100
  for integ in verlet gear5; do
    ours=$("$ROOT/build/headless/ratchet" bench ratcheting --packing "$LAMMPS_WORK/dense_$n.xyr" \
      --set integration.integrator=$integ --steps "$ours_steps" --repeats "$REPEATS" --threads 1 \
      | sed -n 's/^MEDIAN.*particle-steps\/s=\([0-9.e+]*\).*/\1/p')
    printf '%-6s %-8s %14s %14s %8.2f\n' "$n" "$integ" "$lam" "$ours" "$(awk -v a="$ours" -v b="$lam" 'BEGIN{print a/b}')"
  done
done
