#!/usr/bin/env bash
# make slurm-test: a sweep through a real single-node Slurm, checked against the same sweep run
# by the server. Not part of `make test` (it installs and starts Slurm, and takes minutes).
#
#  1. start-cluster.sh: munge + slurmctld + slurmd, everything under WORK/cluster;
#  2. uavrecon-server on a free 127.0.0.1 gRPC port (HTTP on port 0), data in WORK/server-data;
#  3. submit-sweep.sh deploy/slurm/test-sweep.json (6 short missions) as sweep `slurm-test`:
#     a job array of `uavrecon sweep run-index`, then the dependent import job; wait for both;
#  4. the same sweep through the server: `uavrecon sweep submit --sweep-id server-test`, wait
#     for its 6 missions; a second submit must add none;
#  5. `uavrecon sweep report --json` of both ids: the per-point figures must be equal
#     (missions are deterministic per spec and seed; wall-clock figures are left out).
# A trap stops the server and the cluster by their pids. Prints PASS or FAIL and the wall time.
#
#   deploy/slurm/slurm-test.sh [--cluster-only]   (--cluster-only: steps 1 and a trivial job
#                                                  array with a dependent job, no uavrecon)
# UAVRECON / UAVRECON_SERVER_BIN name the binaries (default build/client, build/server);
# KEEP=1 keeps WORK (/tmp/uavrecon-slurm-test.*) after a pass; it is always kept after a failure.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
cli=${UAVRECON:-$repo/build/client/uavrecon}
server_bin=${UAVRECON_SERVER_BIN:-$repo/build/server/uavrecon-server}
sweep=$here/test-sweep.json
mode=full
case "${1:-}" in
  "") ;;
  --cluster-only) mode=cluster ;;
  *) echo "usage: slurm-test.sh [--cluster-only]" >&2; exit 2 ;;
esac

work=$(mktemp -d /tmp/uavrecon-slurm-test.XXXXXX)
chmod 755 "$work"
started=$(date +%s)
result=FAIL
server_pid=
jobs_submitted=()

log() { echo "slurm-test: $*" >&2; }

cleanup() {
  local status=$?
  set +e
  if [ ${#jobs_submitted[@]} -gt 0 ] && [ -n "${SLURM_CONF:-}" ]; then
    scancel "${jobs_submitted[@]}" 2>/dev/null
  fi
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid"
    for _ in $(seq 100); do kill -0 "$server_pid" 2>/dev/null || break; sleep 0.1; done
    kill -0 "$server_pid" 2>/dev/null && kill -KILL "$server_pid"
    wait "$server_pid" 2>/dev/null
  fi
  "$here/stop-cluster.sh" "$work/cluster"
  local took=$(( $(date +%s) - started ))
  if [ "$result" = PASS ] && [ "$status" -eq 0 ]; then
    if [ "${KEEP:-0}" = 1 ]; then log "kept $work"; else rm -rf "$work"; fi
    echo "slurm-test: PASS ($mode, ${took} s)"
    exit 0
  fi
  echo "slurm-test: FAIL ($mode, ${took} s); logs in $work" >&2
  echo "slurm-test: FAIL"
  exit 1
}
trap cleanup EXIT
trap 'exit 1' INT TERM

fail() { log "$*"; exit 1; }

# wait_jobs TIMEOUT_S JOB...: until no task of the jobs is pending or running.
wait_jobs() {
  local timeout=$1 deadline line active
  shift
  deadline=$(( $(date +%s) + timeout ))
  while :; do
    active=0
    for job in "$@"; do
      while read -r line; do
        case "$line" in
          *JobState=PENDING*|*JobState=RUNNING*|*JobState=CONFIGURING*|*JobState=COMPLETING*|*JobState=SUSPENDED*)
            active=$((active + 1)) ;;
        esac
      done < <(scontrol show job -o "$job" 2>/dev/null)
    done
    [ "$active" -eq 0 ] && return 0
    [ "$(date +%s)" -lt "$deadline" ] || fail "jobs $* still have $active tasks active after ${timeout} s"
    sleep 2
  done
}

# job_states JOB: one line per task, "TASK STATE EXIT" (TASK is - for a job that is no array).
job_states() {
  scontrol show job -o "$1" | awk '{
    task = "-"; state = "?"; code = "?"
    for (i = 1; i <= NF; i++) {
      eq = index($i, "="); key = substr($i, 1, eq - 1); value = substr($i, eq + 1)
      if (key == "ArrayTaskId") task = value
      else if (key == "JobState") state = value
      else if (key == "ExitCode") code = value
    }
    print task, state, code
  }'
}

log "work folder $work"
"$here/start-cluster.sh" "$work/cluster"
export SLURM_CONF=$work/cluster/etc/slurm.conf

if [ "$mode" = cluster ]; then
  mkdir -p "$work/trivial"
  # shellcheck disable=SC2016  # expanded by the task's shell
  array=$(sbatch --parsable --array=0-3 --output="$work/trivial/task-%a.out" \
    --wrap 'echo "task $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_JOB_ID"')
  after=$(sbatch --parsable --dependency="afterany:$array" --output="$work/trivial/after.out" \
    --wrap "cat $work/trivial/task-*.out")
  jobs_submitted=("$array" "$after")
  wait_jobs 120 "$array" "$after"
  job_states "$array"; job_states "$after"
  [ "$(job_states "$array" | grep -c ' COMPLETED 0:0$')" -eq 4 ] || fail "not all 4 array tasks COMPLETED"
  [ "$(grep -c '^task [0-3] of' "$work/trivial/after.out")" -eq 4 ] ||
    fail "the dependent job did not see the 4 tasks' output"
  result=PASS
  exit 0
fi

# ---- the full test
[ -x "$cli" ] || fail "no CLI at $cli (UAVRECON=...)"
[ -x "$server_bin" ] || fail "no server at $server_bin (UAVRECON_SERVER_BIN=...)"
"$cli" sweep run-index --help >/dev/null 2>&1 || fail "$cli has no \`sweep run-index\`"
n=$("$cli" sweep count "$sweep")
[ "$n" -eq 6 ] || fail "$sweep has $n missions, expected 6"

port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
address=127.0.0.1:$port
"$server_bin" --data-dir "$work/server-data" --grpc-address "$address" --http-address 127.0.0.1:0 \
  --workers 2 --grace-period-s 1 >"$work/server.log" 2>&1 &
server_pid=$!
for _ in $(seq 150); do
  "$cli" health --server "$address" >/dev/null 2>&1 && break
  kill -0 "$server_pid" 2>/dev/null || fail "uavrecon-server exited; see $work/server.log"
  sleep 0.2
done
"$cli" health --server "$address" >/dev/null || fail "uavrecon-server at $address is not SERVING after 30 s"
log "uavrecon-server $server_pid at $address"

# ---- Slurm: the job array, then the dependent import
t0=$(date +%s)
read -r array import < <(UAVRECON=$cli "$here/submit-sweep.sh" "$sweep" "$work/results" "$address" slurm-test)
jobs_submitted=("$array" "$import")
wait_jobs 1200 "$array" "$import"
log "Slurm: array job $array and import job $import ended after $(( $(date +%s) - t0 )) s"
job_states "$array" >&2
job_states "$import" >&2
[ "$(job_states "$array" | grep -c ' COMPLETED 0:0$')" -eq "$n" ] ||
  fail "not all $n array tasks COMPLETED with exit 0 (logs in $work/results/slurm-logs)"
[ "$(job_states "$import" | grep -c ' COMPLETED 0:0$')" -eq 1 ] ||
  fail "the import job did not complete (logs in $work/results/slurm-logs)"

count_missions() {  # count_missions SWEEP_ID [STATES...]: missions of the sweep (in those states)
  local id=$1
  shift
  "$cli" list --label "sweep=$id" --json --server "$address" |
    /usr/bin/python3 -c 'import json, sys
missions = json.load(sys.stdin).get("missions", [])
states = sys.argv[1:]
print(sum(1 for m in missions if not states or m.get("state") in states))' "$@"
}
[ "$(count_missions slurm-test SUCCEEDED)" -eq "$n" ] ||
  fail "the server holds $(count_missions slurm-test SUCCEEDED) SUCCEEDED missions labelled sweep=slurm-test, expected $n"

# ---- the same sweep through the server
t0=$(date +%s)
"$cli" sweep submit "$sweep" --sweep-id server-test --server "$address" >&2
deadline=$(( $(date +%s) + 1200 ))
while :; do
  ended=$(count_missions server-test SUCCEEDED FAILED CANCELLED 2>>"$work/poll.log") || ended=-1
  [ "$ended" -eq "$n" ] && break
  [ "$(date +%s)" -lt "$deadline" ] || fail "server-test: $ended of $n missions ended after 1200 s"
  sleep 3
done
log "server: $n missions ended after $(( $(date +%s) - t0 )) s"
[ "$(count_missions server-test SUCCEEDED)" -eq "$n" ] || fail "not all server-test missions SUCCEEDED"
"$cli" sweep submit "$sweep" --sweep-id server-test --server "$address" >&2 ||
  fail "a second sweep submit failed"
[ "$(count_missions server-test)" -eq "$n" ] || fail "a second sweep submit added missions"

# ---- the reports must agree
for id in slurm-test server-test; do
  "$cli" sweep report "$id" --server "$address" --json --out "$work/report-$id" >"$work/report-$id.json"
  if [ ! -s "$work/report-$id/report.csv" ] || [ ! -s "$work/report-$id/report.svg" ]; then
    fail "sweep report $id wrote no report.csv / report.svg"
  fi
done
/usr/bin/python3 - "$work/report-slurm-test.json" <<'PY' || fail "the slurm-test report is not 3 points x 2 succeeded runs"
import json, sys
points = json.load(open(sys.argv[1]))["points"]
print("slurm-test report:", [(p["point"], p["runs"], p["succeeded"]) for p in points], file=sys.stderr)
sys.exit(0 if len(points) == 3 and all(p["runs"] == 2 and p["succeeded"] == 2 for p in points) else 1)
PY
/usr/bin/python3 "$here/compare_reports.py" "$work/report-slurm-test.json" slurm-test \
  "$work/report-server-test.json" server-test || fail "the two reports differ"

result=PASS
