#!/usr/bin/env bash
# A real single-node Slurm for tests: installs slurm-wlm and munge (once; idempotent), then runs
# munged, slurmctld and slurmd with everything under one folder:
#
#   deploy/slurm/start-cluster.sh DIR      then   export SLURM_CONF=DIR/etc/slurm.conf
#   deploy/slurm/stop-cluster.sh DIR
#
# DIR/etc      slurm.conf (its own ports, free ones), the munge key
# DIR/run      pid files and munge's socket
# DIR/spool    slurmctld state (owned by the slurm user), slurmd spool
# DIR/log      munged.log, slurmctld.log, slurmd.log
# Nothing in /etc/slurm, /etc/munge or /run is used, so this cluster does not meet another one
# on the machine. Needs root (it installs packages and starts slurmd, which runs jobs as their
# user). Returns once `sinfo` shows the node idle.
set -euo pipefail

dir=${1:?usage: start-cluster.sh DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)

if [ "$(id -u)" -ne 0 ]; then
  echo "start-cluster: must run as root (packages, slurmd)" >&2
  exit 1
fi

packages=(slurm-wlm munge)
missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "start-cluster: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ -f "$dir/run/slurmctld.pid" ] && kill -0 "$(cat "$dir/run/slurmctld.pid")" 2>/dev/null; then
  echo "start-cluster: a cluster already runs in $dir (stop-cluster.sh $dir first)" >&2
  exit 1
fi

# The slurm and munge users must reach their folders inside DIR.
chmod 755 "$dir"
for user in munge slurm; do
  if ! runuser -u "$user" -- test -x "$dir"; then
    echo "start-cluster: the $user user cannot enter $dir: a parent folder is closed (chmod o+x it)" >&2
    exit 1
  fi
done
mkdir -p "$dir/etc" "$dir/run" "$dir/log" "$dir/spool/slurmctld" "$dir/spool/slurmd" "$dir/munge"
chmod 755 "$dir/etc" "$dir/run" "$dir/log" "$dir/spool"
chown munge:munge "$dir/munge"
chmod 711 "$dir/munge"  # munged: the socket folder must be searchable by all
chown slurm:slurm "$dir/spool/slurmctld"
touch "$dir/log/slurmctld.log"
chown slurm:slurm "$dir/log/slurmctld.log"

# munge: its own key (1 KiB random, munge-owned, mode 400), socket, pid and log in DIR/munge.
if [ ! -s "$dir/munge/munge.key" ]; then
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
fi
chown munge:munge "$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
socket="$dir/munge/munge.socket"
runuser -u munge -- /usr/sbin/munged \
  --key-file="$dir/munge/munge.key" --socket="$socket" \
  --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed"
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
munge --socket="$socket" -n | unmunge --socket="$socket" >/dev/null

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
host=$(hostname)
# CPUs, cores and memory of this machine as slurmd sees them (its first line is the node).
node=$(slurmd -C | head -n 1 | sed 's/^NodeName=[^ ]* //')

cat > "$dir/etc/slurm.conf" <<CONF
# Written by deploy/slurm/start-cluster.sh for the cluster in $dir
ClusterName=uavrecon-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=slurm
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
StateSaveLocation=$dir/spool/slurmctld
SlurmdSpoolDir=$dir/spool/slurmd
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# Short for tests: a finished job's record is kept 5 minutes.
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 $node State=UNKNOWN
PartitionName=main Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
chmod 644 "$dir/etc/slurm.conf"
export SLURM_CONF="$dir/etc/slurm.conf"

# slurmctld drops to SlurmUser; -i ignores state left by an earlier cluster in DIR.
/usr/sbin/slurmctld -i
for _ in $(seq 100); do scontrol ping >/dev/null 2>&1 && break; sleep 0.1; done
/usr/sbin/slurmd
for _ in $(seq 150); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -n 1)
  [ "$state" = idle ] && break
  sleep 0.2
done
if [ "$state" != idle ]; then
  echo "start-cluster: the node is '$state', not idle, after 30 s; logs in $dir/log" >&2
  exit 1
fi
echo "start-cluster: node $host idle ($node); export SLURM_CONF=$SLURM_CONF" >&2
