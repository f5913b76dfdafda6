"""dataset-eval's keypoint AP / AR against an independent NumPy implementation of COCO's keypoint
evaluation as pycocotools' cocoeval.py describes it (written here from that description: OKS per
gt/dt pair, greedy matching per image and OKS threshold, ignored ground truth and out-of-range
detections, precision at 101 recall points), on the tests' shared dataset with the labels' own
detections perturbed and duplicated so that every rule is exercised."""

import json
import subprocess
import os

import numpy as np

THRESHOLDS = np.linspace(0.5, 0.95, 10)
RECALLS = np.linspace(0.0, 1.0, 101)
AREAS = [(0.0, 1e10), (32.0 ** 2, 96.0 ** 2), (96.0 ** 2, 1e10)]
MAX_DETS = 20


def oks(gt, dt, sigmas):
    g = np.array(gt["keypoints"], float)
    d = np.array(dt["keypoints"], float)
    var = (2 * sigmas) ** 2
    labelled = g[2::3] > 0
    if labelled.any():
        dx, dy = d[0::3] - g[0::3], d[1::3] - g[1::3]
    else:
        x, y, w, h = gt["bbox"]
        dx = np.maximum(0, x - w - d[0::3]) + np.maximum(0, d[0::3] - (x + 2 * w))
        dy = np.maximum(0, y - h - d[1::3]) + np.maximum(0, d[1::3] - (y + 2 * h))
    e = (dx ** 2 + dy ** 2) / var / (gt["area"] + np.spacing(1)) / 2
    if labelled.any():
        e = e[labelled]
    return float(np.mean(np.exp(-e)))


def evaluate(gts, dts, image_ids, sigmas):
    use_box = bool(dts) and "bbox" in dts[0]
    for d in dts:
        if use_box:
            d["_area"] = d["bbox"][2] * d["bbox"][3]
        else:
            x, y = d["keypoints"][0::3], d["keypoints"][1::3]
            d["_area"] = (max(x) - min(x)) * (max(y) - min(y))
    precision = -np.ones((len(THRESHOLDS), len(RECALLS), len(AREAS)))
    recall = -np.ones((len(THRESHOLDS), len(AREAS)))
    for a, (lo, hi) in enumerate(AREAS):
        scores, matched, ignored, n_gt = [], [], [], 0
        for image in sorted(image_ids):
            g = [x for x in gts if x["image_id"] == image]
            d = [x for x in dts if x["image_id"] == image]
            if not g and not d:
                continue
            d = sorted(d, key=lambda x: -x["score"])[:MAX_DETS]  # sorted() is stable
            g_ign = [bool(x["iscrowd"]) or x["num_keypoints"] == 0 or not lo <= x["area"] <= hi
                     for x in g]
            order = sorted(range(len(g)), key=lambda j: g_ign[j])
            g = [g[j] for j in order]
            g_ign = [g_ign[j] for j in order]
            n_gt += sum(not x for x in g_ign)
            m = np.zeros((len(THRESHOLDS), len(d)), bool)
            ig = np.zeros((len(THRESHOLDS), len(d)), bool)
            for t, thr in enumerate(THRESHOLDS):
                taken = [False] * len(g)
                for i, det in enumerate(d):
                    best, pick = min(thr, 1 - 1e-10), -1
                    for j, gt in enumerate(g):
                        if taken[j] and not gt["iscrowd"]:
                            continue
                        if pick > -1 and not g_ign[pick] and g_ign[j]:
                            break
                        o = oks(gt, det, sigmas)
                        if o < best:
                            continue
                        best, pick = o, j
                    if pick > -1:
                        m[t, i], ig[t, i], taken[pick] = True, g_ign[pick], True
            outside = np.array([not lo <= det["_area"] <= hi for det in d], bool)
            ig |= ~m & outside[None, :]
            scores += [det["score"] for det in d]
            matched.append(m)
            ignored.append(ig)
        if not matched or n_gt == 0:
            continue
        order = np.argsort(-np.array(scores), kind="mergesort")
        m = np.concatenate(matched, axis=1)[:, order]
        ig = np.concatenate(ignored, axis=1)[:, order]
        for t in range(len(THRESHOLDS)):
            tp = np.cumsum(m[t] & ~ig[t])
            fp = np.cumsum(~m[t] & ~ig[t])
            rc = tp / n_gt
            pr = list(tp / (tp + fp + np.spacing(1)))
            recall[t, a] = rc[-1] if len(rc) else 0
            for i in range(len(pr) - 1, 0, -1):
                pr[i - 1] = max(pr[i - 1], pr[i])
            idx = np.searchsorted(rc, RECALLS, side="left")
            precision[t, :, a] = [pr[k] if k < len(pr) else 0.0 for k in idx]

    def mean(x):
        x = x[x > -1]
        return float(np.mean(x)) if x.size else -1.0

    return {"AP": mean(precision[:, :, 0]), "AP50": mean(precision[0, :, 0]),
            "AP75": mean(precision[5, :, 0]), "AP_medium": mean(precision[:, :, 1]),
            "AP_large": mean(precision[:, :, 2]), "AR": mean(recall[:, 0]),
            "AR50": mean(recall[0, 0:1]), "AR75": mean(recall[5, 0:1]),
            "AR_medium": mean(recall[:, 1]), "AR_large": mean(recall[:, 2])}


def detections(dataset, rng):
    """The labels' detections, moved by up to 3 px, plus shifted duplicates and stray results."""
    with open(dataset / "annotations.json") as f:
        coco = json.load(f)
    results = []
    for im in coco["images"]:
        with open(dataset / im["file_name"].rsplit("/", 1)[0] / "labels.json") as f:
            labels = json.load(f)
        (cam,) = [c for c in labels["cameras"] if c["name"] == im["camera"]]
        det = cam["detection"]
        if det is None:
            if rng.random() < 0.3:  # a false detection somewhere in the image
                kp = [float(v) for _ in range(5) for v in (*rng.uniform(0, 400, 2), 2)]
                results.append({"image_id": im["id"], "category_id": 1, "keypoints": kp,
                                "score": float(rng.uniform(0, 50))})
            continue
        kp = []
        for p in [det["centre_px"]] + det["corners_px"]:
            kp += [p[0] + float(rng.uniform(-3, 3)), p[1] + float(rng.uniform(-3, 3)), 2]
        results.append({"image_id": im["id"], "category_id": 1, "keypoints": kp,
                        "score": det["decision_margin"]})
        if rng.random() < 0.4:
            dup = [v + (1.5 if k % 3 != 2 else 0) for k, v in enumerate(kp)]
            results.append({"image_id": im["id"], "category_id": 1, "keypoints": dup,
                            "score": float(rng.uniform(0, 100))})
    return coco, results


def test_dataset_eval_matches_the_reference_evaluation(dataset, tmp_path):
    rng = np.random.default_rng(7)
    coco, results = detections(dataset, rng)
    assert len(results) > len(coco["annotations"]) // 2
    sigmas = np.array(coco["info"]["kpt_oks_sigmas"])
    for name, res in (("plain", results),
                      ("boxed", [dict(r, bbox=[0, 0, 40 + 5 * i, 45]) for i, r in enumerate(results)])):
        path = tmp_path / (name + ".json")
        path.write_text(json.dumps(res))
        out = tmp_path / ("out_" + name)
        r = subprocess.run([os.environ["SM7_CLI"], "dataset-eval", str(dataset), "--detections",
                            str(path), "-o", str(out)], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        with open(out / "evaluation.json") as f:
            got = json.load(f)["keypoints"]
        expected = evaluate(coco["annotations"], [dict(x) for x in res],
                            [im["id"] for im in coco["images"]], sigmas)
        for key, value in expected.items():
            assert abs(got[key] - value) < 1e-12, (name, key, got[key], value)
        assert 0 < expected["AP"] < 1  # the perturbations matter: neither nothing nor everything
