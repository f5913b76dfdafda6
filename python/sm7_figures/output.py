"""Writing a figure: every format asked for, byte for byte the same from the same data (no date, no
random ids), each file whole or not at all (a temporary file beside it, then a rename)."""

import os

import matplotlib

# Per format, the metadata that would differ between runs, removed. (SVG's element ids are hashes
# salted with svg.hashsalt, set in save(); PNG holds no date.)
_METADATA = {
    "png": {},
    "svg": {"Date": None},
    "pdf": {"CreationDate": None, "ModDate": None},
}

FORMATS = tuple(_METADATA)


def _freeze_layout(figure):
    """Runs the figure's layout engine once and fixes every axes where it put them, rounded to
    1e-6 of the figure (a thousandth of a pixel). The constrained layout's solver places them with
    differences in the last bits from run to run, which would reach SVG's ids (hashes of the
    geometry); and every format then gets the same layout."""
    engine = figure.get_layout_engine()
    if engine is None:
        return
    engine.execute(figure)
    for ax in figure.axes:
        x0, y0, w, h = ax.get_position().bounds
        ax.set_position([round(v, 6) for v in (x0, y0, w, h)])
    figure.set_layout_engine("none")


def save(figure, stem, formats):
    """Writes figure to stem + "." + format for each format (stem: a path without extension)."""
    _freeze_layout(figure)
    for fmt in formats:
        target = f"{stem}.{fmt}"
        temporary = os.path.join(os.path.dirname(target) or ".",
                                 f".{os.path.basename(target)}.tmp-{os.getpid()}")
        try:
            with matplotlib.rc_context({"svg.hashsalt": "sm7sim"}):
                figure.savefig(temporary, format=fmt, metadata=_METADATA[fmt])
            os.replace(temporary, target)
        finally:
            if os.path.exists(temporary):
                os.remove(temporary)
