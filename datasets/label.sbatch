#!/bin/bash
# Labels a data set with `trigrasp label` as a Slurm job array, one task per shard.
#
#   sbatch --array=0-9 datasets/label.sbatch INPUT OUT [trigrasp label options]
#   trigrasp label --merge OUT        # once every task has ended (or: sbatch --dependency)
#
# Task i labels shard i+1 of the array's N tasks (trigrasp label reads SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT), on SLURM_CPUS_PER_TASK threads; the shards are balanced by triangle
# count and never write the same file, and a task that is cancelled or fails resumes where it
# stopped when it runs again. TRIGRASP names the trigrasp executable (default: trigrasp on PATH).
#SBATCH --job-name=trigrasp-label
#SBATCH --cpus-per-task=2
#SBATCH --output=trigrasp-label-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 INPUT OUT [trigrasp label options]" >&2
  exit 2
fi
input=$1
out=$2
shift 2
exec "${TRIGRASP:-trigrasp}" label "$input" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
