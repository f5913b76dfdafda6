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
