#!/usr/bin/env bash
# One shard of a teleassist sweep as one task of a Slurm job array (submit it with scripts/slurm/submit.sh).
#   sbatch --array=1-N [--output=DIR/slurm/shard-%a.%A.log] sweep_array.sbatch PROGRAM SWEEP.yaml DIR N
# Task I runs `teleassist sweep SWEEP.yaml --shard I/N --out DIR --resume -j <its cores>`: the trials
# whose index mod N is I-1, on the cores Slurm gave it (--cpus-per-task). DIR must be on a file system
# every node sees; the shards write into it side by side (each trial under its own content-hash ID,
# renamed into place when finished), and --resume skips the trials already complete, so a task that
# is rerun (a resubmission, a requeue after a node failure) writes no trial twice.
# Exit status: the sweep's (0 all ran, 70 some trials failed: DIR/failed/ID.log; 130 interrupted).
#SBATCH --job-name=teleassist-sweep
#SBATCH --cpus-per-task=1
#SBATCH --ntasks=1
set -euo pipefail

if [ $# -ne 4 ]; then
  echo "usage: sbatch --array=1-N $0 PROGRAM SWEEP.yaml OUT-DIR N" >&2
  exit 64
fi
program=$1 sweep=$2 out=$3 shards=$4
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "sweep_array.sbatch: SLURM_ARRAY_TASK_ID is not set: submit it as a job array (--array=1-$shards)" >&2
  exit 64
fi

echo "shard ${SLURM_ARRAY_TASK_ID}/${shards} of $sweep on $(hostname -s) (job ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID}, ${SLURM_CPUS_PER_TASK:-1} core(s))"
exec "$program" sweep "$sweep" --shard "$((SLURM_ARRAY_TASK_ID))/$shards" --out "$out" --resume \
  -j "${SLURM_CPUS_PER_TASK:-1}"
