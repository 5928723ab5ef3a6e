#!/usr/bin/env bash
# Branch every run of a sweep at one cycle and take the run and its branch on
# together: two laws (or two values of mu, delta sigma, ...) compared on the
# same late states (docs/model.md §7.6; docs/reproduction.md, "At the
# captions' conditions", the tangential laws on one state).
#
#   scripts/branch_sweep.sh --at N --to M --set KEY=VALUE [--set ...] [--runs 0001,0006] [--jobs J]
#                           [--suffix _objective] SWEEP_OUT BRANCH_OUT
#
# For each run SWEEP_OUT/runs/NNNN (or those --runs names): a run short of
# cycle N is first taken to N; at N it is branched into BRANCH_OUT/NNNN (with
# the --suffix appended, so that one directory can hold several) under
# the --set changes (`ratchet resume --branch`); then the run and the branch
# are each taken to cycle M. A run already past N without its branch cannot
# be branched at N and is reported and left alone. Resumable: run it again
# and it skips what has reached M, resuming the rest from their checkpoints.
# Then compare them window by window with scripts/branch_windows.py.
# Exit 0 when every pair reached M, 1 when a run failed or was left alone,
# 2 for bad arguments. RATCHET names the binary (default build/headless/ratchet);
# each resume runs at `nice -n ${NICE:-19}`.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
RATCHET=${RATCHET:-$ROOT/build/headless/ratchet}
usage() { echo "error: $1" >&2; echo "usage:" >&2; sed -n '7,8p' "$0" | sed 's/^#/ /' >&2; exit 2; }
AT="" TO="" RUNS="" JOBS=1 SUFFIX="" SETS=()
while [ $# -gt 0 ]; do
  case $1 in
    --at) AT=${2:-}; shift 2 ;;
    --to) TO=${2:-}; shift 2 ;;
    --set) SETS+=(--set "${2:-}"); shift 2 ;;
    --runs) RUNS=${2:-}; shift 2 ;;
    --jobs) JOBS=${2:-}; shift 2 ;;
    --suffix) SUFFIX=${2:-}; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) usage "unknown option $1" ;;
    *) break ;;
  esac
done
[ $# -eq 2 ] || usage "give the sweep's output directory and the branches' directory"
SWEEP=$1 OUT=$2
[[ $AT =~ ^[0-9]+$ && $TO =~ ^[0-9]+$ ]] || usage "--at and --to take cycle numbers"
[ "$TO" -gt "$AT" ] || usage "--to ($TO) must come after --at ($AT)"
[ ${#SETS[@]} -gt 0 ] || usage "give the branch's change, e.g. --set contact.tangential=objective"
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || usage "--jobs takes a count of at least 1"
[[ $SUFFIX =~ ^[A-Za-z0-9._-]*$ ]] || usage "--suffix takes letters, digits, '.', '_' and '-'"
[ -d "$SWEEP/runs" ] || usage "$SWEEP/runs is missing: run the sweep first (ratchet sweep FILE --out $SWEEP)"
[ -x "$RATCHET" ] || usage "$RATCHET is not built: ./scripts/setup.sh, or set RATCHET"
mkdir -p "$OUT" || exit 1

last_cycle() { tail -n 1 "$1/cycles.csv" 2>/dev/null | cut -d, -f1 | grep -E '^[0-9]+$' || echo 0; }
# to DIR CYCLE: resume until DIR's records reach CYCLE (a resume counts from
# the last checkpoint, which a killed run may have left behind its records).
to() {
  local n k
  for k in 1 2 3; do
    n=$(last_cycle "$1")
    [ "$n" -ge "$2" ] && return 0
    nice -n "${NICE:-19}" "$RATCHET" resume "$1" --cycles $(($2 - n)) --quiet || return 1
  done
  [ "$(last_cycle "$1")" -ge "$2" ]
}
# pair NNNN: branch the run at AT (once) and take both to TO.
pair() {
  local r=$SWEEP/runs/$1 b=$OUT/$1$SUFFIX
  if [ ! -d "$b" ]; then
    to "$r" "$AT" || { echo "$1: the run failed before cycle $AT" >&2; return 1; }
    if [ "$(last_cycle "$r")" -ne "$AT" ]; then
      echo "$1: the run is at cycle $(last_cycle "$r"), past $AT, and has no branch: it cannot be branched at $AT" >&2
      return 1
    fi
    "$RATCHET" resume "$r" --branch "$b" "${SETS[@]}" --cycles 0 --quiet || return 1
  fi
  to "$b" "$TO" && to "$r" "$TO" || { echo "$1: a resume failed" >&2; return 1; }
  echo "$1: run and branch at cycle $TO"
}
export -f to pair last_cycle
export RATCHET SWEEP OUT AT TO SUFFIX
export SETS_LINE="${SETS[*]}"

if [ -n "$RUNS" ]; then
  LIST=$(tr ',' '\n' <<<"$RUNS")
else
  LIST=$(cd "$SWEEP/runs" && for d in */; do [ -d "$d" ] && echo "${d%/}"; done)
fi
[ -n "$LIST" ] || usage "$SWEEP/runs holds no runs"

for r in $LIST; do
  [ -d "$SWEEP/runs/$r" ] || usage "$SWEEP/runs/$r is not a run of the sweep"
done
# xargs runs the pairs JOBS at a time; the --set changes go through the environment.
echo "$LIST" | xargs -P "$JOBS" -I{} bash -c 'read -ra SETS <<<"$SETS_LINE"; pair {}' || exit 1
