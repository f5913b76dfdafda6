"""Trials, dataset shards and sweep shards of sm7sim as tasks of a dask.distributed client.

Each task is one call of the code the command line runs: a trial is `sm7.run_trial` in the worker
(the numbers of `sm7sim run`, to the bit), a shard is the program sm7sim itself
(`sm7sim dataset --shard K/N`, `sm7sim sweep --shard K/N`) and the merge `dataset-merge` or
`sweep-merge`, run by a worker once every shard is done. Every task is seeded by the spec and its
index alone, so the results are the same whatever the number of workers and the order they run
in, and the same as one unsharded run. The folders are written by the workers: on a cluster they
need the same build of sm7 and a file system shared with the client (docs/python.md).

Nothing here imports Dask: any client with submit and gather (dask.distributed's Client) will do.
"""
import os
import pathlib
import subprocess

import sm7

__all__ = ["CommandError", "dataset", "map_trials", "program", "sweep"]


class CommandError(RuntimeError):
    """sm7sim ended with a nonzero exit status in a task: the command, the status and its stderr
    (exit 2: bad input, the message names the file, key and what was expected)."""

    def __init__(self, command, returncode, stderr):
        super().__init__(command, returncode, stderr)
        self.command, self.returncode, self.stderr = command, returncode, stderr

    def __str__(self):
        return (f"{' '.join(map(str, self.command))}: exit status {self.returncode}\n"
                f"{self.stderr.rstrip()}")


def program():
    """The sm7sim of this module's build or installation: build/sm7sim for the build tree's
    build/python/sm7 (the build folder holds the build tree's marker file), else <prefix>/bin/sm7sim
    for a package installed in <prefix>/lib/python3/dist-packages/sm7 (the prefix data_dir() takes
    share/sm7sim from: core/data_dir.hpp)."""
    package = pathlib.Path(__file__).resolve().parent
    parents = package.parents
    if len(parents) > 1 and (parents[1] / sm7._sm7._BUILD_TREE_MARKER).is_file():
        candidate = parents[1] / "sm7sim"
    elif len(parents) > 3:
        candidate = parents[3] / "bin" / "sm7sim"
    else:
        candidate = None
    if candidate is None or not os.access(candidate, os.X_OK):
        raise FileNotFoundError(f"no sm7sim beside the module {package} (looked for {candidate}): "
                                "pass sm7sim=PATH")
    return str(candidate)


def _trial(scenario, trial, seed):
    return sm7.run_trial(scenario, trial, seed)


def _command(sm7sim, args):
    """Runs sm7sim with args in a task; raises CommandError unless it exits 0."""
    command = [sm7sim or program(), *map(str, args)]
    run = subprocess.run(command, capture_output=True, text=True, stdin=subprocess.DEVNULL)
    if run.returncode != 0:
        raise CommandError(command, run.returncode, run.stderr)
    return run.stdout


def _shard(sm7sim, args, folder):
    _command(sm7sim, args)
    return folder


def _merge(sm7sim, args, shard_folders, out):
    _command(sm7sim, [*args, *shard_folders, "-o", out])
    return out


def _path(value, what):
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{what}: expected a path, got {value!r}")
    # Absolute: a worker's working folder is not the client's.
    return os.path.abspath(os.fspath(value))


def _shards(shards, what):
    if isinstance(shards, bool) or not isinstance(shards, int) or shards < 1:
        raise ValueError(f"shards: expected a whole number of {what} folders, at least 1, "
                         f"got {shards!r}")
    return shards


def _jobs(jobs):
    # (sm7sim refuses more than it takes, exit 2: a CommandError)
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs: expected the worker processes of each task's sm7sim, at least 1, "
                         f"got {jobs!r}")
    return jobs


def map_trials(client, scenario, trials=1, seed=None):
    """Trials 0..trials-1 of a scenario (a path or an sm7.Scenario), one task each: the list
    result.json's `trials` holds after `sm7sim run SCENARIO --trials N [--seed S]`, the same
    numbers to the bit. A bad scenario raises ValueError here, before any task is submitted."""
    if isinstance(scenario, sm7.Scenario):
        scenario = scenario.file
    scenario = _path(scenario, "scenario")
    sm7.load_scenario(scenario)  # bad input fails here, with sm7sim's message
    if isinstance(trials, bool) or not isinstance(trials, int) \
            or not 1 <= trials <= sm7.MAX_TRIALS:
        raise ValueError(f"trials: expected 1..{sm7.MAX_TRIALS}, got {trials!r}")
    futures = [client.submit(_trial, scenario, t, seed, pure=False) for t in range(trials)]
    return client.gather(futures)


def _sharded(client, command, spec, out, shards, jobs, shard_args, merge_args, figures, force,
             sm7sim, shard_root):
    """The shards of `sm7sim COMMAND` as tasks and their merge as one task after them: each shard
    runs with `--jobs J --figures none` and shard_args, the merge with merge_args, then
    `--figures F` (when given) and `--force` (when asked)."""
    shards, jobs = _shards(shards, "shard"), _jobs(jobs)
    shard_args = ["--jobs", jobs, "--figures", "none", *shard_args]
    merge_args = list(merge_args)
    if figures is not None:
        merge_args += ["--figures", figures]
    if force:
        merge_args.append("--force")
    spec, out = _path(spec, "spec"), _path(out, "out")
    if not os.path.isfile(spec):
        raise FileNotFoundError(f"{spec}: no such spec file")
    root = _path(shard_root, "shard_root") if shard_root is not None else out + ".shards"
    folders = [os.path.join(root, str(k)) for k in range(shards)]
    futures = [
        client.submit(_shard, sm7sim,
                      [command, spec, "-o", folder, "--shard", f"{k}/{shards}", *shard_args],
                      folder, pure=False) for k, folder in enumerate(folders)
    ]
    merged = client.submit(_merge, sm7sim, [f"{command}-merge", *merge_args], futures, out,
                           pure=False)
    return client.gather(merged)


def dataset(client, spec, out, shards, *, jobs=1, samples=None, format=None, figures=None,
            force=False, sm7sim=None, shard_root=None):
    """The dataset of a spec in `shards` tasks, then merged into `out`: task K runs
    `sm7sim dataset SPEC -o ROOT/K --shard K/N [--jobs J] [--samples S]` (ROOT: shard_root, else
    OUT.shards), then one task `sm7sim dataset-merge ROOT/0 … -o OUT [--format F] [--figures F]
    [--force]`. The folder is byte for byte that of one unsharded `sm7sim dataset` (but its
    provenance.json). The shard folders stay: called again, each task resumes its own. Returns
    `out` as an absolute path; a failed task raises CommandError with sm7sim's message."""
    shard_args, merge_args = [], []
    if samples is not None:
        shard_args += ["--samples", samples]
    if format is not None:
        shard_args += ["--format", format]
        merge_args += ["--format", format]
    return _sharded(client, "dataset", spec, out, shards, jobs, shard_args, merge_args, figures,
                    force, sm7sim, shard_root)


def sweep(client, spec, out, shards, *, jobs=1, trials=None, figures=None, force=False,
          sm7sim=None, shard_root=None):
    """A sweep spec's points in `shards` tasks, then merged into `out`: task K runs
    `sm7sim sweep SPEC -o ROOT/K --shard K/N [--jobs J] [--trials T]` (ROOT: shard_root, else
    OUT.shards), then one task `sm7sim sweep-merge ROOT/0 … -o OUT [--figures F] [--force]`. The
    folder is byte for byte that of one unsharded `sm7sim sweep` (but its provenance.json); the
    shard folders stay and resume. Returns `out` as an absolute path; a failed task raises
    CommandError with sm7sim's message."""
    shard_args = [] if trials is None else ["--trials", trials]
    return _sharded(client, "sweep", spec, out, shards, jobs, shard_args, [], figures, force,
                    sm7sim, shard_root)
