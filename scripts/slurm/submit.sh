#!/usr/bin/env bash
# Submits a sharded dataset or sweep to Slurm: the job array of its shards (dataset.sbatch or
# sweep.sbatch; tasks 0..SHARDS-1, or those TASKS names, to submit some again) and the merge
# (merge.sbatch) after it, and prints both job ids (`ARRAY MERGE` on stdout). The scripts' variables
# come from the environment (SPEC, SHARDS, SHARD_DIR, OUT, SM7SIM, JOBS, SM7_ARGS, MERGE_ARGS:
# docs/datasets.md); sbatch's own options follow the kind and go to both jobs
# (e.g. --partition=cpu --time=02:00:00).
#   scripts/slurm/submit.sh dataset|sweep [SBATCH OPTIONS…]
# The merge runs once every task of this array has ended, and only if each succeeded
# (afterok); otherwise it stays pending (DependencyNeverSatisfied): cancel it and submit the failed
# tasks again with TASKS=… and AFTER=<the first array's job id>: their merge then waits for the
# first array's tasks to end as well (afterany), and merges every shard.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
kind=${1:-}
case $kind in
  dataset | sweep) shift ;;
  *) echo "submit.sh: expected dataset or sweep as the first argument, got '$kind'" >&2; exit 2 ;;
esac
[[ ${SHARDS:-} =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: SHARDS: expected a count ≥ 1, got '${SHARDS:-}'" >&2; exit 2; }
for v in SPEC SHARD_DIR OUT; do
  [ -n "${!v:-}" ] || { echo "submit.sh: $v is not set (see $here/$kind.sbatch and merge.sbatch)" >&2; exit 2; }
done
command -v sbatch >/dev/null || { echo "submit.sh: sbatch is not installed" >&2; exit 1; }
tasks=${TASKS:-0-$((SHARDS - 1))}
array=$(sbatch --parsable --array="$tasks" "$@" "$here/$kind.sbatch")
array=${array%%;*}  # (--parsable prints ID or ID;CLUSTER)
after=afterok:$array
[ -z "${AFTER:-}" ] || after=afterany:$AFTER,$after
merge=$(KIND=$kind sbatch --parsable --dependency="$after" "$@" "$here/merge.sbatch")
echo "submit.sh: $kind shards $tasks of $SHARDS: job $array; the merge into $OUT: job ${merge%%;*}" >&2
echo "$array ${merge%%;*}"
