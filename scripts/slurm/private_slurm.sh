#!/usr/bin/env bash
# A private one-node Slurm for tests and measurements: its own munged, slurmctld and slurmd, every
# file (key, socket, slurm.conf, state, spool, logs, pid files) under DIR, its ports picked free at
# start. Never touches a system Slurm or munge: every Slurm command must be given
# SLURM_CONF=DIR/slurm.conf (`env` prints the line to export). Runs as root (slurmd must).
# Usage: scripts/slurm/private_slurm.sh start DIR   starts the daemons, waits for the node to be idle
#        scripts/slurm/private_slurm.sh stop DIR    stops the daemons DIR's pid files name
#        scripts/slurm/private_slurm.sh env DIR     prints `export SLURM_CONF=…`
set -euo pipefail

usage() { echo "private_slurm.sh: usage: private_slurm.sh start|stop|env DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$2

# Stops the daemon a pid file names (if it still runs), waiting up to 10 s before SIGKILL.
stop_pid_file() {
  local file=$1 pid
  [ -s "$file" ] || return 0
  pid=$(cat "$file")
  kill -0 "$pid" 2>/dev/null || return 0
  kill "$pid" 2>/dev/null || true
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null || true
}

case $action in
  stop)
    [ -d "$dir" ] || exit 0
    # Jobs still running are killed first (their steps would outlive slurmd), 10 s at most.
    if [ -s "$dir/run/slurmctld.pid" ] && kill -0 "$(cat "$dir/run/slurmctld.pid")" 2>/dev/null; then
      export SLURM_CONF=$dir/slurm.conf
      timeout 10 scancel --signal=KILL --full --user="$(id -un)" 2>/dev/null || true
      for _ in $(seq 100); do
        [ -n "$(timeout 5 squeue -h -t running,completing,suspended 2>/dev/null)" ] || break
        sleep 0.1
      done
    fi
    stop_pid_file "$dir/run/slurmd.pid"
    stop_pid_file "$dir/run/slurmctld.pid"
    stop_pid_file "$dir/run/munged.pid"
    exit 0 ;;
  env)
    echo "export SLURM_CONF=$(cd "$dir" && pwd)/slurm.conf"
    exit 0 ;;
  start) ;;
  *) usage ;;
esac

for tool in munged mungekey slurmctld slurmd sinfo scontrol; do
  command -v "$tool" >/dev/null || {
    echo "private_slurm.sh: $tool is not installed (Debian packages slurm-wlm and munge:" \
      "scripts/setup.sh --tests installs them)" >&2
    exit 1
  }
done
[ "$(id -u)" -eq 0 ] || { echo "private_slurm.sh: slurmd runs jobs as their users: start it as root" >&2; exit 1; }
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
# (munged's socket is a Unix socket: its path holds at most 107 bytes)
((${#dir} <= 80)) || { echo "private_slurm.sh: DIR: '$dir' is longer than 80 characters (munge's socket is under it): take a shorter one, e.g. mktemp -d /tmp/slurm.XXXXXX" >&2; exit 2; }
[ ! -e "$dir/slurm.conf" ] || { echo "private_slurm.sh: $dir already holds a slurm.conf: stop it and use a new folder" >&2; exit 2; }
mkdir -p "$dir"/{munge,run,log,state,spool}
# A start that fails stops what it started.
# shellcheck disable=SC2154  # (status is the trap's own)
trap 'status=$?; ((status == 0)) || "$0" stop "$dir"; exit $status' EXIT
chmod 700 "$dir" "$dir/munge"

# munge: a key of its own, its socket under DIR (the Slurm plugins reach it through AuthInfo).
mungekey --create --keyfile="$dir/munge/munge.key" 2>/dev/null ||
  { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none; }
chmod 600 "$dir/munge/munge.key"
munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
  --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
  --seed-file="$dir/munge/seed" --force

# Two free TCP ports, picked now (the kernel's choice for port 0).
read -r ctld_port slurmd_port < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')

host=$(hostname -s)
# The node as slurmd sees it (CPUs, sockets, cores, threads, RealMemory), from its first line.
node=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]*//')
cat > "$dir/slurm.conf" <<CONF
# A private one-node cluster (scripts/slurm/private_slurm.sh); everything under $dir.
ClusterName=sm7private
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/%n
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
KillWait=5
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host NodeAddr=127.0.0.1$node State=UNKNOWN
PartitionName=main Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF" -N "$host"

# The node idle within 30 s, or the logs' ends.
for _ in $(seq 300); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null || true)
  [ "$state" = idle ] && { echo "export SLURM_CONF=$SLURM_CONF"; exit 0; }
  sleep 0.1
done
echo "private_slurm.sh: the node is not idle after 30 s (state '${state:-none}'); the logs end:" >&2
tail -n 20 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" "$dir/log/munged.log" >&2 || true
exit 1
