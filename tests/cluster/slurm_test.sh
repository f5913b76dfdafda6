#!/usr/bin/env bash
# The shipped Slurm job scripts (scripts/slurm/) on a real Slurm: a private one-node cluster of their
# own (scripts/slurm/private_slurm.sh: its own munged, slurmctld and slurmd, SLURM_CONF, ports and
# folders under a temporary folder; never a system Slurm). A dataset of 30 samples in 3 shards, one
# array task of which is suspended midway, cancelled (scancel) and submitted again with its merge
# (submit.sh), and a sweep of 4 points in 3 shards, merged by the dependent merge job (sbatch --wait):
# each merged folder is the unsharded run's, byte for byte (but provenance.json, which records times
# and command lines). Without slurm-wlm or munge the test fails, it does not skip.
# Usage: slurm_test.sh SM7SIM SOURCE_DIR WORK_DIR   (run as root: slurmd must be)
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: slurm_test.sh SM7SIM SOURCE_DIR WORK_DIR" >&2; exit 2; }
sm7sim=$(realpath "$1")
root=$(realpath "$2")
work=$3
slurm_sh=$root/scripts/slurm/private_slurm.sh
fail() { echo "slurm_test: $*" >&2; exit 1; }
for tool in sbatch scontrol scancel sinfo slurmctld slurmd munged mungekey; do
  command -v "$tool" >/dev/null ||
    fail "$tool is not installed: the test needs Debian's slurm-wlm and munge (scripts/setup.sh --tests)"
done

# The cluster's folder is short and under /tmp (munge's socket path has a length limit); WORK_DIR
# remembers it, so a run that was killed before its trap could run is stopped by the next one.
mkdir -p "$work"
if [ -s "$work/last-cluster" ]; then
  last=$(cat "$work/last-cluster")
  "$slurm_sh" stop "$last/cluster" || true
  rm -rf "$last"
fi
T=$(mktemp -d /tmp/sm7-slurm.XXXXXX)
echo "$T" >"$work/last-cluster"
cleanup() {
  local status=$?
  "$slurm_sh" stop "$T/cluster" || true
  if ((status)); then
    echo "slurm_test: failed; the jobs' and the daemons' logs end:" >&2
    tail -n 30 "$T"/log/* "$T"/cluster/log/* >&2 2>/dev/null || true
  fi
  rm -rf "$T"
  rm -f "$work/last-cluster"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

mkdir -p "$T/log"
cd "$T"
# A dataset that takes seconds: 30 samples of three 320 × 240 cameras, obstacles drawn.
cat >dataset.yaml <<SPEC
name: cluster
seed: 26
samples: 30
scene: $root/scenes/paper/no_obstacle.yaml
poses: {mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, 150]}
cameras: {position_jitter_mm: 20, fovy_scale: [0.95, 1.05], resolution_px: [320, 240]}
obstacles: {count: [0, 2], shapes: [box, sphere, cylinder], size_mm: [40, 120], distance_mm: [150, 500], occluded_share: 0.6}
SPEC
# A sweep of 4 points (one refused by the scenario loader) of a two-camera, five-step scene.
cp "$root/tests/data/small_scene.yaml" scene.yaml
cat >sweep.yaml <<'SPEC'
scenario: scene.yaml
trials: 1
parameters:
  - {key: cameras.count, values: [2, 3]}
  - {key: 'trajectory.approach_mm[2]', values: [142.3, 9999]}
SPEC

# Nothing of the caller's Slurm or of the scripts' settings leaks in (sbatch reads SBATCH_* options).
for v in $(compgen -e | grep -E '^(SBATCH|SLURM|SALLOC|SRUN)_'); do unset "$v"; done
unset TASKS AFTER KIND JOBS
eval "$("$slurm_sh" start "$T/cluster")"  # exports SLURM_CONF: every s* command below uses it
host=$(hostname -s)
[ "$(sinfo -h -n "$host" -o %T)" = idle ] || fail "the private node is not idle"

# The states of job $1's tasks, sorted, each once, on one line.
states() { scontrol show job -o "$1" | grep -o 'JobState=[A-Z_]*' | cut -d= -f2 | sort -u | paste -sd ' '; }
# Waits (60 s at most) until every task of job $1 has ended; prints their states.
wait_ended() {
  local s
  for _ in $(seq 600); do
    s=$(states "$1")
    if ! grep -qE 'PENDING|RUNNING|SUSPENDED|COMPLETING|CONFIGURING|REQUEUE|RESIZING|SIGNALING|STAGE_OUT' <<<"$s"; then
      echo "$s"
      return
    fi
    sleep 0.1
  done
  fail "job $1 has not ended after 60 s: $s"
}
complete_samples() { compgen -G "$1/samples/*/manifest.json" | wc -l; }

export SM7SIM=$sm7sim SHARDS=3 SM7_ARGS="--figures none" MERGE_ARGS="--figures none"
slurm=$root/scripts/slurm

# The dataset, unsharded, and in 3 shards on the cluster.
"$sm7sim" dataset dataset.yaml -o dataset-whole --figures none >/dev/null
export SPEC=$T/dataset.yaml SHARD_DIR=$T/dataset-shards OUT=$T/dataset-merged
array=$(sbatch --parsable --array=0-2 -o "$T/log/%x-%A_%a.out" "$slurm/dataset.sbatch")
# Task 1 midway: suspended once its first sample is complete, then cancelled. Its shard holds the
# samples 1, 4, …, 28 (10 of them).
# (the folder looked at every 20 ms, the task's state, an RPC, every 40th time: 60 s at most)
for i in $(seq 3000); do
  compgen -G "dataset-shards/1/samples/*/manifest.json" >/dev/null && break
  ((i % 40)) || grep -qE '^(PENDING|RUNNING)$' <<<"$(states "${array}_1")" ||
    fail "task 1 ended before it made a sample"
  sleep 0.02
done
scontrol suspend "${array}_1"
made=$(complete_samples dataset-shards/1)
((made >= 1 && made < 10)) || fail "task 1 was to be suspended midway, its shard holds $made of 10 samples"
scancel "${array}_1"
[ "$(wait_ended "${array}_1")" = CANCELLED ] || fail "task 1 is $(states "${array}_1"), not CANCELLED"
made=$(complete_samples dataset-shards/1)
((made < 10)) || fail "the cancelled task 1 completed its shard: it was not cancelled midway"
[ ! -e dataset-shards/1/summary.json ] || fail "the cancelled shard 1 holds its reports"
# Task 1 submitted again (submit.sh, TASKS=1), its merge after it and after the first array's
# tasks have ended (AFTER).
read -r again merge < <(TASKS=1 AFTER=$array "$slurm/submit.sh" dataset -o "$T/log/%x-%A_%a.out")
[ "$(wait_ended "$merge")" = COMPLETED ] || fail "the dataset's merge job is $(states "$merge")"
[ "$(wait_ended "$array")" = "CANCELLED COMPLETED" ] || fail "the array's tasks are $(states "$array")"
# The task submitted again resumed the folder: the samples complete before the cancel were kept.
grep -q "shard 1/3: $((10 - made)) samples made, $made already complete" "$T"/log/sm7-dataset-"${again}"_1.out ||
  fail "task 1 submitted again did not resume its folder ($made samples complete):" \
    "$(cat "$T"/log/sm7-dataset-"${again}"_1.out)"
diff -r -x provenance.json dataset-whole dataset-merged ||
  fail "the dataset merged from the Slurm shards differs from the unsharded run"
echo "slurm_test: dataset: 3 shards (task 1 cancelled with $made of 10 samples, submitted again) merged equal the unsharded run"

# The sweep, unsharded, and its shards by hand: the array, and the merge after it (sbatch --wait).
"$sm7sim" sweep sweep.yaml -o sweep-whole --figures none >/dev/null
export SPEC=$T/sweep.yaml SHARD_DIR=$T/sweep-shards OUT=$T/sweep-merged
array=$(sbatch --parsable --array=0-2 -o "$T/log/%x-%A_%a.out" "$slurm/sweep.sbatch")
KIND=sweep sbatch --wait --dependency="afterok:$array" -o "$T/log/%x-%j.out" "$slurm/merge.sbatch" \
  >/dev/null || fail "the sweep's merge job failed"
[ "$(wait_ended "$array")" = COMPLETED ] || fail "the sweep's array tasks are $(states "$array")"
diff -r -x provenance.json sweep-whole sweep-merged ||
  fail "the sweep merged from the Slurm shards differs from the unsharded run"
echo "slurm_test: sweep: 3 shards merged by the dependent job equal the unsharded run"
