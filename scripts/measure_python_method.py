#!/usr/bin/env python3
"""What a method written in Python costs per call of the loop, against the same method built in,
written as JSON:

    PYTHONPATH=build/python /usr/bin/python3 scripts/measure_python_method.py OUT.json
        [--trials N] [--repeats R] [--scenario SCENARIO]

The built-in `paper` and PaperAgain, the same method in Python (sm7.Method: the fit (4)-(5) and
estimate (6)-(7) through sm7.Context, as paper makes them), run by sm7.compare on the same
observations (jobs 1), R times. Each method's wall time is timing.json's wall_total_s (its own work
per trial: estimates, refinement looks, placement); the calls are PaperAgain's estimate and
refinement_move calls, counted. Recorded (seconds; each repeat's, their median and minimum):

    paper_wall_s, python_wall_s   the two methods' wall time over the trials
    python_body_s                 the time inside PaperAgain.estimate (its Python code and the
                                  fits and estimate it calls), time.perf_counter
    overhead_per_call_us          (python_wall_s - paper_wall_s) / calls: what Python adds per
                                  call, its own code included
    adapter_per_call_us_at_most   (python_wall_s - python_body_s) / calls: everything of the
                                  Python method's trial time outside its estimate's body (the
                                  samples handed over as NumPy arrays, the call, the result taken
                                  back, the copy of the object per trial, and the placement and
                                  looks paper pays as well), an upper bound on the adapter's cost

The numbers must agree exactly
(checked): only the time differs. Timings depend on the machine and its load (`machine`): run it
on a quiet machine.
"""
import argparse
import json
import os
import statistics
import sys
import tempfile
import time

import measurement
import sm7


class PaperAgain(sm7.Method):
    """the paper's method in Python, timed"""

    name = "paper_again"
    calls = 0
    body_s = 0.0

    def estimate(self, samples, target_px, initial, context):
        start = time.perf_counter()
        fits = [context.fit_camera(s["F_mm"], s["pixel_px"]) for s in samples]
        e = context.estimate(fits, target_px, initial)
        PaperAgain.body_s += time.perf_counter() - start
        PaperAgain.calls += 1
        return e

    def refinement_move(self, estimate, last_command, round, context):
        PaperAgain.calls += 1
        return None


def one(scenario, trials):
    PaperAgain.calls, PaperAgain.body_s = 0, 0.0
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "compare")
        r = sm7.compare(scenario, methods=["paper", PaperAgain()], trials=trials, out=out,
                        figures="none")
        with open(os.path.join(out, "timing.json")) as f:
            timing = json.load(f)
    for trial in r["per_trial"][0]:
        if trial[0]["placement_error_rms_mm"] != trial[1]["placement_error_rms_mm"]:
            sys.exit("measure_python_method: paper_again's numbers differ from paper's")
    wall = {m["method"]: m["wall_total_s"] for m in timing["conditions"][0]["methods"]}
    return wall["paper"], wall["paper_again"], PaperAgain.body_s, PaperAgain.calls


def summary(values):
    return {"samples": values, "median": statistics.median(values), "min": min(values)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--scenario", default=f"{sm7.data_dir()}/scenes/paper/no_obstacle.yaml")
    args = parser.parse_args()
    load = os.getloadavg()
    one(args.scenario, 1)  # the first trial builds the cell and fills its memos
    runs = [one(args.scenario, args.trials) for _ in range(args.repeats)]
    calls = runs[0][3]
    doc = {
        "what": "a method written in Python (sm7.Method) against the same method built in",
        "scenario": args.scenario,
        "trials": args.trials,
        "calls": calls,
        "paper_wall_s": summary([r[0] for r in runs]),
        "python_wall_s": summary([r[1] for r in runs]),
        "python_body_s": summary([r[2] for r in runs]),
        "overhead_per_call_us": summary([(r[1] - r[0]) / calls * 1e6 for r in runs]),
        "adapter_per_call_us_at_most": summary([(r[1] - r[2]) / calls * 1e6 for r in runs]),
        "machine": measurement.machine(load),
    }
    measurement.write(args.out, doc)


if __name__ == "__main__":
    main()
