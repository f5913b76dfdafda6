#!/usr/bin/env python3
"""The results tables of README.md and docs/*.md, made from the files the commands write.

A generated table sits in a Markdown file between two comments:

    <!-- generated table: NAME -->
    | ... |
    <!-- end of generated table -->

and is never edited by hand. Each NAME below says which command's output (a "source") it is drawn
from and how. A source's output files are kept in docs/data/SOURCE/ (small CSV and JSON files, copied
as the command wrote them), so the tables can be checked without running anything:

    python3 scripts/docs_tables.py check           # every table equals its rendering of docs/data/
    python3 scripts/docs_tables.py update [SOURCE…] # run the sources' commands, copy their files to
                                                   # docs/data/, rewrite the tables
    python3 scripts/docs_tables.py rerun SOURCE…   # run the commands again and fail when a file
                                                   # differs from docs/data/ (a stale snapshot)
    python3 scripts/docs_tables.py list            # the sources, their commands and tables

`check` runs in the test suite (tests/docs/), and `rerun paper` and `rerun dataset-occlusion` too, so
a change of the paper method's numbers, or of what the example dataset holds, fails until the tables say
the new ones. Kept as a small script of its own (standard library
only): no Debian package renders Markdown tables from these files.
"""
import argparse
import csv
import difflib
import json
import os
import shutil
import re
import subprocess
import sys
import tempfile

ROOT = DATA = None
DOCUMENTS = []


def set_root(root):
    """The repository whose documents and docs/data/ are read (default: this script's)."""
    global ROOT, DATA, DOCUMENTS
    ROOT = os.path.abspath(root)
    DATA = os.path.join(ROOT, "docs", "data")
    DOCUMENTS = ["README.md"] + sorted(
        os.path.join("docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))


set_root(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
BEGIN = "<!-- generated table: "
END = "<!-- end of generated table -->"
# A method's placement error is written to three decimals (0.001 mm), as the commands print it.
DECIMALS = 3


class Source:
    """One command of sm7sim and the files of its -o folder that tables read."""

    def __init__(self, name, command, files, figure=None, measurement=False):
        # figure: (file of the -o folder, where docs/ shows it), copied by `update` only: a PNG's
        # bytes depend on matplotlib's version, so `rerun` compares the data files alone.
        # measurement: a script of scripts/ that times something ({out}: its output folder,
        # {sm7sim}: the program), not an sm7sim command; its times differ at each run, so it is
        # updated only when named and never rerun.
        self.name, self.command, self.files, self.figure = name, command, files, figure
        self.measurement = measurement

    def path(self, file):
        return os.path.join(DATA, self.name, file)

    def read_csv(self, file):
        with open(self.path(file), newline="") as f:
            return list(csv.DictReader(f))

    def read_json(self, file):
        with open(self.path(file)) as f:
            return json.load(f)


SWEEP = ["--jobs", "2", "--figures", "png"]


def study(name, figure=True):
    """A shipped study: `sweep scenes/studies/NAME.yaml`, its summary and (figure) its figure."""
    return Source(f"study-{name}", ["sweep", f"scenes/studies/{name}.yaml"] + SWEEP,
                  ["summary.csv"], ("sweep.png", f"docs/studies/{name}.png") if figure else None)

SOURCES = {s.name: s for s in [
    Source("paper", ["paper", "--jobs", "2", "--figures", "none"], ["summary.json"]),
    Source("compare-paper",
           ["compare", "--paper", "--methods",
            "paper,weighted,refine,flattened,flattened:rounds=0,pinhole,changepoint",
            "--trials", "5", "--jobs", "2", "--figures", "none"], ["compare.csv"]),
    study("approach"), study("cameras"), study("distortion"), study("bump"),
    study("distortion_regions"), study("knowledge"), study("approach_directions", figure=False),
    study("motion"),
    Source("dataset-occlusion",
           ["dataset", "scenes/datasets/occlusion.yaml", "--jobs", "2", "--figures", "none"],
           ["summary.json"]),
    # What sharding costs (docs/performance.md): on a private one-node Slurm, as root, and on a
    # dask.distributed LocalCluster of two worker processes.
    Source("cluster-slurm",
           ["/usr/bin/python3", "scripts/slurm/measure.py", "{out}", "--sm7sim", "{sm7sim}",
            "--samples", "150", "--big-samples", "300"], ["slurm_measure.json"], measurement=True),
    Source("cluster-dask",
           ["/usr/bin/python3", "scripts/measure_dask.py", "{out}/dask_measure.json"],
           ["dask_measure.json"], measurement=True),
    # What a method from outside the build costs (docs/performance.md): a plug-in's and a Python
    # class's, each against the same method built in.
    Source("method-plugin",
           ["/usr/bin/python3", "scripts/measure_plugin.py", "{out}/plugin_measure.json",
            "--sm7sim", "{sm7sim}"], ["plugin_measure.json"], measurement=True),
    Source("method-python",
           ["/usr/bin/python3", "scripts/measure_python_method.py", "{out}/python_method.json"],
           ["python_method.json"], measurement=True),
    # What a frame that sees motion costs against a still one (docs/performance.md): sm7bench's
    # BM_RenderTimed_*.
    Source("timed-render",
           ["/usr/bin/python3", "scripts/measure_timed_render.py", "{out}/timed_render.json",
            "--sm7sim", "{sm7sim}"], ["timed_render.json"], measurement=True),
]}


def fmt(x, decimals=DECIMALS):
    return f"{float(x):.{decimals}f}"


def dash(lo, hi, decimals=DECIMALS):
    return f"{fmt(lo, decimals)}–{fmt(hi, decimals)}"


def en_dash(text):
    """A range as the tables write it: 0.504–0.577, not 0.504-0.577."""
    return re.sub(r"(?<=\d)-(?=\d)", "–", text)


def table(header, rows):
    def line(cells):
        return "|" + "|".join(f" {c} " if c else " " for c in cells) + "|"
    return "\n".join([line(header), "|" + "---|" * len(header)] + [line(r) for r in rows])


# --- the paper's conditions (`sm7sim paper`) --------------------------------------------------------

def paper_groups(conditions):
    """The rows of the paper table: no obstacle, region A in four groups of types, region B by type."""
    by = {(c["region"], c["type"]): c for c in conditions}
    groups = [("no obstacle", [by[("-", 0)]])]
    steps = 21  # the paper's trajectory; region A type 11 hides 11 of its steps
    for label, types in [("types 1–4", range(1, 5)), ("types 5–8", range(5, 9)),
                         ("type 9, 10", range(9, 11)),
                         (f"type 11 ({round(100 * 11 / steps)} %)", [11])]:
        groups.append(("region A, " + label, [by[("A", t)] for t in types]))
    for t in (1, 2, 3):
        groups.append((f"region B, type {t}", [by[("B", t)]]))
    return groups


def placement_cell(members):
    stats = [m["summary"]["placement_error_rms_mm"] for m in members]
    std = max(s["std"] for s in stats)
    if len(stats) == 1:
        s = stats[0]
        return f"{fmt(s['mean'])} ± {fmt(std)} ({dash(s['min'], s['max'])})"
    means = [s["mean"] for s in stats]
    if len(stats) == 2:
        return f"{fmt(means[0])}, {fmt(means[1])} ± {fmt(std)}"
    return f"{dash(min(means), max(means))} ± {fmt(std)}"


def render_paper_conditions():
    doc = SOURCES["paper"].read_json("summary.json")
    rows, seen_region = [], set()
    for label, members in paper_groups(doc["conditions"]):
        fits = [m["summary"]["fit_rms_px"] for m in members]
        first = members[0]
        region = first["region"]
        # The paper gives one range for all of region A, and one fit range for all of region B: the
        # reference values are written once, on the region's first row.
        paper_e9 = en_dash(first["paper_placement_error_rms_text"])
        paper_fit = en_dash(first["paper_fit_error_px"])
        if region in seen_region:
            paper_fit = ""
            if region == "A":
                paper_e9 = ""
        seen_region.add(region)
        rows.append([label, placement_cell(members), paper_e9,
                     dash(min(f["min"] for f in fits), max(f["max"] for f in fits)), paper_fit])
    return table(["condition", "placement error (9), mm: mean ± std (min–max)", "paper",
                  "fit error (8), px", "paper"], rows)


# --- every method on the paper's conditions (`sm7sim compare --paper`) -------------------------------

def compare_rows():
    rows = SOURCES["compare-paper"].read_csv("compare.csv")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    return rows, methods, conditions


def placed_cell(r):
    if int(r["trials_placed"]) == 0:
        return f"0/{r['trials']} placed"
    cell = (f"{fmt(r['placement_error_rms_mean_mm'])} ± {fmt(r['placement_error_rms_std_mm'])} "
            f"({dash(r['placement_error_rms_min_mm'], r['placement_error_rms_max_mm'])})")
    if r["trials_placed"] != r["trials"]:
        cell += f", {r['trials_placed']}/{r['trials']} placed"
    return cell


def render_compare_placement():
    rows, methods, conditions = compare_rows()
    at = {(r["condition"], r["method"]): r for r in rows}
    return table(["condition"] + methods,
                 [[c] + [placed_cell(at[(c, m)]) for m in methods] for c in conditions])


def render_compare_costs():
    rows, methods, _ = compare_rows()
    out = []
    for m in methods:
        mine = [r for r in rows if r["method"] == m]
        moves = [float(r["extra_moves_mean"]) for r in mine]
        frames = [float(r["extra_frames_mean"]) for r in mine]
        fits = [float(r["fit_rms_mean_px"]) for r in mine if r["fit_rms_mean_px"]]
        out.append([m, dash(min(moves), max(moves), 1), dash(min(frames), max(frames), 1),
                    fmt(sum(fits) / len(fits)) if fits else "–"])
    return table(["method", "extra moves / trial", "extra frames / trial",
                  "fit error (8), px, mean over conditions"], out)


# --- the studies (`sm7sim sweep scenes/studies/NAME.yaml`) -------------------------------------------

def sweep_mean(r):
    """A point's mean placement error, or – when no trial placed."""
    if int(r["trials_placed"]) == 0:
        return "–"
    cell = fmt(r["placement_error_rms_mean_mm"])
    if r["trials_placed"] != r["trials"]:
        cell += f" ({r['trials_placed']}/{r['trials']} placed)"
    return cell


def signed(x):
    """An offset as the tables write it: −20, 0, +10 (a real minus sign)."""
    v = round(float(x), 6)
    v = int(v) if v == int(v) else v
    return "0" if v == 0 else (f"+{v}" if v > 0 else f"−{-v}")


def render_study_approach():
    rows = SOURCES["study-approach"].read_csv("summary.csv")
    target_x, target_z = 512.949, 132.3  # scenes/paper/no_obstacle.yaml's target, mm
    default_z = 10.0  # the scene's own approach point: 10 mm above the target
    xs = sorted({float(r["trajectory.approach_mm[0]"]) for r in rows})
    zs = sorted({float(r["trajectory.approach_mm[2]"]) for r in rows})
    at = {(float(r["trajectory.approach_mm[0]"]), float(r["trajectory.approach_mm[2]"])): r
          for r in rows}
    out = []
    for z in zs:
        dz = round(z - target_z, 6)
        line = [signed(dz).lstrip("+")]
        for x in xs:
            cell = sweep_mean(at[(x, z)])
            if round(x - target_x, 6) == 0 and dz in (0, default_z):
                cell = f"**{cell}**" + (" (the default)" if dz == default_z else "")
            line.append(cell)
        out.append(line)
    return table(["approach − target: x → / z ↓"] + [signed(x - target_x) for x in xs], out)


def render_study_approach_directions():
    rows = SOURCES["study-approach_directions"].read_csv("summary.csv")
    target = (512.949, -243.686, 132.3)  # scenes/paper/no_obstacle.yaml's target, mm
    default = (0.0, 0.0, 10.0)  # the scene's own approach point, relative to it
    out = []
    for r in rows:
        d = [round(a - t, 3) for a, t in zip(json.loads(r["trajectory.approach_mm"]), target)]
        distance = sum(x * x for x in d) ** 0.5
        moved = [i for i in range(3) if d[i] != 0]
        if not moved:
            direction = "at the target"
        elif moved == [2]:
            direction = "above" if d[2] > 0 else "below"
        elif len(moved) == 1:
            direction = f"lateral, {'+' if d[moved[0]] > 0 else '−'}{'xyz'[moved[0]]}"
        else:
            direction = "oblique"
        offset = "(" + ", ".join(signed(x).lstrip("+") for x in d) + ")"
        placed = sweep_mean(r)
        if placed != "–":
            placed += f" ± {fmt(r['placement_error_rms_std_mm'])}"
        line = [offset, f"{distance:.1f}".rstrip("0").rstrip("."), direction, placed,
                f"{fmt(r['fit_rms_mean_px'])} / {fmt(r['fit_rms_max_px'])}"]
        if tuple(d) == default:
            line = [f"**{c}**" for c in line[:4]] + line[4:]
            line[2] = "**above (the default)**"
        out.append(line)
    return table(["approach − target, mm", "distance, mm", "direction",
                  "placement error (9), mm: mean ± std", "fit error (8), px: mean / worst camera"],
                 out)


def render_study_cameras():
    rows = SOURCES["study-cameras"].read_csv("summary.csv")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    distances = sorted({float(r["cameras.distance_mm"]) for r in rows})
    out = []
    for m in methods:
        line = [m]
        for d in distances:
            cells = sorted((int(float(r["cameras.count"])), sweep_mean(r)) for r in rows
                           if r["method"] == m and float(r["cameras.distance_mm"]) == d)
            line.append(", ".join(c for _, c in cells))
        out.append(line)
    return table(["method"] + [f"{d / 1000:g} m" for d in distances], out)


def render_study_distortion():
    rows = SOURCES["study-distortion"].read_csv("summary.csv")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    k1s = sorted({float(r["k1"]) for r in rows}, reverse=True)
    at = {(r["method"], float(r["k1"])): r for r in rows}
    out = [[m] + [sweep_mean(at[(m, k)]) for k in k1s] for m in methods]
    out.append(["fit error (8), px, paper: mean / max"] +
               [f"{fmt(at[('paper', k)]['fit_rms_mean_px'])} / {fmt(at[('paper', k)]['fit_rms_max_px'])}"
                for k in k1s])
    return table(["k1"] + [signed(k) for k in k1s], out)


def render_study_bump():
    rows = SOURCES["study-bump"].read_csv("summary.csv")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    t_key, r_key = "cameras[1].bump.translate_mm[1]", "cameras[1].bump.rotate_deg[2]"
    combos = sorted({(float(r[t_key]), float(r[r_key])) for r in rows})
    at = {(r["method"], float(r[t_key]), float(r[r_key])): r for r in rows}
    out = []
    for t, rot in combos:
        label = f"{t:g} mm, {rot:g}°" + (" (no bump)" if t == 0 and rot == 0 else "")
        out.append([label] + [sweep_mean(at[(m, t, rot)]) for m in methods])
    return table(["translate / roll"] + methods, out)


def render_study_distortion_regions():
    rows = SOURCES["study-distortion_regions"].read_csv("summary.csv")
    k1_key = "k1"
    conditions = list(dict.fromkeys(r["obstacles"] for r in rows))

    def label(obstacles):
        o = json.loads(obstacles)
        return "no obstacle" if not o else f"{o[0]['region']} type {int(o[0]['type'])}"

    out = []
    for k in sorted({float(r[k1_key]) for r in rows}, reverse=True):
        mine = {r["obstacles"]: r for r in rows if float(r[k1_key]) == k}
        fits = [float(r["fit_rms_max_px"]) for r in mine.values() if r["fit_rms_max_px"]]
        out.append(["no distortion" if k == 0 else f"k1 = {signed(k)}"]
                   + [sweep_mean(mine[c]) for c in conditions]
                   + [fmt(max(fits)) if fits else "–"])
    # The paper's own values of the same conditions (docs/data/paper/, its reference column).
    paper = {(c["region"], c["type"]): c for c in SOURCES["paper"].read_json("summary.json")["conditions"]}
    refs = []
    for c in conditions:
        o = json.loads(c)
        key = ("-", 0) if not o else (o[0]["region"], int(o[0]["type"]))
        refs.append(en_dash(paper[key]["paper_placement_error_rms_text"]).replace(" (all types)", ""))
    out.append(["the paper (Tables IV-VII)"] + refs + [""])
    return table([""] + [label(c) for c in conditions] + ["fit error (8), px, worst camera"], out)


def render_study_knowledge():
    rows = SOURCES["study-knowledge"].read_csv("summary.csv")
    # What the stated values are measured against: the simulated lens of scenes/paper/no_obstacle.yaml
    # (240 / tan(9°) px at 10 µm), the cameras' mean distance to the target and the image's centre.
    true_focal_mm, mean_distance_mm, centre_px = 15.1530036, 2186.0, (319.5, 239.5)

    def label(known):
        k = json.loads(known)
        if "distance_mm" in k:
            return f"distance {signed(round(100 * (k['distance_mm'] / mean_distance_mm - 1)))} %"
        if k.get("principal_px") != "centre":
            dx, dy = (k["principal_px"][i] - centre_px[i] for i in (0, 1))
            return f"principal point ({signed(dx)}, {signed(dy)}) px"
        return f"focal length {signed(round(100 * (k['focal_mm'] / true_focal_mm - 1)))} %"

    statements = list(dict.fromkeys(r["known"] for r in rows))

    def hidden(r):
        # the sweep writes a YAML scalar as given: `true` is the string "true"
        return any(str(o.get("hides_refinement", "false")).lower() == "true"
                   for o in json.loads(r["obstacles"]))

    out = []
    for k in statements:
        mine = [r for r in rows if r["known"] == k]
        visible = [r for r in mine if not hidden(r)]
        hid = [r for r in mine if hidden(r)]
        out.append([label(k), sweep_mean(visible[0]), sweep_mean(hid[0])])
    return table(["stated value (every camera)", "looks visible", "looks hidden"], out)


def figure_study_knowledge(path):
    """The knowledge study's figure: its sweep cannot draw one (its values are whole `known` blocks),
    so it is drawn here from the same summary.csv, in the figure scripts' style."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.style.use(os.path.join(ROOT, "python", "sm7_figures", "sm7.mplstyle"))
    rows = [line.strip("| ").split(" | ") for line in render_study_knowledge().split("\n")[2:]]
    labels = [r[0] for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, (name, column) in enumerate([("refinement looks visible", 1), ("looks hidden", 2)]):
        values = [float(r[column]) if r[column] != "–" else float("nan") for r in rows]
        ax.barh([i + 0.4 * k for i in range(len(rows))], values, height=0.4, label=name)
    ax.set_yticks([i + 0.2 for i in range(len(rows))], labels)
    ax.invert_yaxis()
    ax.set_xlabel("placement error (9), mm: mean of the trials")
    ax.set_title("flattened, region B type 3: one stated value off at a time")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


# The motion study's cells: its points by (tool speed, compensate, line time, exposure).
MOTION_KEYS = ("motion.tool_speed_mm_s", "motion.compensate", "line_time_us", "exposure_ms")


def motion_points():
    rows = SOURCES["study-motion"].read_csv("summary.csv")
    at = {tuple(r[k] for k in MOTION_KEYS): r for r in rows}
    speeds = sorted({r[MOTION_KEYS[0]] for r in rows}, key=float)
    lines = sorted({r["line_time_us"] for r in rows}, key=float)
    exposures = sorted({r["exposure_ms"] for r in rows}, key=float)
    return at, speeds, lines, exposures


def shutter(line_time_us):
    return "global" if float(line_time_us) == 0 else f"rolling {fmt(line_time_us, 0)} µs/row"


def render_study_motion():
    at, speeds, lines, exposures = motion_points()
    head = ["tool speed, mm/s"] + [f"{shutter(l)}, exposure {fmt(e, 0)} ms"
                                   for e in exposures for l in lines]
    out = [[fmt(v, 0)] + [f"{sweep_mean(at[(v, 'false', l, e)])} / {sweep_mean(at[(v, 'true', l, e)])}"
                          for e in exposures for l in lines] for v in speeds]
    return table(head, out)


def render_study_motion_missed():
    at, speeds, lines, exposures = motion_points()
    head = ["tool speed, mm/s"] + [f"{shutter(l)}, exposure {fmt(e, 0)} ms"
                                   for e in exposures for l in lines]
    out = []
    for v in speeds:
        row = [fmt(v, 0)]
        for e in exposures:
            for l in lines:
                paired, compensated = (at[(v, c, l, e)]["looks_missed_fraction"] for c in ("false", "true"))
                # compensation changes no image: both points saw the same frames
                if paired != compensated:
                    raise SystemExit(f"study-motion: at {v} mm/s, {shutter(l)}, {e} ms the paired and "
                                     f"compensated points missed different looks ({paired}, {compensated})")
                row.append(fmt(100 * float(paired), 1))
        out.append(row)
    return table(head, out)


def figure_study_motion(path):
    """The motion study's figure, drawn here from its summary.csv in the figure scripts' style: the
    sweep's own figure would give every varied number its panels (40 of them)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.style.use(os.path.join(ROOT, "python", "sm7_figures", "sm7.mplstyle"))
    at, speeds, lines, exposures = motion_points()
    x = [float(v) for v in speeds]
    fig, axes = plt.subplots(2, len(exposures), figsize=(4.2 * len(exposures), 6.4), sharex=True,
                             sharey="row", squeeze=False)
    for j, e in enumerate(exposures):
        for i, l in enumerate(lines):
            for c, (comp, name, style) in enumerate([("false", "paired by frame", "-"),
                                                     ("true", "compensated", "--")]):
                pts = [at[(v, comp, l, e)] for v in speeds]
                y = [float(p["placement_error_rms_mean_mm"]) if int(p["trials_placed"]) else float("nan")
                     for p in pts]
                axes[0][j].plot(x, y, style, marker="os"[i], color=f"C{i}", label=f"{shutter(l)}, {name}")
            missed = [100 * float(at[(v, "false", l, e)]["looks_missed_fraction"]) for v in speeds]
            axes[1][j].plot(x, missed, "-", marker="os"[i], color=f"C{i}", label=shutter(l))
        axes[0][j].set_title(f"exposure {fmt(e, 0)} ms", loc="left")
        axes[1][j].set_xlabel("tool speed (mean along the path), mm/s")
    axes[0][0].set_ylabel("placement error (9), mm")
    axes[1][0].set_ylabel("tool looks missed, %")
    axes[0][0].legend(fontsize=7)
    axes[1][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


FIGURES = {"study-knowledge": figure_study_knowledge, "study-motion": figure_study_motion}


# --- the example dataset (`sm7sim dataset scenes/datasets/occlusion.yaml`) -------------------------

def pooled(bins):
    """Several visible-fraction bins of summary.json as one: images, detected, centre error mean
    (the bins' means weighted by their detections) and max, px (None without a detection)."""
    images = sum(b["images"] for b in bins)
    detected = sum(b["detected"] for b in bins)
    errors = [b for b in bins if b["centre_error_mean_px"] is not None]
    n = sum(b["detected"] for b in errors)
    mean = sum(b["centre_error_mean_px"] * b["detected"] for b in errors) / n if n else None
    worst = max((b["centre_error_max_px"] for b in errors), default=None)
    return images, detected, mean, worst


def visib_row(label, bins):
    images, detected, mean, worst = pooled(bins)
    rate = fmt(detected / images, 2) if images else "–"
    error = f"{fmt(mean)} / {fmt(worst)}" if mean is not None else "–"
    return [label, str(images), str(detected), rate, error]


def render_dataset_occlusion():
    doc = SOURCES["dataset-occlusion"].read_json("summary.json")
    bins = doc["by_visib_fract"]
    obstacle = doc["hidden_by_obstacle"]["by_visib_fract"]
    robot = doc["hidden_by_robot_only"]["by_visib_fract"]
    # The last bin below 1, [0.9, 1), split by what hides the tag; every hidden image is in one part.
    top = len(bins) - 2
    if obstacle[top]["images"] + robot[top]["images"] != bins[top]["images"]:
        raise SystemExit("docs_tables: dataset-occlusion: the [0.9, 1) bin's images are not the sum "
                         "of hidden_by_obstacle's and hidden_by_robot_only's")
    lo = f"{bins[top]['visib_fract_lo']:g}"
    return table(["visible fraction", "images", "detected", "rate", "centre error mean / max (px)"], [
        visib_row(f"0 – {lo}", bins[:top]),
        visib_row(f"{lo} – < 1, an obstacle over the tag", [obstacle[top]]),
        visib_row(f"{lo} – < 1, only the robot's tool over it", [robot[top]]),
        visib_row("1 (whole tag)", [bins[-1]]),
    ])


def render_dataset_occlusion_counts():
    doc = SOURCES["dataset-occlusion"].read_json("summary.json")
    samples, images = doc["samples"], doc["images_with_tag"]

    def of_samples(n):
        return f"{n} of {samples} ({100 * n / samples:.1f} %)"

    robot = doc["hidden_by_robot_only"]
    least = robot["visib_fract_min"]
    least = "–" if least is None else f"{least:.4f} (the tool hides {100 * (1 - least):.2f} % of the face)"
    return table(["the samples and their images", "count"], [
        [f"occluded by design (the spec's occluded_share: {100 * doc['occluded_share_spec']:g} %)",
         of_samples(doc["samples_occluded_by_design"])],
        ["samples whose tag an obstacle hides partly or fully in some camera",
         of_samples(doc["samples_with_tag_hidden_by_obstacle"])],
        ["samples whose tag anything hides in some camera, the robot's tool included",
         of_samples(doc["samples_with_tag_hidden"])],
        ["images with the tag partly hidden", f"{doc['images_partly_hidden']} of {images}"],
        ["images with the tag fully hidden", f"{doc['images_fully_hidden']} of {images}"],
        ["images whose tag only the robot's tool hides", f"{robot['images']} of {images}"],
        ["their least visible fraction", least],
    ])


# --- what sharding costs (scripts/slurm/measure.py, scripts/measure_dask.py) -----------------------

def measured_on(machine, date, load):
    """When a measurement was made, on what machine and under what load."""
    return (f"{date[:16].replace('T', ' ')} UTC on a {machine['cpus']}-core x86_64 machine "
            f"(Linux {machine['platform'].split('-')[1]}, no GPU: Mesa llvmpipe), nothing else "
            f"running (load average {load[0]:.2f} before)")


def render_cluster_shards():
    doc = SOURCES["cluster-slurm"].read_json("slurm_measure.json")
    d = doc["dataset"]
    rows = [[f"one run, `--jobs {r['jobs']}`, no Slurm", fmt(r["wall_s"], 1),
             fmt(r["images_per_s"], 1), "", ""] for r in (doc["direct"], doc["direct_all_cpus"])]
    for r in doc["slurm_array"]:
        rows.append([f"Slurm array of {r['shards']} shard{'s' if r['shards'] > 1 else ''}, "
                     f"{r['cpus_per_task']} CPU and `--jobs {r['jobs']}` a task", fmt(r["wall_s"], 1),
                     fmt(r["images_per_s"], 1), fmt(r["merge_wall_s"], 2),
                     "yes" if r["merged_equals_direct"] else "**no**"])
    return ("Measured " + measured_on(doc["machine"], doc["date_utc"],
                                      doc["machine"]["load_average_before"])
            + f": the test's dataset at {d['samples']} samples, {d['images']} images of "
            f"{d['resolution_px'][0]} × {d['resolution_px'][1]}.\n\n"
            + table(["run", "wall (s)", "images/s", "merge (s)", "merged = one run"], rows))


def render_cluster_merge():
    doc = SOURCES["cluster-slurm"].read_json("slurm_measure.json")
    return table(["dataset-merge of 3 shards", "size (MB)", "wall (s)", "MB/s"], [
        [f"{r['samples']} samples, {r['images']} images", fmt(r["bytes"] / 1e6, 1),
         fmt(r["wall_s"], 2), fmt(r["bytes"] / 1e6 / r["wall_s"], 0)] for r in doc["merge"]])


def med(x):
    return fmt(x["median_s"], 3)


def render_cluster_overhead_slurm():
    slurm = SOURCES["cluster-slurm"].read_json("slurm_measure.json")
    o, m = slurm["task_overhead"], slurm["machine"]
    return (f"Measured {measured_on(m, slurm['date_utc'], m['load_average_before'])}, medians of "
            f"{len(o['trivial_task_submit_to_end_s'])} runs:\n\n" + table(["Slurm", "time (s)"], [
                ["a task that runs `true`, from sbatch to its end", fmt(o["trivial_task_median_s"], 3)],
                ["a one-sample shard, beyond the same run without Slurm",
                 fmt(o["slurm_overhead_median_s"], 3)],
                ["sm7sim's start-up (`sm7sim --help`)", fmt(o["sm7sim_startup_median_s"], 3)],
                ["sm7sim's start-up and one scene's build (a one-sample run less one sample)",
                 fmt(o["startup_and_scene_build_s"], 3)],
            ]))


def render_cluster_overhead_dask():
    dask = SOURCES["cluster-dask"].read_json("dask_measure.json")
    m, trial = dask["machine"], dask["trial"]

    def three(what):
        return " / ".join(med(dask[what][k]) for k in ("in_process", "in_task", "task_round_trip"))
    return (f"Measured with Dask {m['distributed']}, {measured_on(m, m['date_utc'], m['load_average_1_5_15'])}, "
            f"medians of {dask['repeats']} runs:\n\n" + table(["Dask", "time (s)"], [
                [f"a LocalCluster of {dask['cluster']['n_workers']} worker processes started",
                 fmt(dask["cluster_start_s"], 3)],
                ["a task that does nothing, round trip", med(dask["noop_task"]["round_trip"])],
                [f"the same, per task of {dask['noop_batch']['tasks']} submitted at once",
                 fmt(dask["noop_batch"]["per_task_s"], 4)],
                ["`import sm7` in a new interpreter", med(dask["import_sm7"])],
                ["a scene built in the caller's process / in a task / round trip of that task",
                 three("scene_build")],
                ["a trial (`sm7.run_trial`) in the caller's process / in a task / round trip",
                 three("trial")],
                ["the trial in a new interpreter given the nanny's environment "
                 f"(`MALLOC_TRIM_THRESHOLD_={dask['nanny_environ'].get('MALLOC_TRIM_THRESHOLD_')}`, …) / "
                 "in a task of workers spawned without that variable",
                 f"{med(trial['in_process_nanny_environ'])} / {med(trial['in_task_without_malloc_trim'])}"],
                ["`sm7sim --version` in the caller's process / in a task / round trip",
                 three("sm7sim_start")],
            ]))


# --- what a method from outside the build costs (scripts/measure_plugin.py, ...python_method.py) ---

def medians(d, scale=1.0, digits=3):
    return fmt(d["median"] * scale, digits)


def render_method_plugin():
    doc = SOURCES["method-plugin"].read_json("plugin_measure.json")
    m, t, r = doc["machine"], doc["trial_method_wall_s"], doc["run_wall_s"]
    e, n = doc["estimate_us"], doc["trials"]
    trial_s = r["without_plugin"]["median"] / n
    return (f"Measured {measured_on(m, m['date_utc'], m['load_average_before'])}, medians of "
            f"{doc['repeats']} runs of {n} trials of `{doc['scenario']}`:\n\n"
            + table(["", "built in (`paper`)", "from the plug-in (`mylab_paper`)"], [
                ["loading the library, once per process (ms)", "—", fmt(doc["plugin_open_ms"], 2)],
                ["one estimate (4)-(7), CPU (µs)", fmt(e["paper"], 1), fmt(e["mylab_paper"], 1)],
                ["the method's work in a trial, wall (ms)", medians(t["paper"], 1e3, 2),
                 medians(t["mylab_paper"], 1e3, 2)],
            ])
            + f"\n\n`run` of the same scene with `paper`, the whole command for {n} trials: "
            f"{medians(r['without_plugin'], digits=2)} s without `--plugin`, "
            f"{medians(r['with_plugin'], digits=2)} s with it (the library loaded, its methods "
            f"unused). The load is {fmt(doc['plugin_open_ms'] / 1e3 / trial_s * 100, 2)} % of one "
            f"trial ({fmt(trial_s, 2)} s, the command's time over its trials), once per process.")


def render_method_python():
    doc = SOURCES["method-python"].read_json("python_method.json")
    m = doc["machine"]
    return (f"Measured {measured_on(m, m['date_utc'], m['load_average_before'])}, medians of "
            f"{len(doc['paper_wall_s']['samples'])} runs of {doc['trials']} trials of the paper's "
            f"scene, {doc['calls']} calls of the Python method:\n\n"
            + table(["", "time"], [
                ["`paper` built in, its work over the trials (s)",
                 medians(doc["paper_wall_s"], digits=4)],
                ["the same method in Python (`sm7.Method`), over the same trials (s)",
                 medians(doc["python_wall_s"], digits=4)],
                ["what Python adds per call of the loop (µs)",
                 medians(doc["overhead_per_call_us"], digits=1)],
                ["the adapter per call, at most: everything outside the method's body (µs)",
                 medians(doc["adapter_per_call_us_at_most"], digits=1)],
            ]))


# --- what a frame that sees motion costs (scripts/measure_timed_render.py) -------------------------

TIMED_FRAMES = {
    "BM_RenderTimed_Still": "still (exposure 0, global shutter)",
    "BM_RenderTimed_Exposure8ms": "exposure 8 ms, global shutter",
    "BM_RenderTimed_RollingShutter30us": "exposure 0, rolling shutter 30 µs a row",
    "BM_RenderTimed_Exposure8msRollingShutter30us": "exposure 8 ms, rolling shutter 30 µs a row",
}


def render_timed_render():
    doc = SOURCES["timed-render"].read_json("timed_render.json")
    m = doc["machine"]
    before, after = m["load_average_before"], m["load_average_after"]
    w, h = doc["resolution_px"]
    return (f"Measured {m['date_utc'][:16].replace('T', ' ')} UTC on a {m['cpus']}-core x86_64 "
            f"machine (Linux {m['platform'].split('-')[1]}, no GPU: Mesa llvmpipe), load average "
            f"{before[0]:.2f} before and {after[0]:.2f} after, medians of {doc['repeats']} "
            f"repetitions; `{doc['camera']}`, {w} × {h}, the default sub-frames and bands:\n\n"
            + table(["frame", "renders", "wall (ms)", "× a still frame"], [
                [TIMED_FRAMES[f["name"]], str(f["renders"]), fmt(f["wall_ms"], 1),
                 fmt(f["ratio"], 1)] for f in doc["frames"]]))


TABLES = {
    "paper-conditions": ("paper", render_paper_conditions),
    "compare-placement": ("compare-paper", render_compare_placement),
    "compare-costs": ("compare-paper", render_compare_costs),
    "study-approach": ("study-approach", render_study_approach),
    "study-approach_directions": ("study-approach_directions", render_study_approach_directions),
    "study-cameras": ("study-cameras", render_study_cameras),
    "study-distortion": ("study-distortion", render_study_distortion),
    "study-bump": ("study-bump", render_study_bump),
    "study-distortion_regions": ("study-distortion_regions", render_study_distortion_regions),
    "study-knowledge": ("study-knowledge", render_study_knowledge),
    "study-motion": ("study-motion", render_study_motion),
    "study-motion-missed": ("study-motion", render_study_motion_missed),
    "dataset-occlusion": ("dataset-occlusion", render_dataset_occlusion),
    "dataset-occlusion-counts": ("dataset-occlusion", render_dataset_occlusion_counts),
    "cluster-shards": ("cluster-slurm", render_cluster_shards),
    "cluster-merge": ("cluster-slurm", render_cluster_merge),
    "cluster-overhead-slurm": ("cluster-slurm", render_cluster_overhead_slurm),
    "cluster-overhead-dask": ("cluster-dask", render_cluster_overhead_dask),
    "method-plugin-cost": ("method-plugin", render_method_plugin),
    "method-python-cost": ("method-python", render_method_python),
    "timed-render-cost": ("timed-render", render_timed_render),
}


# --- the blocks in the Markdown files --------------------------------------------------------------

class Block:
    def __init__(self, document, name, first, last):
        self.document, self.name, self.first, self.last = document, name, first, last


def blocks(document, lines):
    """The generated tables of one document: (name, first and last line of its body)."""
    found, open_block = [], None
    for i, line in enumerate(lines):
        if line.startswith(BEGIN):
            if open_block:
                raise SystemExit(f"{document}:{i + 1}: a generated table opens inside another")
            name = line[len(BEGIN):].strip()
            if not name.endswith("-->"):
                raise SystemExit(f"{document}:{i + 1}: expected '{BEGIN}NAME -->'")
            name = name[:-3].strip()
            if name not in TABLES:
                raise SystemExit(f"{document}:{i + 1}: no table named '{name}'; known: "
                                 + ", ".join(TABLES))
            open_block = (name, i + 1)
        elif line.strip() == END:
            if not open_block:
                raise SystemExit(f"{document}:{i + 1}: '{END}' without its opening comment")
            found.append(Block(document, open_block[0], open_block[1], i))
            open_block = None
    if open_block:
        raise SystemExit(f"{document}: the table '{open_block[0]}' is not closed by '{END}'")
    return found


def read_lines(document):
    with open(os.path.join(ROOT, document)) as f:
        return f.read().split("\n")


def rendered(name):
    source, render = TABLES[name]
    try:
        return render().split("\n")
    except FileNotFoundError as e:
        raise SystemExit(f"table '{name}': {e.filename} is missing; run "
                         f"`python3 scripts/docs_tables.py update {source}`")


def check():
    problems, used = [], set()
    for document in DOCUMENTS:
        lines = read_lines(document)
        for b in blocks(document, lines):
            used.add(b.name)
            want, have = rendered(b.name), lines[b.first:b.last]
            if want != have:
                diff = "\n".join(difflib.unified_diff(have, want, f"{document} (committed)",
                                                      f"{b.name} (from docs/data)", lineterm=""))
                problems.append(f"{document}:{b.first}: table '{b.name}' differs from its "
                                f"rendering of docs/data/{TABLES[b.name][0]}/:\n{diff}")
    for name in TABLES:
        if name not in used:
            problems.append(f"table '{name}' appears in no document")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"docs_tables: {len(problems)} problem(s); `python3 scripts/docs_tables.py update` "
              "rewrites the tables from docs/data", file=sys.stderr)
        return 1
    print(f"docs_tables: {len(used)} tables in {len(DOCUMENTS)} documents equal their data")
    return 0


def rewrite_tables():
    for document in DOCUMENTS:
        lines = read_lines(document)
        for b in reversed(blocks(document, lines)):
            lines[b.first:b.last] = rendered(b.name)
        with open(os.path.join(ROOT, document), "w") as f:
            f.write("\n".join(lines))


def run_source(source, sm7sim, out):
    env = None
    if source.measurement:
        os.makedirs(out)
        command = [c.format(out=out, sm7sim=sm7sim) for c in source.command]
        # the build's Python module (sm7sim's folder's python/), for scripts that import sm7
        env = dict(os.environ, PYTHONPATH=os.path.join(os.path.dirname(sm7sim), "python"))
    else:
        command = [sm7sim] + source.command + ["-o", out]
    print("docs_tables: " + " ".join(command[1:]), file=sys.stderr, flush=True)
    p = subprocess.run(command, cwd=ROOT, stdout=subprocess.DEVNULL, env=env)
    if p.returncode != 0:
        raise SystemExit(f"docs_tables: `{' '.join(command)}` exited {p.returncode}")


def chosen(names):
    for n in names:
        if n not in SOURCES:
            raise SystemExit(f"no source named '{n}'; known: " + ", ".join(SOURCES))
    if not names:  # all but the measurements, which are updated only when named
        return [s for s in SOURCES.values() if not s.measurement]
    return [SOURCES[n] for n in names]


def kept(out, file):
    """A file as docs/data/ keeps it: the command's bytes with this checkout's folder taken out of
    the paths it names (summary.json names its scenario by its full path), so that a snapshot
    does not depend on where the repository was cloned."""
    with open(os.path.join(out, file), "rb") as f:
        return f.read().replace((ROOT + os.sep).encode(), b"")


def update(names, sm7sim):
    for source in chosen(names):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out")
            run_source(source, sm7sim, out)
            os.makedirs(os.path.join(DATA, source.name), exist_ok=True)
            for f in source.files:
                with open(source.path(f) + ".new", "wb") as new:
                    new.write(kept(out, f))
                os.replace(source.path(f) + ".new", source.path(f))
            if source.figure:
                made, shown = source.figure
                # A study's own drawing, where the sweep's cannot show it (whole blocks as values,
                # or too many varied numbers), else the command's figure.
                if source.name in FIGURES:
                    FIGURES[source.name](os.path.join(ROOT, shown))
                elif os.path.exists(os.path.join(out, made)):
                    shutil.copyfile(os.path.join(out, made), os.path.join(ROOT, shown))
                else:
                    raise SystemExit(f"docs_tables: `{' '.join(source.command)}` drew no {made}")
    rewrite_tables()
    return check()


def rerun(names, sm7sim):
    stale = []
    for source in chosen(names):
        if source.measurement:
            raise SystemExit(f"docs_tables: {source.name} is a measurement: its times differ at "
                             "each run, so it is not rerun")
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "out")
            run_source(source, sm7sim, out)
            for f in source.files:
                with open(source.path(f), "rb") as b:
                    if kept(out, f) != b.read():
                        stale.append(f"docs/data/{source.name}/{f}")
    for s in stale:
        print(f"docs_tables: {s} differs from what `sm7sim {' '.join(SOURCES[s.split('/')[2]].command)}` "
              "writes now; run `python3 scripts/docs_tables.py update "
              f"{s.split('/')[2]}` and read what moved", file=sys.stderr)
    if not stale:
        print("docs_tables: the data of " + ", ".join(s.name for s in chosen(names))
              + " equal a new run's")
    return 1 if stale else 0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("action", choices=["check", "update", "rerun", "list"], nargs="?",
                   default="check")
    p.add_argument("sources", nargs="*", help="sources for update and rerun (default: all)")
    p.add_argument("--sm7sim", help="the program to run (default: build/sm7sim)")
    p.add_argument("--root", help="the repository to read and write (default: this script's)")
    a = p.parse_args()
    if a.root:
        set_root(a.root)
    if a.action == "check":
        return check()
    if a.action == "list":
        for s in SOURCES.values():
            tables = [n for n, (src, _) in TABLES.items() if src == s.name]
            program = "" if s.measurement else "sm7sim "
            print(f"{s.name}: {program}{' '.join(s.command)} -> {', '.join(s.files)}; tables: "
                  + ", ".join(tables))
        return 0
    sm7sim = os.path.abspath(a.sm7sim or os.path.join(ROOT, "build", "sm7sim"))
    return update(a.sources, sm7sim) if a.action == "update" else rerun(a.sources, sm7sim)


if __name__ == "__main__":
    sys.exit(main())
