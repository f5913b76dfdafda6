# sm7.dask on a LocalCluster of two worker processes against the command line: trials, a dataset and
# a sweep run as tasks give what `sm7sim run`, `sm7sim dataset` and `sm7sim sweep` give unsharded,
# exactly (the same code runs; compared as JSON text, which spells every double exactly, and as
# bytes); bad input and a failing task raise with sm7sim's message.
import json
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import sm7
import sm7.dask
from conftest import ROOT, cli, folder_files

MINIMAL = ROOT / "scenes" / "examples" / "minimal.yaml"

# A small dataset (6 samples of 3 images: seconds), after tests/app/dataset's.
DATASET = f"""name: small
seed: 5
samples: 6
scene: {ROOT}/scenes/paper/no_obstacle.yaml
poses: {{mode: joint_limits, theta1_deg: [-20, 60], theta2_deg: [-120, 0], d3_mm: [0, 150]}}
cameras: {{position_jitter_mm: 20, fovy_scale: [0.95, 1.05]}}
lighting: {{headlight_scale: [0.7, 1.3]}}
obstacles: {{count: [0, 2], shapes: [box, sphere, cylinder], size_mm: [40, 120], distance_mm: [150, 500], occluded_share: 0.6}}
"""

# A small sweep (4 points of one trial, one of them invalid), after tests/app/sweep's.
SCENE = (pathlib.Path(__file__).resolve().parents[1] / "data" / "small_scene.yaml").read_text()
SWEEP = """scenario: small.yaml
trials: 1
parameters:
  - {key: cameras.count, values: [2, 3]}
  - {key: 'trajectory.approach_mm[2]', values: [142.3, 9999]}
"""


def exact(value):
    """JSON text: equal texts mean equal numbers to the bit (repr spells a double exactly)."""
    return json.dumps(value, sort_keys=True)


def test_import_sm7_needs_no_dask():
    # sys.modules[name] = None makes importing name fail, as when python3-distributed is missing.
    code = ("import sys\nsys.modules['dask'] = sys.modules['distributed'] = None\n"
            "import sm7, sm7.dask\nprint(sm7.Scenario.__module__, sm7.dask.program())")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["sm7", os.path.realpath(os.environ["SM7_CLI"])]


def test_trials_are_those_of_sm7sim_run(client, tmp_path):
    trials = sm7.dask.map_trials(client, MINIMAL, trials=3)
    cli("run", MINIMAL, "--trials", 3, "--figures", "none", "-o", tmp_path / "run")
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert exact(trials) == exact(result["trials"])
    # The numbers of this scene's first two trials as the paper's method gives them (a change of
    # the method's numbers shows here too, not only as a difference between CLI and tasks).
    assert [t["placement_error_rms_mm"] for t in trials[:2]] == [0.7765971046659653,
                                                                 0.7290308747444617]
    # Every task ran in a worker process (the cluster has two), none in this one.
    assert len(client.scheduler_info()["workers"]) == 2


def test_seeded_trials_of_a_scenario_object_are_those_of_sm7sim_run_seed(client, tmp_path):
    trials = sm7.dask.map_trials(client, sm7.load_scenario(str(MINIMAL)), trials=2, seed=7)
    cli("run", MINIMAL, "--trials", 2, "--seed", 7, "--figures", "none", "-o", tmp_path / "run")
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert exact(trials) == exact(result["trials"])


def test_bad_trials_raise_before_any_task(client, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nseed: x\n")
    with pytest.raises(ValueError, match="bad.yaml"):
        sm7.dask.map_trials(client, bad, trials=1)
    with pytest.raises(ValueError, match=f"trials: expected 1..{sm7.MAX_TRIALS}, got 0"):
        sm7.dask.map_trials(client, MINIMAL, trials=0)


def test_dataset_shards_merge_to_the_unsharded_dataset(client, tmp_path):
    spec = tmp_path / "small.yaml"
    spec.write_text(DATASET)
    cli("dataset", spec, "--figures", "none", "-o", tmp_path / "whole")
    out = sm7.dask.dataset(client, spec, tmp_path / "merged", shards=3, figures="none")
    assert out == str(tmp_path / "merged")
    whole, merged = folder_files(tmp_path / "whole"), folder_files(out)
    assert sorted(merged) == sorted(whole)
    assert [name for name in whole if whole[name] != merged[name]] == []
    # Each task wrote its shard's folder: the samples k, k + 3.
    for k in range(3):
        shard = tmp_path / "merged.shards" / str(k)
        samples = sorted(p.name for p in (shard / "samples").iterdir())
        assert samples == [f"{k:06d}", f"{k + 3:06d}"]
    # Called again with a sample of a shard lost: its task makes that sample again, the merge
    # replaces its own earlier output, and the folder is again the unsharded one.
    shutil.rmtree(tmp_path / "merged.shards" / "1" / "samples" / "000004")
    sm7.dask.dataset(client, spec, tmp_path / "merged", shards=3, figures="none")
    assert folder_files(out) == whole


def test_a_failing_shard_raises_with_its_message(client, tmp_path):
    spec = tmp_path / "small.yaml"
    spec.write_text(DATASET.replace("samples: 6", "samples: six"))
    # Every shard task runs sm7sim, which refuses the spec (exit 2) naming the file and the key;
    # the merge never runs.
    with pytest.raises(sm7.dask.CommandError) as failed:
        sm7.dask.dataset(client, spec, tmp_path / "out", shards=2)
    assert failed.value.returncode == 2
    assert failed.value.command[1:3] == ["dataset", str(spec)]
    assert "--shard" in failed.value.command
    assert "small.yaml" in failed.value.stderr and "samples" in failed.value.stderr
    assert failed.value.stderr.strip() in str(failed.value)
    assert not (tmp_path / "out").exists()
    with pytest.raises(FileNotFoundError, match="missing.yaml"):
        sm7.dask.dataset(client, tmp_path / "missing.yaml", tmp_path / "out", shards=2)
    with pytest.raises(ValueError, match="shards: expected"):
        sm7.dask.dataset(client, spec, tmp_path / "out", shards=0)


def test_sweep_shards_merge_to_the_unsharded_sweep(client, tmp_path):
    (tmp_path / "small.yaml").write_text(SCENE)
    spec = tmp_path / "study.yaml"
    spec.write_text(SWEEP)
    cli("sweep", spec, "--figures", "none", "-o", tmp_path / "whole")
    out = sm7.dask.sweep(client, spec, tmp_path / "merged", shards=2, figures="none")
    whole, merged = folder_files(tmp_path / "whole"), folder_files(out)
    assert sorted(merged) == sorted(whole)
    assert [name for name in whole if whole[name] != merged[name]] == []
    assert sorted(p.name for p in (tmp_path / "merged.shards" / "1" / "points").glob("*.json")) == [
        "000001.json", "000003.json"]


def test_the_measurement_script_writes_round_trips_that_hold_their_tasks(tmp_path):
    # scripts/measure_dask.py at one repeat: a task's round trip (submit to result, timed here)
    # contains the task's own run (timed in the worker; perf_counter is the machine's monotonic
    # clock, so the two compare), sample by sample.
    out = tmp_path / "measure.json"
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "measure_dask.py"), str(out),
                          "--repeats", "1"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    doc = json.loads(out.read_text())
    assert doc["sm7sim"] == os.path.realpath(os.environ["SM7_CLI"])
    for name in ("scene_build", "trial", "sm7sim_start"):
        trips, inside = doc[name]["task_round_trip"]["samples_s"], doc[name]["in_task"]["samples_s"]
        assert len(trips) == len(inside) == 1
        assert all(t >= i > 0 for t, i in zip(trips, inside)), (name, trips, inside)
    assert doc["noop_batch"]["tasks"] == 10 and doc["noop_batch"]["wall_s"] > 0
