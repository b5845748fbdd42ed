#!/usr/bin/env bash
# A one-machine SLURM cluster for tests: munged, slurmctld and slurmd on localhost, every file
# (config, key, spool, logs, pid files, sockets) in one state folder, nothing under /etc.
#
#   slurm/local_cluster.sh start STATE_DIR   # prints the SLURM_CONF to export; waits until idle
#   slurm/local_cluster.sh stop STATE_DIR    # stops exactly the daemons that `start` started
#
# Needs root and Debian's slurm-wlm and munge; every folder above STATE_DIR must be traversable by
# the munge user. The ports (6817/6818 by default; override with
# SLURMCTLD_PORT / SLURMD_PORT) must be free: a second cluster on the same machine is refused.
set -euo pipefail

command=${1:-}
state=${2:-}
if [[ -z $command || -z $state ]]; then
  echo "usage: $0 start|stop STATE_DIR" >&2
  exit 2
fi
ctld_port=${SLURMCTLD_PORT:-6817}
slurmd_port=${SLURMD_PORT:-6818}

# Stops one daemon by the pid its pid file names, and only if that pid still runs the program
# we started (a recycled pid is left alone).
stop_daemon() {
  local pidfile=$1 program=$2 pid
  [[ -s $pidfile ]] || return 0
  pid=$(<"$pidfile")
  if [[ $pid =~ ^[0-9]+$ ]] && [[ "$(readlink "/proc/$pid/exe" 2>/dev/null)" == *"$program"* ]]; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$pidfile"
}

stop() {
  # Jobs first, so that slurmd does not leave their steps behind.
  if [[ -s $state/slurmctld.pid ]] && [[ -f $state/slurm.conf ]]; then
    SLURM_CONF=$state/slurm.conf scancel --quiet --user=root 2>/dev/null || true
  fi
  stop_daemon "$state/slurmd.pid" slurmd
  stop_daemon "$state/slurmctld.pid" slurmctld
  stop_daemon "$state/munge/munged.pid" munged
}

port_in_use() {
  # /proc/net/tcp lists listening sockets (state 0A) with the port in hex.
  local hex
  hex=$(printf '%04X' "$1")
  awk -v p=":$hex" '$2 ~ p"$" && $4 == "0A" {found=1} END {exit !found}' /proc/net/tcp /proc/net/tcp6
}

start() {
  for p in "$ctld_port" "$slurmd_port"; do
    if port_in_use "$p"; then
      echo "local_cluster: port $p is in use (another SLURM?); set SLURMCTLD_PORT / SLURMD_PORT" >&2
      exit 1
    fi
  done
  mkdir -p "$state"/{munge,spool/ctld,spool/d,log}
  chmod 755 "$state"
  # munged insists on its own key and socket folder, owned by the user it runs as.
  chown munge: "$state/munge"
  chmod 755 "$state/munge"  # clients need to reach the socket; the key itself is 0400
  dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
  chown munge: "$state/munge/munge.key"
  chmod 400 "$state/munge/munge.key"
  local socket=$state/munge/munge.socket
  runuser -u munge -- /usr/sbin/munged --key-file="$state/munge/munge.key" --socket="$socket" \
    --pid-file="$state/munge/munged.pid" --log-file="$state/munge/munged.log" \
    --seed-file="$state/munge/munged.seed"

  cat >"$state/slurm.conf" <<CONF
ClusterName=clogmaptest
SlurmctldHost=localhost
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$state/spool/ctld
SlurmdSpoolDir=$state/spool/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SchedulerType=sched/backfill
# Short intervals: the test waits on them.
SchedulerParameters=sched_interval=2
MinJobAge=300
KillWait=10
NodeName=localhost NodeHostname=$(hostname) CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$state/slurm.conf
  /usr/sbin/slurmctld -f "$SLURM_CONF"
  /usr/sbin/slurmd -f "$SLURM_CONF"
  for _ in $(seq 100); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qx idle; then
      echo "$SLURM_CONF"
      return 0
    fi
    sleep 0.2
  done
  echo "local_cluster: the node did not come up within 20 s; logs in $state/log" >&2
  sinfo >&2 || true
  stop
  exit 1
}

case $command in
  start) start ;;
  stop) stop ;;
  *) echo "usage: $0 start|stop STATE_DIR" >&2; exit 2 ;;
esac
