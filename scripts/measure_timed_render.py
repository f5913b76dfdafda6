#!/usr/bin/env python3
"""What a frame that sees motion costs against a still one (sim/timed_render.hpp), written as JSON:

    /usr/bin/python3 scripts/measure_timed_render.py OUT.json [--sm7sim build/sm7sim]
        [--repeats R]

Runs sm7bench's BM_RenderTimed_* (bench/micro/bench_render.cpp, beside sm7sim in the build tree):
the default scene's centre camera, 640 x 480, a still frame, an exposure of 8 ms, a rolling shutter
of 30 us a row, and both, in the default sub-frames and bands.

    frames     per benchmark: wall_ms (median of the repetitions), renders (the distinct instants
               a frame draws), ratio (wall_ms over the still frame's)
    machine    the platform, CPUs, load average before and after, date

Times depend on the machine and its load (`machine`): run it on a quiet machine.
"""
import argparse
import os
import subprocess
import sys
import tempfile
import json

import measurement

NAMES = ["BM_RenderTimed_Still", "BM_RenderTimed_Exposure8ms", "BM_RenderTimed_RollingShutter30us",
         "BM_RenderTimed_Exposure8msRollingShutter30us"]


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("out")
    p.add_argument("--sm7sim", default="build/sm7sim")
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args()
    sm7bench = os.path.join(os.path.dirname(os.path.abspath(a.sm7sim)), "sm7bench")
    if not os.access(sm7bench, os.X_OK):
        sys.exit(f"measure_timed_render: no {sm7bench} (build the sm7bench target)")
    load_before = list(os.getloadavg())
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "bench.json")
        subprocess.run([sm7bench, "--benchmark_filter=^BM_RenderTimed_",
                        f"--benchmark_repetitions={a.repeats}", f"--benchmark_out={out}",
                        "--benchmark_out_format=json"], check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            doc = json.load(f)
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}  # to ms
    medians = {}  # the median of the repetitions (the one run when there is one)
    for b in doc["benchmarks"]:
        if b.get("aggregate_name") == "median" or (a.repeats == 1 and b["run_type"] == "iteration"):
            medians[b["run_name"].removesuffix("/real_time")] = b  # UseRealTime's suffix
    missing = [n for n in NAMES if n not in medians]
    if missing:
        sys.exit("measure_timed_render: sm7bench ran no " + ", ".join(missing))
    still_ms = medians[NAMES[0]]["real_time"] * scale[medians[NAMES[0]]["time_unit"]]
    frames = []
    for n in NAMES:
        b = medians[n]
        wall_ms = b["real_time"] * scale[b["time_unit"]]
        frames.append({"name": n, "wall_ms": wall_ms, "renders": int(b["renders"]),
                       "ratio": wall_ms / still_ms})
    m = measurement.machine(load_before)
    m["load_average_after"] = list(os.getloadavg())
    measurement.write(a.out, {"machine": m, "repeats": a.repeats, "camera": "cam_centre",
                              "resolution_px": [640, 480], "frames": frames})


if __name__ == "__main__":
    main()
