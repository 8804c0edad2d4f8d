#!/bin/bash
# Labels a data set with `trigrasp label` as a Slurm job array, one task per shard.
#
#   sbatch --array=0-9 datasets/label.sbatch INPUT OUT [trigrasp label options]
#   trigrasp label --merge OUT        # once every task has ended (or: sbatch --dependency)
#
# Task i labels shard i+1 of the array's N tasks (trigrasp label reads SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT), on SLURM_CPUS_PER_TASK threads; the shards are balanced by estimated
# cost (longest first) and never write the same file, and a task that is cancelled or fails resumes where it
# stopped when it runs again. The trigrasp executable is $TRIGRASP when set, else trigrasp on
# PATH, else build/bin/trigrasp of the checkout this script is in (Slurm runs a copy of the
# script, so the checkout is found from the job's command, or from the folder sbatch ran in).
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
trigrasp_command() {
  if [ -n "${TRIGRASP:-}" ]; then echo "$TRIGRASP"; return; fi
  if command -v trigrasp >/dev/null 2>&1; then command -v trigrasp; return; fi
  local script="" candidate
  if [ -n "${SLURM_JOB_ID:-}" ] && command -v scontrol >/dev/null 2>&1; then
    script=$(scontrol show job "$SLURM_JOB_ID" 2>/dev/null | sed -n 's/^ *Command=\([^ ]*\).*/\1/p' | head -1)
  fi
  for candidate in ${script:+"$(dirname "$script")/../build/bin/trigrasp"} \
                   "$(dirname "$0")/../build/bin/trigrasp" \
                   ${SLURM_SUBMIT_DIR:+"$SLURM_SUBMIT_DIR/build/bin/trigrasp"}; do
    if [ -x "$candidate" ]; then echo "$candidate"; return; fi
  done
  echo "label.sbatch: no trigrasp: set TRIGRASP, put it on PATH, or build the checkout (./reproduce build)" >&2
  exit 2
}
command=$(trigrasp_command)
exec "$command" label "$input" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" "$@"
