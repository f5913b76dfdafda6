"""python3 -m sm7_figures [--formats png,svg,pdf] [--quiet-if-missing] PATH...

Draws the figure of each data file given (NAME_data.csv of a figure in sm7_figures.figures), or of
every one in or below each folder given, beside it, in each format. Every file is read and every
figure built before the first is written, so a bad data file writes nothing.

Exit status: 0 drawn; 2 bad input (a file that is no figure's data or not as sm7sim writes it, a
folder without any, an unknown format), the message naming it; 3 matplotlib or numpy cannot be
imported (with --quiet-if-missing without a message: sm7sim, which tries another interpreter and
then says so once itself).

Progress: when the environment variable SM7_REPORT_FD names an open file descriptor (sm7sim's
progress pipe), one line "K<TAB>STEM" is written to it as figure K (from 1) is written, STEM its
path without the extension.
"""

import argparse
import os
import sys

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3
DATA_SUFFIX = "_data.csv"


def _fail(message):
    print(f"sm7_figures: {message}", file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


def _data_files(paths, names):
    """(figure name, path) for every data file given or found under the folders given."""
    wanted = {name + DATA_SUFFIX: name for name in names}
    found = []
    for path in paths:
        if os.path.isdir(path):
            here = []
            for folder, dirs, files in os.walk(path):
                dirs.sort()
                here += [(wanted[f], os.path.join(folder, f)) for f in sorted(files) if f in wanted]
            if not here:
                _fail(f"{path}: holds no figure data (expected one of {', '.join(wanted)})")
            found += here
        elif os.path.basename(path) in wanted:
            if not os.path.isfile(path):
                _fail(f"{path}: no such file")
            found.append((wanted[os.path.basename(path)], path))
        else:
            _fail(f"{path}: neither a folder nor a figure's data file (expected one of "
                  f"{', '.join(wanted)})")
    return found


def _progress_reporter():
    """A function reporting figure K written at STEM, or one doing nothing."""
    fd = os.environ.get("SM7_REPORT_FD", "")
    if not fd.isdigit():
        return lambda k, stem: None

    def report(k, stem):
        try:
            os.write(int(fd), f"{k}\t{stem}\n".encode())
        except OSError:
            pass  # nobody listening: progress is only shown
    return report


def main(argv):
    parser = argparse.ArgumentParser(prog="python3 -m sm7_figures",
                                     description="Draws sm7sim's figures from their data files.")
    parser.add_argument("--formats", default="png",
                        help="comma-separated: png, svg, pdf (default png)")
    parser.add_argument("--quiet-if-missing", action="store_true",
                        help="exit 3 without a message when matplotlib or numpy is missing")
    parser.add_argument("paths", nargs="+", metavar="PATH",
                        help="a figure's data file, or a folder holding some")
    args = parser.parse_args(argv)
    try:
        import matplotlib
        import matplotlib.style
        import numpy  # noqa: F401
    except ImportError as e:
        if not args.quiet_if_missing:
            print(f"sm7_figures: needs matplotlib and numpy ({e}); on Debian: "
                  "apt-get install python3-matplotlib python3-numpy", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB
    matplotlib.use("Agg")

    from sm7_figures import output
    from sm7_figures.data import DataError, read_table
    from sm7_figures.figures import FIGURES

    formats = [f for f in args.formats.split(",") if f]
    unknown = [f for f in formats if f not in output.FORMATS]
    if unknown or not formats:
        _fail(f"--formats: expected some of {', '.join(output.FORMATS)}, got {args.formats!r}")

    styles = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "sm7.mplstyle")]
    styles += [s for s in os.environ.get("SM7_FIGURE_STYLE", "").split(",") if s]
    try:
        matplotlib.style.use(styles)  # this process draws only these figures
    except OSError as e:
        _fail(f"SM7_FIGURE_STYLE: {e}")
    try:
        figures = []
        for name, path in _data_files(args.paths, FIGURES):
            draw, columns = FIGURES[name]
            figures.append((draw(read_table(path, columns)), path[:-len(DATA_SUFFIX)]))
    except DataError as e:
        _fail(str(e))
    report = _progress_reporter()
    for k, (figure, stem) in enumerate(figures, start=1):
        output.save(figure, stem, formats)
        report(k, stem)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
