"""The dataset's bop/ folder read as the BOP toolkit reads a scene-wise dataset
(bop_toolkit_lib/inout.py: load_json(keys_to_int), load_scene_camera, load_scene_gt, load_depth,
load_ply; dataset_params.py's path templates), every field checked against the native labels
(samples/NNNNNN/labels.json) and the files against each other."""

import json
import os

import numpy as np
import pytest
from PIL import Image

# Tolerances: projections are exact algebra on the same doubles (1e-6 px); depth is 0.1 mm per
# unit on top of a 24-bit depth buffer (0.5 mm).
PX_TOL = 1e-6
DEPTH_TOL_MM = 0.5


def load_json(path, keys_to_int=False):
    with open(path) as f:
        content = json.load(f)
    if keys_to_int:
        content = {int(k) if k.isdigit() else k: v for k, v in content.items()}
    return content


def load_ply_ascii(path):
    """A mirror of inout.load_ply for ASCII files: the header's properties, then the rows."""
    with open(path) as f:
        lines = f.read().splitlines()
    assert lines[0] == "ply" and lines[1] == "format ascii 1.0"
    texture, n_pts, n_faces, props, section, i = None, 0, 0, [], None, 2
    while lines[i] != "end_header":
        words = lines[i].split()
        if lines[i].startswith("comment TextureFile"):
            texture = words[-1]
        elif words[:2] == ["element", "vertex"]:
            n_pts, section = int(words[-1]), "vertex"
        elif words[:2] == ["element", "face"]:
            n_faces, section = int(words[-1]), "face"
        elif words[0] == "property" and section == "vertex":
            props.append(words[-1])
        i += 1
    rows = [list(map(float, l.split())) for l in lines[i + 1:i + 1 + n_pts]]
    faces = [list(map(int, l.split())) for l in lines[i + 1 + n_pts:i + 1 + n_pts + n_faces]]
    data = np.array(rows)
    model = {"pts": data[:, [props.index(p) for p in "xyz"]], "texture_file": texture,
             "normals": data[:, [props.index(p) for p in ("nx", "ny", "nz")]],
             "texture_uv": data[:, [props.index("texture_u"), props.index("texture_v")]],
             "faces": np.array(faces)}
    return model


def read_png(path):
    return np.array(Image.open(path))


def calc_2d_bbox(xs, ys):
    """bop_toolkit_lib/misc.calc_2d_bbox."""
    return [int(xs.min()), int(ys.min()), int(xs.max() - xs.min()), int(ys.max() - ys.min())]


def native_labels(dataset):
    samples = dataset / "samples"
    return {int(d): load_json(samples / d / "labels.json") for d in sorted(os.listdir(samples))}


def test_dataset_level_files(dataset):
    bop = dataset / "bop"
    labels = native_labels(dataset)
    cam = load_json(bop / "camera.json")
    assert set(cam) == {"cx", "cy", "depth_scale", "fx", "fy", "height", "width"}
    first = labels[min(labels)]["cameras"][0]
    assert cam["fx"] == first["K"][0][0] and cam["fy"] == first["K"][1][1]
    assert cam["cx"] == first["K"][0][2] and cam["cy"] == first["K"][1][2]
    assert (cam["width"], cam["height"]) == (first["width_px"], first["height_px"])
    assert cam["depth_scale"] == pytest.approx(0.1)

    info = load_json(bop / "models" / "models_info.json", keys_to_int=True)
    assert list(info) == [1]
    size = labels[min(labels)]["tag_model"]["size_mm"]
    model = load_ply_ascii(bop / "models" / "obj_000001.ply")
    pts = model["pts"]
    # models_info as the BOP toolkit computes it (scripts/calc_model_info.py): the 3D box of the
    # vertices and the largest distance between two of them.
    for k, axis in enumerate("xyz"):
        assert info[1]["min_" + axis] == pytest.approx(pts[:, k].min(), abs=1e-6)
        assert info[1]["size_" + axis] == pytest.approx(np.ptp(pts[:, k]), abs=1e-6)
        assert info[1]["size_" + axis] == pytest.approx(size[k], abs=1e-6)
    d = np.sqrt(((pts[:, None, :] - pts[None, :, :]) ** 2).sum(-1)).max()
    assert info[1]["diameter"] == pytest.approx(d, abs=1e-6)
    # The origin is the centre of the model's 3D bounding box (docs/bop_datasets_format.md).
    assert np.allclose(pts.min(0) + pts.max(0), 0.0, atol=1e-9)
    assert np.allclose(np.linalg.norm(model["normals"], axis=1), 1.0)
    assert model["faces"].shape == (12, 4) and (model["faces"][:, 0] == 3).all()
    assert (model["texture_uv"] >= 0).all() and (model["texture_uv"] <= 1).all()
    texture = bop / "models" / model["texture_file"]
    assert texture.is_file() and Image.open(texture).size[0] > 0


def test_scenes_match_the_native_labels(dataset):
    bop = dataset / "bop"
    labels = native_labels(dataset)
    cameras = len(labels[min(labels)]["cameras"])
    assert sorted(os.listdir(bop / "train")) == ["%06d" % c for c in range(cameras)]
    checked_depth = 0
    for c in range(cameras):
        scene = bop / "train" / ("%06d" % c)
        scene_camera = load_json(scene / "scene_camera.json", keys_to_int=True)
        scene_gt = load_json(scene / "scene_gt.json", keys_to_int=True)
        scene_gt_info = load_json(scene / "scene_gt_info.json", keys_to_int=True)
        assert sorted(scene_camera) == sorted(labels) == sorted(scene_gt) == sorted(scene_gt_info)
        for im_id, L in labels.items():
            cam = L["cameras"][c]
            sc = scene_camera[im_id]
            assert set(sc) == {"cam_K", "cam_R_w2c", "cam_t_w2c", "depth_scale"}
            K = np.array(sc["cam_K"], np.float64).reshape((3, 3))
            R_w2c = np.array(sc["cam_R_w2c"], np.float64).reshape((3, 3))
            t_w2c = np.array(sc["cam_t_w2c"], np.float64).reshape((3, 1))
            assert np.array_equal(K, np.array(cam["K"]))
            assert np.allclose(R_w2c, np.array(cam["R_CW"]), atol=1e-12)
            # The camera's centre in the world, mm: -R^T t.
            assert np.allclose(-R_w2c.T @ t_w2c, np.array(cam["position_mm"]).reshape(3, 1),
                               atol=1e-6)
            assert sc["depth_scale"] == pytest.approx(0.1)

            assert len(scene_gt[im_id]) == 1
            gt = scene_gt[im_id][0]
            assert set(gt) == {"cam_R_m2c", "cam_t_m2c", "obj_id"} and gt["obj_id"] == 1
            R = np.array(gt["cam_R_m2c"], np.float64).reshape((3, 3))
            t = np.array(gt["cam_t_m2c"], np.float64).reshape((3, 1))
            assert np.allclose(R @ R.T, np.eye(3), atol=1e-9) and np.linalg.det(R) > 0
            # P_m2i = K [R, t] puts the model's black-square corners (8 of the 10 cells across,
            # on the +z face) and the face's centre on the native labels' pixels.
            sx, sy, sz = L["tag_model"]["size_mm"]
            corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]  # bottom-left, ..., top-left
            points = [(0.0, 0.0, sz / 2)] + [(0.4 * sx * u, 0.4 * sy * v, sz / 2) for u, v in corners]
            truth = [cam["P"]["pixel_px"]] + [k["pixel_px"] for k in cam["tag_corners"]]
            for p, px in zip(points, truth):
                q = K @ (R @ np.array(p).reshape(3, 1) + t)
                assert np.allclose((q[:2] / q[2]).ravel(), px, atol=PX_TOL), (c, im_id, p)

            info = scene_gt_info[im_id][0]
            assert set(info) == {"bbox_obj", "bbox_visib", "px_count_all", "px_count_valid",
                                 "px_count_visib", "visib_fract"}
            mask = read_png(scene / "mask" / ("%06d_000000.png" % im_id)) > 0
            visib = read_png(scene / "mask_visib" / ("%06d_000000.png" % im_id)) > 0
            depth_png = Image.open(scene / "depth" / ("%06d.png" % im_id))
            depth = np.array(depth_png).astype(np.float32) * sc["depth_scale"]  # load_depth, mm
            gray = Image.open(scene / "gray" / ("%06d.png" % im_id))
            assert gray.mode == "L" and gray.size == (cam["width_px"], cam["height_px"])
            assert depth.shape == mask.shape == visib.shape == (cam["height_px"], cam["width_px"])
            assert np.array(depth_png).dtype in (np.uint16, np.int32) and depth.max() < 6553.6
            with open(scene / "gray" / ("%06d.png" % im_id), "rb") as f, \
                    open(dataset / "samples" / ("%06d" % im_id) / cam["image"], "rb") as g:
                assert f.read() == g.read()
            assert info["px_count_all"] == mask.sum() == cam["tag_pixels_unoccluded"]
            assert info["px_count_visib"] == visib.sum() == cam["tag_pixels_visible"]
            assert not (visib & ~mask).any()
            assert info["px_count_valid"] == (depth[mask] > 0).sum()
            assert info["visib_fract"] == pytest.approx(
                visib.sum() / mask.sum() if mask.sum() else 0.0, abs=1e-15)
            if visib.any():
                ys, xs = mask.nonzero()
                assert info["bbox_obj"] == calc_2d_bbox(xs, ys)
                ys, xs = visib.nonzero()
                assert info["bbox_visib"] == calc_2d_bbox(xs, ys)
            else:
                assert info["bbox_obj"] == info["bbox_visib"] == [-1, -1, -1, -1]

            # Depth is the Z in the camera frame: on the visible face (away from its outline) the ray of pixel (u, v) meets the face's plane n . x = n . x0,
            # n = R's third column, x0 = R (0, 0, sz/2) + t, at Z = depth.
            # Eroded twice: the plate's 3 mm sides show as strips up to about 1 px wide.
            inner = visib.copy()
            for _ in range(2):
                e = inner.copy()
                e[1:, :] &= inner[:-1, :]
                e[:-1, :] &= inner[1:, :]
                e[:, 1:] &= inner[:, :-1]
                e[:, :-1] &= inner[:, 1:]
                inner = e
            if inner.any():
                n = R[:, 2]
                x0 = (R @ np.array([[0.0], [0.0], [sz / 2]]) + t).ravel()
                ys, xs = inner.nonzero()
                rays = np.linalg.inv(K) @ np.vstack([xs, ys, np.ones_like(xs)])
                z = (n @ x0) / (n @ rays)
                assert np.abs(depth[ys, xs] - z).max() < DEPTH_TOL_MM
                checked_depth += len(xs)
    assert checked_depth > 1000
