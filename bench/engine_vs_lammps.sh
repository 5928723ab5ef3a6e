#!/usr/bin/env bash
# Times LAMMPS (bench/lammps/run.sh) and this engine on the same dense
# packing, back to back in one run, and prints the ratio of their median
# particle-steps/s. Needs the Debian package lammps and a built ./build.
# usage: bench/engine_vs_lammps.sh [N ...]        (default: 1000 4000 16000)
#   env: STEPS (LAMMPS steps per repeat, default 20000), REPEATS (3),
#        ANCHORS (the directory holding lammps/, default bench/), LAMMPS_WORK (/tmp/lammps-anchor),
#        RATCHET (default ./build/headless/ratchet; a copy lets you rebuild meanwhile),
#        SORT=1: also time ours on the same disks renumbered in Morton order
#        (bench/sort_packing.py; LAMMPS sorts its atoms spatially itself),
#        WARMUP (untimed steps before ours are timed, default 20000; see below),
#        ROUNDS (default 1): the whole measurement (LAMMPS's REPEATS, then ours) this many times
#        per N, each round's ratios printed and, at the end, their median: with REPEATS=1 LAMMPS
#        and ours alternate, so a host that speeds up or slows down meanwhile moves both,
#        LAMMPS_SKIN (m): LAMMPS's neighbour skin instead of the anchor's 0.002 m (0.2 mean
#        radii), from a copy of the anchor with that one line of prod.in changed, so that
#        LAMMPS too can be timed at our default skin (0.05 mean radii = 0.0005 m).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
ANCHORS=${ANCHORS:-$ROOT/bench}
STEPS=${STEPS:-20000}; REPEATS=${REPEATS:-3}
# LAMMPS times its packing settled at its own pressure (prep.in relaxed it);
# ours starts from the same positions jammed at ~30x our P0 and relaxes it
# first (hundreds of contact-list rebuilds at N = 16000). WARMUP untimed
# steps let it settle so that both time a settled packing; the per-repeat
# rebuild counts `ratchet bench` prints show whether it has (docs/performance.md).
WARMUP=${WARMUP:-20000}
export LAMMPS_WORK=${LAMMPS_WORK:-/tmp/lammps-anchor}
if [ -n "${LAMMPS_SKIN:-}" ]; then
  copy=$(mktemp -d); trap 'rm -rf "$copy"' EXIT
  cp -r "$ANCHORS/lammps" "$copy/"
  sed -i "s/^neighbor .*/neighbor        $LAMMPS_SKIN bin/" "$copy/lammps/prod.in"
  grep -q "^neighbor        $LAMMPS_SKIN bin" "$copy/lammps/prod.in" || { echo "error: could not set the skin" >&2; exit 1; }
  ANCHORS=$copy
fi
command -v lmp >/dev/null || { echo "error: LAMMPS not found: apt-get install -y lammps" >&2; exit 1; }
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(1000 4000 16000)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
SORT=${SORT:-0}
# Two ratios: of wall-clock rates (what a user waits for) and of CPU-time
# rates (LAMMPS's from its log's "% CPU use", ours from the process CPU
# clock), which do not depend on what else the machine runs.
printf '%-6s %-8s %-8s %12s %12s %7s %14s %14s %7s  %s\n' N integr order lammps_pss ours_pss ratio lammps_cpu_pss ours_cpu_pss ratio \
  "our rebuilds per timed repeat (warmup)"
ROUNDS=${ROUNDS:-1}
declare -A ratios
for round in $(seq "$ROUNDS"); do
for n in "${sizes[@]}"; do
  lam=$(bash "$ANCHORS/lammps/run.sh" "$n" 1 "$STEPS" "$REPEATS" | sed -n 's/^MEDIAN.*particle-steps\/s=\([0-9.e+]*\).*/\1/p')
  lam_cpu=$(for r in $(seq "$REPEATS"); do
      awk -v n="$n" '/^Loop time of/ {t=$4; s=$9} /% CPU use/ {c=$1} END {printf "%.6g\n", s/t*n/(c/100)}' \
        "$LAMMPS_WORK/prod_${n}_1_$r.log"; done | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}')
  # Our steps per repeat: LAMMPS's, after WARMUP untimed ones. Every repeat's
  # line (with its rebuild count) goes to $LAMMPS_WORK/ours_N.log.
  ours_steps=$STEPS
  : > "$LAMMPS_WORK/ours_$n.log"
  # LAMMPS's periodic box, cut by our walls, would start with disks half
  # inside them: the same disks shifted clear of the walls (bench/walled_packing.py).
  python3 "$ROOT/bench/walled_packing.py" "$LAMMPS_WORK/dense_$n.xyr" "$LAMMPS_WORK/walled_$n.xyr"
  packings=("file:$LAMMPS_WORK/walled_$n.xyr")
  if [ "$SORT" = 1 ]; then
    python3 "$ROOT/bench/sort_packing.py" "$LAMMPS_WORK/walled_$n.xyr" "$LAMMPS_WORK/walled_${n}_morton.xyr"
    packings+=("morton:$LAMMPS_WORK/walled_${n}_morton.xyr")
  fi
  for pk in "${packings[@]}"; do
    for integ in verlet gear5; do
      out=$("$RATCHET" bench n400 --packing "${pk#*:}" --set integration.integrator=$integ \
        --steps "$ours_steps" --repeats "$REPEATS" --warmup "$WARMUP" --threads 1 | tee -a "$LAMMPS_WORK/ours_$n.log")
      line=$(grep '^MEDIAN' <<<"$out")
      rebuilds=$(sed -n 's/.*repeat=.*rebuilds=\([0-9]*\).*/\1/p' <<<"$out" | paste -sd, -)
      warm=$(sed -n 's/.*warmup steps=\([0-9]*\) rebuilds=\([0-9]*\).*/\2 in \1 warmup steps/p' <<<"$out")
      ours=$(sed -n 's/.* particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
      ours_cpu=$(sed -n 's/.*cpu-particle-steps\/s=\([0-9.e+]*\).*/\1/p' <<<"$line")
      printf '%-6s %-8s %-8s %12s %12s %7.2f %14s %14s %7.2f  %s (%s)\n' "$n" "$integ" "${pk%%:*}" "$lam" "$ours" \
        "$(awk -v a="$ours" -v b="$lam" 'BEGIN{print a/b}')" "$lam_cpu" "$ours_cpu" \
        "$(awk -v a="$ours_cpu" -v b="$lam_cpu" 'BEGIN{print a/b}')" "$rebuilds" "$warm"
      ratios["$n ${pk%%:*} $integ"]+="$(awk -v a="$ours_cpu" -v b="$lam_cpu" 'BEGIN{printf "%.3f", a/b}') "
    done
  done
done
done
if [ "$ROUNDS" -gt 1 ]; then
  for key in $(printf '%s\n' "${!ratios[@]}" | sort -n | tr ' ' '_'); do
    k=${key//_/ }
    med=$(printf '%s\n' ${ratios[$k]} | sort -g | awk '{v[NR]=$1} END{print v[int((NR+1)/2)]}')
    echo "MEDIAN of $ROUNDS rounds, CPU ratio ours/LAMMPS: N=${k%% *} ${k##* } $med (rounds: ${ratios[$k]% })"
  done
fi
