#!/usr/bin/env bash
# scripts/branch_sweep.sh on a tiny sweep: runs branched at a cycle, run and
# branch taken on, a rerun that changes nothing, a run short of the cycle
# taken to it first, one past it refused, and bad arguments refused.
#   tests/tools/branch_sweep.sh RATCHET SOURCE_DIR WORK_DIR
set -uo pipefail
export RATCHET=$1 NICE=0
SRC=$2 W=$3
S=$SRC/scripts/branch_sweep.sh
rm -rf "$W"; mkdir -p "$W"; cd "$W" || exit 1
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }
last() { tail -n 1 "$1/cycles.csv" | cut -d, -f1; }
cat > s.json <<'J'
{"name": "tiny",
 "base": {"particles": {"count": 60}, "loading": {"t0": 300, "cycles": 2},
          "analysis": {"samples_per_cycle": 60},
          "output": {"series_per_cycle": 20, "checkpoint_every": 1, "energy": false}},
 "grid": {"particles.seed": [1, 2, 3]}}
J
"$RATCHET" sweep s.json --out o --quiet > sweep.log 2>&1 || { cat sweep.log; exit 1; }
"$RATCHET" resume o/runs/0002 --cycles 2 --quiet   # past cycle 2 without a branch
"$RATCHET" resume o/runs/0001 --cycles 0 --quiet   # at 2 (no-op)
"$S" --at 2 --to 4 --set contact.tangential=objective --runs 0000,0001 --jobs 2 o b > out1.txt 2> err1.txt; rc=$?
check "two pairs branched at 2 and taken to 4" '[ $rc -eq 0 ] && [ "$(last o/runs/0000)" = 4 ] && [ "$(last b/0000)" = 4 ] && [ "$(last b/0001)" = 4 ]'
check "the branch records where it came from and its change" \
  'grep -q "\"cycle\": 2" b/0000/branch.json && grep -q "contact.tangential=objective" b/0000/branch.json && grep -q "\"tangential\": \"objective\"" b/0000/scene.json'
check "the run keeps its law" 'grep -q "\"tangential\": \"classic\"" o/runs/0000/scene.json'
check "the branch starts from the run's state: cycle 3 and on only in the branch" \
  '[ "$(sed -n 2,3p b/0000/cycles.csv)" = "$(sed -n 2,3p o/runs/0000/cycles.csv)" ] && [ "$(sed -n 4p b/0000/cycles.csv)" != "$(sed -n 4p o/runs/0000/cycles.csv)" ]'
before=$(stat -c %Y.%s b/0000/cycles.csv o/runs/0000/cycles.csv)
"$S" --at 2 --to 4 --set contact.tangential=objective --runs 0000 o b > out2.txt 2>&1; rc=$?
check "a rerun changes nothing" '[ $rc -eq 0 ] && [ "$before" = "$(stat -c %Y.%s b/0000/cycles.csv o/runs/0000/cycles.csv)" ]'
"$S" --at 4 --to 5 --set contact.mu=0.3 --suffix _mu0.3 --runs 0000 o b > out9.txt 2>&1; rc=$?
check "--suffix names a second branch of the same run beside the first" \
  '[ $rc -eq 0 ] && grep -q "contact.mu=0.3" b/0000_mu0.3/branch.json && [ "$(last b/0000_mu0.3)" = 5 ] && grep -q "\"cycle\": 4" b/0000_mu0.3/branch.json && [ "$(last b/0000)" = 4 ] && [ -d b/0000 ]'
"$S" --at 3 --to 4 --set contact.mu=0.2 --runs 0001 o c > out3.txt 2>&1; rc=$?
check "a run past --at without a branch is left alone and named (exit 1)" \
  '[ $rc -eq 1 ] && grep -q "0001: the run is at cycle 4, past 3" out3.txt && [ ! -e c/0001 ]'
"$S" --at 6 --to 7 --set contact.tangential=objective --runs 0000 o d > out4.txt 2>&1; rc=$?
check "a run short of --at is taken to it first" '[ $rc -eq 0 ] && grep -q "\"cycle\": 6" d/0000/branch.json && [ "$(last d/0000)" = 7 ]'
"$S" --at 2 --to 4 --set contact.tangential=objective --runs 0009 o b > out5.txt 2>&1; rc=$?
check "an unknown run is refused before anything runs (exit 2)" '[ $rc -eq 2 ] && grep -q "o/runs/0009 is not a run" out5.txt'
"$S" --at 4 --to 3 --set contact.tangential=objective o b > out6.txt 2>&1; rc=$?
check "--to before --at is refused (exit 2)" '[ $rc -eq 2 ] && grep -q "must come after" out6.txt'
"$S" --at 2 --to 4 o b > out7.txt 2>&1; rc=$?
check "a branch without a change is refused (exit 2)" '[ $rc -eq 2 ] && grep -q "give the branch.s change" out7.txt'
"$S" --at 2 --to 4 --set loading.p0=0.001 --runs 0000 o e > out8.txt 2>&1; rc=$?
check "a key a branch may not change is refused by ratchet, nothing written" '[ $rc -eq 1 ] && [ ! -e e/0000 ]'
exit $fail
