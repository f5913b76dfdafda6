#!/usr/bin/env bash
# The Slurm job scripts (scripts/slurm/) run outside Slurm, or with a variable they need unset: each
# exits 2 naming the variable, and runs nothing (SM7SIM is a program that records being run). Needs no
# Slurm. Usage: job_scripts_test.sh SOURCE_DIR
set -euo pipefail
slurm=$(realpath "$1")/scripts/slurm
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
printf '#!/bin/sh\ntouch "%s/ran"\n' "$T" >"$T/sm7sim"
chmod +x "$T/sm7sim"
failures=0
# Runs script $1 (with its arguments, split at spaces) with the environment "${@:3}" (nothing else of
# Slurm's or the scripts' own) and expects exit 2 with a message naming $2.
expect_refused() {
  local script name=$2 err status=0
  read -ra script <<<"$1"
  shift 2
  err=$(env -i PATH="$PATH" SM7SIM="$T/sm7sim" "$@" bash "$slurm/${script[0]}" "${script[@]:1}" 2>&1) ||
    status=$?
  if [ "$status" -ne 2 ] || ! grep -q "$name" <<<"$err" || [ -e "$T/ran" ]; then
    echo "FAIL: ${script[*]} with $* gave status $status (expected 2 naming $name): $err" >&2
    failures=$((failures + 1))
  fi
  rm -f "$T/ran"
}
task=(SLURM_JOB_ID=7 SLURM_ARRAY_TASK_ID=1)
for kind in dataset sweep; do
  expect_refused "$kind.sbatch" SLURM_ARRAY_TASK_ID SPEC=s.yaml SHARDS=3 SHARD_DIR="$T/s"
  expect_refused "$kind.sbatch" "SPEC is not set" "${task[@]}" SHARDS=3 SHARD_DIR="$T/s"
  expect_refused "$kind.sbatch" "SHARDS is not set" "${task[@]}" SPEC=s.yaml SHARD_DIR="$T/s"
  expect_refused "$kind.sbatch" "SHARD_DIR is not set" "${task[@]}" SPEC=s.yaml SHARDS=3
  expect_refused "$kind.sbatch" "SM7SIM: '$T/none' is not a program" "${task[@]}" SPEC=s.yaml \
    SHARDS=3 SHARD_DIR="$T/s" SM7SIM="$T/none"
done
merge=(KIND=dataset SHARDS=3 SHARD_DIR="$T/s" OUT="$T/m")
expect_refused merge.sbatch SLURM_JOB_ID "${merge[@]}"
expect_refused merge.sbatch "KIND is not set" SLURM_JOB_ID=7 SHARDS=3 SHARD_DIR="$T/s" OUT="$T/m"
expect_refused merge.sbatch "OUT is not set" SLURM_JOB_ID=7 KIND=dataset SHARDS=3 SHARD_DIR="$T/s"
expect_refused merge.sbatch "KIND: expected dataset or sweep, got 'data'" SLURM_JOB_ID=7 KIND=data \
  SHARDS=3 SHARD_DIR="$T/s" OUT="$T/m"
expect_refused merge.sbatch "SHARDS: expected a count" SLURM_JOB_ID=7 KIND=sweep SHARDS=0 \
  SHARD_DIR="$T/s" OUT="$T/m"
expect_refused "submit.sh dataset" "SHARDS: expected a count" SPEC=s.yaml SHARD_DIR="$T/s" OUT="$T/m"
expect_refused "submit.sh dataset" "OUT is not set" SHARDS=3 SPEC=s.yaml SHARD_DIR="$T/s"
expect_refused "submit.sh data" "expected dataset or sweep" SHARDS=3 SPEC=s.yaml SHARD_DIR="$T/s" OUT="$T/m"
[ ! -e "$T/s" ] || { echo "FAIL: a refused script made $T/s" >&2; failures=$((failures + 1)); }
# The check itself can fail: a task with every variable runs the program (status 0).
if ! env -i PATH="$PATH" SM7SIM="$T/sm7sim" "${task[@]}" SPEC=s.yaml SHARDS=3 SHARD_DIR="$T/s" \
  bash "$slurm/dataset.sbatch" || [ ! -e "$T/ran" ]; then
  echo "FAIL: dataset.sbatch with every variable did not run SM7SIM" >&2
  failures=$((failures + 1))
fi
((failures == 0)) || exit 1
echo "job scripts: every missing variable named, exit 2, nothing run"
