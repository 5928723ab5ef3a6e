#!/usr/bin/env bash
# An output directory that cannot be created and a disk that fills up are a
# clear error (exit 1, the file and the OS reason named) that corrupts no
# earlier file: the run then resumes to the uninterrupted run's results.
# We run as root in CI, so permissions would not stop us: the failures used
# are a path under a regular file (ENOTDIR), /proc (no new entries), /dev/full
# (ENOSPC on every write) and, when mount is allowed, a tiny tmpfs.
#   bad_output.sh RATCHET WORKDIR
set -euo pipefail
R=$1 W=$2
rm -rf "$W" && mkdir -p "$W"
fail() { echo "FAIL: $*" >&2; exit 1; }
args=(n400 --quiet --set loading.t0=300 --set loading.cycles=3 --set output.checkpoint_every=1)
expect() {  # expect CODE PATTERN LOG -- command...
  local code=$1 pattern=$2 log=$3; shift 4
  set +e; "$@" 2>"$log"; local rc=$?; set -e
  [ $rc -eq "$code" ] || fail "exit $rc (expected $code) from $*: $(cat "$log")"
  grep -q -- "$pattern" "$log" || fail "no '$pattern' in the message of $*: $(cat "$log")"
}

"$R" run "${args[@]}" --out "$W/ref" 2>/dev/null || fail "reference run"

# Output directories that cannot be made.
touch "$W/a_file"
expect 1 "cannot create output directory '$W/a_file/run': Not a directory" "$W/notdir.log" -- \
  "$R" run "${args[@]}" --out "$W/a_file/run"
expect 1 "cannot create output directory '/proc/ratchet_run'" "$W/proc.log" -- "$R" run "${args[@]}" --out /proc/ratchet_run

# A full disk at a checkpoint: checkpoint.bin.tmp is /dev/full. The previous
# checkpoint and the rows before it stay as they were; resume completes.
dir=$W/full
"$R" run "${args[@]}" --cycles 1 --out "$dir" 2>/dev/null || fail "first cycle"
cp "$dir/checkpoint.bin" "$W/ckpt_before"; cp "$dir/cycles.csv" "$W/cycles_before"; cp "$dir/series.csv" "$W/series_before"
ln -s /dev/full "$dir/checkpoint.bin.tmp"
expect 1 "cannot write checkpoint '$dir/checkpoint.bin.tmp': No space left on device" "$W/devfull.log" -- \
  "$R" resume "$dir" --quiet --cycles 2
grep -q "is unchanged" "$W/devfull.log" || fail "the message does not say the checkpoint is kept: $(cat "$W/devfull.log")"
cmp "$W/ckpt_before" "$dir/checkpoint.bin" || fail "checkpoint.bin changed after a failed checkpoint"
cmp -n "$(stat -c %s "$W/cycles_before")" "$W/cycles_before" "$dir/cycles.csv" || fail "earlier cycles.csv rows changed"
cmp -n "$(stat -c %s "$W/series_before")" "$W/series_before" "$dir/series.csv" || fail "earlier series.csv rows changed"
[ ! -e "$dir/checkpoint.bin.tmp" ] || fail "the failed temporary file was left behind"
"$R" resume "$dir" --quiet --cycles 2 2>"$W/after_full.log" || fail "resume after the full disk: $(cat "$W/after_full.log")"
cmp "$W/ref/cycles.csv" "$dir/cycles.csv" || fail "cycles.csv after the full disk differs from the uninterrupted run"
cmp "$W/ref/series.csv" "$dir/series.csv" || fail "series.csv after the full disk differs"

# A full summary.json (written at the end) fails the same way and keeps the rest.
dir2=$W/full_summary
"$R" run "${args[@]}" --cycles 1 --out "$dir2" 2>/dev/null || fail "first cycle (2)"
rm "$dir2/summary.json"; ln -s /dev/full "$dir2/summary.json.tmp"
expect 1 "cannot write file '$dir2/summary.json.tmp': No space left on device" "$W/summary.log" -- \
  "$R" resume "$dir2" --quiet --cycles 1
"$R" resume "$dir2" --quiet --cycles 1 2>/dev/null || fail "resume after the full summary"
cmp "$W/ref/cycles.csv" "$dir2/cycles.csv" || fail "cycles.csv after the full summary differs"

# A real full file system, when this machine lets us mount one: the run stops
# at whichever write fails first, with the OS reason; copied to a roomy disk,
# it resumes to the uninterrupted results.
mnt=$W/tiny
mkdir -p "$mnt"
# Room for the first checkpoint and a few rows, not for the run.
room=$(( $(stat -c %s "$W/ref/checkpoint.bin") / 1024 + 16 ))k
if mount -t tmpfs -o size=$room tmpfs "$mnt" 2>/dev/null; then
  trap 'umount "$mnt" 2>/dev/null || true' EXIT
  set +e; "$R" run "${args[@]}" --out "$mnt/run" 2>"$W/tmpfs.log"; rc=$?; set -e
  [ $rc -eq 1 ] || fail "exit $rc on a full tmpfs: $(cat "$W/tmpfs.log")"
  grep -q "No space left on device" "$W/tmpfs.log" || fail "tmpfs message: $(cat "$W/tmpfs.log")"
  grep -q "continue with \`ratchet resume $mnt/run\`" "$W/tmpfs.log" || fail "no way on: $(cat "$W/tmpfs.log")"
  cp -r "$mnt/run" "$W/rescued"; umount "$mnt"; trap - EXIT
  rm -f "$W/rescued/"*.tmp
  "$R" resume "$W/rescued" --quiet 2>"$W/rescued.log" || fail "resume of the rescued run: $(cat "$W/rescued.log")"
  cmp "$W/ref/cycles.csv" "$W/rescued/cycles.csv" || fail "rescued cycles.csv differs"
  cmp "$W/ref/series.csv" "$W/rescued/series.csv" || fail "rescued series.csv differs"
  echo "tmpfs: $(head -c 300 "$W/tmpfs.log" | tr '\n' ' ')"
else
  echo "skipped the tmpfs case: mount is not permitted here"
fi
echo "ok: unwritable directories and full disks are named errors (exit 1); earlier files intact, resumes exact"
