"""Measured load–deflection data for a fit: reading and checking a CSV file.

The file has a header and one measurement per line, in engineering units named in the
columns::

    pressure_bar, deflection_mm, load_kN, counter_deflection_mm
    2.0, 10.1, 1.79, 0.55
    2.0, 20.3, 3.67,

``pressure_bar``, ``load_kN`` and at least one of ``deflection_mm`` and
``counter_deflection_mm`` are needed on each line (an empty cell means "not measured";
the ``counter_deflection_mm`` column is optional). Blank lines and lines starting with ``#``
are skipped; the separator may be ``,``, ``;`` or a tab. Every problem is reported as a
``MeasurementError`` (a ``ValueError``) naming the line and what is wrong; values that look
like the wrong unit (deflection in metres, load in newtons, pressure in kPa) are refused
with the fix. Inside the core the values are SI (Pa, m, N).
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import MeasurementError

__all__ = [
    "COLUMNS",
    "MAX_BYTES",
    "MAX_ROWS",
    "MAX_PRESSURES",
    "Measurements",
    "read_measurements",
]

#: Column name -> (SI scale, SI unit) of the CSV's columns.
COLUMNS: dict[str, tuple[float, str]] = {
    "pressure_bar": (1e5, "Pa"),
    "deflection_mm": (1e-3, "m"),
    "load_kN": (1e3, "N"),
    "counter_deflection_mm": (1e-3, "m"),
}
_REQUIRED = ("pressure_bar", "deflection_mm", "load_kN")
#: Largest file accepted [bytes] (1 MB: far more than any load–deflection test).
MAX_BYTES = 1_000_000
#: Most measurement lines accepted.
MAX_ROWS = 10_000
#: Most distinct inflation pressures accepted (each costs one load curve per model evaluation).
MAX_PRESSURES = 10

# Plausibility limits that catch a wrong unit (the model's own ranges are wider).
_MAX_PRESSURE_BAR = 10.0  # TireParams.P ≤ 1e6 Pa
_MIN_MAX_DEFLECTION_MM = 0.5  # a largest deflection below 0.5 mm: given in metres
_MAX_DEFLECTION_MM = 1000.0  # beyond the largest belt radius: given in µm
_MAX_LOAD_KN = 500.0  # more than any tire: given in newtons
_MAX_COUNTER_MM = 100.0


@dataclass(frozen=True, eq=False)
class Measurements:
    """Measured points, one entry per line of the file [SI units].

    Attributes
    ----------
    pressure : ndarray
        Inflation pressure of each point [Pa].
    deflection : ndarray
        Vertical deflection D [m]; nan where only the counter-deflection was measured.
    load : ndarray
        Vertical load F [N], > 0.
    counter_deflection : ndarray
        Counter-deflection u_r(π) − u_r0 [m]; nan where not measured.
    line : ndarray of int
        Line of the file each point came from (1 = the header); 0 for points not from a file.
    source : str
        File name, or ``"<text>"``.
    """

    pressure: np.ndarray
    deflection: np.ndarray
    load: np.ndarray
    counter_deflection: np.ndarray
    line: np.ndarray
    source: str = "<data>"

    @classmethod
    def from_arrays(
        cls, pressure_Pa, deflection_m, load_N, counter_deflection_m=None, source: str = "<data>"
    ) -> Measurements:
        """Build from SI arrays (nan = not measured), with the checks of the CSV reader."""
        P = np.asarray(pressure_Pa, dtype=float).ravel()
        n = P.size
        D = _column(deflection_m, n, "deflection_m")
        F = _column(load_N, n, "load_N")
        c = _column(counter_deflection_m, n, "counter_deflection_m")
        m = cls(P, D, F, c, np.zeros(n, dtype=int), source)
        rows = [
            (
                i + 1,
                {
                    "pressure_bar": P[i] / 1e5,
                    "deflection_mm": D[i] * 1e3,
                    "load_kN": F[i] / 1e3,
                    "counter_deflection_mm": c[i] * 1e3,
                },
            )
            for i in range(n)
        ]
        _check_rows(rows, source, label="point")
        _check_overall(m, source)
        return m

    def __len__(self) -> int:
        return int(self.load.size)

    @property
    def pressures(self) -> np.ndarray:
        """Distinct pressures in the order they first appear [Pa]."""
        _, first = np.unique(self.pressure, return_index=True)
        return self.pressure[np.sort(first)]

    @property
    def has_counter_deflection(self) -> bool:
        """Whether any counter-deflection was measured."""
        return bool(np.any(np.isfinite(self.counter_deflection)))

    def at(self, pressure: float) -> np.ndarray:
        """Indices of the points at one pressure [Pa]."""
        return np.flatnonzero(self.pressure == pressure)

    def to_csv(self) -> str:
        """The points as CSV text in the format :func:`read_measurements` reads."""

        def cell(x: float, scale: float) -> str:
            return "" if math.isnan(x) else f"{x * scale:.10g}"

        rows = [", ".join(COLUMNS)]
        for i in range(len(self)):
            rows.append(
                ", ".join(
                    (
                        cell(self.pressure[i], 1e-5),
                        cell(self.deflection[i], 1e3),
                        cell(self.load[i], 1e-3),
                        cell(self.counter_deflection[i], 1e3),
                    )
                )
            )
        return "\n".join(rows) + "\n"

    def where(self, index: int) -> str:
        """``"data.csv line 7"`` (or ``"point 7"``) for error messages."""
        line = int(self.line[index])
        return f"{self.source} line {line}" if line else f"point {index + 1}"


def _column(values, n: int, name: str) -> np.ndarray:
    if values is None:
        return np.full(n, np.nan)
    a = np.asarray(values, dtype=float).ravel()
    if a.size != n:
        raise MeasurementError(f"{name} has {a.size} values, pressure has {n}")
    return a


def _delimiter(header: str) -> str:
    for d in (",", ";", "\t"):
        if d in header:
            return d
    return ","


def _header(cells: list[str], where: str) -> list[str]:
    names = [c.strip() for c in cells]
    known = {k.lower(): k for k in COLUMNS}
    out = []
    for name in names:
        key = known.get(name.lower())
        if key is None:
            stem = name.lower().rsplit("_", 1)[0]
            hint = next((k for k in COLUMNS if k.rsplit("_", 1)[0].lower() == stem), None)
            fix = (
                f"give it as {hint!r} ({COLUMNS[hint][1]} are not accepted: the unit is "
                f"{hint.rsplit('_', 1)[1]})"
                if hint
                else f"the columns are {', '.join(COLUMNS)}"
            )
            raise MeasurementError(f"{where}: unknown column {name!r}; {fix}")
        if key in out:
            raise MeasurementError(f"{where}: column {key!r} appears twice")
        out.append(key)
    missing = [k for k in _REQUIRED if k not in out]
    if missing:
        raise MeasurementError(
            f"{where}: missing column(s) {', '.join(missing)}; the header must name "
            f"{', '.join(_REQUIRED)} and optionally counter_deflection_mm"
        )
    return out


def _number(text: str, name: str, where: str) -> float:
    text = text.strip()
    if text == "":
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise MeasurementError(f"{where}: {name} = {text!r} is not a number") from None
    if not math.isfinite(value):
        raise MeasurementError(f"{where}: {name} = {text!r} is not a finite number")
    return value


def _check_rows(rows: list[tuple[int, dict[str, float]]], source: str, label: str) -> None:
    """Line-by-line checks; raises on the first problem, saying how many lines have one."""
    problems: list[str] = []
    for line, v in rows:
        where = f"{source} line {line}" if label == "line" else f"{label} {line}"
        p, d, f, c = (
            v["pressure_bar"],
            v["deflection_mm"],
            v["load_kN"],
            v["counter_deflection_mm"],
        )
        msg = None
        if math.isnan(p):
            msg = "pressure_bar is empty"
        elif not math.isfinite(p) or not 0.0 <= p <= _MAX_PRESSURE_BAR:
            msg = f"pressure_bar = {p:g} is out of range [0, {_MAX_PRESSURE_BAR:g}] bar" + (
                " (it looks like kPa or Pa: give bar, e.g. 2 for 200 kPa)"
                if p > _MAX_PRESSURE_BAR
                else ""
            )
        elif math.isnan(f):
            msg = "load_kN is empty"
        elif not math.isfinite(f) or f <= 0.0:
            msg = f"load_kN = {f:g} must be positive (the load pressing the tire down, kN)"
        elif f > _MAX_LOAD_KN:
            msg = (
                f"load_kN = {f:g} kN is implausibly large (over {_MAX_LOAD_KN:g} kN; "
                "it looks like newtons: give kN)"
            )
        elif math.isnan(d) and math.isnan(c):
            msg = "neither deflection_mm nor counter_deflection_mm is given"
        elif not math.isnan(d) and (not math.isfinite(d) or d <= 0.0):
            msg = f"deflection_mm = {d:g} must be positive (mm, from the inflated tire)"
        elif not math.isnan(d) and d > _MAX_DEFLECTION_MM:
            msg = (
                f"deflection_mm = {d:g} is implausibly large (over {_MAX_DEFLECTION_MM:g} "
                "mm; give mm)"
            )
        elif not math.isnan(c) and (not math.isfinite(c) or abs(c) > _MAX_COUNTER_MM):
            msg = (
                f"counter_deflection_mm = {c:g} is implausibly large (over "
                f"{_MAX_COUNTER_MM:g} mm; give mm)"
            )
        if msg:
            problems.append(f"{where}: {msg}")
    if problems:
        more = f" (and {len(problems) - 1} more line(s) with problems)" if len(problems) > 1 else ""
        raise MeasurementError(problems[0] + more)


def _check_overall(m: Measurements, source: str) -> None:
    if len(m) == 0:
        raise MeasurementError(
            f"{source}: no measurements (only a header); add lines of {', '.join(_REQUIRED)}"
        )
    if len(m) > MAX_ROWS:
        raise MeasurementError(
            f"{source}: {len(m)} measurements is more than the limit of {MAX_ROWS}"
        )
    if m.pressures.size > MAX_PRESSURES:
        raise MeasurementError(
            f"{source}: {m.pressures.size} distinct pressures is more than "
            f"the limit of {MAX_PRESSURES}"
        )
    d = m.deflection[np.isfinite(m.deflection)]
    if d.size and d.max() < _MIN_MAX_DEFLECTION_MM * 1e-3:
        i = int(np.nanargmax(m.deflection))
        raise MeasurementError(
            f"{m.where(i)}: the largest deflection_mm is {d.max() * 1e3:g}; that looks like "
            "metres: give millimetres (e.g. 24.1 for 0.0241 m)"
        )
    c = m.counter_deflection[np.isfinite(m.counter_deflection)]
    if c.size and np.abs(c).max() < 1e-6 and np.any(c != 0.0):
        raise MeasurementError(
            f"{source}: the largest counter_deflection_mm is {np.abs(c).max() * 1e3:g}; that "
            "looks like metres: give millimetres"
        )


def _read_text(source: str | Path | bytes, name: str | None) -> tuple[str, str]:
    if isinstance(source, bytes):
        if len(source) > MAX_BYTES:
            raise MeasurementError(
                f"{name or '<upload>'}: {len(source)} bytes is more than "
                f"the limit of {MAX_BYTES} bytes (1 MB)"
            )
        try:
            return source.decode("utf-8-sig"), "<upload>"
        except UnicodeDecodeError:
            raise MeasurementError(f"{name or '<upload>'}: not a text (UTF-8) CSV file") from None
    if isinstance(source, str) and ("\n" in source or "," in source or ";" in source):
        if len(source.encode()) > MAX_BYTES:
            raise MeasurementError(f"<text>: more than the limit of {MAX_BYTES} bytes (1 MB)")
        return source, "<text>"
    path = Path(source)
    try:
        size = path.stat().st_size
    except OSError as e:
        raise MeasurementError(f"{path}: cannot read ({e.strerror})") from None
    if size > MAX_BYTES:
        raise MeasurementError(
            f"{path}: {size} bytes is more than the limit of {MAX_BYTES} bytes (1 MB)"
        )
    try:
        return path.read_bytes().decode("utf-8-sig"), path.name
    except UnicodeDecodeError:
        raise MeasurementError(f"{path}: not a text (UTF-8) CSV file") from None
    except OSError as e:
        raise MeasurementError(f"{path}: cannot read ({e.strerror})") from None


def read_measurements(source: str | Path | bytes, name: str | None = None) -> Measurements:
    """Read and check a measurement CSV (see the module docstring for the format).

    Parameters
    ----------
    source : str, Path or bytes
        A file path, the CSV text itself (a string with a line break or a separator), or
        the bytes of an upload.
    name : str or None
        Name used in messages instead of the file name (e.g. an upload's file name).

    Returns
    -------
    Measurements
        The points in SI units.

    Raises
    ------
    MeasurementError
        Naming the line and the problem: missing or unknown columns, a non-numeric, NaN or
        infinite value, a load ≤ 0, a deflection ≤ 0, a value that looks like the wrong unit,
        an empty file, more than :data:`MAX_BYTES` bytes, :data:`MAX_ROWS` lines or
        :data:`MAX_PRESSURES` pressures.
    """
    text, src = _read_text(source, name)
    src = name or src
    lines = [
        (i + 1, ln)
        for i, ln in enumerate(text.splitlines())
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        raise MeasurementError(
            f"{src}: the file is empty; it needs a header "
            f"({', '.join(_REQUIRED)}[, counter_deflection_mm]) and lines "
            "of values"
        )
    if len(lines) - 1 > MAX_ROWS:
        raise MeasurementError(
            f"{src}: {len(lines) - 1} lines is more than the limit of {MAX_ROWS}"
        )
    delim = _delimiter(lines[0][1])
    reader = csv.reader(io.StringIO("\n".join(ln for _, ln in lines)), delimiter=delim)
    rows = list(reader)
    columns = _header(rows[0], f"{src} line {lines[0][0]} (header)")
    values: list[tuple[int, dict[str, float]]] = []
    for (line, _), cells in zip(lines[1:], rows[1:], strict=True):
        where = f"{src} line {line}"
        if len(cells) != len(columns):
            raise MeasurementError(
                f"{where}: {len(cells)} values for {len(columns)} columns ({', '.join(columns)})"
            )
        v = {k: math.nan for k in COLUMNS}
        for key, cell in zip(columns, cells, strict=True):
            v[key] = _number(cell, key, where)
        values.append((line, v))
    _check_rows(values, src, label="line")
    arr = {k: np.array([v[k] for _, v in values], dtype=float) * COLUMNS[k][0] for k in COLUMNS}
    m = Measurements(
        pressure=arr["pressure_bar"],
        deflection=arr["deflection_mm"],
        load=arr["load_kN"],
        counter_deflection=arr["counter_deflection_mm"],
        line=np.array([ln for ln, _ in values], dtype=int),
        source=src,
    )
    _check_overall(m, src)
    return m
