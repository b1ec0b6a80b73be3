#!/usr/bin/env bash
# Stops the cluster of deploy/slurm/start-cluster.sh DIR: slurmd, slurmctld, munged, each by
# its pid file in DIR (never by name: other clusters may run on the machine). Leaves DIR.
set -uo pipefail

dir=${1:?usage: stop-cluster.sh DIR}

stop() {  # stop NAME PIDFILE
  local pid
  [ -f "$2" ] || return 0
  pid=$(cat "$2")
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid"
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      echo "stop-cluster: $1 ($pid) still runs after 10 s: SIGKILL" >&2
      kill -KILL "$pid"
    fi
  fi
  rm -f "$2"
}

stop slurmd "$dir/run/slurmd.pid"
stop slurmctld "$dir/run/slurmctld.pid"
stop munged "$dir/munge/munged.pid"
