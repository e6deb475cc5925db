#!/usr/bin/env bash
# A one-node Slurm cluster on this machine (Debian's slurm-wlm and munge), configured and started in
# a temporary folder, nothing in /etc changed: scripts/slurm-sweep.sh runs a 4-shard sweep, and the
# merged aggregates must equal a local single run byte for byte. Exit 77 (ctest: skipped) when
# slurm or munge is not installed or we are not root; the daemons are stopped by their pids.
#   tests/slurm/test_slurm_sweep.sh QUADLAB_BINARY
set -euo pipefail
quadlab="$(realpath "${1:?usage: $0 QUADLAB_BINARY}")"
repo="$(cd "$(dirname "$0")/../.." && pwd)"

skip() { echo "SKIP: $*"; exit 77; }
for tool in munged munge slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (apt-get install slurm-wlm munge; scripts/setup.sh does)"
done
[ "$(id -u)" -eq 0 ] || skip "the one-node cluster runs its daemons as root"

tmp="$(mktemp -d /tmp/quadlab-slurm.XXXXXX)"
cleanup() {
  local daemons=()
  for pidfile in "$tmp"/slurmd.pid "$tmp"/slurmctld.pid "$tmp"/munged.pid; do
    [ -s "$pidfile" ] && daemons+=("$(cat "$pidfile")")
  done
  for pid in "${daemons[@]}"; do kill "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do  # up to 5 s for them to go, so the next test finds the ports free
    local alive=0
    for pid in "${daemons[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$tmp"/*.log "$tmp"/out/*.log; do [ -f "$log" ] && { echo "--- $log"; tail -n 20 "$log"; }; done
  exit 1
}

# munge: its own key, socket, pid and log in $tmp.
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
munged --force --key-file="$tmp/munge.key" --socket="$tmp/munge.socket" --pid-file="$tmp/munged.pid" \
       --log-file="$tmp/munged.log" --seed-file="$tmp/munge.seed" 2>>"$tmp/munged.log" || fail "munged did not start"
munge -S "$tmp/munge.socket" -n | unmunge -S "$tmp/munge.socket" >/dev/null || fail "munge does not round-trip"

host="$(hostname -s)"
port=$((20000 + RANDOM % 20000))
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=quadlabtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SchedulerParameters=sched_interval=1
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/out"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 60); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && break
  sleep 0.5
done
[ "$(sinfo -h -o %T 2>/dev/null)" = idle ] || fail "the node is not idle: $(sinfo 2>&1)"

cat > "$tmp/sweep.json" <<'JSON'
{"base": {"scenario": "hover", "horizon": 400, "disturbance": {"enabled": true}},
 "grid": {"controller.R": [[1, 1], [10, 10]], "disturbance.magnitude": [0.5, 2]},
 "seeds": 6}
JSON
"$quadlab" sweep "$tmp/sweep.json" --jobs 2 > "$tmp/local.json" 2>/dev/null

read -r array merge < <("$repo/scripts/slurm-sweep.sh" --shards 4 --quadlab "$quadlab" "$tmp/sweep.json" "$tmp/out")
echo "submitted array $array, merge $merge"
for _ in $(seq 240); do
  [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h 2>/dev/null)" ] || fail "jobs still queued: $(squeue 2>&1)"
[ -f "$tmp/out/aggregates.json" ] || fail "the merge job wrote no aggregates"
[ "$(ls "$tmp"/out/rows-*.jsonl | wc -l)" -eq 4 ] || fail "not 4 shards of rows"
cmp "$tmp/local.json" "$tmp/out/aggregates.json" || fail "merged aggregates differ from the local run"
echo "PASS: 4 Slurm shards merged equal the local run ($(wc -c < "$tmp/local.json") bytes)"
