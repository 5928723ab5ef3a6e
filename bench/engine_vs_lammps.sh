#!/usr/bin/env bash
# Times LAMMPS (shared/anchors/lammps/run.sh) and this engine on the same dense
# packing, back to back in one run, and prints the ratio of their median
# particle-steps/s. Needs the Debian package lammps and a built ./build.
# usage: bench/engine_vs_lammps.sh [N ...]        (default: 1000 4000 16000)
#   env: STEPS (LAMMPS steps per repeat, default 20000), REPEATS (3),
#        ANCHORS (default ../shared/anchors), LAMMPS_WORK (/tmp/lammps-anchor),
#        RATCHET (default ./build/headless/ratchet; a copy lets you rebuild meanwhile),
#        SORT=1: also time ours on the same disks renumbered in Morton order
#        (bench/sort_packing.py; LAMMPS sorts its atoms spatially itself).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
ANCHORS=${ANCHORS:-$ROOT/../shared/anchors}
STEPS=${STEPS:-20000}; REPEATS=${REPEATS:-3}
export LAMMPS_WORK=${LAMMPS_WORK:-/tmp/lammps-anchor}
command -v lmp >/dev/null || { echo "error: LAMMPS not found: apt-get install -y lammps" >&2; exit 1; }
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(1000 4000 16000)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
SORT=${SORT:-0}
# Two ratios: of wall-clock rates (what a user waits for) and of CPU-time
# rates (LAMMPS's from its log's "% CPU use", ours from the process CPU
# clock), which do not depend on what else the machine runs.
printf '%-6s %-8s %-8s %12s %12s %7s %14s %14s %7s\n' N integr order lammps_pss ours_pss ratio lammps_cpu_pss ours_cpu_pss ratio
for n in "${sizes[@]}"; do
  lam=$(bash "$ANCHORS/lammps/run.sh" "$n" 1 "$STEPS" "$REPEATS" | sed -n 's/^MEDIAN.*particle-steps\/s=\([0-9.e+]*\).*/\1/p')
  lam_cpu=$(for r in $(seq "$REPEATS"); do
      awk -v n="$n" '/^Loop time of/ {t=$4; s=$9} /% CPU use/ {c=$1} END {printf "%.6g\n", s/t*n/(c/100)}' \
        "$LAMMPS_WORK/prod_${n}_1_$r.log"; done | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}')
  # Our steps per repeat: LAMMPS's, so that both time the same stretch of the
  # run from the same start (our engine relaxes the packing at first; fewer
  # steps at large N would time that transient only).
  ours_steps=$STEPS
  packings=("file:$LAMMPS_WORK/dense_$n.xyr")
  if [ "$SORT" = 1 ]; then
    python3 "$ROOT/bench/sort_packing.py" "$LAMMPS_WORK/dense_$n.xyr" "$LAMMPS_WORK/dense_${n}_morton.xyr"
    packings+=("morton:$LAMMPS_WORK/dense_${n}_morton.xyr")
  fi
  for pk in "${packings[@]}"; do
    for integ in verlet gear5; do
      line=$("$RATCHET" bench ratcheting --packing "${pk#*:}" \
        --set integration.integrator=$integ --steps "$ours_steps" --repeats "$REPEATS" --threads 1 | grep '^MEDIAN')
      ours=$(sed -n 's/.* particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
      ours_cpu=$(sed -n 's/.*cpu-particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
      printf '%-6s %-8s %-8s %12s %12s %7.2f %14s %14s %7.2f\n' "$n" "$integ" "${pk%%:*}" "$lam" "$ours" \
        "$(awk -v a="$ours" -v b="$lam" 'BEGIN{print a/b}')" "$lam_cpu" "$ours_cpu" \
        "$(awk -v a="$ours_cpu" -v b="$lam_cpu" 'BEGIN{print a/b}')"
    done
  done
done
