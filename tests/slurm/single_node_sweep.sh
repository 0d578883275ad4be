#!/usr/bin/env bash
# Brings up a private single-node Slurm cluster (munged, slurmctld and slurmd from Debian's
# slurm-wlm, all state in a temporary folder, ports of its own), runs a small sweep through
# scripts/slurm-sweep.sh as a 3-task job array plus its merge job, and checks the merged
# runs.csv, summary.json and shard.json equal the single-process sweep's byte for byte.
# Exits 77 (CTest: skipped) with the reason when Slurm cannot start here.
#   tests/slurm/single_node_sweep.sh BUILD/magnav
set -uo pipefail
magnav=$(realpath "$1")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
src=$(cd "$here/../.." && pwd)
skip() { echo "SKIPPED: $*" >&2; exit 77; }
fail() { echo "FAILED: $*" >&2; for f in "$work"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; } >&2; done; exit 1; }

for p in munged mungekey slurmctld slurmd sbatch squeue scontrol; do
  command -v "$p" >/dev/null || skip "$p not installed (Debian: munge slurmctld slurmd slurm-client; scripts/setup.sh installs them)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd needs root to launch jobs as their user; run the tests as root (as CI does)"

work=$(mktemp -d /tmp/magnav-slurm-XXXXXX)
chmod 755 "$work"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT

# Two free TCP ports for slurmctld and slurmd.
read -r p1 p2 < <(python3 -c 'import socket
s=[socket.socket() for _ in range(2)]
[x.bind(("127.0.0.1",0)) for x in s]
print(*[x.getsockname()[1] for x in s])')

# munge: a key of our own, its socket in the work folder (munged insists on private dirs).
mkdir -p "$work/munge" && chmod 700 "$work/munge"
mungekey -c -k "$work/munge/munge.key" >/dev/null 2>&1 || skip "mungekey could not make a key"
chmod 400 "$work/munge/munge.key"
munged --force -S "$work/munge/munge.socket" --key-file="$work/munge/munge.key" --pid-file="$work/munge/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge/munged.seed" >/dev/null 2>&1 || skip "munged did not start: $(tail -2 "$work/munged.log" 2>/dev/null)"
pids+=("$(cat "$work/munge/munged.pid")")

host=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=magnavtest
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmctldPort=$p1
SlurmdPort=$p2
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 60); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "${state:-}" = idle ] || skip "the single-node cluster did not come up (node state '${state:-none}'): $(tail -3 "$work/slurmctld.log" "$work/slurmd.log" 2>/dev/null | tr '\n' ' ')"

cat >"$work/sweep.json" <<JSON
{"name": "slurm-test", "scenario": "$src/scenarios/paper-ir.json", "seeds": {"first": 1, "count": 4},
 "grid": {"environment.light_zone_lux": [500, 20000]}, "columns": ["status", "distance_mm", "overall.rmse_mm"]}
JSON
"$magnav" sweep "$work/sweep.json" --jobs 2 --out "$work/whole" >/dev/null 2>&1 || fail "single-process sweep"
MAGNAV_BIN=$magnav timeout 300 "$src/scripts/slurm-sweep.sh" "$work/sweep.json" 3 --out "$work/cluster" --wait \
  >"$work/submit.log" 2>&1 || fail "slurm-sweep.sh (see submit.log)"
for f in runs.csv summary.json shard.json; do
  cmp "$work/whole/$f" "$work/cluster/$f" || fail "$f: the merged sweep differs from the single-process sweep"
done
for i in 0 1 2; do [ -f "$work/cluster/shard-$i/shard.json" ] || fail "shard $i did not run as an array task"; done
echo "slurm: a 3-task array and its merge job gave the single-process sweep's bytes ($(($(wc -l <"$work/whole/runs.csv") - 1)) runs)"
