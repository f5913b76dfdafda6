"""annotations.json against the COCO format's rules, as the COCO API reads them
(PythonAPI/pycocotools/coco.py: createIndex, loadRes; cocoeval.py: what the keypoint evaluation
uses: keypoints, num_keypoints, area, bbox, iscrowd, one sigma per keypoint), every field checked
against the sample's masks and native labels."""

import json

import numpy as np
from matplotlib.path import Path
from PIL import Image

REQUIRED = {"id", "image_id", "category_id", "segmentation", "area", "bbox", "iscrowd",
            "keypoints", "num_keypoints"}


def load(dataset):
    with open(dataset / "annotations.json") as f:
        return json.load(f)


def test_structure_ids_and_joins(dataset):
    coco = load(dataset)
    for key in ("info", "images", "annotations", "categories"):
        assert key in coco
    image_ids = [im["id"] for im in coco["images"]]
    ann_ids = [a["id"] for a in coco["annotations"]]
    cat_ids = [c["id"] for c in coco["categories"]]
    assert len(set(image_ids)) == len(image_ids) and len(set(ann_ids)) == len(ann_ids)
    assert len(set(cat_ids)) == len(cat_ids) == 1
    assert all(isinstance(i, int) and i > 0 for i in image_ids + ann_ids + cat_ids)
    images = {im["id"]: im for im in coco["images"]}
    (cat,) = coco["categories"]
    k = len(cat["keypoints"])
    assert k == 5 and len(coco["info"]["kpt_oks_sigmas"]) == k
    assert all(0 < s < 1 for s in coco["info"]["kpt_oks_sigmas"])
    for a, b in cat["skeleton"]:
        assert 1 <= a <= k and 1 <= b <= k
    for im in coco["images"]:
        with Image.open(dataset / im["file_name"]) as png:
            assert png.size == (im["width"], im["height"])
    assert len(coco["annotations"]) > 0
    for a in coco["annotations"]:
        assert REQUIRED <= set(a)
        assert a["image_id"] in images and a["category_id"] in cat_ids
        assert a["iscrowd"] == 0
        assert len(a["keypoints"]) == 3 * k


def sample_of(dataset, image):
    sample = dataset / image["file_name"].rsplit("/", 1)[0]
    with open(sample / "labels.json") as f:
        labels = json.load(f)
    (cam,) = [c for c in labels["cameras"] if c["name"] == image["camera"]]
    return sample, cam


def raster(polygons, width, height):
    """Pixels whose centre (i + 0.5, j + 0.5) in COCO's pixel-edge coordinates lies inside a polygon
    (COCO's maskApi.c rleFrPoly samples the same centres; several polygons: their union)."""
    xs, ys = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    centres = np.column_stack([xs.ravel(), ys.ravel()])
    inside = np.zeros(width * height, bool)
    for p in polygons:
        inside |= Path(np.array(p).reshape(-1, 2)).contains_points(centres, radius=1e-9)
    return inside.reshape(height, width)


def test_every_annotation_against_its_mask_and_labels(dataset):
    coco = load(dataset)
    images = {im["id"]: im for im in coco["images"]}
    annotated = set()
    for a in coco["annotations"]:
        image = images[a["image_id"]]
        annotated.add(image["id"])
        sample, cam = sample_of(dataset, image)
        visib = np.array(Image.open(sample / cam["mask_visib_image"])) > 0
        assert a["area"] == visib.sum() == cam["tag_pixels_visible"] > 0
        # bbox: COCO's [x, y, w, h] of the same pixels, in pixel edges, inside the image.
        ys, xs = visib.nonzero()
        assert a["bbox"] == [xs.min(), ys.min(), xs.max() - xs.min() + 1, ys.max() - ys.min() + 1]
        x, y, w, h = a["bbox"]
        assert x >= 0 and y >= 0 and w > 0 and h > 0
        assert x + w <= image["width"] and y + h <= image["height"]
        assert w * h >= a["area"]
        # segmentation: COCO's annToMask of it is the mask, pixel for pixel. Polygons (at least 4
        # integer pixel corners: a list of 4 numbers would be read as a box by the COCO API) inside
        # the bbox, filled by COCO's rule (pixel centres inside); uncompressed RLE (column-major
        # runs, the first of background) where the mask has a hole.
        seg = a["segmentation"]
        if isinstance(seg, dict):
            assert seg["size"] == [image["height"], image["width"]]
            runs = np.array(seg["counts"])
            assert runs.sum() == image["width"] * image["height"]
            values = np.arange(len(runs)) % 2 == 1
            filled = np.repeat(values, runs).reshape(image["width"], image["height"]).T
        else:
            assert isinstance(seg, list) and seg
            for p in seg:
                assert len(p) >= 8 and len(p) % 2 == 0
                assert all(isinstance(c, int) for c in p)
                q = np.array(p).reshape(-1, 2)
                assert (q[:, 0] >= x).all() and (q[:, 0] <= x + w).all()
                assert (q[:, 1] >= y).all() and (q[:, 1] <= y + h).all()
            filled = raster(seg, image["width"], image["height"])
        assert (filled == visib).all(), image["file_name"]
        # keypoints: the native pixels unchanged (pixel indices), v as the labels say.
        points = [cam["P"]] + cam["tag_corners"]
        kp = np.array(a["keypoints"], float).reshape(-1, 3)
        for (u, v, vis), point in zip(kp, points):
            if not point["in_image"]:
                assert (u, v, vis) == (0, 0, 0)
            else:
                assert [u, v] == point["pixel_px"]
                assert vis == (2 if point["visible"] else 1)
        assert a["num_keypoints"] == int((kp[:, 2] > 0).sum())
    # Every image with visible tag pixels has its annotation, and only those.
    for im in coco["images"]:
        _, cam = sample_of(dataset, im)
        assert (cam["tag_pixels_visible"] > 0) == (im["id"] in annotated)


def test_keypoint_evaluation_inputs_as_cocoeval_uses_them(dataset):
    """COCOeval(gt, dt, 'keypoints') with params.kpt_oks_sigmas = info's sigmas: its computeOks
    indexes sigmas by keypoint and divides by the gt's area; a detection equal to the gt scores
    OKS 1."""
    coco = load(dataset)
    sigmas = np.array(coco["info"]["kpt_oks_sigmas"])
    variances = (sigmas * 2) ** 2
    for a in coco["annotations"]:
        g = np.array(a["keypoints"])
        xg, yg, vg = g[0::3], g[1::3], g[2::3]
        assert len(xg) == len(sigmas)
        if np.count_nonzero(vg > 0) == 0:
            continue
        d = g.copy()
        e = ((d[0::3] - xg) ** 2 + (d[1::3] - yg) ** 2) / variances / (a["area"] + np.spacing(1)) / 2
        assert np.sum(np.exp(-e[vg > 0])) / e[vg > 0].shape[0] == 1.0
        # One pixel off in x for every keypoint: exp(-1 / (2 area (2 sigma)^2)).
        d[0::3] += 1
        e = ((d[0::3] - xg) ** 2 + (d[1::3] - yg) ** 2) / variances / (a["area"] + np.spacing(1)) / 2
        expected = np.exp(-1.0 / (2 * a["area"] * (2 * sigmas[0]) ** 2))
        assert abs(np.mean(np.exp(-e[vg > 0])) - expected) < 1e-12
