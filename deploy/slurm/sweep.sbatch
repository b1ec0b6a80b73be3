#!/usr/bin/env bash
# One mission of a sweep per array task: task I runs `uavrecon sweep run-index SWEEP --index I`
# embedded (no server) and writes RESULTS/<sweep-id>-<I:03d>/. Submit it with submit-sweep.sh,
# which sizes the array from `uavrecon sweep count` and queues import.sbatch after it, or by hand:
#
#   sbatch --array=0-$(( $(uavrecon sweep count SWEEP.json) - 1 )) deploy/slurm/sweep.sbatch SWEEP.json RESULTS [SWEEP_ID]
#
# The CLI is $UAVRECON (sbatch passes the submitting shell's environment), else `uavrecon` on
# PATH. Exit codes are the CLI's: 0 ok, 3 the mission failed (its folder is still written),
# 2 bad input.
#SBATCH --job-name=uavrecon-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=3G
#SBATCH --output=uavrecon-sweep-%A_%a.out
set -euo pipefail

sweep=${1:?usage: sweep.sbatch SWEEP.json RESULTS [SWEEP_ID]}
results=${2:?usage: sweep.sbatch SWEEP.json RESULTS [SWEEP_ID]}
sweep_id=${3:-}
index=${SLURM_ARRAY_TASK_ID:?sweep.sbatch runs as a job array: sbatch --array=0-N-1}
cli=${UAVRECON:-uavrecon}

args=(sweep run-index "$sweep" --index "$index" --out "$results")
if [ -n "$sweep_id" ]; then args+=(--sweep-id "$sweep_id"); fi
echo "uavrecon-sweep: task $index of job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname): $cli ${args[*]}" >&2
exec "$cli" "${args[@]}"
