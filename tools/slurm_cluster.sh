#!/usr/bin/env bash
# A real single-node Slurm (Debian's slurmctld + slurmd, munge for authentication) in a folder of
# its own, for the suite's Slurm tests and for trying `--slurm` on one machine:
#   tools/slurm_cluster.sh start DIR   # prints "export SLURM_CONF=DIR/slurm.conf"
#   tools/slurm_cluster.sh stop DIR
# Nothing outside DIR: its own munge key and socket, state, spool, logs and free ports; the node
# is this machine with all its CPUs, one partition `vgrasp`. Runs as root (the test machines' user)
# or as any user (SlurmUser = that user).
set -euo pipefail
cmd=${1:?start or stop}
dir=$(realpath -m "${2:?state folder}")
conf=$dir/slurm.conf
stop() {
  if [ -f "$conf" ]; then
    SLURM_CONF=$conf scontrol shutdown >/dev/null 2>&1 || true
  fi
  for f in slurmctld.pid slurmd.pid; do
    [ -f "$dir/$f" ] && kill "$(cat "$dir/$f")" 2>/dev/null || true
  done
  [ -S "$dir/munge/munge.sock" ] && munged -s --socket="$dir/munge/munge.sock" >/dev/null 2>&1 || true
  for i in $(seq 50); do
    pgrep -f "$conf" >/dev/null 2>&1 || break
    sleep 0.1
  done
  return 0
}
if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$cmd" = start ] || { echo "slurm_cluster.sh: start or stop" >&2; exit 2; }
for p in slurmctld slurmd munged sbatch; do
  command -v "$p" >/dev/null || { echo "slurm_cluster.sh: $p missing (tools/setup.sh)" >&2; exit 1; }
done
mkdir -p "$dir"/{state,spool,log}
mkdir -p -m 700 "$dir/munge"
[ -f "$dir/munge/munge.key" ] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 2>/dev/null; chmod 600 "$dir/munge/munge.key"; }
env -u LD_PRELOAD munged -f --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.sock" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed"
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
host=$(uname -n | cut -d. -f1)  # what slurmd calls this node
user=$(id -un)
cat > "$conf" <<CONF
# Written by tools/slurm_cluster.sh: a single-node cluster in $dir
ClusterName=vgrasp
# Addresses given, not looked up: a machine whose own name is not in /etc/hosts (a fresh root,
# a container) still reaches its daemons.
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.sock
SlurmUser=$user
SlurmdUser=root
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=vgrasp Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
# slurmd 22.05 initialises a cgroup plugin even with proctrack/linuxproc and task/none, and its
# autodetection fails where no cgroup filesystem is mounted (a fresh root, some containers): pin
# cgroup/v1, which nothing here then uses.
cat > "$dir/cgroup.conf" <<CGROUP
CgroupPlugin=cgroup/v1
CGROUP
export SLURM_CONF=$conf
# The daemons without the caller's preloads (the sanitize preset preloads Mesa's driver into the
# tests; the jobs still get the submitter's environment from sbatch).
fail() {
  echo "slurm_cluster.sh: $1 did not start; its log:" >&2
  tail -20 "$dir/log/$1.log" >&2 2>/dev/null || true
  stop
  exit 1
}
env -u LD_PRELOAD slurmctld -c || fail slurmctld
env -u LD_PRELOAD slurmd -c || fail slurmd
for i in $(seq 100); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then
    echo "export SLURM_CONF=$conf"
    exit 0
  fi
  sleep 0.2
done
echo "slurm_cluster.sh: the node did not come up; logs in $dir/log" >&2
tail -5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
stop
exit 1
