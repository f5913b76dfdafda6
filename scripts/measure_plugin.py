#!/usr/bin/env python3
"""What a method from a plug-in costs against the same method built in, written as JSON:

    /usr/bin/python3 scripts/measure_plugin.py OUT.json [--sm7sim build/sm7sim] [--trials N]
        [--repeats R]

The plug-in is the build tree's tests/app/plugin/plugins/lib/libgood.so, made from
examples/method_plugin/: its `mylab_paper` is the paper's class (controller::OrthographicMethod)
compiled into the library, so it and the built-in `paper` do the same work.

    plugin_open_ms          BM_PluginOpen of sm7bench: what the loader does once per process
                            (dlopen, the two entry points, the methods' specs), wall, ms
    estimate_us             BM_MethodEstimate/paper and /mylab_paper: one estimate (4)-(7), CPU, us
    trial_method_wall_s     `compare --methods paper,mylab_paper` on the paper's scene, each
                            method's own work per trial (timing.json's wall_mean_s), per repeat;
                            the two methods' numbers are checked equal
    run_wall_s              `run` of the paper's scene with the built-in paper, with and without
                            `--plugin` (the library loaded, its methods unused), the whole command

Times depend on the machine and its load (`machine`): run it on a quiet machine.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import measurement

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def summary(values):
    return {"samples": values, "median": statistics.median(values), "min": min(values)}


def bench(sm7bench, plugin, repeats):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.json")
        subprocess.run([sm7bench, "--benchmark_filter=BM_PluginOpen|BM_MethodEstimate/(paper|mylab_paper)$",
                        f"--benchmark_repetitions={repeats}", f"--benchmark_out={out}",
                        "--benchmark_out_format=json"], check=True, stdout=subprocess.DEVNULL,
                       env=dict(os.environ, SM7_BENCH_PLUGIN=plugin))
        with open(out) as f:
            doc = json.load(f)
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}  # to us
    medians = {}  # the median of the repetitions (the one run when there is one)
    for b in doc["benchmarks"]:
        if b.get("aggregate_name") == "median" or (repeats == 1 and b["run_type"] == "iteration"):
            medians[b["run_name"]] = b
    open_ms = medians["BM_PluginOpen"]["real_time"] * scale[medians["BM_PluginOpen"]["time_unit"]] / 1e3
    estimate = {m: medians[f"BM_MethodEstimate/{m}"]["cpu_time"] *
                scale[medians[f"BM_MethodEstimate/{m}"]["time_unit"]] for m in ("paper", "mylab_paper")}
    return open_ms, estimate


def compare(sm7sim, plugin, scenario, trials):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "compare")
        subprocess.run([sm7sim, "compare", scenario, "--plugin", plugin, "--methods", "paper,mylab_paper",
                        "--trials", str(trials), "--jobs", "1", "--figures", "none", "-o", out],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(out, "timing.json")) as f:
            timing = json.load(f)
        with open(os.path.join(out, "compare.json")) as f:
            doc = json.load(f)
    methods = doc["conditions"][0]["methods"]
    errors = [m["placement_error_rms_mm"] for m in methods]  # every statistic of (9)
    if errors[0] != errors[1]:
        sys.exit(f"measure_plugin: mylab_paper's numbers differ from paper's: {errors}")
    return {m["method"]: m["wall_mean_s"] for m in timing["conditions"][0]["methods"]}


def run(sm7sim, plugin, scenario, trials):
    args = ["--plugin", plugin] if plugin else []
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        subprocess.run([sm7sim, "run", scenario, *args, "--trials", str(trials), "--jobs", "1",
                        "--figures", "none", "-o", os.path.join(tmp, "run")],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--sm7sim", default=os.path.join(ROOT, "build", "sm7sim"))
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    build = os.path.dirname(os.path.abspath(args.sm7sim))
    plugin = os.path.join(build, "tests", "app", "plugin", "plugins", "lib", "libgood.so")
    scenario = os.path.join(ROOT, "scenes", "paper", "no_obstacle.yaml")
    load = os.getloadavg()
    open_ms, estimate = bench(os.path.join(build, "sm7bench"), plugin, args.repeats)
    trial = [compare(args.sm7sim, plugin, scenario, args.trials) for _ in range(args.repeats)]
    walls = {"without_plugin": [], "with_plugin": []}
    for _ in range(args.repeats):  # interleaved, so that a drift of the machine hits both
        walls["without_plugin"].append(run(args.sm7sim, None, scenario, args.trials))
        walls["with_plugin"].append(run(args.sm7sim, plugin, scenario, args.trials))
    doc = {
        "what": "a method from a plug-in (mylab_paper: the paper's class in libgood.so) against "
                "the same method built in",
        "scenario": "scenes/paper/no_obstacle.yaml",
        "trials": args.trials,
        "repeats": args.repeats,
        "plugin_open_ms": open_ms,
        "estimate_us": estimate,
        "trial_method_wall_s": {m: summary([t[m] for t in trial]) for m in ("paper", "mylab_paper")},
        "run_wall_s": {k: summary(v) for k, v in walls.items()},
        "machine": measurement.machine(load),
    }
    measurement.write(args.out, doc)


if __name__ == "__main__":
    main()
