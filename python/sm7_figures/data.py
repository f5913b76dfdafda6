"""Reading the figures' data files (CSV, as sm7sim writes them): the columns a figure needs, as
text or as numbers (an empty field is NaN). Standard library and numpy only."""

import csv

import numpy as np


# The names a column had before it took its one name (docs/names.md), old: new, still read: an old
# file's column is read under its new name.
OLD_NAMES = {
    "measured_x_px": "detected_x_px",
    "measured_y_px": "detected_y_px",
    "placement_error_rms_mm": "placement_error_rms_mean_mm",  # the bars of Figs 8-9 and compare
    # the sweep's statistics, named as paper's and compare's (app/sweep/sweep_report.hpp)
    "placement_error_rms_mm_mean": "placement_error_rms_mean_mm",
    "placement_error_rms_mm_std": "placement_error_rms_std_mm",
}


class DataError(Exception):
    """A data file that is not as sm7sim writes it; the message names the file and what was
    expected."""


class Table:
    """The columns of one data file, by name, each a list of the fields as text."""

    def __init__(self, path, columns):
        self.path = path
        self._columns = columns

    def __len__(self):
        return len(next(iter(self._columns.values()), []))

    def has(self, name):
        return name in self._columns

    def text(self, name):
        return list(self._columns[name])

    def numbers(self, name):
        values = []
        for row, field in enumerate(self._columns[name], start=2):
            try:
                values.append(float(field) if field != "" else np.nan)
            except ValueError:
                raise DataError(f"{self.path}: line {row}, column {name}: expected a number or "
                                f"nothing, got {field!r}") from None
        return np.array(values, dtype=float)

    def integers(self, name):
        values = self.numbers(name)
        if np.isnan(values).any() or (values != np.round(values)).any():
            raise DataError(f"{self.path}: column {name}: expected whole numbers in every row")
        return values.astype(int)


def _new_names(header):
    """The header with each old name replaced by its new one, unless the new one is there too."""
    old = {o: n for o, n in OLD_NAMES.items() if n not in header}
    return [old.get(name, name) for name in header]


def read_table(path, required):
    """The file's columns; DataError unless it has a header with every column in `required` and
    at least one row, each row with as many fields as the header."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise DataError(f"{path}: cannot be read ({e})") from None
    if not rows:
        raise DataError(f"{path}: empty (expected a header line: {','.join(required)})")
    header, body = _new_names(rows[0]), rows[1:]
    missing = [c for c in required if c not in header]
    if missing:
        raise DataError(f"{path}: the header lacks the column(s) {', '.join(missing)} "
                        f"(expected {','.join(required)})")
    if not body:
        raise DataError(f"{path}: no rows after the header (expected one per plotted point or bar)")
    for line, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise DataError(f"{path}: line {line} has {len(row)} fields, the header {len(header)}")
    return Table(path, {name: [row[i] for row in body] for i, name in enumerate(header)})
