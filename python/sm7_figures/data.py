"""Reading the figures' data files (CSV, as sm7sim writes them): the columns a figure needs, as
text or as numbers (an empty field is NaN). Standard library and numpy only."""

import csv

import numpy as np


# Columns a file written by an earlier sm7sim may name differently (old name: today's name), read
# as today's: the sweep's statistics are named as paper's and compare's (app/sweep/sweep_report.hpp).
OLD_COLUMN_NAMES = {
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
    header, body = rows[0], rows[1:]
    header = [OLD_COLUMN_NAMES[c] if c in OLD_COLUMN_NAMES and OLD_COLUMN_NAMES[c] not in header
              else c for c in header]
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
