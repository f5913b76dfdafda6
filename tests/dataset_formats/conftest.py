"""pytest setup for reading a dataset's BOP and COCO files back as a user's tool would
(tests/dataset_formats/): one small dataset made by the real sm7sim (SM7_CLI), shared by the tests.

numpy and PIL are imported here, at the top, on purpose: without them the tests fail (an error
collecting them) instead of being skipped. scripts/setup.sh installs python3-numpy and
python3-matplotlib (which brings python3-pil)."""

import os
import subprocess

import numpy  # noqa: F401
import PIL  # noqa: F401
import pytest

SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

SPEC = """name: formats
seed: 11
samples: 5
scene: {root}/scenes/paper/no_obstacle.yaml
poses: {{mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, 150]}}
cameras: {{position_jitter_mm: 20, fovy_scale: [0.95, 1.05]}}
lighting: {{headlight_scale: [0.7, 1.3]}}
obstacles: {{count: [1, 2], shapes: [box, sphere, cylinder], size_mm: [40, 120], distance_mm: [150, 500], occluded_share: 0.8}}
"""


@pytest.fixture(scope="session")
def dataset(tmp_path_factory):
    """The folder of a 5-sample dataset (15 images, most with an occluder), all formats."""
    cli = os.environ.get("SM7_CLI")
    assert cli, "SM7_CLI must name the sm7sim program"
    work = tmp_path_factory.mktemp("formats")
    spec = work / "formats.yaml"
    spec.write_text(SPEC.format(root=SOURCE_ROOT))
    out = work / "ds"
    r = subprocess.run([cli, "dataset", str(spec), "-o", str(out), "--figures", "none"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return out
