#!/usr/bin/env bash
# The work-precision report: runs build/bench/ratchet-accuracy over integrators,
# time steps, loading periods, tangential laws and seeds, then
# scripts/accuracy_report.py writes docs/accuracy/*.csv, *.png and fills
# docs/accuracy.md from docs/accuracy/report.md.in.
#
#   scripts/accuracy.sh                 quick version (~10 min of CPU)
#   scripts/accuracy.sh --full          the full study (see docs/accuracy.md for its cost)
#   scripts/accuracy.sh --parts first,rate
#                                       only these parts (impact, lens, first, ensembles,
#                                       rate; default: all of them, in --full all but the
#                                       two-disk impact and the lens, which do not depend
#                                       on the mode)
#   scripts/accuracy.sh --report        only re-make the report from finished runs
#   env ACC_ENS_SEEDS="1 2", ACC_ENS_CONFIGS="verlet:0.5 gear5:0.5"
#                                       only these seeds / integrator:dt_fraction pairs
#                                       of the ensembles (the report takes whatever is done)
#
# The report always reads both work folders: the quick study fills the main
# sections, the full study's finished runs (any parts) its own section.
#
# Runs are cached in WORK (default /tmp/ratchet-accuracy-{quick,full}): a run
# whose _run.json exists is not repeated, so an interrupted study resumes.
# Everything runs under nice -n 10 with JOBS (default 2) processes.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
JOBS=${JOBS:-2}
MODE=quick
REPORT_ONLY=0
PARTS=""
usage() { echo "usage: scripts/accuracy.sh [--full] [--parts impact,lens,first,ensembles,rate] [--report]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --full) MODE=full ;;
    --report) REPORT_ONLY=1 ;;
    --parts) [ $# -ge 2 ] || usage; PARTS=$2; shift ;;
    *) usage ;;
  esac
  shift
done
if [ -z "$PARTS" ]; then
  if [ "$MODE" = full ]; then PARTS=first,ensembles,rate; else PARTS=impact,lens,first,ensembles,rate; fi
fi
for p in ${PARTS//,/ }; do
  case "$p" in impact|lens|first|ensembles|rate) ;; *) echo "error: unknown part '$p' in --parts" >&2; usage ;; esac
done
want() { [[ ",$PARTS," == *",$1,"* ]]; }
QUICK_WORK=${QUICK_WORK:-/tmp/ratchet-accuracy-quick}
FULL_WORK=${FULL_WORK:-/tmp/ratchet-accuracy-full}
if [ "$MODE" = full ]; then WORK=$FULL_WORK; else WORK=$QUICK_WORK; fi
ACC=$BUILD_DIR/bench/ratchet-accuracy
RATCHET=$BUILD_DIR/headless/ratchet
OUT=$ROOT/docs/accuracy
mkdir -p "$WORK/runs" "$WORK/packings" "$OUT"
if [ ! -x "$ACC" ] || [ ! -x "$RATCHET" ]; then
  echo "error: $ACC or $RATCHET missing: build first (scripts/setup.sh, or ninja -C $BUILD_DIR)" >&2
  exit 1
fi

N1000=$ROOT/assets/packings/n1000.xyr
N400=$ROOT/assets/packings/n400.xyr
if [ "$MODE" = quick ]; then
  FIRST_T0=5000                       # first-cycle study (1000 disks)
  FIRST_REF=0.1                       # Gear-5 reference dt fraction
  FIRST_GEAR="0.2 0.35 0.5 0.7 0.9"
  FIRST_VERLET="0.05 0.1 0.2 0.35 0.5 0.7 0.9"
  ENS_N=200 ENS_T0=2000 ENS_CYCLES=10 ENS_SEEDS="1 2 3 4"
  ENS_CONFIGS="gear5:0.25 gear5:0.5 verlet:0.25 verlet:0.5"
  RATE_T0S="1000 2000 5000 10000 20000" RATE_CYCLES=3 RATE_INTEGRATOR=gear5:0.5
  RATEV_T0S="1000 2000 5000 10000 20000 40000 100000" RATEV_CYCLES=2
else
  FIRST_T0=20000
  FIRST_REF=0.05
  FIRST_GEAR="0.1 0.2 0.35 0.5 0.7 0.9"
  FIRST_VERLET="0.05 0.1 0.2 0.35 0.5 0.7 0.9"
  ENS_N=1000 ENS_T0=20000 ENS_CYCLES=30 ENS_SEEDS="1 2 3 4 5 6 7 8"
  ENS_CONFIGS="gear5:0.25 gear5:0.5 verlet:0.25 verlet:0.5"
  RATE_T0S="1000 2000 5000 10000 20000 40000 100000" RATE_CYCLES=5 RATE_INTEGRATOR=gear5:0.5
  RATEV_T0S="1000 2000 5000 10000 20000 40000 100000 200000" RATEV_CYCLES=5
fi
# A part of the ensembles at a time (the runs already done are kept either way),
# e.g. ACC_ENS_CONFIGS="verlet:0.5 gear5:0.5" ACC_ENS_SEEDS="1 2 3 4" scripts/accuracy.sh --full --parts ensembles
ENS_SEEDS=${ACC_ENS_SEEDS:-$ENS_SEEDS}
ENS_CONFIGS=${ACC_ENS_CONFIGS:-$ENS_CONFIGS}
for cfg in $ENS_CONFIGS; do
  case "$cfg" in gear5:[0-9]*|verlet:[0-9]*) ;; *) echo "error: ACC_ENS_CONFIGS entry '$cfg' is not integrator:dt_fraction (gear5:0.5, verlet:0.25)" >&2; exit 2 ;; esac
done

JOBFILE=$WORK/jobs.$$.txt
job() {  # name checkpoint cycles sets...: a run from a prepared checkpoint
  local name=$1 from=$2 cycles=$3
  shift 3
  [ -f "$WORK/runs/${name}_run.json" ] && return 0
  local sets=""
  for s in "$@"; do sets+=" --set $s"; done
  echo "nice -n 10 $ACC cycles --from $from --cycles $cycles --prefix $WORK/runs/$name$sets > $WORK/runs/$name.log 2>&1 || true" >> "$JOBFILE"
}
prepared() {  # checkpoint scene sets...: prepare once, save the checkpoint
  local ckpt=$1 scene=$2
  shift 2
  [ -f "$ckpt" ] && return 0
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  nice -n 10 "$ACC" cycles "$scene" --cycles 0 --prefix "${ckpt%.ckpt}_prep" --save-prepared "$ckpt" "${sets[@]}"
}

if [ "$REPORT_ONLY" = 0 ]; then
  : > "$JOBFILE"
  if want impact; then nice -n 10 "$ACC" impact --out "$OUT/impact.csv"; fi
  if want lens; then nice -n 10 "$ACC" lens --out "$OUT/lens_error.csv" --packings "$N400" "$N1000" --dist-out "$OUT/lens_u.csv" \
    > "$OUT/lens_cost.csv"; fi

  if want first; then
    # 1. First loading cycle of the 1000-disk packing: every run starts from
    # the same state, prepared with the reference integrator and step.
    C1=$WORK/packings/n1000_t0_$FIRST_T0.ckpt
    prepared "$C1" "$ROOT/bench/accuracy_n1000.json" particles.packing=$N1000 loading.t0=$FIRST_T0 \
      output.series_per_cycle=200 integration.integrator=gear5 integration.dt_fraction=$FIRST_REF
    job "first_gear5_ref" "$C1" 1 integration.integrator=gear5 integration.dt_fraction=$FIRST_REF
    for f in $FIRST_GEAR; do
      job "first_gear5_$f" "$C1" 1 integration.integrator=gear5 integration.dt_fraction=$f
    done
    for f in $FIRST_VERLET; do
      job "first_verlet_$f" "$C1" 1 integration.integrator=verlet integration.dt_fraction=$f
    done
    # The sensitivity floor: steps 1 % apart have the same truncation error.
    for cfg in gear5:0.505 verlet:0.505 verlet:0.0505; do
      job "perturb_${cfg%%:*}_${cfg##*:}" "$C1" 1 integration.integrator=${cfg%%:*} integration.dt_fraction=${cfg##*:}
    done
  fi

  if want ensembles; then
    # 3. Ensembles: per seed a packing prepared once (Verlet, cheaper), brought
    # to rest once with Gear-5 at 0.25; every law x config starts from there.
    for seed in $ENS_SEEDS; do
      pk=$WORK/packings/n${ENS_N}_s$seed.xyr
      if [ ! -f "$pk" ]; then
        nice -n 10 "$RATCHET" prepare "$ROOT/bench/accuracy_n1000.json" --quiet --out "$pk" \
          --set particles.count=$ENS_N --set particles.seed=$seed --set integration.integrator=verlet
      fi
      ck=$WORK/packings/n${ENS_N}_s$seed.ckpt
      prepared "$ck" "$ROOT/bench/accuracy_n1000.json" particles.packing=$pk particles.count=$ENS_N \
        particles.seed=$seed loading.t0=$ENS_T0 output.series_per_cycle=20 integration.integrator=gear5 \
        integration.dt_fraction=0.25
      for law in classic objective; do
        for cfg in $ENS_CONFIGS; do
          integ=${cfg%%:*} f=${cfg##*:}
          job "ens_${law}_${integ}_${f}_s$seed" "$ck" $ENS_CYCLES contact.tangential=$law \
            integration.integrator=$integ integration.dt_fraction=$f
        done
      done
    done
  fi

  if want rate; then
    # Loading-rate front: the shipped 400-disk packing, the default integrator.
    integ=${RATE_INTEGRATOR%%:*} f=${RATE_INTEGRATOR##*:}
    C3=$WORK/packings/n400_rate.ckpt
    prepared "$C3" "$ROOT/assets/scenes/n400.json" integration.integrator=$integ integration.dt_fraction=$f \
      output.series_per_cycle=20
    for t0 in $(printf "%s\n" $RATE_T0S | sort -rn); do  # longest first
      job "rate_t0_$t0" "$C3" $RATE_CYCLES loading.t0=$t0
    done
    # The same front with Verlet at 0.5 (8x cheaper per t_s), further in t0.
    for t0 in $(printf "%s\n" $RATEV_T0S | sort -rn); do
      job "ratev_t0_$t0" "$C3" $RATEV_CYCLES loading.t0=$t0 integration.integrator=verlet integration.dt_fraction=0.5
    done
  fi

  echo "$(wc -l < "$JOBFILE") runs to do in $WORK/runs ($JOBS at a time)"
  # Longest first (the file is in that order within each study) keeps both jobs busy.
  xargs -P "$JOBS" -I{} sh -c '{}' < "$JOBFILE"
  rm -f "$JOBFILE"
fi

"${PYTHON:-/usr/bin/python3}" "$ROOT/scripts/accuracy_report.py" --work "$QUICK_WORK" --full-work "$FULL_WORK" --root "$ROOT"
