"""How the ``tire2d`` commands print: aligned tables, CSV or JSON columns."""

from __future__ import annotations

import csv
import json
import math
import sys
from collections.abc import Sequence

__all__ = ["print_table", "print_columns", "json_default", "one_line"]


def one_line(text: object) -> str:
    """``str(text)`` on one line with nothing in it a terminal acts on: line breaks, tabs,
    escape sequences and other control or invisible formatting characters (a file name, a
    CSV header or a ``--set`` value quoted in a message may hold any) are written as Python
    escapes (``\\n``, ``\\x1b``, ``\\u202e``)."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in str(text))


def json_default(x: object) -> object:
    """``json.dumps(default=...)``: non-finite floats as null."""
    if isinstance(x, float) and not math.isfinite(x):
        return None
    raise TypeError(type(x).__name__)


def print_table(rows: Sequence[tuple[str, str, str]]) -> None:
    """Print ``(quantity, value, unit)`` rows as an aligned table."""
    width = max(len(r[0]) for r in rows)
    for name, value, unit in rows:
        print(f"{name:<{width}}  {value} {unit}".rstrip())


def _cell(x: object) -> object:
    """A column value: text as it is, a number as a float."""
    return x if isinstance(x, str) else float(x)  # type: ignore[arg-type]


def print_columns(columns: dict[str, Sequence[float] | Sequence[str]], as_json: bool) -> None:
    """Print equal-length columns (numbers or text) as CSV (a header, numbers to 10
    significant digits) or one strict JSON object of lists (non-finite numbers as null)."""
    if as_json:
        data = {
            k: [None if isinstance(c, float) and not math.isfinite(c) else c for c in map(_cell, v)]
            for k, v in columns.items()
        }
        print(json.dumps(data, allow_nan=False))
        return
    writer = csv.writer(sys.stdout, lineterminator="\n")
    writer.writerow(columns)
    for row in zip(*columns.values(), strict=True):
        writer.writerow([c if isinstance(c, str) else f"{c:.10g}" for c in map(_cell, row)])
