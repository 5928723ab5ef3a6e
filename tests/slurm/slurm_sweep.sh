#!/usr/bin/env bash
# A single-node Slurm (Debian's slurm-wlm and munge) on localhost, started in a
# temporary directory, runs a tiny sweep emitted by `ratchet sweep --emit slurm`
# through `sbatch --wait`; the collect step runs as a Slurm job too; the table
# must list every run as finished. Stops only the
# daemons it started (their PIDs). Exit 77 (ctest SKIP) only when the packages
# are missing and cannot be installed.
#   usage: slurm_sweep.sh RATCHET_EXECUTABLE
set -u
RATCHET=$(readlink -f "$1")
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; dump_logs; exit 1; }

need=()
for b in munged mungekey slurmctld slurmd sbatch sinfo; do command -v "$b" > /dev/null || need+=("$b"); done
if [ ${#need[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ] && command -v apt-get > /dev/null; then
    echo "installing slurm-wlm and munge (missing: ${need[*]})"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge > /dev/null 2>&1 ||
      { apt-get update -qq > /dev/null 2>&1 &&
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge > /dev/null 2>&1; }
  fi
  for b in munged mungekey slurmctld slurmd sbatch sinfo; do
    command -v "$b" > /dev/null || skip "$b not found and the Debian packages slurm-wlm, munge cannot be installed here (scripts/setup.sh installs them)"
  done
fi

T=$(mktemp -d /tmp/ratchet_slurm.XXXXXX)
chmod 755 "$T"
PIDS=()
dump_logs() {
  for f in "$T"/munge/munged.log "$T"/slurmctld.log "$T"/slurmd.log "$T"/sweep/slurm/*.out; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 30 "$f"; }
  done
}
cleanup() {
  local p
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2> /dev/null; done
  for _ in $(seq 30); do
    local alive=0
    for p in "${PIDS[@]}"; do kill -0 "$p" 2> /dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  # slurmd ignores SIGTERM when munge went first: whatever is left gets SIGKILL
  for p in "${PIDS[@]}"; do kill -0 "$p" 2> /dev/null && kill -KILL "$p" 2> /dev/null; done
  rm -rf "$T"
}
trap cleanup EXIT

# munge: as user munge when we are root (the packaged key is munge's), else
# as ourselves with a key of our own. A private socket: nothing else is touched.
mkdir -p "$T/munge"
SOCK=$T/munge/munge.socket
MUNGE_ARGS=(-F --socket="$SOCK" --pid-file="$T/munge/munged.pid" --log-file="$T/munge/munged.log"
  --seed-file="$T/munge/munged.seed")
if [ "$(id -u)" = 0 ]; then
  id munge > /dev/null 2>&1 || skip "no user 'munge' (the munge package is broken)"
  [ -f /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key > /dev/null 2>&1
  chown munge:munge /etc/munge/munge.key 2> /dev/null
  chown -R munge:munge "$T/munge"
  chmod 755 "$T/munge"  # munged wants the socket's directory searchable by all
  runuser -u munge -- munged "${MUNGE_ARGS[@]}" --key-file=/etc/munge/munge.key > "$T/munged.out" 2>&1 &
  PIDS+=($!)
  SLURM_USER=root
else
  mungekey --create --keyfile="$T/munge/munge.key" > /dev/null 2>&1 || fail "mungekey could not create a key"
  chmod 755 "$T/munge"
  munged "${MUNGE_ARGS[@]}" --key-file="$T/munge/munge.key" > "$T/munged.out" 2>&1 &
  PIDS+=($!)
  SLURM_USER=$(id -un)
fi
for _ in $(seq 50); do [ -S "$SOCK" ] && break; sleep 0.1; done
[ -f "$T/munge/munged.pid" ] && PIDS+=("$(cat "$T/munge/munged.pid")")
munge --socket="$SOCK" -n | unmunge --socket="$SOCK" > /dev/null 2>&1 || fail "munge does not work (munge -n | unmunge)"

# Ports of our own, so that another test's Slurm on this machine does not answer.
BASE=$((20000 + ($$ % 20000)))
mkdir -p "$T/state" "$T/spool"
cat > "$T/slurm.conf" << EOF
ClusterName=ratchettest
SlurmctldHost=localhost
SlurmUser=$SLURM_USER
SlurmdUser=$SLURM_USER
SlurmctldPort=$BASE
SlurmdPort=$((BASE + 1))
AuthType=auth/munge
AuthInfo=socket=$SOCK
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
MailProg=/bin/true
ReturnToService=2
NodeName=localhost CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf
slurmctld -D -f "$SLURM_CONF" > "$T/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -N localhost -f "$SLURM_CONF" > "$T/slurmd.out" 2>&1 &
PIDS+=($!)
state=
for _ in $(seq 150); do
  state=$(sinfo -h -n localhost -o %t 2> /dev/null | head -1)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || fail "the node did not come up idle (state '$state')"
echo "slurm up: node localhost idle (ports $BASE, $((BASE + 1)))"

# Three runs of 60 disks, 2 cycles each.
cat > "$T/tiny.json" << 'EOF'
{"name": "slurmtiny",
 "base": {"particles": {"count": 60}, "loading": {"t0": 300, "cycles": 2},
          "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20, "energy": false}},
 "grid": {"loading.delta_sigma": [0.1, 0.2, 0.3]}}
EOF
"$RATCHET" sweep "$T/tiny.json" --out "$T/sweep" --emit slurm --slurm-option=--time=10 || fail "--emit slurm failed"
# sbatch --wait under our own deadline (a job pending forever must not hang
# the test past its ctest timeout, which would leave the daemons running).
wait_job() {
  sbatch --wait "$1" > "$T/sbatch.out" 2>&1 &
  local w=$! t0=$SECONDS
  while kill -0 $w 2> /dev/null; do
    if [ $((SECONDS - t0)) -gt 150 ]; then
      kill $w 2> /dev/null
      scancel --user="$(id -un)" 2> /dev/null
      cat "$T/sbatch.out"
      fail "$(basename "$1") did not finish within 150 s (squeue: $(squeue -h 2>&1 | head -3))"
    fi
    sleep 0.5
  done
  wait $w || { cat "$T/sbatch.out"; fail "$(basename "$1") failed"; }
  echo "$(basename "$1"): $(head -1 "$T/sbatch.out"), done after $((SECONDS - t0)) s"
}
wait_job "$T/sweep/slurm/array.sbatch"
wait_job "$T/sweep/slurm/collect.sbatch"
[ -f "$T/sweep/table.csv" ] || fail "no table.csv after the collect job"
rows=$(tail -n +2 "$T/sweep/table.csv" | wc -l)
finished=$(tail -n +2 "$T/sweep/table.csv" | grep -c ',finished,')
cat "$T/sweep/table.csv"
[ "$rows" = 3 ] || fail "table has $rows rows, expected 3"
[ "$finished" = 3 ] || fail "$finished of 3 runs finished"
for k in 0 1 2; do
  grep -q '"status": "finished"' "$T/sweep/runs/000$k/summary.json" || fail "run $k has no finished summary"
done
echo "PASS: 3 runs through sbatch --wait, table collected by a Slurm job"
