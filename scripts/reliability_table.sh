#!/usr/bin/env bash
# Runs every class of bad input against the ratchet CLI and prints the
# markdown table of docs/reliability.md: what was tried, the exit code and
# the first error line the user sees. Regenerate the table with
#   scripts/reliability_table.sh build/headless/ratchet > /tmp/table.md
set -uo pipefail
R=$(realpath "${1:-build/headless/ratchet}")
# The shipped scenes' folder, as this checkout names it: printed as "assets".
ASSETS=$(cd "$(dirname "$0")/.." && pwd)/assets
V=$(realpath "$(dirname "$R")/../viewer/app/ratchet-viewer" 2>/dev/null || true)
W=/tmp/ratchet_bad
rm -rf "$W" && mkdir -p "$W" && cd "$W"
ok_run=(n400 --quiet --set loading.t0=300 --set loading.cycles=2)
"$R" run "${ok_run[@]}" --out good >/dev/null 2>&1 || { echo "the good run failed" >&2; exit 1; }

row() {  # row CLASS WHAT -- command...
  local cls=$1 what=$2; shift 3
  "$@" >out.log 2>err.log; local rc=$?
  local msg
  msg=$(grep -m1 -E "error|Error|ERROR|interrupted|^[A-Z].*: " err.log || head -1 err.log)
  [ -n "$msg" ] || msg=$(head -1 out.log)
  msg=${msg//"$ASSETS"/assets}
  msg=${msg//|/\\|}
  printf '| %s | %s | %s | `` %s `` |\n' "$cls" "$what" "$rc" "$msg"
}
scene() { printf '%s' "$1" > scene.json; }

echo "| class | input | exit | what the user sees (first line of stderr) |"
echo "|---|---|---|---|"
scene '{"particles": {'; row scene "malformed JSON" -- "$R" run scene.json --quiet --out s1
scene ''; row scene "empty file" -- "$R" run scene.json --quiet --out s1
scene '[1, 2]'; row scene "not an object" -- "$R" run scene.json --quiet --out s1
scene '{"loading": {"delta_sgma": 0.3}}'; row scene "unknown key (typo)" -- "$R" run scene.json --quiet --out s1
scene '{"lodaing": {}}'; row scene "unknown section" -- "$R" run scene.json --quiet --out s1
scene '{"particles": {"count": "many"}}'; row scene "wrong type" -- "$R" run scene.json --quiet --out s1
scene '{"particles": 3}'; row scene "section not an object" -- "$R" run scene.json --quiet --out s1
scene '{"particles": {"count": 2.5}}'; row scene "non-integer count" -- "$R" run scene.json --quiet --out s1
scene '{"particles": {"radius_mean": -0.01}}'; row scene "negative radius" -- "$R" run scene.json --quiet --out s1
scene '{"loading": {"p0": 1e400}}'; row scene "number out of double range" -- "$R" run scene.json --quiet --out s1
scene '{"integration": {"dt": 1.0}}'; row scene "dt above the stability bound" -- "$R" run scene.json --quiet --out s1
scene '{"integration": {"integrator": "rk4"}}'; row scene "unknown enum value" -- "$R" run scene.json --quiet --out s1
scene '{"name": "../x"}'; row scene "unsafe name" -- "$R" run scene.json --quiet --out s1
row scene "no such file or shipped scene" -- "$R" run no_such_scene --quiet
row scene "a checkpoint given as the scene" -- "$R" run good/checkpoint.bin --quiet --out s1
row scene "a bad scene in the viewer (scripted)" -- "$V" scene.json --frames 1
row scene "ratchet check of the same" -- "$R" check scene.json
RATCHET_ASSETS=/nonexistent row scene "RATCHET_ASSETS not a directory" -- "$R" run two_disks --quiet
row "--set" "negative cycles" -- "$R" run two_disks --quiet --set loading.cycles=-1
row "--set" "unknown key" -- "$R" run two_disks --quiet --set loading.nosuch=1
row "--set" "no '='" -- "$R" run two_disks --quiet --set loading.delta_sigma
row "--set" "empty path part" -- "$R" run two_disks --quiet --set loading..p0=1
printf '0.1 0.2\n' > bad.xyr
row packing "line with two numbers" -- "$R" run two_disks --quiet --out p1 --set particles.packing="$W/bad.xyr"
printf 'box inf 1\n0.5 0.5 0.1\n' > bad2.xyr
row packing "infinite box" -- "$R" run two_disks --quiet --out p1 --set particles.packing="$W/bad2.xyr"
printf '0.1 0.1 0.01\n0.3 0.3 0.01\n0.5 0.5 0.01\n' > three.xyr
row packing "disk count differs from particles.count" -- "$R" run two_disks --quiet --out p1 --set particles.packing="$W/three.xyr"
head -c -3 "$("$R" check n400 | python3 -c 'import json, sys; print(json.load(sys.stdin)["particles"]["packing"])')" > cut.xyr
row packing "cut off inside a number" -- "$R" run n400 --quiet --out p1 --set particles.packing="$W/cut.xyr"
printf '0.1 0.2 0.01x\n' > junk.xyr
row packing "characters after a number" -- "$R" run two_disks --quiet --out p1 --set particles.packing="$W/junk.xyr"
row packing "missing file" -- "$R" run two_disks --quiet --out p1 --set particles.packing=/nonexistent.xyr
"$R" prepare two_disks --out two.xyr --quiet >/dev/null 2>&1
row prep "as_prepared from a text packing" -- "$R" run two_disks --quiet --out p1 --set particles.packing="$W/two.xyr" --set prep.start=as_prepared
"$R" prepare two_disks --out two.ckpt --quiet >/dev/null 2>&1
row prep "as_prepared at another P0" -- "$R" run two_disks --quiet --out p1 --set particles.packing="$W/two.ckpt" --set prep.start=as_prepared --set loading.p0=1e-3
row prep "prep.mu out of range" -- "$R" run two_disks --quiet --out p1 --set prep.mu=-0.5
row prep "a solid fraction no friction reaches" -- "$R" run n400 --quiet --out p1 --set prep.phi_target=0.95
cp -r good trunc; head -c 5000 good/checkpoint.bin > trunc/checkpoint.bin
row checkpoint "truncated" -- "$R" resume trunc --quiet
row checkpoint "truncated, to snapshot" -- "$R" snapshot trunc --out t.png --quiet
row checkpoint "truncated, to vortex" -- "$R" vortex trunc --quiet
row checkpoint "truncated, to the viewer" -- "$V" trunc --frames 1
cp -r good flip; python3 - flip/checkpoint.bin <<'PY'
import sys; p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); b[len(b) // 2] ^= 0x10; open(p, 'wb').write(b)
PY
row checkpoint "one bit flipped" -- "$R" resume flip --quiet
cp -r good other; python3 - other/checkpoint.bin <<'PY'
import sys, struct
p = sys.argv[1]; b = bytearray(open(p, 'rb').read())
n = struct.unpack_from('<Q', b, 12)[0]; b[20:20 + n] = b'9' * n   # the version text
h = 1469598103934665603
for c in b[:-8]: h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
b[-8:] = struct.pack('<Q', h); open(p, 'wb').write(b)
PY
row checkpoint "another version (resealed)" -- "$R" resume other --quiet
cp -r good fmt; python3 - fmt/checkpoint.bin <<'PY'
import sys; p = sys.argv[1]; b = bytearray(open(p, 'rb').read()); b[8] = 7; open(p, 'wb').write(b)
PY
row checkpoint "another format number" -- "$R" resume fmt --quiet
cp -r good garbage; head -c 4000 /dev/urandom > garbage/checkpoint.bin
row checkpoint "not a checkpoint" -- "$R" resume garbage --quiet
cp -r good shortcsv; head -c 100 good/cycles.csv > shortcsv/cycles.csv
row checkpoint "cycles.csv shorter than the checkpoint says" -- "$R" resume shortcsv --quiet
mkdir -p noprep; cp good/scene.json noprep/
row resume "killed before the first checkpoint" -- "$R" resume noprep --quiet
row resume "not a run directory" -- "$R" resume /tmp --quiet
row CLI "unknown option" -- "$R" run n400 --bogus
row CLI "misspelt option" -- "$R" run n400 --cycels 3
row CLI "--threads 0" -- "$R" run n400 --threads 0
row CLI "--cycles -3" -- "$R" run n400 --cycles -3
row CLI "--cycles abc" -- "$R" run n400 --cycles abc
row CLI "no subcommand" -- "$R"
row CLI "dashboard smaller than 960x600" -- "$R" snapshot good --view dashboard --size 400x300 --out d.png --quiet
row CLI "viewer window below 1280x800" -- "$V" --width 1024 --height 700 --frames 1
row CLI "--compare with a key the sample fixes" -- "$R" run n400 --quiet --compare contact.k_n=3e6 --out c1
row CLI "--compare with the scene's own value" -- "$R" run n400 --quiet --compare contact.tangential=classic --out c1
row CLI "snapshot --compare with a plot view" -- "$R" snapshot n400 --compare contact.mu=0.2 --view loop --out c.png --quiet
row output "existing run, no --force" -- "$R" run "${ok_run[@]}" --out good
touch afile
row output "directory under a regular file" -- "$R" run "${ok_run[@]}" --out afile/run
row output "directory in /proc" -- "$R" run "${ok_run[@]}" --out /proc/ratchet_run
cp -r good full; ln -s /dev/full full/checkpoint.bin.tmp
row output "full disk at a checkpoint (/dev/full)" -- "$R" resume full --quiet --cycles 1
mkdir -p tiny
if mount -t tmpfs -o size=160k tmpfs tiny 2>/dev/null; then
  row output "full file system (160 kB tmpfs)" -- "$R" run "${ok_run[@]}" --out tiny/run
  umount tiny
fi
row run "preparation does not reach rest" -- "$R" run two_disks --quiet --set prep.max_time=1 --out f1
printf '| run | (its summary.json) | | `` "status": %s `` |\n' \
  "$(python3 -c 'import json; print(json.dumps(json.load(open("f1/summary.json"))["status"]))' | sed 's/|/\\|/g')"
"$R" run two_disks --cycles 2 --out few >out.log 2>err.log; rc=$?
printf '| run | 2 cycles: too few for a rate | %s | `` %s `` |\n' "$rc" "$(grep -m1 regime err.log)"
"$R" run two_disks --cycles 1 --quiet --out q >out.log 2>err.log; rc=$?
printf '| run | --quiet, all well | %s | `` %s `` |\n' "$rc" "$(cat out.log err.log | wc -l) lines"
# SIGINT: the run stops at the next step, checkpoints mid-cycle, says how to go on.
"$R" run n400 --quiet --set loading.t0=30000 --set loading.cycles=2 --out int >out.log 2>err.log & pid=$!
while [ ! -f int/checkpoint.bin ]; do sleep 0.1; done; sleep 0.5; kill -INT $pid; wait $pid; rc=$?
printf '| signal | SIGINT during a cycle | %s | `` %s `` |\n' "$rc" "$(grep -m1 continue err.log)"
"$R" run n400 --quiet --set loading.t0=30000 --set loading.cycles=2 --out kill >/dev/null 2>&1 & pid=$!
while [ ! -f kill/checkpoint.bin ]; do sleep 0.1; done; sleep 0.5; kill -KILL $pid; wait $pid; rc=$?
row signal "SIGKILL, then resume (prints where it restarts)" -- "$R" resume kill --cycles 1
printf '| signal | (the SIGKILLed run itself) | %s | `(nothing: killed)` |\n' "$rc"
