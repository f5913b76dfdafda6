# The Python module's tests. ctest runs them (tests/CMakeLists.txt) as
#   /usr/bin/python3 -m pytest tests/python
# with PYTHONPATH=build/python and SM7_CLI=build/sm7sim. NumPy and sm7 are imported here, not
# skipped: a missing NumPy, pytest or module fails the run.
import json
import os
import pathlib
import subprocess

import numpy  # noqa: F401
import pytest

import sm7

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = str(ROOT / "scenes" / "paper" / "no_obstacle.yaml")


def cli(*args, check=True):
    """Runs the build's sm7sim; returns (exit status, stdout, stderr)."""
    run = subprocess.run([os.environ["SM7_CLI"], *map(str, args)], capture_output=True, text=True)
    if check and run.returncode != 0:
        raise AssertionError(f"sm7sim {' '.join(map(str, args))}: {run.returncode}\n{run.stderr}")
    return run.returncode, run.stdout, run.stderr


@pytest.fixture(scope="session")
def paper():
    return sm7.load_scenario(PAPER)


@pytest.fixture(scope="session")
def rendered(tmp_path_factory):
    """`sm7sim render` of step 3 of the paper scene: its folder and frame.json."""
    out = tmp_path_factory.mktemp("render") / "out"
    cli("render", PAPER, "--step", 3, "-o", out)
    return out, json.loads((out / "frame.json").read_text())


@pytest.fixture(scope="session")
def cell_at_step_3(paper):
    cell = sm7.Cell(paper)
    encoders = cell.move_to_step(3)
    return cell, encoders
