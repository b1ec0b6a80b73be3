#!/usr/bin/env bash
# Submits a sweep to Slurm: a job array of sweep.sbatch with one task per mission, sized by
# `uavrecon sweep count`, and import.sbatch after it (afterany: failed missions are results too).
#
#   deploy/slurm/submit-sweep.sh SWEEP.json RESULTS SERVER [SWEEP_ID] [-- SBATCH_OPTION...]
#
# SERVER is the uavrecon-server the results are imported into (host:port, reachable from the
# compute nodes). Options after -- go to both sbatch calls (--partition, --account, ...); a
# %N suffix on the array limits tasks at once: UAVRECON_ARRAY_LIMIT=N. Logs go to
# RESULTS/slurm-logs/. Prints the two job ids: ARRAY_JOB IMPORT_JOB.
set -euo pipefail

usage="usage: submit-sweep.sh SWEEP.json RESULTS SERVER [SWEEP_ID] [-- SBATCH_OPTION...]"
here=$(cd "$(dirname "$0")" && pwd)
sweep=${1:?$usage}
results=${2:?$usage}
server=${3:?$usage}
shift 3
sweep_id=
if [ $# -gt 0 ] && [ "$1" != -- ]; then sweep_id=$1; shift; fi
if [ $# -gt 0 ] && [ "$1" = -- ]; then shift; fi
extra=("$@")
cli=${UAVRECON:-uavrecon}

sweep=$(cd "$(dirname "$sweep")" && pwd)/$(basename "$sweep")
mkdir -p "$results/slurm-logs"
results=$(cd "$results" && pwd)
n=$("$cli" sweep count "$sweep")
if [ "$n" -lt 1 ]; then
  echo "submit-sweep: $sweep has no missions" >&2
  exit 2
fi
array="0-$((n - 1))${UAVRECON_ARRAY_LIMIT:+%$UAVRECON_ARRAY_LIMIT}"

array_job=$(sbatch --parsable --array="$array" --output="$results/slurm-logs/sweep-%A_%a.out" \
  "${extra[@]}" "$here/sweep.sbatch" "$sweep" "$results" ${sweep_id:+"$sweep_id"})
array_job=${array_job%%;*}
import_job=$(sbatch --parsable --dependency="afterany:$array_job" \
  --output="$results/slurm-logs/import-%j.out" "${extra[@]}" \
  "$here/import.sbatch" "$sweep" "$results" "$server" ${sweep_id:+"$sweep_id"})
import_job=${import_job%%;*}
echo "submit-sweep: $n missions of $sweep: array job $array_job, import job $import_job" >&2
echo "$array_job $import_job"
