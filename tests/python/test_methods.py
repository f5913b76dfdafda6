# sm7.Method, sm7.run and sm7.compare (docs/python.md, "Methods") against `sm7sim compare` and
# `sm7sim run` and against themselves: every comparison of numbers here is exact (==), as the
# module and the command run the same code on the same observations.
import copy
import filecmp
import math
import json
import subprocess
import sys
import types

import numpy as np
import pytest

import sm7
from conftest import ROOT, cli
from sm7_test_methods import Broken, Interrupting, LooksMore, PaperAgain, Recorder

MINIMAL = str(ROOT / "scenes" / "examples" / "minimal.yaml")
# Files of a folder that depend on the run's time and machine, not on its numbers.
TIMED = {"provenance.json", "timing.json"}


def errors(result):
    return [[[m["placement_error_rms_mm"] for m in t] for t in c] for c in result["per_trial"]]


def same_folders(a, b):
    """Every file of two folders but TIMED, byte for byte; the names compared too."""
    names_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    names_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert names_a == names_b
    differ = [str(n) for n in names_a
              if n.name not in TIMED and not filecmp.cmp(a / n, b / n, shallow=False)]
    assert differ == []
    assert len([n for n in names_a if n.name not in TIMED]) > 0


def test_compare_writes_what_sm7sim_compare_writes(tmp_path):
    cli("compare", MINIMAL, "--methods", "paper,refine:rounds=2", "--trials", 2, "--figures",
        "none", "-o", tmp_path / "cli")
    r = sm7.compare(MINIMAL, methods=["paper", "refine:rounds=2"], trials=2, figures="none",
                    out=tmp_path / "py")
    same_folders(tmp_path / "cli", tmp_path / "py")
    doc = json.loads((tmp_path / "cli" / "compare.json").read_text())
    per_trial = r.pop("per_trial")
    assert r == doc
    # the per-trial numbers are those of `sm7sim run --method` (the same trial, alone)
    for m, method in enumerate(["paper", "refine:rounds=2"]):
        cli("run", MINIMAL, "--method", method, "--trials", 2, "--figures", "none", "-o",
            tmp_path / f"run{m}")
        run = json.loads((tmp_path / f"run{m}" / "result.json").read_text())
        assert [t[m] for t in per_trial[0]] == run["trials"]


def test_run_writes_what_sm7sim_run_writes(tmp_path):
    cli("run", MINIMAL, "--method", "weighted", "--trials", 2, "--figures", "none", "-o",
        tmp_path / "cli")
    r = sm7.run(MINIMAL, method="weighted", trials=2, figures="none", out=tmp_path / "py")
    same_folders(tmp_path / "cli", tmp_path / "py")
    assert r == json.loads((tmp_path / "cli" / "result.json").read_text())
    # today's calls: the scenario's own method
    assert sm7.run(MINIMAL, 2) == sm7.run(sm7.load_scenario(MINIMAL), trials=2, method="paper")


def test_a_python_paper_is_the_paper_to_the_bit():
    # the same fit and estimator on the samples the adapter hands over: any sample lost, reordered
    # or rounded on the way would move the numbers
    r = sm7.compare(MINIMAL, methods=["paper", PaperAgain()], trials=2)
    assert [m["method"] for m in r["conditions"][0]["methods"]] == ["paper", "paper_again"]
    for trial in r["per_trial"][0]:
        a, b = (dict(t) for t in trial)
        # result.json names a method (and its extra moves and frames) only when it is not paper
        assert (b.pop("method"), b.pop("extra_moves"), b.pop("extra_frames")) == \
            ("paper_again", 0, 0)
        assert a == b
        assert a["status"] == "placed"


def test_every_jobs_gives_the_same_numbers(tmp_path):
    methods = ["paper", PaperAgain(), "refine:rounds=2"]
    one = sm7.compare(MINIMAL, methods=methods, trials=3, jobs=1, out=tmp_path / "one",
                      figures="none")
    two = sm7.compare(MINIMAL, methods=methods, trials=3, jobs=2, out=tmp_path / "two",
                      figures="none")
    assert one == two
    same_folders(tmp_path / "one", tmp_path / "two")
    assert sm7.run(MINIMAL, trials=3, jobs=2, method=PaperAgain()) == \
        sm7.run(MINIMAL, trials=3, jobs=1, method=PaperAgain())


def test_a_method_sees_the_samples_and_what_the_user_states():
    Recorder.seen.clear()
    scenario = sm7.load_scenario(MINIMAL)
    trial = sm7.run(scenario, trials=1, method=Recorder())["trials"][0]
    estimates = [s for s in Recorder.seen if "counts" in s]
    cameras = len(scenario.cameras)
    # one estimate per trajectory step, each with one more sample per camera seeing the tool
    assert len(estimates) == scenario.steps
    for k, e in enumerate(estimates):
        assert len(e["counts"]) == cameras
        assert all(c <= k + 1 for c in e["counts"])
        assert all(kinds == ["trajectory"] * c for kinds, c in zip(e["kinds"], e["counts"]))
        assert all(f == (c, 3) and p == (c, 2)
                   for (f, p), c in zip(e["shapes"], e["counts"]))
        assert [c["name"] for c in e["cameras"]] == scenario.cameras
        # the minimal scene states no camera's timing: nothing is filled in
        assert all(c["timing"] is None for c in e["cameras"])
    # at the end every step's sample of a camera but the steps it missed (result.json's record)
    assert estimates[-1]["counts"] == [scenario.steps - len(c["missing_steps"])
                                       for c in trial["cameras"]]
    assert [None if t is None else list(t) for t in estimates[-1]["target_px"]] == \
        [c["target_px"] for c in trial["cameras"]]
    assert {"round": 0, "ok": True} in Recorder.seen


def test_calibration_and_refinement_looks_are_made_and_paid_for():
    LooksMore.seen.clear()
    LooksMore.times.clear()
    r = sm7.compare(MINIMAL, methods=["paper", LooksMore()], trials=1)
    trial = r["per_trial"][0][0][1]
    # two calibration moves and one refinement move, each a look of every camera
    assert trial["extra_moves"] == 3
    cameras = len(trial["cameras"])
    assert trial["extra_frames"] == 3 * cameras
    first, last = LooksMore.seen[0], LooksMore.seen[-1]
    # the calibration samples come first, in order; the refinement look's last
    for looks in first:
        calibration = [("calibration", 0), ("calibration", 1)]
        assert [k for k in looks if k[0] == "calibration"] == calibration
        assert looks[:2] == calibration
    assert all(looks[-1] == ("refinement", 0) for looks in last)
    # a loop that settles: no sample has a time (NaN), one per sample
    for call, looks in zip(LooksMore.times, LooksMore.seen):
        for (frame_t, encoders_t), camera_looks in zip(call, looks):
            assert len(frame_t) == len(encoders_t) == len(camera_looks)
            assert all(math.isnan(t) for t in frame_t + encoders_t)


def test_a_python_exception_fails_its_own_trial_naming_the_method_its_type_and_message():
    # the trial of the method fails, the other method's does not: the message carries the method's
    # source, the call, the exception's type and message
    r = sm7.compare(MINIMAL, methods=["paper", Broken()], trials=1)
    trial = r["per_trial"][0][0]
    assert trial[0]["status"] == "placed"
    assert trial[1]["status"] == "method_failed"
    assert "python:sm7_test_methods.Broken.estimate" in trial[1]["message"]
    assert "ZeroDivisionError: broken on purpose" in trial[1]["message"]


def test_ctrl_c_inside_a_method_stops_the_run():
    # KeyboardInterrupt raised in a method's call is not that method's failure: the run stops
    with pytest.raises(KeyboardInterrupt):
        sm7.compare(MINIMAL, methods=["paper", Interrupting()], trials=2)


def test_a_method_that_cannot_be_imported_by_name_is_refused_for_jobs():
    class Local(sm7.Method):
        def estimate(self, samples, target_px, initial, context):
            return sm7.Estimate()

    with pytest.raises(ValueError, match=r"worker processes.*test_methods\..*Local.*cannot be "
                                         r"pickled.*top level of a module.*jobs=1"):
        sm7.compare(MINIMAL, methods=["paper", Local()], trials=2, jobs=2)
    # jobs=1 needs no import
    assert sm7.compare(MINIMAL, methods=[Local()], trials=1)["conditions"][0]["methods"][0][
        "trials_placed"] == 0


def test_a_worker_that_cannot_import_a_method_says_so(monkeypatch):
    # a module that exists only in this process: the object pickles, a worker cannot import it
    ghost = types.ModuleType("sm7_ghost")
    exec("import sm7\nclass Ghost(sm7.Method):\n    pass\n", ghost.__dict__)
    monkeypatch.setitem(sys.modules, "sm7_ghost", ghost)
    with pytest.raises(RuntimeError, match=r"worker process could not set up.*No module named "
                                           r"'sm7_ghost'.*importable by name"):
        sm7.compare(MINIMAL, methods=[ghost.Ghost()], trials=2, jobs=2)


def test_names_are_refused_as_the_commands_refuse_them():
    class Paper(sm7.Method):
        name = "paper"

    with pytest.raises(ValueError, match="the name of built-in's method"):
        sm7.compare(MINIMAL, methods=[Paper()], trials=1)
    with pytest.raises(ValueError, match="given twice"):
        sm7.compare(MINIMAL, methods=[PaperAgain(), PaperAgain()], trials=1)
    with pytest.raises(ValueError, match="rounds"):
        sm7.compare(MINIMAL, methods=["refine:rounds=99"], trials=1)
    with pytest.raises(TypeError, match="sm7.Method"):
        sm7.compare(MINIMAL, methods=[len], trials=1)


def test_the_context_fits_as_fit_camera_does():
    # exact samples of a scaled orthographic camera, which the model (3) describes exactly: a
    # rotation's first two rows times 0.8 px/mm plus an offset
    rng = np.random.default_rng(7)
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    F = rng.uniform(-200, 200, size=(12, 3)) + [500, 0, 300]
    px = 0.8 * F @ R[:2].T + [320.0, 240.0]
    fit = sm7.Context().fit_camera(F, px)
    ref = sm7.fit_camera(F, px)
    assert fit.converged and fit.status == ref["status"] == "converged"
    assert np.array_equal(fit.C, ref["C"]) and fit.rms_px == ref["rms_px"]
    assert fit.rms_px < 1e-6  # exact samples: the fit's rounding only
    assert sm7.Context().fit_camera(F[:2], px[:2]).status == "too_few_samples"
    # the estimate from fits that cannot place: no target, no usable camera
    e = sm7.Context().estimate([fit, fit], [None, [1.0, 2.0]], {"theta1_deg": 0, "theta2_deg": 30,
                                                               "d3_mm": 100, "theta4_deg": 0})
    assert e.target is None and e.usable_cameras == 1


def test_the_example_places_and_repeats(monkeypatch):
    monkeypatch.syspath_prepend(str(ROOT / "examples"))  # for the workers too
    import python_method

    methods = ["paper", python_method.RecencyWeighted()]
    first = sm7.compare(MINIMAL, methods=methods, trials=2, jobs=1)
    again = sm7.compare(MINIMAL, methods=copy.deepcopy(methods), trials=2, jobs=2)
    assert first == again
    assert [m["trials_placed"] for m in first["conditions"][0]["methods"]] == [2, 2]
    # the method is not the paper's: its weights move the numbers
    assert errors(first)[0][0][0] != errors(first)[0][0][1]


def test_a_script_without_a_main_guard_is_told_why_its_workers_ended(tmp_path):
    # spawned workers import the script run: unguarded, each starts the work again and ends
    script = tmp_path / "unguarded.py"
    script.write_text(f"import sm7\n"
                      f"sm7.compare({MINIMAL!r}, methods=['paper'], trials=2, jobs=2)\n")
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120)
    assert run.returncode != 0
    assert "RuntimeError: a worker process ended before its trials were done" in run.stderr
    assert 'if __name__ == "__main__":' in run.stderr
