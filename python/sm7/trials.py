"""sm7.run and sm7.compare: trials of built-in and Python methods (docs/python.md).

Both run every method on the same observations of each trial, as `sm7sim compare` does, through
sm7._sm7._Plan; jobs > 1 hands the trials to worker processes started with multiprocessing's spawn
context, which import sm7 and unpickle the methods (by reference to their classes), so every jobs
gives the same numbers.
"""
import concurrent.futures
import multiprocessing
import os
import pickle
import sys

from sm7 import _sm7
from sm7.method import Method

_worker_plan = None
_worker_error = None


def _worker_init(args, methods):
    # the methods come pickled, unpickled here: a class a worker cannot import is then this
    # error, reported with the first task, not a worker that dies before it starts
    global _worker_plan, _worker_error
    try:
        _worker_plan = _sm7._Plan(args[0], args[1], pickle.loads(methods), *args[2:])
    except Exception as e:  # handed to the parent with the task
        _worker_error = f"{type(e).__qualname__}: {e}"


def _worker_run(index):
    if _worker_error is not None:
        raise RuntimeError(f"a worker process could not set up the trials: {_worker_error} (a "
                           f"method given with jobs > 1 must be importable by name in a new "
                           f"process: its module on sys.path, the class at its top level)")
    return _worker_plan.run([index])[0]


def _check_importable(methods):
    """A Python method sent to worker processes must be importable by name; else ValueError."""
    main = sys.modules.get("__main__")
    for m in methods:
        if not isinstance(m, Method):
            continue
        cls = type(m)
        where = f"{cls.__module__}.{cls.__qualname__}"
        fix = ("define the class at the top level of a module (or of the script run) so that "
               "worker processes can import it by name, or use jobs=1")
        if cls.__module__ == "__main__" and not getattr(main, "__file__", None):
            raise ValueError(f"methods: jobs > 1 runs trials in worker processes, which cannot "
                             f"import {where}: it is defined in an interactive session; {fix}")
        try:
            pickle.dumps(m)
        except Exception as e:  # pickle raises several types
            raise ValueError(f"methods: jobs > 1 runs trials in worker processes, which import "
                             f"each method by name; {where} cannot be pickled ({e}); "
                             f"{fix}") from None


def _jobs(jobs):
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs: expected a whole number >= 1, got {jobs!r}")
    return jobs


def _scenario_arg(scenario):
    # a worker loads the scenario's file again (an sm7.Scenario is its file, loaded)
    if isinstance(scenario, _sm7.Scenario):
        return scenario.file
    return os.fspath(scenario) if not isinstance(scenario, str) else scenario


def _run_plan(args, jobs, out, command, force):
    plan = _sm7._Plan(*args)
    if out is not None:
        plan.claim(os.fspath(out), command, force)
    n = plan.tasks
    if jobs == 1 or n == 1:
        wires = plan.run(list(range(n)))
    else:
        _check_importable(args[2])
        worker_args = (_scenario_arg(args[0]), args[1]) + tuple(args[3:])
        with concurrent.futures.ProcessPoolExecutor(
                min(jobs, n), mp_context=multiprocessing.get_context("spawn"),
                initializer=_worker_init,
                initargs=(worker_args, pickle.dumps(args[2]))) as pool:
            try:
                wires = list(pool.map(_worker_run, range(n)))
            except concurrent.futures.process.BrokenProcessPool as e:
                raise RuntimeError(
                    f"a worker process ended before its trials were done ({e}): a script that "
                    f"runs trials with jobs > 1 must start its work under "
                    f"`if __name__ == \"__main__\":` (each worker imports it), and a method's "
                    f"code must not end its process") from None
    return plan, wires


def compare(scenario_or_paper, methods, trials=1, jobs=1, out=None, seed=None, figures="png",
            force=False):
    """Every method on the same observations of each trial, as `sm7sim compare` runs them.

    scenario_or_paper: an sm7.Scenario, a scenario file, or "paper" (`compare --paper`: the paper's
    conditions). methods: names with parameters as --methods takes them ("refine:rounds=2") and
    sm7.Method objects, in order. Returns compare.json's document with per_trial[condition][trial]
    [method] (each trial as result.json holds one); with out, writes the folder `sm7sim compare -o`
    writes (figures: as --figures; force: as --force)."""
    methods = list(methods)
    if not methods:
        raise ValueError("methods: expected at least one method")
    plan, wires = _run_plan((scenario_or_paper, True, methods, trials, seed), _jobs(jobs), out,
                            "compare", force)
    return plan.finish_compare(wires, None if out is None else os.fspath(out), figures)


def run(scenario, trials=1, seed=None, method=None, jobs=1, out=None, figures="png", force=False):
    """Trials 0..trials-1 of a scenario: the document result.json of `sm7sim run` holds.

    method: the scenario's own when None, else a name with parameters ("refine:rounds=2") or an
    sm7.Method; with out, writes the folder `sm7sim run -o` writes."""
    methods = [] if method is None else [method]
    plan, wires = _run_plan((scenario, False, methods, trials, seed), _jobs(jobs), out, "run",
                            force)
    return plan.finish_run(wires, None if out is None else os.fspath(out), figures)
