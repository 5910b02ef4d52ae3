"""The CSV beside each figure: exactly the numbers it draws, full precision."""

import csv
import math


def _field(value):
    if value is None:
        return ""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        # repr is the shortest text that reads back as the same double.
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def write_csv(path, header, rows):
    """One header line, then one line per row; None and non-finite numbers are empty."""
    with open(path, "w", encoding="utf-8", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(header)
        for row in rows:
            out.writerow([_field(v) for v in row])
    return path.name
