"""pytest setup for the figure scripts (python/sm7_figures; tests/figures/): the package from this source tree, and
the small fixed data files in data/, one per figure.

matplotlib and numpy are imported here, at the top, on purpose: on a machine without them the
tests fail (an error collecting them) instead of being skipped, so CI cannot pass without figures.
scripts/setup.sh installs python3-matplotlib, python3-numpy and python3-pytest."""

import os
import shutil
import sys

import matplotlib
import numpy  # noqa: F401
import pytest

matplotlib.use("Agg")

SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PYTHON_DIR = os.path.join(SOURCE_ROOT, "python")
DATA_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
sys.path.insert(0, PYTHON_DIR)


@pytest.fixture
def data(tmp_path):
    """A scratch folder holding a copy of every fixed data file."""
    for name in os.listdir(DATA_DIR):
        shutil.copy(os.path.join(DATA_DIR, name), tmp_path / name)
    return tmp_path
