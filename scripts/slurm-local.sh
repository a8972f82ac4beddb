#!/usr/bin/env bash
# A real single-node Slurm cluster on this machine, for `c3reg sweep --slurm` and its tests: Debian's munged,
# slurmctld and slurmd, on localhost only, with every file (config, keys, state, logs, sockets) in one private
# folder, so nothing in /etc is touched and a real cluster's configuration on the machine is never read.
#
#   scripts/slurm-local.sh start [DIR]    configure and start (a no-op when DIR's cluster already answers)
#   scripts/slurm-local.sh stop  [DIR]    stop the daemons
#   scripts/slurm-local.sh env   [DIR]    print the export line the Slurm commands need
#
# DIR defaults to $C3REG_SLURM_DIR, else /tmp/c3reg-slurm. Clients find the cluster through SLURM_CONF
# (DIR/slurm.conf): run `eval "$(scripts/slurm-local.sh env)"` before sbatch/squeue, or c3reg sweep --slurm.
# The ports are C3REG_SLURM_PORT and the one after it (default 16817, 16818), away from a real cluster's 6817/6818.
# Run as root, it takes jobs of every user; run as another user, that user's jobs only. Needs the packages
# slurm-wlm and munge (scripts/install-deps.sh).
set -euo pipefail

cmd=${1:-}
dir=$(realpath -m "${2:-${C3REG_SLURM_DIR:-/tmp/c3reg-slurm}}")  # absolute: the daemons run from /
port=${C3REG_SLURM_PORT:-16817}

usage() {
  echo "usage: $0 start|stop|env [DIR]" >&2
  exit 2
}

need() {
  command -v "$1" >/dev/null 2>&1 || {
    echo "slurm-local: $1 not found: install slurm-wlm and munge (scripts/install-deps.sh)" >&2
    exit 1
  }
}

# Stops the daemon whose pid file is $1, waiting for it to exit.
stop_pid_file() {
  local pid_file=$1 pid
  [ -f "$pid_file" ] || return 0
  pid=$(cat "$pid_file" 2>/dev/null || true)
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$pid_file"
}

cluster_answers() {
  SLURM_CONF="$dir/slurm.conf" timeout 3 sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'
}

start() {
  need munged
  need slurmctld
  need slurmd
  need sinfo
  if [ -f "$dir/slurm.conf" ] && cluster_answers; then
    echo "slurm-local: the cluster in $dir is up"
    return 0
  fi
  stop >/dev/null
  mkdir -p "$dir"/{munge,state,spool,log}
  chmod 0700 "$dir/munge"
  # A key of this cluster's own: credentials of another munged (a real cluster's) are never accepted here.
  if [ ! -f "$dir/munge/munge.key" ]; then
    dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
    chmod 0400 "$dir/munge/munge.key"
  fi
  munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"

  local host node_line user
  host=$(hostname -s)
  # As root, slurmd may start jobs as any user; as anyone else, the cluster runs that user's jobs only.
  user=$(id -un)
  # The node as slurmd sees it (CPUs, sockets, memory), so the controller accepts its registration.
  node_line=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]*/NodeName='"$host"' NodeAddr=127.0.0.1/')
  cat >"$dir/slurm.conf" <<EOF
# Written by scripts/slurm-local.sh: a single-node cluster on localhost for c3reg's tests.
ClusterName=c3reg-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/slurmd-%n
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# No cgroups: containers and CI machines rarely delegate them, and one node needs no isolation.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
# Each finished job's state and exit code, for c3reg sweep --status when sacct has no database.
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
# Jobs may start as soon as they are submitted, and a finished job is forgotten a minute later.
MinJobAge=60
SlurmdTimeout=60
$node_line State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -f "$SLURM_CONF"
  slurmd -f "$SLURM_CONF"
  local deadline=$((SECONDS + 30))
  while [ "$SECONDS" -lt "$deadline" ]; do
    if cluster_answers; then
      echo "slurm-local: up ($dir, partition 'local', $(sinfo -h -o '%c') CPUs); before sbatch or c3reg sweep --slurm:"
      echo "  export SLURM_CONF=$dir/slurm.conf"
      return 0
    fi
    sleep 0.5
  done
  echo "slurm-local: the cluster in $dir did not come up; its logs:" >&2
  tail -n 20 "$dir"/log/*.log >&2 || true
  exit 1
}

stop() {
  stop_pid_file "$dir/slurmd.pid"
  stop_pid_file "$dir/slurmctld.pid"
  stop_pid_file "$dir/munge/munged.pid"
  echo "slurm-local: stopped ($dir)"
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  env) echo "export SLURM_CONF=$dir/slurm.conf" ;;
  *) usage ;;
esac
