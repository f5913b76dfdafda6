"""scripts/docs_tables.py: the committed tables equal their data, and the check fails when either a
table or its data is changed by hand."""
import json
import os
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "docs_tables.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import docs_tables  # noqa: E402


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


@pytest.fixture
def copy(tmp_path):
    """A copy of the repository's documents and docs/data/, for the script's --root."""
    shutil.copy(os.path.join(ROOT, "README.md"), tmp_path / "README.md")
    shutil.copytree(os.path.join(ROOT, "docs"), tmp_path / "docs")
    yield tmp_path
    docs_tables.set_root(ROOT)


def test_the_committed_tables_equal_their_data():
    p = run("check")
    assert p.returncode == 0, p.stderr


def test_a_number_changed_by_hand_in_a_table_fails(copy):
    readme = (copy / "README.md").read_text()
    begin = readme.index("<!-- generated table: paper-conditions -->")
    row = readme.index("| no obstacle |", begin)
    end = readme.index("\n", row)
    # One digit of the mean placement error of the no-obstacle row.
    cells = readme[row:end].split("|")
    cells[2] = cells[2].replace("0.5", "0.6", 1)
    (copy / "README.md").write_text(readme[:row] + "|".join(cells) + readme[end:])
    p = run("check", "--root", str(copy))
    assert p.returncode == 1
    assert "README.md" in p.stderr and "'paper-conditions'" in p.stderr


def test_data_changed_without_the_tables_fails(copy):
    path = copy / "docs" / "data" / "paper" / "summary.json"
    doc = json.loads(path.read_text())
    doc["conditions"][0]["summary"]["placement_error_rms_mm"]["mean"] += 0.01
    path.write_text(json.dumps(doc))
    p = run("check", "--root", str(copy))
    assert p.returncode == 1 and "'paper-conditions'" in p.stderr


def test_an_unknown_or_unclosed_table_is_refused(copy):
    studies = copy / "docs" / "studies.md"
    studies.write_text(studies.read_text() + "\n<!-- generated table: no-such-table -->\n")
    p = run("check", "--root", str(copy))
    assert p.returncode != 0 and "no-such-table" in p.stderr
    studies.write_text(studies.read_text().replace("no-such-table", "study-approach"))
    p = run("check", "--root", str(copy))
    assert p.returncode != 0 and "not closed" in p.stderr


def condition(region, type_, e9, fit):
    """One condition of `paper`'s summary.json: e9 = (mean, std, min, max) mm, fit = (min, max) px."""
    keys = ("mean", "std", "min", "max")
    return {"condition": f"{region}_type_{type_}", "region": region, "type": type_,
            "summary": {"placement_error_rms_mm": dict(zip(keys, e9)),
                        "fit_rms_px": {"min": fit[0], "max": fit[1]}},
            "paper_placement_error_rms_text": "1.0-2.0" if region == "A" else "9.9",
            "paper_fit_error_px": "0.1-0.2"}


def test_the_paper_table_groups_as_its_rows_say(copy):
    """Constructed numbers, each row's text worked out from the table's stated rules: one condition
    is mean ± std (min–max); two are both means ± the larger std; more are the means' range ± the
    largest std; the fit column is the range over the group's cameras."""
    conditions = [condition("-", 0, (0.5, 0.01, 0.49, 0.52), (0.1, 0.2))]
    for t in range(1, 12):
        conditions.append(condition("A", t, (0.5 + t / 1000, 0.01 + t / 10000, 0.4, 0.6),
                                    (0.1 + t / 100, 0.3)))
    for t in (1, 2, 3):
        conditions.append(condition("B", t, (t, 0.02, t - 0.1, t + 0.1), (0.05, 0.25)))
    (copy / "docs" / "data" / "paper" / "summary.json").write_text(
        json.dumps({"conditions": conditions}))
    docs_tables.set_root(str(copy))
    rows = docs_tables.render_paper_conditions().split("\n")[2:]
    assert rows[0] == "| no obstacle | 0.500 ± 0.010 (0.490–0.520) | 9.9 | 0.100–0.200 | 0.1–0.2 |"
    # types 1-4: means 0.501..0.504, largest std 0.0104; fits 0.11..0.3
    assert rows[1] == ("| region A, types 1–4 | 0.501–0.504 ± 0.010 | 1.0–2.0 | 0.110–0.300 "
                       "| 0.1–0.2 |")
    assert rows[3] == "| region A, type 9, 10 | 0.509, 0.510 ± 0.011 | | 0.190–0.300 | |"
    assert rows[4] == ("| region A, type 11 (52 %) | 0.511 ± 0.011 (0.400–0.600) | | 0.210–0.300 "
                       "| |")
    assert rows[5] == "| region B, type 1 | 1.000 ± 0.020 (0.900–1.100) | 9.9 | 0.050–0.250 | 0.1–0.2 |"
    assert rows[7] == "| region B, type 3 | 3.000 ± 0.020 (2.900–3.100) | 9.9 | 0.050–0.250 | |"


def visib_bins(counts):
    """summary.json's by_visib_fract from {bin: (images, detected, centre error mean, max px)}: the
    eleven bins [0, 0.1) … [0.9, 1) and 1, empty where not given."""
    bins = []
    for b in range(11):
        images, detected, mean, worst = counts.get(b, (0, 0, None, None))
        bins.append({"visib_fract_lo": b / 10, "visib_fract_hi": min(1.0, (b + 1) / 10),
                     "images": images, "detected": detected,
                     "detection_rate": detected / images if images else None,
                     "centre_error_mean_px": mean, "centre_error_median_px": mean,
                     "centre_error_max_px": worst})
    return bins


def dataset_summary(robot_least=0.99248):
    """A constructed `dataset` summary.json: 10 samples, 30 images."""
    return {"samples": 10, "images": 30, "images_with_tag": 30, "occluded_share_spec": 0.6,
            "samples_occluded_by_design": 6, "samples_with_tag_hidden_by_obstacle": 5,
            "samples_with_tag_hidden": 9, "images_partly_hidden": 12, "images_fully_hidden": 2,
            "by_visib_fract": visib_bins({0: (2, 0, None, None), 4: (3, 1, 0.5, 0.5),
                                          8: (2, 1, 0.1, 0.1), 9: (7, 6, 0.06, 0.2),
                                          10: (16, 16, 0.05, 0.3)}),
            "hidden_by_obstacle": {"images": 8, "visib_fract_min": 0.0, "by_visib_fract": visib_bins(
                {0: (2, 0, None, None), 4: (3, 1, 0.5, 0.5), 8: (2, 1, 0.1, 0.1),
                 9: (1, 0, None, None)})},
            "hidden_by_robot_only": {"images": 6, "visib_fract_min": robot_least,
                                     "by_visib_fract": visib_bins({9: (6, 6, 0.07, 0.2)})}}


def test_the_dataset_tables_pool_and_split_the_bins_as_their_rows_say(copy):
    """Constructed numbers, each row worked out by hand: bins below 0.9 pooled (images and detections
    added, the centre error's mean weighted by the detections: (0.5 + 0.1) / 2, its max the largest),
    [0.9, 1) from the two parts of the hidden images, rates to two decimals; the counts as given,
    shares of the samples to 0.1 %."""
    path = copy / "docs" / "data" / "dataset-occlusion" / "summary.json"
    path.write_text(json.dumps(dataset_summary()))
    docs_tables.set_root(str(copy))
    rows = docs_tables.render_dataset_occlusion().split("\n")[2:]
    assert rows == ["| 0 – 0.9 | 7 | 2 | 0.29 | 0.300 / 0.500 |",
                    "| 0.9 – < 1, an obstacle over the tag | 1 | 0 | 0.00 | – |",
                    "| 0.9 – < 1, only the robot's tool over it | 6 | 6 | 1.00 | 0.070 / 0.200 |",
                    "| 1 (whole tag) | 16 | 16 | 1.00 | 0.050 / 0.300 |"]
    rows = docs_tables.render_dataset_occlusion_counts().split("\n")[2:]
    assert rows[0] == "| occluded by design (the spec's occluded_share: 60 %) | 6 of 10 (60.0 %) |"
    assert rows[2] == ("| samples whose tag anything hides in some camera, the robot's tool included "
                       "| 9 of 10 (90.0 %) |")
    assert rows[4] == "| images with the tag fully hidden | 2 of 30 |"
    # 1 - 0.99248 = 0.752 %
    assert rows[6] == "| their least visible fraction | 0.9925 (the tool hides 0.75 % of the face) |"


def test_a_split_that_does_not_add_up_to_its_bin_is_refused(copy):
    doc = dataset_summary()
    doc["hidden_by_robot_only"]["by_visib_fract"][9]["images"] = 5  # 1 + 5 of the bin's 7
    (copy / "docs" / "data" / "dataset-occlusion" / "summary.json").write_text(json.dumps(doc))
    p = run("check", "--root", str(copy))
    assert p.returncode != 0 and "[0.9, 1)" in p.stderr


def test_every_source_has_a_table_in_some_document():
    """`update` of a source whose files no table reads would keep data nothing checks."""
    for name in docs_tables.SOURCES:
        assert any(source == name for source, _ in docs_tables.TABLES.values()), name
