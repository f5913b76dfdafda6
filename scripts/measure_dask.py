#!/usr/bin/env python3
"""What a task of sm7.dask costs on a dask.distributed LocalCluster of worker processes, against the
same work in this process, written as JSON:

    PYTHONPATH=build/python /usr/bin/python3 scripts/measure_dask.py OUT.json [--repeats R]
        [--workers W] [--scenario SCENARIO]

Measured (wall seconds, time.perf_counter; each R times, the samples kept with their median and
minimum; a first call apart where it pays a one-time cost):

    cluster_start         LocalCluster(processes=True, W workers of one thread) and its Client
    import_sm7            `import sm7` in a fresh interpreter, timed in it (a worker pays it once;
                          a spawned worker imports this script's modules as it starts)
    noop_task             a task that does nothing: submit, run, result (the round trip)
    noop_batch            R * 10 such tasks submitted at once and gathered: wall time per task
    scene_build           sm7.Cell(scenario) (the MuJoCo world, the renderer, the servos): here,
                          as a task (round trip), and inside that task (so the difference is the
                          task's overhead)
    trial                 sm7.run_trial(scenario, 0) the same three ways, and
                          sm7.dask.map_trials(client, scenario, 1) as a user calls it
    trial.in_process_nanny_environ
                          the trial in a fresh interpreter with the environment a Dask nanny
                          gives its worker (distributed.nanny.pre-spawn-environ, recorded as
                          nanny_environ): its MALLOC_TRIM_THRESHOLD_ alone slows a trial
    sm7sim_start          `sm7sim --version` as a process (a shard task's start-up): from here,
                          and as a task

Timings depend on the machine and its load (recorded in `machine`): run it on a quiet machine.
Standard library and python3-distributed only.
"""
import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import time

import dask
import distributed

import sm7
import sm7.dask

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def stats(samples):
    return {"samples_s": samples, "median_s": statistics.median(samples), "min_s": min(samples)}


def timed(call, repeats):
    """call() repeats times: the wall seconds of each, and the last result."""
    samples, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = call()
        samples.append(time.perf_counter() - start)
    return samples, result


# The tasks: defined here, so the worker gets them by value (this file is not importable there).
def noop():
    return None


def import_sm7():
    code = ("import time\nstart = time.perf_counter()\nimport sm7\n"
            "print(time.perf_counter() - start)")
    run = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    return float(run.stdout)


def build_scene(scenario):
    start = time.perf_counter()
    sm7.Cell(scenario)
    return time.perf_counter() - start


def run_trial(scenario):
    start = time.perf_counter()
    sm7.run_trial(scenario, 0)
    return time.perf_counter() - start


def trials_in_fresh_process(scenario, repeats, environ):
    """sm7.run_trial(scenario, 0) in a new interpreter whose environment has `environ` added: its
    first call, then `repeats` calls, each timed in it."""
    code = ("import json, sys, time\nimport sm7\nsc = sm7.load_scenario(sys.argv[1])\ntimes = []\n"
            "for _ in range(int(sys.argv[2]) + 1):\n    start = time.perf_counter()\n"
            "    sm7.run_trial(sc, 0)\n    times.append(time.perf_counter() - start)\n"
            "print(json.dumps(times[1:]))")
    env = dict(os.environ, **{k: str(v) for k, v in environ.items()})
    run = subprocess.run([sys.executable, "-c", code, scenario, str(repeats)], check=True,
                         capture_output=True, text=True, env=env)
    return json.loads(run.stdout)


def start_sm7sim(program):
    start = time.perf_counter()
    subprocess.run([program, "--version"], check=True, capture_output=True)
    return time.perf_counter() - start


def round_trips(client, function, args, repeats):
    """The task function(*args) submitted and waited for, repeats times, one at a time: the round
    trips and the times the task measured inside itself."""
    trips, inside = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        value = client.submit(function, *args, pure=False).result()
        trips.append(time.perf_counter() - start)
        inside.append(value)
    return trips, inside


def machine():
    return {
        "date_utc": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "cpus": os.cpu_count(),
        "load_average_1_5_15": list(os.getloadavg()),
        "platform": platform.platform(),
        "python": sys.version.split()[0],
        "distributed": distributed.__version__,
        "sm7": sm7.__version__,
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", help="the JSON file to write")
    parser.add_argument("--repeats", type=int, default=5, help="samples per measurement (5)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes (2)")
    parser.add_argument("--scenario", default=os.path.join(ROOT, "scenes/paper/no_obstacle.yaml"),
                        help="the scene built and the trial run (the paper's no_obstacle)")
    args = parser.parse_args(argv)
    if args.repeats < 1 or args.workers < 1:
        parser.error("--repeats and --workers: expected at least 1")
    scenario = os.path.abspath(args.scenario)
    sm7.load_scenario(scenario)  # a bad scenario fails here, before any cluster starts
    program = sm7.dask.program()
    doc = {"machine": machine(), "repeats": args.repeats, "scenario": scenario, "sm7sim": program,
           "cluster": {"processes": True, "n_workers": args.workers, "threads_per_worker": 1}}

    # This process first: the first call pays the one-time costs (the module's data, OSMesa).
    first, _ = timed(lambda: sm7.Cell(scenario), 1)
    samples, _ = timed(lambda: sm7.Cell(scenario), args.repeats)
    doc["scene_build"] = {"in_process_first_s": first[0], "in_process": stats(samples)}
    first, _ = timed(lambda: sm7.run_trial(scenario, 0), 1)
    samples, _ = timed(lambda: sm7.run_trial(scenario, 0), args.repeats)
    doc["trial"] = {"in_process_first_s": first[0], "in_process": stats(samples)}
    environ = dict(dask.config.get("distributed.nanny.pre-spawn-environ", {}))
    doc["nanny_environ"] = environ
    doc["trial"]["in_process_nanny_environ"] = stats(
        trials_in_fresh_process(scenario, args.repeats, environ))
    samples, _ = timed(lambda: start_sm7sim(program), args.repeats)
    doc["sm7sim_start"] = {"in_process": stats(samples)}
    doc["import_sm7"] = stats([import_sm7() for _ in range(args.repeats)])

    start = time.perf_counter()
    with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(args.workers)
        doc["cluster_start_s"] = time.perf_counter() - start

        trips, _ = round_trips(client, noop, (), args.repeats + 1)
        doc["noop_task"] = {"first_s": trips[0], "round_trip": stats(trips[1:])}
        tasks = 10 * args.repeats
        start = time.perf_counter()
        client.gather(client.map(lambda i: None, range(tasks), pure=False))
        wall = time.perf_counter() - start
        doc["noop_batch"] = {"tasks": tasks, "wall_s": wall, "per_task_s": wall / tasks}

        # One round per worker first, so every worker has paid its one-time costs.
        round_trips(client, build_scene, (scenario,), args.workers)
        trips, inside = round_trips(client, build_scene, (scenario,), args.repeats)
        doc["scene_build"].update(task_round_trip=stats(trips), in_task=stats(inside))
        round_trips(client, run_trial, (scenario,), args.workers)
        trips, inside = round_trips(client, run_trial, (scenario,), args.repeats)
        doc["trial"].update(task_round_trip=stats(trips), in_task=stats(inside))
        samples, _ = timed(lambda: sm7.dask.map_trials(client, scenario, 1), args.repeats)
        doc["trial"]["map_trials_1"] = stats(samples)
        trips, inside = round_trips(client, start_sm7sim, (program,), args.repeats)
        doc["sm7sim_start"].update(task_round_trip=stats(trips), in_task=stats(inside))

    # The same trial on workers spawned without the nanny's MALLOC_TRIM_THRESHOLD_ (docs/python.md).
    kept = {k: v for k, v in environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    with dask.config.set({"distributed.nanny.pre-spawn-environ": kept}), \
            distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.wait_for_workers(args.workers)
        round_trips(client, run_trial, (scenario,), args.workers)
        trips, inside = round_trips(client, run_trial, (scenario,), args.repeats)
        doc["trial"]["in_task_without_malloc_trim"] = stats(inside)

    doc["machine"]["load_average_1_5_15_after"] = list(os.getloadavg())
    with open(args.out, "w", encoding="utf-8") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    print(f"measure_dask: wrote {args.out}")


if __name__ == "__main__":
    main()
