#!/bin/bash
# The merge of a sharded dataset or sweep, as a Slurm job submitted after the shards' array
# (sbatch --dependency=afterok:ARRAY_JOB_ID merge.sbatch; submit.sh does both): runs
#   $SM7SIM $KIND-merge $SHARD_DIR/0 … $SHARD_DIR/<SHARDS-1> -o $OUT $MERGE_ARGS
#   KIND        dataset or sweep (required)
#   SHARDS      the number of shards (required); SHARD_DIR their folders' folder (required)
#   OUT         the merged folder (required)
#   SM7SIM      the program (default: sm7sim on PATH)
#   MERGE_ARGS  more options of the merge command, split at spaces (e.g. --figures none)
# A variable missing (this script run outside Slurm has no SLURM_JOB_ID) exits 2 naming it; a shard
# folder or a sample missing fails the merge, which names it.
#SBATCH --job-name=sm7-merge
#SBATCH --open-mode=append
set -euo pipefail
need() {
  [ -n "${!1:-}" ] || { echo "merge.sbatch: $1 is not set: $2" >&2; exit 2; }
}
need SLURM_JOB_ID "run this script as a Slurm job, sbatch --dependency=afterok:<array job> merge.sbatch"
need KIND "dataset or sweep"
need SHARDS "the number of shards"
need SHARD_DIR "the folder of the shards' folders"
need OUT "the merged folder"
case $KIND in
  dataset | sweep) ;;
  *) echo "merge.sbatch: KIND: expected dataset or sweep, got '$KIND'" >&2; exit 2 ;;
esac
[[ $SHARDS =~ ^[1-9][0-9]*$ ]] || { echo "merge.sbatch: SHARDS: expected a count ≥ 1, got '$SHARDS'" >&2; exit 2; }
SM7SIM=${SM7SIM:-sm7sim}
command -v "$SM7SIM" >/dev/null || { echo "merge.sbatch: SM7SIM: '$SM7SIM' is not a program" >&2; exit 2; }
shards=()
for ((k = 0; k < SHARDS; ++k)); do shards+=("$SHARD_DIR/$k"); done
# shellcheck disable=SC2086  # MERGE_ARGS is a list of options
exec "$SM7SIM" "$KIND-merge" "${shards[@]}" -o "$OUT" ${MERGE_ARGS:-}
