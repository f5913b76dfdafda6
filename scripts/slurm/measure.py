#!/usr/bin/env python3
"""What a sharded dataset costs on Slurm, measured on a private one-node cluster
(scripts/slurm/private_slurm.sh), into OUTDIR/slurm_measure.json:

- the dataset of tests/cluster/slurm_test.sh (SAMPLES samples, three 320 x 240 cameras) made by
  one direct run, and as a job array of N = 1, 2, 3 shards (dataset.sbatch, one CPU a task): wall
  time from the first sbatch to the last task's end, images/s, and whether the merge equals the
  direct run (diff -r, but provenance.json);
- `dataset-merge` of that dataset's 3 shards, and of one BIG_SAMPLES samples large, against the
  dataset's size on disk;
- the overhead of a Slurm task: submit-to-end of a trivial task (`true`), and of a one-sample shard
  against the same command run directly; sm7sim's start-up alone (`sm7sim --help`), and a one-sample
  run, which is start-up, scene build and one sample.

Times are wall clock (time.monotonic), each Slurm job's end seen by polling scontrol every POLL s.
Usage: scripts/slurm/measure.py OUTDIR [--sm7sim build/sm7sim] [--samples 30] [--big-samples 90]
       [--repeats 5]   (as root: slurmd must be)
"""
import argparse
import datetime
import json
import os
import platform
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
POLL = 0.05
ACTIVE = {"PENDING", "RUNNING", "SUSPENDED", "COMPLETING", "CONFIGURING", "REQUEUED",
          "RESIZING", "SIGNALING", "STAGE_OUT"}


def spec_text(samples):
    return f"""name: cluster
seed: 26
samples: {samples}
scene: {ROOT}/scenes/paper/no_obstacle.yaml
poses: {{mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, 150]}}
cameras: {{position_jitter_mm: 20, fovy_scale: [0.95, 1.05], resolution_px: [320, 240]}}
obstacles: {{count: [0, 2], shapes: [box, sphere, cylinder], size_mm: [40, 120], distance_mm: [150, 500], occluded_share: 0.6}}
"""


def run(cmd, **kw):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, **kw)


def timed(cmd, **kw):
    t = time.monotonic()
    run(cmd, **kw)
    return time.monotonic() - t


def states(job):
    out = subprocess.run(["scontrol", "show", "job", "-o", job], check=True, text=True,
                         capture_output=True).stdout
    return [w.split("=", 1)[1] for w in out.split() if w.startswith("JobState=")]


def wait_ended(job, timeout_s=600):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        s = states(job)
        if s and not ACTIVE.intersection(s):
            if set(s) != {"COMPLETED"}:
                sys.exit(f"measure: job {job} ended {sorted(set(s))}")
            return
        time.sleep(POLL)
    sys.exit(f"measure: job {job} has not ended after {timeout_s} s")


def sbatch(args, env):
    out = subprocess.run(["sbatch", "--parsable"] + args, check=True, text=True,
                         capture_output=True, env=env).stdout
    return out.strip().split(";")[0]


def same(a, b):
    return subprocess.run(["diff", "-rq", "-x", "provenance.json", a, b],
                          stdout=subprocess.DEVNULL).returncode == 0


def size_bytes(path):
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(path) for f in fs)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("outdir")
    p.add_argument("--sm7sim", default=os.path.join(ROOT, "build", "sm7sim"))
    p.add_argument("--samples", type=int, default=30)
    p.add_argument("--big-samples", type=int, default=90)
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    sm7sim = os.path.abspath(a.sm7sim)
    if not os.access(sm7sim, os.X_OK):
        sys.exit(f"measure: --sm7sim: '{sm7sim}' is not a program")
    for tool in ("sbatch", "scontrol", "slurmctld", "slurmd", "munged"):
        if not shutil.which(tool):
            sys.exit(f"measure: {tool} is not installed (slurm-wlm, munge: scripts/setup.sh --tests)")
    os.makedirs(a.outdir, exist_ok=True)
    work = tempfile.mkdtemp(prefix="sm7-measure.", dir="/tmp")
    cluster = os.path.join(work, "cluster")
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    try:
        out = subprocess.run([os.path.join(HERE, "private_slurm.sh"), "start", cluster],
                             check=True, text=True, capture_output=True).stdout
        env = dict(os.environ, SLURM_CONF=out.strip().split("=", 1)[1])
        os.environ["SLURM_CONF"] = env["SLURM_CONF"]
        result = measure(a, sm7sim, work, env)
    finally:
        subprocess.run([os.path.join(HERE, "private_slurm.sh"), "stop", cluster])
        shutil.rmtree(work, ignore_errors=True)
    path = os.path.join(a.outdir, "slurm_measure.json")
    with open(path, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    print(f"measure: {path}")


def measure(a, sm7sim, work, env):
    cams = 3
    spec = os.path.join(work, "dataset.yaml")
    with open(spec, "w") as f:
        f.write(spec_text(a.samples))
    images = a.samples * cams
    log = os.path.join(work, "log")
    os.makedirs(log)
    result = {
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(),
                    "load_average_before": list(os.getloadavg())},
        "commit": subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], text=True,
                                 capture_output=True).stdout.strip() or None,
        "sm7sim": sm7sim,
        "poll_interval_s": POLL,
        "what": {
            "direct": "one sm7sim dataset run of the whole dataset, no Slurm",
            "slurm_array": "dataset.sbatch as an array of N tasks of one CPU each: the first sbatch to "
                           "the last task's end seen in scontrol; then dataset-merge of the N shards, "
                           "run directly, and whether it equals the direct run (diff -r, but "
                           "provenance.json)",
            "merge": "dataset-merge of 3 shards, run directly, against the merged folder's bytes",
            "task_overhead": "submit-to-end of `sbatch --wrap true`; a one-sample shard through "
                             "dataset.sbatch against the same run directly; `sm7sim --help` (start-up); "
                             "startup_and_scene_build_s: the one-sample run less per_sample_s, the "
                             "direct run's time per sample beyond the first",
        },
        "dataset": {"samples": a.samples, "cameras": cams, "images": images,
                    "resolution_px": [320, 240]},
    }
    whole = os.path.join(work, "whole")
    t = timed([sm7sim, "dataset", spec, "-o", whole, "--figures", "none", "--jobs", "1"])
    result["direct"] = {"jobs": 1, "wall_s": t, "images_per_s": images / t}
    t = timed([sm7sim, "dataset", spec, "-o", os.path.join(work, "whole2"), "--figures", "none",
               "--jobs", str(os.cpu_count())])
    result["direct_all_cpus"] = {"jobs": os.cpu_count(), "wall_s": t, "images_per_s": images / t}

    sharded = []
    for n in (1, 2, 3):
        shard_dir = os.path.join(work, f"shards-{n}")
        e = dict(env, SM7SIM=sm7sim, SPEC=spec, SHARDS=str(n), SHARD_DIR=shard_dir, JOBS="1",
                 SM7_ARGS="--figures none")
        t0 = time.monotonic()
        job = sbatch([f"--array=0-{n - 1}", "--cpus-per-task=1", "-o", f"{log}/%x-%A_%a.out",
                      os.path.join(HERE, "dataset.sbatch")], e)
        wait_ended(job)
        t = time.monotonic() - t0
        merged = os.path.join(work, f"merged-{n}")
        tm = timed([sm7sim, "dataset-merge"] + [os.path.join(shard_dir, str(k)) for k in range(n)] +
                   ["-o", merged, "--figures", "none"])
        sharded.append({"shards": n, "cpus_per_task": 1, "jobs": 1, "wall_s": t, "images_per_s": images / t, "merge_wall_s": tm,
                        "merged_equals_direct": same(whole, merged)})
    result["slurm_array"] = sharded

    # The merge against the dataset's size: this dataset's 3 shards, and a bigger one's.
    merges = [{"samples": a.samples, "images": images, "bytes": size_bytes(whole),
               "wall_s": sharded[2]["merge_wall_s"]}]
    if a.big_samples > 0:
        big = os.path.join(work, "big.yaml")
        with open(big, "w") as f:
            f.write(spec_text(a.big_samples))
        for k in range(3):
            run([sm7sim, "dataset", big, "-o", os.path.join(work, "big", str(k)), "--shard", f"{k}/3",
                 "--figures", "none", "--jobs", str(os.cpu_count())])
        bigout = os.path.join(work, "big-merged")
        tm = timed([sm7sim, "dataset-merge"] + [os.path.join(work, "big", str(k)) for k in range(3)] +
                   ["-o", bigout, "--figures", "none"])
        merges.append({"samples": a.big_samples, "images": a.big_samples * cams,
                       "bytes": size_bytes(bigout), "wall_s": tm})
    result["merge"] = merges

    # The overhead of one task: a trivial one, and a one-sample shard against the same run directly.
    trivial = []
    for _ in range(a.repeats):
        t0 = time.monotonic()
        wait_ended(sbatch(["-o", "/dev/null", "--wrap", "true"], env))
        trivial.append(time.monotonic() - t0)
    one_slurm, one_direct, startup = [], [], []
    e = dict(env, SM7SIM=sm7sim, SPEC=spec, SHARDS="1", JOBS="1",
             SM7_ARGS="--figures none --samples 1")
    for i in range(a.repeats):
        t0 = time.monotonic()
        e["SHARD_DIR"] = os.path.join(work, f"one-slurm-{i}")
        wait_ended(sbatch(["--array=0", "-o", "/dev/null", os.path.join(HERE, "dataset.sbatch")], e))
        one_slurm.append(time.monotonic() - t0)
        one_direct.append(timed([sm7sim, "dataset", spec, "-o", os.path.join(work, f"one-{i}"),
                                 "--samples", "1", "--figures", "none", "--jobs", "1"]))
        startup.append(timed([sm7sim, "--help"]))
    per_sample = (result["direct"]["wall_s"] - statistics.median(one_direct)) / (a.samples - 1)
    result["task_overhead"] = {
        "trivial_task_submit_to_end_s": trivial,
        "trivial_task_median_s": statistics.median(trivial),
        "one_sample_shard_slurm_s": one_slurm,
        "one_sample_direct_s": one_direct,
        "slurm_overhead_median_s": statistics.median(one_slurm) - statistics.median(one_direct),
        "sm7sim_help_s": startup,
        "sm7sim_startup_median_s": statistics.median(startup),
        # a one-sample run less one sample's share of the direct run: start-up and scene build
        "per_sample_s": per_sample,
        "startup_and_scene_build_s": statistics.median(one_direct) - per_sample,
    }
    result["machine"]["load_average_after"] = list(os.getloadavg())
    return result


if __name__ == "__main__":
    main()
