#!/usr/bin/env bash
# The Slurm path of `karc bench` for real (docs/bench.md): starts a one-node Slurm cluster
# on this machine from Debian's slurm-wlm and munge (its own key, socket, ports, state and
# logs in a temporary folder; every daemon started here and stopped by its pid), submits
# the job array of bench/slurm.sh for a tiny experiment, waits for the merge job, and
# compares the merged results with a local run of the same experiment.
# Usage: tests/cluster/slurm_test.sh KARC_BINARY
# Exit 0 passed, 1 failed, 77 skipped (services unavailable; the reason is printed).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
karc=$(realpath "$1")
skip() { echo "SKIPPED: $*"; exit 77; }

for tool in munged slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null || skip "$tool not found: install Debian's slurm-wlm and munge (scripts/install-deps.sh --test)"
done
[[ $(id -u) -eq 0 ]] || skip "slurmd must run as root to start jobs (running as uid $(id -u))"

tmp=$(mktemp -d /tmp/karc-slurm.XXXXXX)
chmod 700 "$tmp"
pids=()
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$tmp"
}
trap cleanup EXIT
logs() { for f in "$tmp"/*.log; do echo "--- $f"; tail -20 "$f"; done; }

# Ports of our own: the first free pair from a random start.
port=$((20000 + RANDOM % 20000))
while ss -ltn 2>/dev/null | grep -qE ":($port|$((port + 1)))\b"; do port=$((port + 2)); done

mkdir -p "$tmp/state" "$tmp/spool" "$tmp/munge"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
socket=$tmp/munge/munge.socket
munged --foreground --force --socket="$socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --seed-file="$tmp/munge/munged.seed" --log-file="$tmp/munged.log" \
  >"$tmp/munged.stderr.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S "$socket" ]] && break; sleep 0.1; done
[[ -S "$socket" ]] || { logs; skip "munged did not start"; }

host=$(hostname -s)
node=$(slurmd -C | head -1 | sed "s/^NodeName=[^ ]*/NodeName=$host/")
cat >"$tmp/slurm.conf" <<CONF
ClusterName=karctest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
$node State=UNKNOWN
PartitionName=karctest Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/slurmctld.stderr.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$tmp/slurmd.stderr.log" 2>&1 &
pids+=($!)
state=""
for _ in $(seq 100); do
  state=$(sinfo -h -o %T 2>/dev/null | head -1 || true)
  [[ "$state" == idle* ]] && break
  sleep 0.2
done
[[ "$state" == idle* ]] || { logs; skip "the one-node cluster did not come up (node state '${state:-none}')"; }
echo "one-node Slurm cluster up: $host, ports $port/$((port + 1))"

# The array of 4 shards and the merge job, then the same experiment locally.
out=$tmp/cluster
KARC=$karc "$here/../../bench/slurm.sh" "$here/tiny.yaml" "$out" 4 | tee "$tmp/submit.txt"
merge=$(sed -n 's/.*merge job \([0-9]*\).*/\1/p' "$tmp/submit.txt")
for _ in $(seq 600); do
  [[ -z "$(squeue -h 2>/dev/null)" ]] && break
  sleep 0.2
done
[[ -z "$(squeue -h)" ]] || { logs; echo "FAILED: jobs still queued after 120 s"; squeue; exit 1; }
cat "$out"/slurm-merge-"$merge".txt
[[ -f "$out/results.db" && -f "$out/report.html" && -f "$out/results.csv" ]] || {
  logs; cat "$out"/slurm-*.txt; echo "FAILED: the merge job wrote no results"; exit 1; }
ls "$out"/shard-*-of-4.db

"$karc" bench "$here/tiny.yaml" -o "$tmp/local" --jobs 2 >/dev/null
# key, kind, status, cost, makespan of every trial (CSV columns 2, 3, 14, 19, 20).
cols() { tail -n +2 "$1" | cut -d, -f2,3,14,19,20 | sort; }
if ! diff <(cols "$tmp/local/results.csv") <(cols "$out/results.csv"); then
  echo "FAILED: the merged cluster run differs from the local run"; exit 1
fi
echo "PASSED: $(($(wc -l <"$out/results.csv") - 1)) trials over 4 array tasks, merged, equal to the local run"
