#!/usr/bin/env bash
# The same bad input gets the same message and exit code from every command
# that takes it (headless/exit_codes.h: 2 bad input, 3 the run failed), and
# the command line's own errors say what is wrong.
#   usage: errors_agree.sh RATCHET VIEWER|- WORK
set -uo pipefail
R=$1 V=$2 W=$3
rm -rf "$W" && mkdir -p "$W" && cd "$W" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# expect CODE PATTERN -- command...: exit code and a line of stderr matching PATTERN (grep -E).
expect() {
  local code=$1 pattern=$2; shift 3
  "$@" > out.log 2> err.log
  local rc=$?
  [ "$rc" = "$code" ] || fail "$* exited $rc, expected $code; stderr: $(head -3 err.log)"
  grep -qE -- "$pattern" err.log || fail "$*: no stderr line matches '$pattern'; stderr: $(head -3 err.log)"
}

"$R" run two_disks --quiet --cycles 1 --out good > /dev/null 2>&1 || { echo "the good run failed"; exit 1; }

# A build without the renderer (RATCHET_BUILD_GL=OFF, the sanitizer build) has
# no snapshot subcommand; `ratchet snapshot --help` then prints the main help
# and exits 0, so ask the list of subcommands instead.
HAS_SNAPSHOT=0
"$R" --help 2>&1 | grep -qE '^ +snapshot ' && HAS_SNAPSHOT=1

# A truncated checkpoint: bad input (2) for resume, snapshot, vortex and the viewer alike.
cp -r good trunc && head -c 3000 good/checkpoint.bin > trunc/checkpoint.bin
msg="checkpoint 'trunc/checkpoint.bin' is (truncated|not a Ratchet checkpoint)"
expect 2 "$msg" -- "$R" resume trunc --quiet
expect 2 "$msg" -- "$R" vortex trunc --quiet
if [ "$HAS_SNAPSHOT" = 1 ]; then
  expect 2 "$msg" -- "$R" snapshot trunc --out t.png --quiet
fi
[ "$V" = - ] || expect 2 "$msg" -- "$V" trunc --frames 1 --timeout 5

# A bad scene: ratchet run's message from check, snapshot and the viewer, at once (no --timeout wait).
printf '{"loading": {"delta_sgma": 0.3}}' > bad.json
msg="error: bad.json: unknown key 'loading.delta_sgma' \(did you mean 'delta_sigma'\?"
expect 2 "$msg" -- "$R" run bad.json --quiet --out never
[ ! -e never ] || fail "run of a bad scene created its output directory"
expect 2 "$msg" -- "$R" check bad.json
if [ "$HAS_SNAPSHOT" = 1 ]; then expect 2 "$msg" -- "$R" snapshot bad.json --out b.png --quiet; fi
if [ "$V" != - ]; then
  start=$(date +%s)
  expect 2 "$msg" -- "$V" bad.json --frames 1 --timeout 60
  [ $(( $(date +%s) - start )) -lt 20 ] || fail "the viewer took $(( $(date +%s) - start )) s to refuse a bad scene"
  expect 2 "error: .*is a directory without a checkpoint.bin" -- "$V" "$W" --frames 1
fi

# A dashboard too small to read is refused before anything runs.
if [ "$HAS_SNAPSHOT" = 1 ]; then
  expect 2 "^error: --size 400x300 is too small for the dashboard, which needs at least 960x600" -- \
    "$R" snapshot good --view dashboard --size 400x300 --out d.png --quiet
  expect 2 "^error: --snapshot-size 400x300 is too small for the dashboard" -- \
    "$R" run two_disks --quiet --out frames --snapshot-every 1 --snapshot-size 400x300
  [ ! -e frames ] || fail "a refused --snapshot-size still created the run directory"
fi

# A packing cut off inside a number.
packing=$("$R" check n400 | python3 -c 'import json, sys; print(json.load(sys.stdin)["particles"]["packing"])')
head -c -3 "$packing" > cut.xyr
if [ -s cut.xyr ]; then
  lines=$(wc -l < cut.xyr)
  expect 2 "cut.xyr:$((lines + 1)): the last line .* has no newline: the file looks cut off" -- \
    "$R" run n400 --quiet --out cut --set particles.packing="$W/cut.xyr"
fi

# A preparation that fails still leaves a summary.json saying why.
expect 3 "error: the run failed: preparation did not reach rest" -- "$R" run two_disks --quiet --set prep.max_time=1 --out prep
python3 - prep/summary.json <<'PY' || fail "prep/summary.json: no status naming the failed preparation"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"].startswith("failed in preparation: preparation did not reach rest"), s["status"]
assert "checkpoint.bin" not in s["files"], s["files"]
PY

# Too few cycles for a rate: the reason, not "0 +- 0".
expect 0 "regime undetermined \(fewer than 4 cycles\)" -- "$R" run two_disks --cycles 2 --out few
grep -q "e+00 +- 0" err.log && fail "the undetermined regime still prints a rate: $(grep regime err.log)"

# --quiet: nothing on stderr when all goes well.
"$R" run two_disks --cycles 1 --quiet --out quiet > out.log 2> err.log || fail "quiet run failed"
[ ! -s err.log ] && [ ! -s out.log ] || fail "--quiet printed: $(cat out.log err.log)"
"$R" resume quiet --cycles 1 --quiet > out.log 2> err.log || fail "quiet resume failed"
[ ! -s err.log ] || fail "resume --quiet printed: $(cat err.log)"

# The command line: a word for a number, a misspelt option, a missing subcommand.
expect 2 "^error: --cycles: 'abc' is not a whole number: expected an integer in \[0, 100000000\]" -- \
  "$R" run two_disks --cycles abc
expect 2 "^error: --threads: '0' is out of range: expected an integer in \[1, 256\]" -- "$R" run two_disks --threads 0
expect 2 "'--cycels': did you mean --cycles\?" -- "$R" run two_disks --cycels 3
expect 2 "see \`ratchet run --help\`" -- "$R" run two_disks --cycels 3
expect 2 "'--jbos': did you mean --jobs\?" -- "$R" sweep x.json --out s --jbos 2
expect 2 "^error: A subcommand is required" -- "$R"
[ "$V" = - ] || expect 2 "'--frame': did you mean --frames\?" -- "$V" --frame 3
[ "$V" = - ] || expect 2 "^error: --height: '700' is out of range: expected an integer in \[800, 8192\]" -- \
  "$V" --width 1280 --height 700 --frames 1

[ $failures = 0 ] && echo "all agree" || { echo "$failures failure(s)"; exit 1; }
