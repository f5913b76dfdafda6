"""One function per figure: each takes the Table of its data file (data.py) and returns a
matplotlib Figure. The look is sm7.mplstyle's; what is drawn is here.

FIGURES maps a figure's name (its data file is NAME_data.csv) to its function and the columns it
reads."""

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator

from sm7_figures.data import DataError

# Camera i's measured points (open markers), as in the paper's Figs 5-7.
_MARKERS = ["s", "o", "D", "^", "v", "P"]
_NO_DATA_GREY = "0.9"


def _unique(values):
    """The distinct values in the order they first appear."""
    return list(dict.fromkeys(values))


def _shade_steps(ax, steps):
    for s in steps:
        ax.axvspan(s - 0.5, s + 0.5, color=_NO_DATA_GREY, lw=0, zorder=0)


TRACKS_COLUMNS = ["scenario", "trial", "step", "camera", "detected_x_px", "detected_y_px",
                  "model_x_px", "model_y_px", "residual_x_px", "residual_y_px", "vision_data"]


def tracks(t):
    """Figs 5-7: per coordinate, the tool tag's measured pixel (Xc, Yc) and the final model's (3)
    pixel Xm(F(θ); C) per camera along the trajectory, and under it the residual measured minus
    model; the steps at which a camera had no vision data shaded."""
    steps = t.integers("step")
    camera = np.array(t.text("camera"))
    vision = t.integers("vision_data")
    cameras = _unique(camera)
    no_data = sorted(set(steps[vision == 0].tolist()))

    fig = Figure(figsize=(10, 9.5))
    axes = fig.subplots(4, 1, sharex=True, gridspec_kw={"height_ratios": [3, 1.4, 3, 1.4]})
    for k, (c, C) in enumerate([("x", "X"), ("y", "Y")]):
        ax, res = axes[2 * k], axes[2 * k + 1]
        measured = t.numbers(f"detected_{c}_px")
        model = t.numbers(f"model_{c}_px")
        residual = t.numbers(f"residual_{c}_px")
        for i, cam in enumerate(cameras):
            rows = camera == cam
            colour, marker = f"C{i % 10}", _MARKERS[i % len(_MARKERS)]
            ax.plot(steps[rows], model[rows], "-", color=colour, label=f"{cam}: model (3)")
            ax.plot(steps[rows], measured[rows], ls="none", marker=marker, mfc="none",
                    mec=colour, mew=1.2, label=f"{cam}: measured")
            res.plot(steps[rows], residual[rows], "-", marker=marker, ms=4, lw=0.8, mfc="none",
                     color=colour)
        res.axhline(0.0, color="0.35", lw=0.8, zorder=1)
        ax.set_title(f"{C} of the tool tag: measured {C}c and model {C}m(F(θ); C) of (3)",
                     loc="left")
        ax.set_ylabel(f"{C}c, {C}m (px)")
        res.set_ylabel(f"{C}c − {C}m (px)")
    for ax in axes:
        _shade_steps(ax, no_data)
    axes[-1].set_xlim(steps.min() - 0.5, steps.max() + 0.5)
    axes[-1].xaxis.set_major_locator(MaxNLocator(integer=True, steps=[1, 2, 5, 10]))
    axes[-1].set_xlabel("step of the trajectory")
    handles, labels = axes[0].get_legend_handles_labels()
    if no_data:
        handles.append(Patch(color=_NO_DATA_GREY, label="no vision data (some camera)"))
        labels.append(handles[-1].get_label())
    # One column per camera (its model and its measured points), the shading's last.
    axes[0].legend(handles, labels, loc="lower left", bbox_to_anchor=(0.0, 1.12, 1.0, 0.1),
                   mode="expand", ncol=len(cameras) + (1 if no_data else 0), borderaxespad=0.0)
    fig.suptitle(f"Figs 5–7: pixel tracks of the tool tag, {t.text('scenario')[0]}, "
                 f"trial {t.integers('trial')[0]}")
    return fig


PLACEMENT_COLUMNS = ["condition", "obstacle_type", "bar", "trials_placed",
                     "placement_error_rms_mean_mm", "placement_error_rms_std_mm",
                     "paper_range_low_mm", "paper_range_high_mm"]


def _placement_bars(t, title):
    """Figs 8-9: per condition the simulated placement error (9), mean ± std over the trials,
    beside the paper's value; where the paper gives one range for several conditions, that range
    as a band across them."""
    bar = np.array(t.text("bar"))
    condition = np.array(t.text("condition"))
    kind = np.array(t.text("obstacle_type"))
    value = t.numbers("placement_error_rms_mean_mm")
    std = t.numbers("placement_error_rms_std_mm")
    low, high = t.numbers("paper_range_low_mm"), t.numbers("paper_range_high_mm")
    placed = t.numbers("trials_placed")
    names = _unique(condition)
    sim = [np.flatnonzero((condition == n) & (bar == "simulated")) for n in names]
    paper = [np.flatnonzero((condition == n) & (bar == "paper")) for n in names]
    if any(len(i) != 1 for i in sim + paper):
        raise DataError(f"{t.path}: expected one row with bar=simulated and one with bar=paper "
                        f"per condition")
    sim = np.array([i[0] for i in sim])
    paper = np.array([i[0] for i in paper])

    x = np.arange(len(names))
    width = 0.38
    fig = Figure(figsize=(10, 5.8))
    ax = fig.add_subplot()
    trials = sorted(set(placed[sim][~np.isnan(placed[sim])].astype(int).tolist()))
    n_text = f"n = {trials[0]} trials each" if len(trials) == 1 else "n = trials placed"
    ax.bar(x - width / 2, value[sim], width, yerr=std[sim], color="C0",
           error_kw={"elinewidth": 1.0, "ecolor": "0.15"},
           label=f"simulated: mean ± std ({n_text})")
    tops = value[sim] + np.nan_to_num(std[sim])
    for xi, top, v in zip(x, tops, value[sim]):
        if np.isfinite(v):
            ax.annotate(f"{v:.3f}", (xi - width / 2, top), xytext=(0, 2),
                        textcoords="offset points", ha="center", va="bottom", fontsize=8)
    has_value = np.isfinite(value[paper])
    if has_value.any():
        ax.bar(x[has_value] + width / 2, value[paper][has_value], width, color="C1",
               label="paper")
        for xi, v in zip(x[has_value], value[paper][has_value]):
            ax.annotate(f"{v:.3f}", (xi + width / 2, v), xytext=(0, 2),
                        textcoords="offset points", ha="center", va="bottom", fontsize=8)
    # The paper's ranges: one band over each run of neighbouring conditions that share one.
    in_range = np.isfinite(low[paper]) & np.isfinite(high[paper])
    start = 0
    while start < len(names):
        if not in_range[start]:
            start += 1
            continue
        end = start
        lo, hi = low[paper][start], high[paper][start]
        while (end + 1 < len(names) and in_range[end + 1]
               and (low[paper][end + 1], high[paper][end + 1]) == (lo, hi)):
            end += 1
        types = f"{kind[sim][start]}–{kind[sim][end]}" if end > start else kind[sim][start]
        ax.fill_between([start - 0.5, end + 0.5], lo, hi, color="C1", alpha=0.28, lw=0,
                        zorder=0.5,
                        label=f"paper: {lo:.3f}–{hi:.3f} mm over types {types}")
        start = end + 1
    ax.set_xticks(x, kind[sim])
    ax.set_xlim(-0.6, len(names) - 0.4)
    finite = np.concatenate([tops[np.isfinite(tops)], value[paper][has_value],
                             high[paper][in_range]])
    ax.set_ylim(0.0, 1.12 * finite.max() if finite.size else 1.0)
    ax.set_xlabel("obstacle type (steps of the trajectory hidden); none: no obstacle")
    ax.set_ylabel("placement error (9), mm")
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: (not labels[i].startswith("simulated"),
                                                      labels[i] != "paper"))
    ax.legend([handles[i] for i in order], [labels[i] for i in order], loc="lower left",
              bbox_to_anchor=(0.0, 1.01), ncol=3, borderaxespad=0.0)
    fig.suptitle(title)
    return fig


def fig8_region_A(t):
    """Fig 8: the obstacle in region A, the middle of the trajectory."""
    return _placement_bars(t, "Fig. 8: placement error with the obstacle in region A "
                              "(the middle of the trajectory)")


def fig9_region_B(t):
    """Fig 9: the obstacle in region B, the end of the trajectory near the target."""
    return _placement_bars(t, "Fig. 9: placement error with the obstacle in region B "
                              "(near the target)")


SUMMARY_COLUMNS = ["dataset", "visib_fract_lo", "visib_fract_hi", "images", "detected",
                   "detection_rate", "centre_error_mean_px", "centre_error_median_px"]


def summary(t):
    """A dataset's summary: per bin of the tag's visible fraction the images (detected and not),
    the detection rate and the centre error of the detections, on one shared x-axis."""
    lo, hi = t.numbers("visib_fract_lo"), t.numbers("visib_fract_hi")
    images, detected = t.integers("images"), t.integers("detected")
    labels = [f"[{a:.1f}, {b:.1f})" if b > a else "1 (whole)" for a, b in zip(lo, hi)]
    x = np.arange(len(labels))

    fig = Figure(figsize=(9, 8))
    ax_n, ax_r, ax_e = fig.subplots(3, 1, sharex=True,
                                    gridspec_kw={"height_ratios": [1.3, 1, 1]})
    ax_n.bar(x, detected, 0.7, color="C0", label="detected")
    missed = ax_n.bar(x, images - detected, 0.7, bottom=detected, color="C0", alpha=0.35,
                      label="not detected")
    ax_n.bar_label(missed, labels=[str(n) for n in images], padding=2, fontsize=8)
    ax_n.set_ylim(0, 1.15 * max(images.max(), 1))
    ax_n.set_ylabel("images")
    ax_n.set_title("images per bin (the number above each bar)", loc="left")
    ax_n.legend(loc="upper left")

    ax_r.plot(x, t.numbers("detection_rate"), "o-", color="C0")
    ax_r.set_ylim(-0.04, 1.06)
    ax_r.set_ylabel("detection rate")

    errors = np.concatenate([t.numbers("centre_error_mean_px"), t.numbers("centre_error_median_px")])
    ax_e.plot(x, t.numbers("centre_error_mean_px"), "o-", color="C1", label="mean")
    ax_e.plot(x, t.numbers("centre_error_median_px"), "s--", color="C2", label="median")
    finite = errors[np.isfinite(errors)]
    ax_e.set_ylim(0.0, 1.15 * finite.max() if finite.size and finite.max() > 0 else 1.0)
    ax_e.set_ylabel("centre error (px)")
    ax_e.set_title("centre error of the detections against the ground truth", loc="left")
    ax_e.legend(loc="upper left")
    ax_e.set_xticks(x, labels)
    ax_e.set_xlabel("visible fraction of the tag (bin; 1: the whole tag visible)")
    fig.suptitle(f"Dataset {t.text('dataset')[0]}: detection against the tag's visible fraction "
                 f"({images.sum()} images with the tag)")
    return fig


COMPARE_COLUMNS = ["condition", "method", "trials", "trials_placed", "placement_error_rms_mean_mm",
                   "placement_error_rms_std_mm"]


def _compare_bars(t, title):
    """compare: per condition one bar per method, the placement error (9) mean ± std over the
    trials placed; a method that placed no trial of a condition has no bar there, and says so."""
    condition = np.array(t.text("condition"))
    method = np.array(t.text("method"))
    value = t.numbers("placement_error_rms_mean_mm")
    std = t.numbers("placement_error_rms_std_mm")
    placed = t.integers("trials_placed")
    trials = t.integers("trials")
    names, methods = _unique(condition), _unique(method)
    x = np.arange(len(names))
    width = 0.8 / len(methods)
    fig = Figure(figsize=(max(8, 1.1 * len(names) * max(1, len(methods) / 3)), 5.8))
    ax = fig.add_subplot()
    for k, m in enumerate(methods):
        rows = [np.flatnonzero((condition == n) & (method == m)) for n in names]
        if any(len(r) != 1 for r in rows):
            raise DataError(f"{t.path}: expected one row per condition and method ({m})")
        rows = np.array([r[0] for r in rows])
        xs = x - 0.4 + width * (k + 0.5)
        ax.bar(xs, value[rows], width, yerr=np.nan_to_num(std[rows]), color=f"C{k % 10}",
               error_kw={"elinewidth": 0.8, "ecolor": "0.15"}, label=m)
        for xi, r in zip(xs, rows):
            if placed[r] < trials[r]:
                ax.annotate(f"{placed[r]}/{trials[r]}", (xi, 0), xytext=(0, 2),
                            textcoords="offset points", ha="center", va="bottom", fontsize=7,
                            rotation=90)
    ax.set_xticks(x, names, rotation=30, ha="right")
    ax.set_ylabel("placement error (9), mm: mean ± std")
    ax.set_title(title, loc="left")
    ax.legend(loc="upper left")
    fig.tight_layout()
    return fig


def compare_region_A(t):
    """compare: the methods beside each other with the obstacle in region A (and no obstacle)."""
    return _compare_bars(t, "Methods compared: obstacle in region A")


def compare_region_B(t):
    """compare: the methods with the obstacle in region B, the refinement looks visible and
    hidden by it."""
    return _compare_bars(t, "Methods compared: obstacle in region B (refinement looks visible / "
                            "hidden)")


SWEEP_COLUMNS = ["parameter", "x", "panel", "method", "placement_error_rms_mean_mm",
                 "placement_error_rms_std_mm", "trials_placed"]


def sweep(t):
    """sweep: the placement error (9) against each varied number, mean ± std over a point's trials,
    one line per method; one panel per varied number and values of the other grid keys, each
    labelled in words with its unit (the column label; a file without it, by the key), all on one
    scale of the error. When the file has looks_missed_fraction and some look was missed, each
    panel has a second one below it: the percentage of the trajectory's looks in which the detector
    found no tool tag, on one scale too."""
    parameter = np.array(t.text("parameter"))
    label = np.array(t.text("label")) if t.has("label") else parameter
    panel = np.array(t.text("panel"))
    method = np.array(t.text("method"))
    x = t.numbers("x")
    value = t.numbers("placement_error_rms_mean_mm")
    std = t.numbers("placement_error_rms_std_mm")
    missed = t.numbers("looks_missed_fraction") if t.has("looks_missed_fraction") else None
    if np.isnan(x).any():
        raise DataError(f"{t.path}: column x: expected a number in every row")
    with_missed = missed is not None and bool(np.nan_to_num(missed).max(initial=0.0) > 0.0)
    panels = _unique(zip(parameter, panel))
    methods = _unique(method)
    cols = min(4, len(panels))
    rows = -(-len(panels) // cols)
    per_panel = 2 if with_missed else 1
    fig = Figure(figsize=(3.6 * cols + 0.6, 3.0 * rows * per_panel + 0.6))
    grid = fig.subplots(rows * per_panel, cols, squeeze=False)
    error_axes = grid[0::per_panel].ravel()
    missed_axes = grid[1::per_panel].ravel() if with_missed else []
    # Every panel of a row kind shows the same quantity: one y scale, labelled on the left column.
    for axes in (error_axes, missed_axes):
        for ax in axes[1:len(panels)]:
            ax.sharey(axes[0])
        for ax in axes[len(panels):]:
            ax.set_visible(False)
    for k, (p, q) in enumerate(panels):
        ax = error_axes[k]
        below = missed_axes[k] if with_missed else None
        for i, m in enumerate(methods):
            r = np.flatnonzero((parameter == p) & (panel == q) & (method == m))
            if len(r) == 0:
                continue
            r = r[np.argsort(x[r], kind="stable")]
            style = dict(color=f"C{i % 10}", marker=_MARKERS[i % len(_MARKERS)], ms=4, lw=1.2)
            ax.errorbar(x[r], value[r], yerr=np.nan_to_num(std[r]), capsize=2, label=m, **style)
            if below is not None:
                below.plot(x[r], 100.0 * missed[r], label=m, **style)
        for a in (ax, below):
            if a is None:
                continue
            a.set_xlabel(label[parameter == p][0])
            if (x[parameter == p] == np.round(x[parameter == p])).all():  # a count: whole ticks
                a.xaxis.set_major_locator(MaxNLocator(integer=True))
        if k % cols == 0:
            ax.set_ylabel("placement error (9), mm")
            if below is not None:
                below.set_ylabel("tool looks missed, %")
        if q:
            ax.set_title(q, loc="left", fontsize=8)
        if k == 0:
            ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


FIGURES = {
    "sweep": (sweep, SWEEP_COLUMNS),
    "compare_region_A": (compare_region_A, COMPARE_COLUMNS),
    "compare_region_B": (compare_region_B, COMPARE_COLUMNS),
    "tracks": (tracks, TRACKS_COLUMNS),
    "fig8_region_A": (fig8_region_A, PLACEMENT_COLUMNS),
    "fig9_region_B": (fig9_region_B, PLACEMENT_COLUMNS),
    "summary": (summary, SUMMARY_COLUMNS),
}
