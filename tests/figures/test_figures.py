"""The figure scripts (python/sm7_figures) on small fixed data: every figure function draws, in
every format, the same bytes each time; what the figures must show is there; bad input is refused
with exit status 2 and nothing written; a Python without matplotlib exits 3."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.collections import PolyCollection

from conftest import DATA_DIR, PYTHON_DIR
from sm7_figures.__main__ import main
from sm7_figures.data import read_table
from sm7_figures.figures import FIGURES

MAGIC = {"png": b"\x89PNG\r\n\x1a\n", "svg": b"<?xml", "pdf": b"%PDF-"}


def figure(name):
    draw, columns = FIGURES[name]
    return draw(read_table(os.path.join(DATA_DIR, f"{name}_data.csv"), columns))


def test_every_figure_has_fixed_data():
    assert sorted(f"{name}_data.csv" for name in FIGURES) == sorted(os.listdir(DATA_DIR))


@pytest.mark.parametrize("fmt", ["png", "svg", "pdf"])
@pytest.mark.parametrize("name", sorted(FIGURES))
def test_draws_each_figure_in_each_format(data, name, fmt):
    assert main(["--formats", fmt, str(data / f"{name}_data.csv")]) == 0
    with open(data / f"{name}.{fmt}", "rb") as f:
        assert f.read(len(MAGIC[fmt])) == MAGIC[fmt]
    others = {"png", "svg", "pdf"} - {fmt}
    assert not any((data / f"{name}.{o}").exists() for o in others)
    assert not [p for p in os.listdir(data) if ".tmp-" in p]


def test_a_folder_draws_all_of_its_figures_the_same_each_time(data):
    assert main(["--formats", "png,svg,pdf", str(data)]) == 0
    first = {p: (data / p).read_bytes() for p in os.listdir(data) if not p.endswith(".csv")}
    assert len(first) == 3 * len(FIGURES)
    assert main(["--formats", "png,svg,pdf", str(data)]) == 0
    for p, content in first.items():
        assert (data / p).read_bytes() == content, p
    # No date in the vector formats' metadata.
    for name in FIGURES:
        assert b"<dc:date>" not in first[f"{name}.svg"]
        assert b"/CreationDate" not in first[f"{name}.pdf"]


def test_svg_has_the_real_symbols(data):
    # SVG draws text as glyph paths named after the code point: ± is U+00B1, θ U+03B8, − U+2212.
    assert main(["--formats", "svg", str(data)]) == 0
    assert b"DejaVuSans-b1" in (data / "fig8_region_A.svg").read_bytes()
    tracks = (data / "tracks.svg").read_bytes()
    assert b"DejaVuSans-3b8" in tracks and b"DejaVuSans-2212" in tracks


def test_region_a_shows_the_papers_range_as_a_band():
    ax = figure("fig8_region_A").axes[0]
    bands = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(bands) == 1
    ys = bands[0].get_paths()[0].vertices[:, 1]
    assert ys.min() == pytest.approx(0.504) and ys.max() == pytest.approx(0.577)
    # Across region A's types (groups 1-3), not the no-obstacle group (0).
    xs = bands[0].get_paths()[0].vertices[:, 0]
    assert xs.min() == pytest.approx(0.5) and xs.max() == pytest.approx(3.5)
    # Error bars (std) on the simulated bars, whose legend entry says so.
    simulated = [c for c in ax.containers if c.get_label().startswith("simulated")]
    assert simulated[-1].errorbar is not None
    std = simulated[-1].errorbar.lines[2][0].get_segments()
    assert [round(y1 - y0, 6) for (_, y0), (_, y1) in std] == [0.022346, 0.024381, 0.024749,
                                                                0.018979]
    labels = ax.get_legend_handles_labels()[1]
    assert any("mean ± std" in label for label in labels)
    assert any("0.504–0.577" in label for label in labels)


def test_region_b_has_no_band_and_the_papers_bars():
    ax = figure("fig9_region_B").axes[0]
    assert not [c for c in ax.collections if isinstance(c, PolyCollection)]
    paper = [c for c in ax.containers if c.get_label() == "paper"]
    assert [round(p.get_height(), 3) for p in paper[0]] == [0.505, 0.639, 0.923, 1.218]


def test_tracks_have_a_residual_panel_under_each_coordinate():
    fig = figure("tracks")
    axes = fig.axes
    assert len(axes) == 4
    assert [ax.get_ylabel() for ax in axes] == ["Xc, Xm (px)", "Xc − Xm (px)", "Yc, Ym (px)",
                                                "Yc − Ym (px)"]
    assert all(ax.get_shared_x_axes().joined(axes[0], ax) for ax in axes)
    # The residual drawn is measured minus model, per camera.
    t = read_table(os.path.join(DATA_DIR, "tracks_data.csv"), FIGURES["tracks"][1])
    left = np.array(t.text("camera")) == "cam_left"
    drawn = axes[1].get_lines()[0].get_ydata()
    expected = (t.numbers("detected_x_px") - t.numbers("model_x_px"))[left]
    np.testing.assert_allclose(np.asarray(drawn, float), expected, rtol=1e-12, equal_nan=True)
    # Steps 8-12 have no vision data (the obstacle of A_type_5): shaded on every panel.
    for ax in axes:
        spans = [p.get_xy()[:, 0] for p in ax.patches]
        assert sorted(round(x.min() + 0.5) for x in spans) == [8, 9, 10, 11, 12]
        assert all(x.max() - x.min() == 1.0 for x in spans)


# Files written before a quantity took its one name (docs/names.md) must draw the same bytes.
OLD_HEADERS = [
    ("tracks", "detected_x_px,detected_y_px", "measured_x_px,measured_y_px"),
    ("fig8_region_A", ",placement_error_rms_mean_mm,", ",placement_error_rms_mm,"),
    ("fig9_region_B", ",placement_error_rms_mean_mm,", ",placement_error_rms_mm,"),
    ("compare_region_A", ",placement_error_rms_mean_mm,", ",placement_error_rms_mm,"),
    ("compare_region_B", ",placement_error_rms_mean_mm,", ",placement_error_rms_mm,"),
]


@pytest.mark.parametrize("fmt", ["png", "svg"])
@pytest.mark.parametrize("name, new, old", OLD_HEADERS)
def test_a_file_with_the_old_column_names_draws_the_same_figure(data, tmp_path, fmt, name, new,
                                                                old):
    header, rest = (data / f"{name}_data.csv").read_text().split("\n", 1)
    assert new in header
    folder = tmp_path / "old"
    folder.mkdir()
    (folder / f"{name}_data.csv").write_text(header.replace(new, old) + "\n" + rest)
    assert main(["--formats", fmt, str(data / f"{name}_data.csv")]) == 0
    assert main(["--formats", fmt, str(folder / f"{name}_data.csv")]) == 0
    assert (folder / f"{name}.{fmt}").read_bytes() == (data / f"{name}.{fmt}").read_bytes()


def test_an_old_name_beside_its_new_name_is_not_read_as_it(data):
    # A file with both names reads the new one; the old stays an ordinary (unread) column.
    path = data / "tracks_data.csv"
    header, rest = path.read_text().split("\n", 1)
    rows = [r + ",1e9" for r in rest.rstrip("\n").split("\n")]
    path.write_text(header + ",measured_x_px\n" + "\n".join(rows) + "\n")
    t = read_table(str(path), FIGURES["tracks"][1])
    assert not np.any(t.numbers("detected_x_px") == 1e9)
    np.testing.assert_array_equal(t.numbers("measured_x_px"), 1e9)


def test_dataset_summary_counts_images_per_bin_on_shared_axes():
    fig = figure("summary")
    axes = fig.axes
    assert len(axes) == 3
    assert all(ax.get_shared_x_axes().joined(axes[0], ax) for ax in axes)
    detected, missed = axes[0].containers[:2]
    totals = [d.get_height() + m.get_height() for d, m in zip(detected, missed)]
    assert totals == [5, 2, 0, 4, 1, 1, 5, 4, 4, 3, 60]
    assert [t.get_text() for t in axes[2].get_xticklabels()][-1] == "1 (whole)"


@pytest.mark.parametrize("broken, message", [
    ("condition,bar\nA,simulated\n", "lacks the column"),
    ("", "empty"),
])
def test_a_bad_data_file_exits_2_and_writes_nothing(data, capsys, broken, message):
    (data / "fig9_region_B_data.csv").write_text(broken)
    with pytest.raises(SystemExit) as exit:
        main(["--formats", "png", str(data)])
    assert exit.value.code == 2
    err = capsys.readouterr().err
    assert "fig9_region_B_data.csv" in err and message in err
    assert not [p for p in os.listdir(data) if not p.endswith(".csv")]


def test_a_number_that_is_no_number_is_named(data, capsys):
    path = data / "summary_data.csv"
    path.write_text(path.read_text().replace("0.25", "a quarter"))
    with pytest.raises(SystemExit) as exit:
        main([str(path)])
    assert exit.value.code == 2
    assert "line 9, column detection_rate" in capsys.readouterr().err


@pytest.mark.parametrize("args", [["EMPTY"], ["EMPTY/notes.csv"], ["--formats", "gif", "DATA"]])
def test_bad_arguments_exit_2(data, tmp_path_factory, args):
    empty = tmp_path_factory.mktemp("empty")
    (empty / "notes.csv").write_text("a\n1\n")
    args = [a.replace("EMPTY", str(empty)).replace("DATA", str(data)) for a in args]
    with pytest.raises(SystemExit) as exit:
        main(args)
    assert exit.value.code == 2


def test_restyled_through_the_environment(data, monkeypatch, tmp_path):
    style = tmp_path / "big.mplstyle"
    style.write_text("figure.dpi: 50\nsavefig.dpi: 50\n")
    monkeypatch.setenv("SM7_FIGURE_STYLE", str(style))
    assert main(["--formats", "png", str(data / "summary_data.csv")]) == 0
    png = (data / "summary.png").read_bytes()
    width = int.from_bytes(png[16:20], "big")
    assert width == 9 * 50  # the figure is 9 inches wide
    monkeypatch.setenv("SM7_FIGURE_STYLE", "no-such-style")
    with pytest.raises(SystemExit) as exit:
        main(["--formats", "png", str(data / "summary_data.csv")])
    assert exit.value.code == 2


@pytest.mark.parametrize("quiet", [True, False])
def test_without_matplotlib_exit_3(data, quiet):
    # -S leaves out site-packages (Debian's dist-packages): a Python without matplotlib or numpy.
    args = [sys.executable, "-S", "-m", "sm7_figures"] + (["--quiet-if-missing"] if quiet else [])
    env = dict(os.environ, PYTHONPATH=PYTHON_DIR, PYTHONDONTWRITEBYTECODE="1")
    r = subprocess.run(args + [str(data)], env=env, capture_output=True, text=True)
    assert r.returncode == 3
    assert (r.stderr == "") == quiet
    assert not [p for p in os.listdir(data) if not p.endswith(".csv")]


def test_compare_draws_one_bar_per_condition_and_method():
    # The fixed data: 2 conditions x 3 methods, each placed in every trial.
    fig = figure("compare_region_B")
    ax = fig.axes[0]
    assert len(ax.patches) == 2 * 3
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["paper", "refine", "flattened"]
    heights = sorted(round(p.get_height(), 6) for p in ax.patches)
    t = read_table(os.path.join(DATA_DIR, "compare_region_B_data.csv"),
                   FIGURES["compare_region_B"][1])
    assert heights == sorted(round(v, 6) for v in t.numbers("placement_error_rms_mean_mm"))


def test_sweep_panels_say_their_parameter_in_words_on_one_scale():
    fig = figure("sweep")
    shown = [ax for ax in fig.axes if ax.get_visible()]
    assert len(shown) == 3  # (count, 1500 mm), (count, 4000 mm), (distance, 2 cameras)
    assert [ax.get_xlabel() for ax in shown] == ["number of cameras"] * 2 + ["camera distance, mm"]
    assert shown[0].get_ylabel() == "placement error (9), mm"
    # One y scale: every panel's limits are the first's, though their values differ.
    assert len({ax.get_ylim() for ax in shown}) == 1
    assert shown[2].get_title(loc="left") == "number of cameras = 2"
    # The number of cameras has whole ticks only.
    assert all(v == round(v) for v in shown[0].get_xticks())


def test_sweep_data_of_the_old_column_names_still_draws(tmp_path):
    # A file of an earlier sm7sim: placement_error_rms_mm_mean/_std, no label column.
    old = tmp_path / "sweep_data.csv"
    with open(os.path.join(DATA_DIR, "sweep_data.csv"), encoding="utf-8") as f:
        new = list(csv.reader(f))
    keep = [i for i, c in enumerate(new[0]) if c != "label"]
    renamed = {"placement_error_rms_mean_mm": "placement_error_rms_mm_mean",
               "placement_error_rms_std_mm": "placement_error_rms_mm_std"}
    with open(old, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow([renamed.get(new[0][i], new[0][i]) for i in keep])
        for row in new[1:]:
            w.writerow([row[i] for i in keep])
    draw, columns = FIGURES["sweep"]
    t = read_table(str(old), columns)
    np.testing.assert_array_equal(t.numbers("placement_error_rms_mean_mm"),
                                  [0.61, 0.55, 0.31, 0.28, 0.41, 0.39, 0.61, 0.41, 0.31])
    shown = [ax for ax in draw(t).axes if ax.get_visible()]
    assert shown[0].get_xlabel() == "cameras.count"  # the key, as the old file names it
    assert main(["--formats", "png", str(old)]) == 0
    assert (tmp_path / "sweep.png").exists()



def test_reports_each_figure_written_on_the_progress_pipe(data, monkeypatch):
    # sm7sim's progress pipe (SM7_REPORT_FD): one line "K<TAB>STEM" per figure, in order, each
    # after its file is in place.
    read_end, write_end = os.pipe()
    monkeypatch.setenv("SM7_REPORT_FD", str(write_end))
    try:
        assert main(["--formats", "png", str(data)]) == 0
    finally:
        os.close(write_end)
    with os.fdopen(read_end) as pipe:
        lines = pipe.read().splitlines()
    names = sorted(n[:-len("_data.csv")] for n in os.listdir(data) if n.endswith("_data.csv"))
    assert [line.split("\t")[0] for line in lines] == [str(k) for k in range(1, len(names) + 1)]
    stems = [line.split("\t")[1] for line in lines]
    assert sorted(os.path.basename(s) for s in stems) == names
    assert all(os.path.isfile(s + ".png") for s in stems)


def _sweep_data_with_missed(tmp_path, fractions):
    # The shipped sweep data with a looks_missed_fraction column of the given values, row by row.
    path = tmp_path / "sweep_data.csv"
    with open(os.path.join(DATA_DIR, "sweep_data.csv"), encoding="utf-8") as f:
        rows = list(csv.reader(f))
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(rows[0] + ["looks_missed_fraction"])
        for row, v in zip(rows[1:], fractions):
            w.writerow(row + [v])
    draw, columns = FIGURES["sweep"]
    return draw(read_table(str(path), columns))


def test_sweep_missed_looks_get_a_panel_below_each_only_when_some_look_was_missed(tmp_path):
    fractions = [0.0, 0.25, 0.5, 0.0, 0.1, 0.0, 0.0, 0.0, 0.05]
    shown = [ax for ax in _sweep_data_with_missed(tmp_path, fractions).axes if ax.get_visible()]
    assert len(shown) == 6  # the three panels above, each with its missed looks below
    below = shown[3:]  # the grid's second row
    assert [ax.get_ylabel() for ax in below] == ["tool looks missed, %", "", ""]
    assert [ax.get_xlabel() for ax in below] == [ax.get_xlabel() for ax in shown[:3]]
    # The lower panels' points are the fractions in percent, each row of the file drawn once.
    drawn = sorted(v for ax in below for line in ax.get_lines() for v in line.get_ydata())
    np.testing.assert_allclose(drawn, sorted(100.0 * v for v in fractions), rtol=0, atol=1e-12)
    none = [ax for ax in _sweep_data_with_missed(tmp_path, [0.0] * 9).axes if ax.get_visible()]
    assert len(none) == 3
