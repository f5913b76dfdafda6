# sm7.dask's tests. ctest runs them (tests/CMakeLists.txt) as
#   /usr/bin/python3 -m pytest tests/dask
# with PYTHONPATH=build/python and SM7_CLI=build/sm7sim. dask.distributed and sm7 are imported here,
# not skipped: a missing python3-distributed, pytest or module fails the run.
import os
import pathlib
import subprocess

import distributed
import pytest

import sm7

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli(*args):
    """Runs the build's sm7sim (the program the tasks are compared with); returns its stdout."""
    run = subprocess.run([os.environ["SM7_CLI"], *map(str, args)], capture_output=True, text=True)
    if run.returncode != 0:
        raise AssertionError(f"sm7sim {' '.join(map(str, args))}: {run.returncode}\n{run.stderr}")
    return run.stdout


@pytest.fixture(scope="session")
def client():
    """Two worker processes of one thread each, as on a cluster: every task runs in a process of its
    own, not in the test's."""
    with distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


def folder_files(folder):
    """Every file below folder (relative path -> bytes) but provenance.json, which records what made
    the folder and when, so differs from run to run."""
    folder = pathlib.Path(folder)
    return {str(p.relative_to(folder)): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file() and p.name != "provenance.json"}
