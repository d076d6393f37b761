#!/usr/bin/env bash
# A one-node Slurm cluster on localhost for tests (munge, slurmctld, slurmd), every file under DIR
# (the recipe of docs/cohorts.md: proctrack/linuxproc, task/none, no accounting, private ports).
# Usage: slurm-cluster.sh start DIR   -> writes DIR/env (source it: SLURM_CONF, the PIDs' files)
#        slurm-cluster.sh stop DIR    -> TERM to the PIDs in DIR's pid files, KILL after 10 s
# SLURM_TEST_CPUS: the CPUs the node declares (default nproc; a test may oversubscribe).
# Needs root (SlurmUser=root) and Debian's slurmctld, slurmd, slurm-client, munge.
set -euo pipefail
action=${1:?usage: slurm-cluster.sh start|stop DIR}
dir=${2:?usage: slurm-cluster.sh start|stop DIR}

stop() {
  local pids=()
  for f in "$dir"/run/slurmd.pid "$dir"/run/slurmctld.pid "$dir"/munge/munged.pid; do
    [[ -s $f ]] && pids+=("$(cat "$f")")
  done
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for _ in $(seq 1 50); do
    local alive=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    ((alive)) || return 0
    sleep 0.2
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
}

if [[ $action == stop ]]; then
  stop
  exit 0
fi
[[ $action == start ]] || { echo "usage: slurm-cluster.sh start|stop DIR" >&2; exit 2; }
for tool in munged slurmctld slurmd sbatch scontrol; do
  command -v "$tool" >/dev/null || [[ -x /usr/sbin/$tool ]] || { echo "slurm-cluster: $tool not installed" >&2; exit 3; }
done
export PATH=$PATH:/usr/sbin
mkdir -p "$dir"/{munge,run,state,spool,log}
chmod 0755 "$dir" "$dir/munge"
key=$dir/munge/munge.key
dd if=/dev/urandom of="$key" bs=1024 count=1 status=none
chmod 0400 "$key"
socket=$dir/munge/munge.socket
munged --key-file="$key" --socket="$socket" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed" --force
# Private ports from the folder's name, so that two clusters on one machine do not meet.
base=$((20000 + $(cksum <<<"$dir" | cut -d' ' -f1) % 20000))
conf=$dir/slurm.conf
cat >"$conf" <<CONF
ClusterName=depvrtest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmctldPort=$base
SlurmdPort=$((base + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MailProg=/bin/true
SchedulerParameters=sched_interval=2
ReturnToService=2
# The node may declare more CPUs than it has (SLURM_TEST_CPUS): small test jobs oversubscribe it.
SlurmdParameters=config_overrides
NodeName=localhost NodeHostname=$(hostname -s) NodeAddr=127.0.0.1 CPUs=${SLURM_TEST_CPUS:-$(nproc)} RealMemory=20000
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$conf
slurmctld -f "$conf"
slurmd -f "$conf" -N localhost
for _ in $(seq 1 100); do
  if scontrol show node localhost 2>/dev/null | grep -qE "State=IDLE"; then
    echo "export SLURM_CONF=$conf" >"$dir/env"
    echo "slurm-cluster: up (SLURM_CONF=$conf)"
    exit 0
  fi
  sleep 0.2
done
echo "slurm-cluster: the node did not become idle in 20 s; logs in $dir/log" >&2
scontrol show node localhost >&2 || true
stop
exit 1
