# The Python module sm7 against the CLI: the same scenario, frame, ground truth, fit and trial give
# the same numbers (exactly: both run the same libraries), and bad arguments raise exceptions.
import gc
import json
import math
import os
import struct
import zlib

import numpy as np
import pytest

import sm7
from conftest import PAPER, ROOT, cli


def read_grey_png(path):
    """An 8-bit greyscale PNG (as sm7sim writes them) as an H x W uint8 array."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos : pos + 8])
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert (depth, colour, interlace) == (8, 0, 0)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    image = np.zeros((height, width), np.uint8)
    previous = np.zeros(width, np.int64)
    for y in range(height):
        kind = raw[y * (width + 1)]
        line = np.frombuffer(raw, np.uint8, width, y * (width + 1) + 1).astype(np.int64)
        if kind == 0:  # None
            row = line
        elif kind == 1:  # Sub (what OpenCV writes)
            row = np.cumsum(line) & 0xFF
        elif kind == 2:  # Up
            row = (line + previous) & 0xFF
        else:  # Average, Paeth
            row = np.zeros(width, np.int64)
            for x in range(width):
                a, b = (row[x - 1] if x else 0), previous[x]
                c = previous[x - 1] if x else 0
                if kind == 3:
                    p = (a + b) // 2
                else:
                    pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                    p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                row[x] = (line[x] + p) & 0xFF
        image[y] = row
        previous = row
    return image


def test_the_module_is_the_builds_and_knows_its_version():
    # The package build/python/sm7: its __init__.py and the extension _sm7 beside it.
    package = os.path.join(os.path.abspath(os.environ["PYTHONPATH"].split(":")[0]), "sm7")
    assert os.path.dirname(sm7.__file__) == package
    assert os.path.dirname(sm7._sm7.__file__) == package
    _, out, _ = cli("--version")
    assert out.strip() == sm7.__version__
    assert os.path.exists(os.path.join(sm7.data_dir(), "models", "sm7.xml"))


def test_a_scenario_reads_as_the_file_says(paper):
    assert paper.name == "no_obstacle"
    assert paper.file == PAPER
    assert paper.steps == len(paper.trajectory) > 3
    assert paper.cameras == ["cam_left", "cam_centre", "cam_right"]
    assert set(paper.trajectory[0]) == {"theta1_deg", "theta2_deg", "d3_mm", "theta4_deg"}
    assert paper.target_mm.shape == (3,)


def test_a_bad_scenario_raises_value_error_with_the_clis_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(PAPER).read().replace("fovy_deg: ", "fovy_deg: -", 1))
    status, _, err = cli("run", bad, "-o", tmp_path / "out", check=False)
    assert status == 2
    with pytest.raises(ValueError) as e:
        sm7.load_scenario(bad)
    assert err == f"sm7sim: {e.value}\n"
    assert "fovy_deg" in str(e.value) and str(bad) in str(e.value)
    missing = tmp_path / "missing.yaml"
    status, _, err = cli("run", missing, "-o", tmp_path / "out", check=False)
    with pytest.raises(ValueError) as e:
        sm7.run_trial(str(missing))
    assert status == 2 and err == f"sm7sim: {e.value}\n"


def test_a_move_gives_the_encoders_of_the_render_command(cell_at_step_3, rendered):
    cell, encoders = cell_at_step_3
    _, frame = rendered
    assert encoders == frame["joints"]
    assert cell.settled == frame["settled"]
    assert cell.settle_time_s == frame["settle_time_s"]
    assert cell.tool_point_mm().tolist() == frame["P_simulated_mm"]


def test_every_camera_renders_the_render_commands_image(cell_at_step_3, rendered):
    cell, _ = cell_at_step_3
    out, frame = rendered
    assert cell.cameras == [c["name"] for c in frame["cameras"]]
    for index, camera in enumerate(frame["cameras"]):
        image = cell.render(camera["name"])
        assert image.dtype == np.uint8 and image.shape == (camera["height_px"], camera["width_px"])
        assert np.array_equal(image, read_grey_png(out / camera["image"]))
        assert np.array_equal(cell.render(index), image)


def test_the_ground_truth_is_frame_jsons(cell_at_step_3, rendered):
    cell, _ = cell_at_step_3
    _, frame = rendered
    for camera in frame["cameras"]:
        assert cell.ground_truth(camera["name"]) == camera


def test_a_rendered_image_owns_its_buffer_without_a_copy(paper):
    cell = sm7.Cell(paper)
    cell.move_to_step(0)
    image = cell.render(0)
    assert not image.flags.owndata and image.base is not None  # the capsule of the C++ buffer
    assert image.flags.c_contiguous and image.flags.writeable
    total = int(image.sum())
    del cell
    gc.collect()
    assert int(image.sum()) == total > 0


def test_segmentation_and_visibility_agree_with_the_pixels(cell_at_step_3):
    cell, _ = cell_at_step_3
    tag = cell.geom_id("tool_tag")
    assert cell.geom_name(tag) == "tool_tag"
    for camera in cell.cameras:
        seg = cell.segmentation(camera)
        truth = cell.ground_truth(camera)["P"]
        assert seg.dtype == np.int32 and seg.shape == (480, 640)
        assert truth["visible"] and truth["in_image"]
        x, y = (round(v) for v in truth["pixel_px"])
        assert seg[y, x] == tag


def test_the_detector_finds_the_tool_tag_where_the_truth_is(cell_at_step_3):
    cell, _ = cell_at_step_3
    for camera in cell.cameras:
        found = [d for d in sm7.detect_tags(cell.render(camera)) if d["id"] == sm7.TOOL_TAG_ID]
        assert len(found) == 1
        truth = np.array(cell.ground_truth(camera)["P"]["pixel_px"])
        assert np.linalg.norm(found[0]["centre_px"] - truth) < 0.5
        assert len(found[0]["corners_px"]) == 4
    only = sm7.detect_tags(cell.render(0), expected_id=sm7.TARGET_TAG_ID)
    assert all(d["id"] == sm7.TARGET_TAG_ID for d in only)


def known_camera():
    C = np.array([1.1, 0.2, -0.3, 0.25, 330.0, 250.0])
    F = np.array([[450.0 + 40 * i, -60.0 + 40 * j, 80.0 + 50 * k]
                  for i in range(4) for j in range(4) for k in range(2)])
    q1, q2, q3, q4 = C[:4]
    M = np.array([[q1**2 + q2**2 - q3**2 - q4**2, 2 * (q2 * q3 + q1 * q4), 2 * (q2 * q4 - q1 * q3)],
                  [2 * (q2 * q3 - q1 * q4), q1**2 - q2**2 + q3**2 - q4**2, 2 * (q3 * q4 + q1 * q2)]])
    return C, F, F @ M.T + C[4:]


def test_fit_camera_recovers_a_known_camera_as_the_cli_does(tmp_path):
    C, F, pixels = known_camera()
    fit = sm7.fit_camera(F, pixels)
    assert fit["status"] == "converged" and fit["converged"]
    assert np.allclose(fit["C"], C, rtol=0, atol=1e-9) and fit["rms_px"] < 1e-9
    csv = tmp_path / "samples.csv"
    csv.write_text("Fx_mm,Fy_mm,Fz_mm,Xc_px,Yc_px\n" +
                   "".join(f"{f[0]!r},{f[1]!r},{f[2]!r},{p[0]!r},{p[1]!r}\n"
                           for f, p in zip(F.tolist(), pixels.tolist())))
    _, out, _ = cli("fit-camera", "--samples", csv)
    expected = json.loads(out)
    assert fit["C"].tolist() == expected["C"]
    assert {k: fit[k] for k in expected if k != "C"} == {k: v for k, v in expected.items() if k != "C"}
    weighted = sm7.fit_camera(F.tolist(), pixels.tolist(), weights=[1.0] * len(F))
    assert weighted["C"].tolist() == fit["C"].tolist()
    few = sm7.fit_camera(F[:2], pixels[:2])
    assert not few["converged"] and few["C"] is None and few["status"] == "too_few_samples"


def test_fit_camera_refuses_bad_arrays():
    C, F, pixels = known_camera()
    with pytest.raises(ValueError, match="F_mm: expected an N x 3"):
        sm7.fit_camera(F[:, :2], pixels)
    with pytest.raises(ValueError, match="pixels: expected an N x 2"):
        sm7.fit_camera(F, pixels.ravel())
    with pytest.raises(ValueError, match="pixels: expected 32 rows"):
        sm7.fit_camera(F, pixels[:5])
    nan = F.copy()
    nan[3, 1] = math.nan
    with pytest.raises(ValueError, match="F_mm: row 3 is not finite"):
        sm7.fit_camera(nan, pixels)
    with pytest.raises(ValueError, match="weights: entry 0 is negative"):
        sm7.fit_camera(F, pixels, weights=[-1.0] + [1.0] * 31)
    with pytest.raises(ValueError, match="weights: expected 32 weights"):
        sm7.fit_camera(F, pixels, weights=[1.0])
    with pytest.raises(ValueError, match="weights: entry 2 is not finite"):
        sm7.fit_camera(F, pixels, weights=[1.0, 1.0, math.inf] + [1.0] * 29)
    with pytest.raises(ValueError, match="F_mm: expected"):
        sm7.fit_camera("not numbers", pixels)


def test_bad_arguments_raise_and_never_crash(paper):
    cell = sm7.Cell(paper)
    with pytest.raises(ValueError, match="no camera named 'nope'.*cam_left, cam_centre, cam_right"):
        cell.render("nope")
    for index in (3, -1, 10**6):
        with pytest.raises(IndexError, match="out of range 0..2"):
            cell.render(index)
    with pytest.raises(IndexError):
        cell.segmentation(7)
    with pytest.raises(ValueError):
        cell.ground_truth(1.5)
    with pytest.raises(IndexError, match="step: expected a step"):
        cell.move_to_step(paper.steps)
    joints = dict(paper.trajectory[0])
    with pytest.raises(ValueError, match="joints.theta2_deg: expected a finite number, got nan"):
        cell.move_to({**joints, "theta2_deg": math.nan})
    with pytest.raises(ValueError, match="joints.d3_mm: expected a number, got nothing"):
        cell.move_to({k: v for k, v in joints.items() if k != "d3_mm"})
    with pytest.raises(ValueError, match=r"joints.theta1_deg: expected an angle within the SM7's "
                                         r"limits \[-110, 110\] degrees, got 1000"):
        cell.move_to({**joints, "theta1_deg": 1000.0})
    with pytest.raises(ValueError, match="joints.speed: expected one of the known keys"):
        cell.move_to({**joints, "speed": 1.0})
    with pytest.raises(ValueError, match="joints: expected a joint set"):
        cell.move_to([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(IndexError):
        cell.geom_name(10**6)
    with pytest.raises(ValueError):
        cell.geom_id("no_such_geom")
    for image in (np.zeros((4, 4, 3), np.uint8), np.zeros((8, 8)), [[0, 1], [2, 3]],
                  np.zeros((0, 5), np.uint8)):
        with pytest.raises(ValueError, match="image: expected"):
            sm7.detect_tags(image)
    assert sm7.detect_tags(np.zeros((1, 1), np.uint8)) == []
    assert sm7.detect_tags(np.zeros((480, 640), np.uint8)[::2, ::3]) == []  # not contiguous
    with pytest.raises(IndexError, match="trial: expected"):
        sm7.run_trial(PAPER, trial=-1)
    with pytest.raises(ValueError, match="trials: expected 1"):
        sm7.run(PAPER, trials=0)
    # After all that, the cell still works.
    assert cell.move_to(joints) is not None and cell.render(0).shape == (480, 640)


def test_a_trial_from_python_is_the_clis(tmp_path):
    cli("run", PAPER, "--trials", 2, "-o", tmp_path / "run")
    result = json.loads((tmp_path / "run" / "result.json").read_text())
    assert sm7.run_trial(PAPER, trial=1) == result["trials"][1]
    assert sm7.run(PAPER, trials=2) == result
    cli("run", PAPER, "--seed", 7, "-o", tmp_path / "seeded")
    seeded = json.loads((tmp_path / "seeded" / "result.json").read_text())
    assert sm7.run_trial(sm7.load_scenario(PAPER), trial=0, seed=7) == seeded["trials"][0]


def test_a_seed_outside_the_one_range_is_refused(paper):
    # [0, 2^62], as for a scenario's seed and --seed; the CLI's message.
    with pytest.raises(ValueError, match=r"seed: expected a whole number in \[0, 4611686018427387904\]"):
        sm7.run_trial(paper, seed=2**62 + 1)


def test_indices_beyond_a_cpp_int_are_index_errors(paper):
    # Every indexed call, with indices past int (2^31), long long (2^70) and NumPy's integers: the
    # documented IndexError, never a TypeError from the argument's conversion or an overflow.
    cell = sm7.Cell(paper)
    cameras = [cell.render, cell.segmentation, cell.ground_truth]  # a name or an index
    others = [cell.move_to_step, cell.geom_name, lambda i: sm7.run_trial(paper, trial=i),
              lambda i: sm7.run_trial(PAPER, trial=i)]
    for call in cameras + others:
        for index in (2**31, 2**40, -2**40, 2**70, -2**70, np.int64(2**40)):
            with pytest.raises(IndexError, match=f"(got|index|id) {index}( out of range 0..|$)"):
                call(index)
    for call in others:
        with pytest.raises(TypeError, match="expected an integer, got 1.5"):
            call(1.5)
    for trials in (2**40, -2**40, 2**70):
        with pytest.raises(ValueError, match=f"trials: expected 1..100000, got {trials}$"):
            sm7.run(paper, trials=trials)
    # NumPy's integers index as Python's do.
    assert cell.geom_name(np.int64(0)) == cell.geom_name(0)
    assert np.array_equal(cell.segmentation(np.int32(1)), cell.segmentation(1))


def test_cameras_of_different_sizes_in_turn_keep_the_memory_bounded():
    # The lens scene's cam_left is drawn through an ideal render larger than its 640 x 480 image
    # (the remap of its distortion), cam_centre at 640 x 480: segmentations alternating between them
    # change the size of what is drawn at every call. Each such change used to leave about 2 MB of
    # GL buffers behind (over 200 MB for the 100 calls here); now, once both have been drawn, the
    # calls allocate nothing that outlives them. The bound, 20 MB, is room for the allocator's own
    # caching, an order of magnitude below the old growth; the resident set is /proc/self/statm's
    # second field, in pages.
    cell = sm7.Cell(ROOT / "scenes" / "examples" / "lens.yaml")
    page = os.sysconf("SC_PAGE_SIZE")

    def resident_mb():
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * page / 2**20

    first = [cell.segmentation(0), cell.segmentation(1)]  # plans made, buffers at their largest
    before = resident_mb()
    for i in range(100):
        labels = cell.segmentation(i % 2)
    growth = resident_mb() - before
    assert growth < 20, f"{growth:.1f} MB more after 100 segmentations"
    # And the frames are the ones drawn first (the same scene and camera: the same labels).
    assert np.array_equal(labels, first[1]) and not np.array_equal(first[0], first[1])
