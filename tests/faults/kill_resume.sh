#!/usr/bin/env bash
# SIGKILL at random moments, many times: a run resumed after each kill ends
# with cycles.csv and series.csv byte-identical to an uninterrupted run, and
# each resume starts from the last checkpoint, so that at most the cycle in
# flight is recomputed (checkpoint_every = 1).
#   kill_resume.sh RATCHET WORKDIR [KILLS] [SEED]
set -euo pipefail
R=$1 W=$2 KILLS=${3:-12} SEED=${4:-7}
rm -rf "$W" && mkdir -p "$W"
RANDOM=$SEED
fail() { echo "FAIL: $*" >&2; exit 1; }
# 400 disks from the shipped packing, short cycles (~0.5-1 s each on 2 cores).
args=(n400 --quiet --set loading.t0=500 --set loading.cycles=10 --set output.checkpoint_every=1)

t0=$(date +%s%N)
"$R" run "${args[@]}" --out "$W/ref" 2>"$W/ref.log" || fail "reference run: $(cat "$W/ref.log")"
# The kills' delays scale with how long the run takes on this machine (an
# idle machine runs it in about a second, a loaded one in tens): up to 1.5x
# the reference duration / KILLS, so that about KILLS kills land before it ends.
ref_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
max_delay_ms=$(( ref_ms * 3 / (2 * KILLS) ))
[ $max_delay_ms -ge 60 ] || max_delay_ms=60

dir=$W/cut
rows() { [ -f "$dir/cycles.csv" ] && echo $(( $(wc -l < "$dir/cycles.csv") - 1 )) || echo 0; }

# Deterministic fault points first: killed right after cycle 2's row reached
# cycles.csv (before its checkpoint); then, with a stale half-written
# checkpoint.bin.tmp lying around, resumed (from cycle 1: one cycle
# recomputed) and killed right after cycle 3's checkpoint was in place.
RATCHET_TEST_KILL=row:2 "$R" run "${args[@]}" --out "$dir" 2>"$W/row.log" && fail "row fault point did not fire"
[ "$(rows)" -eq 2 ] || fail "after the row fault: $(rows) rows, expected 2"
head -c 1000 /dev/urandom > "$dir/checkpoint.bin.tmp"
RATCHET_TEST_KILL=checkpoint:3 "$R" resume "$dir" 2>"$W/ckpt.log" && fail "checkpoint fault point did not fire"
grep -q "at cycle 1," "$W/ckpt.log" || fail "resume after the row fault: $(cat "$W/ckpt.log")"
[ "$(rows)" -eq 3 ] || fail "after the checkpoint fault: $(rows) rows, expected 3"
RATCHET_TEST_KILL=row:99 "$R" resume "$dir" --cycles 0 2>"$W/ckpt0.log" || fail "$(cat "$W/ckpt0.log")"
grep -q "at cycle 3," "$W/ckpt0.log" || fail "resume after the checkpoint fault: $(cat "$W/ckpt0.log")"

# Then random SIGKILLs, each followed by a resume (or, before the first
# checkpoint, a fresh start with --force).
rm -rf "$dir"
kills=0 in_prep=0 resumes=0 recomputed_max=0
while [ $kills -lt "$KILLS" ]; do
  rows_at_kill=$(rows)
  log=$W/start_$kills.log
  # 20 ms .. max_delay_ms after the start: lands mid-cycle, in row or
  # checkpoint writes, or in the loading of the checkpoint itself.
  ms=$(( 20 + RANDOM % (max_delay_ms - 19) ))
  delay=$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))
  if [ -f "$dir/checkpoint.bin" ]; then
    "$R" resume "$dir" 2>"$log" & pid=$!  # not --quiet: its first line says where it starts
  else
    "$R" run "${args[@]}" --force --out "$dir" 2>"$log" & pid=$!
    if [ $in_prep -eq 0 ]; then
      delay=0.05  # the first kill: during the preparation, before any checkpoint
    else         # else from the first checkpoint on (the preparation takes seconds)
      for _ in $(seq 600); do [ -f "$dir/checkpoint.bin" ] && break; sleep 0.05; done
    fi
    in_prep=$((in_prep + 1))
  fi
  sleep "$delay"
  if kill -KILL $pid 2>/dev/null; then kills=$((kills + 1)); fi
  wait $pid 2>/dev/null || true
  # The resume that just ran said where it started: from the last checkpoint,
  # i.e. the rows complete at the previous kill, or one fewer when that kill
  # fell between a row and its checkpoint.
  if at=$(sed -n 's/^resuming .* at cycle \([0-9]*\),.*/\1/p' "$log") && [ -n "$at" ]; then
    resumes=$((resumes + 1))
    lost=$((rows_at_kill - at))
    [ $lost -ge 0 ] && [ $lost -le 1 ] || fail "resume started at cycle $at with $rows_at_kill rows written"
    [ $lost -gt $recomputed_max ] && recomputed_max=$lost
  fi
  if [ -f "$W/ref/summary.json" ] && [ -f "$dir/summary.json" ]; then break; fi  # finished before the kill
done
# Teeth: the kills must have happened, not the run outpaced them.
[ $kills -ge $(( (KILLS + 1) / 2 )) ] || fail "only $kills of $KILLS kills landed before the run ended (reference ${ref_ms} ms)"
[ $resumes -ge $(( kills / 2 )) ] || fail "only $resumes resumes were checked"
"$R" resume "$dir" --quiet 2>"$W/final.log" || fail "final resume: $(cat "$W/final.log")"
cmp "$W/ref/cycles.csv" "$dir/cycles.csv" || fail "cycles.csv differs from the uninterrupted run"
cmp "$W/ref/series.csv" "$dir/series.csv" || fail "series.csv differs from the uninterrupted run"
h() { sed -n 's/.*"state_hash": "\(.*\)".*/\1/p' "$1/summary.json"; }
[ "$(h "$W/ref")" = "$(h "$dir")" ] || fail "state hash $(h "$dir") != $(h "$W/ref")"
echo "ok: the row and checkpoint fault points, then $kills SIGKILLs ($in_prep starts before the first checkpoint," \
     "$resumes resumes checked, at most $recomputed_max cycle recomputed): cycles.csv, series.csv and the state" \
     "hash $(h "$dir") equal the uninterrupted run's"
