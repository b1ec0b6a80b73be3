#!/usr/bin/env bash
# After a sweep's job array (sbatch --dependency=afterany:ARRAY_JOB, queued by submit-sweep.sh):
# loads the result folders RESULTS/<sweep-id>-<i:03d>/ of every index into a running
# uavrecon-server over gRPC (`uavrecon import`; mission id = folder name, labels from
# labels.json, so `uavrecon sweep report SWEEP_ID` sees them). It imports the folders that
# exist, names the missing ones (a task that died before writing), and fails if any is missing.
#
#   sbatch --dependency=afterany:JOB deploy/slurm/import.sbatch SWEEP.json RESULTS SERVER [SWEEP_ID]
#SBATCH --job-name=uavrecon-import
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --output=uavrecon-import-%j.out
set -euo pipefail

usage="usage: import.sbatch SWEEP.json RESULTS SERVER [SWEEP_ID]"
sweep=${1:?$usage}
results=${2:?$usage}
server=${3:?$usage}
sweep_id=${4:-}
cli=${UAVRECON:-uavrecon}

if [ -z "$sweep_id" ]; then
  sweep_id=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["name"])' "$sweep")
fi
"$cli" health --server "$server" >/dev/null || { echo "uavrecon-import: server $server is not SERVING" >&2; exit 1; }
n=$("$cli" sweep count "$sweep")
folders=()
missing=0
for ((i = 0; i < n; i++)); do
  dir=$(printf '%s/%s-%03d' "$results" "$sweep_id" "$i")
  if [ -f "$dir/summary.json" ]; then
    folders+=("$dir")
  else
    echo "uavrecon-import: missing result folder $dir" >&2
    missing=$((missing + 1))
  fi
done
if [ ${#folders[@]} -gt 0 ]; then
  "$cli" import "${folders[@]}" --server "$server"
fi
echo "uavrecon-import: imported ${#folders[@]} of $n result folders of sweep $sweep_id into $server" >&2
[ "$missing" -eq 0 ]
