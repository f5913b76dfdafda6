#!/bin/bash
# One shard of a dataset per task of a Slurm job array, each shard in a folder of its own
# (docs/datasets.md, "Slurm job arrays"): task K runs
#   $SM7SIM dataset $SPEC -o $SHARD_DIR/K --shard K/$SHARDS --jobs $JOBS $SM7_ARGS
# Submit the array 0..SHARDS-1 with the variables in the environment (sbatch passes it on), then
# merge.sbatch after it (KIND=dataset), or both at once with submit.sh. A task that failed, was
# cancelled or preempted is submitted again (--array=K): the command resumes its folder.
#   SPEC       the dataset spec (required)
#   SHARDS     the number of shards N (required: a task submitted again is an array of one)
#   SHARD_DIR  the folder of the shards' folders (required)
#   SM7SIM     the program (default: sm7sim on PATH)
#   JOBS       worker processes (default: the task's SLURM_CPUS_PER_TASK, else 1)
#   SM7_ARGS   more options of `sm7sim dataset`, split at spaces (e.g. --samples 500)
# A variable missing (this script run outside Slurm has no SLURM_ARRAY_TASK_ID) exits 2 naming it.
#SBATCH --job-name=sm7-dataset
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
# (sbatch runs a copy of this script, so it cannot source a neighbour: sweep.sbatch repeats this.)
need() {
  [ -n "${!1:-}" ] || { echo "dataset.sbatch: $1 is not set: $2" >&2; exit 2; }
}
need SLURM_ARRAY_TASK_ID "run this script as a Slurm job array, sbatch --array=0-<SHARDS-1> dataset.sbatch"
need SPEC "the dataset spec to make"
need SHARDS "the number of shards, the array's size"
need SHARD_DIR "the folder the shards' folders go in"
SM7SIM=${SM7SIM:-sm7sim}
command -v "$SM7SIM" >/dev/null || { echo "dataset.sbatch: SM7SIM: '$SM7SIM' is not a program" >&2; exit 2; }
k=$SLURM_ARRAY_TASK_ID
mkdir -p "$SHARD_DIR"
# shellcheck disable=SC2086  # SM7_ARGS is a list of options
exec "$SM7SIM" dataset "$SPEC" -o "$SHARD_DIR/$k" --shard "$k/$SHARDS" \
  --jobs "${JOBS:-${SLURM_CPUS_PER_TASK:-1}}" ${SM7_ARGS:-}
