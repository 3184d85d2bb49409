"""Measured data for a fit: reading and checking the CSV files of the thesis's four tests.

Load–deflection and load–counter-deflection points (:func:`read_measurements`), inflation
pressure vs expansion (:func:`read_inflation`) and torque vs rotation (:func:`read_torsion`).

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

The inflation file is ``pressure_bar, expansion_mm`` (growth of the belt radius from 0 bar),
the torsion file ``pressure_bar, rotation_deg, torque_Nm``; the same rules apply to them
(see :func:`read_inflation`, :func:`read_torsion`).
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
    "INFLATION_COLUMNS",
    "InflationMeasurements",
    "read_inflation",
    "TORSION_COLUMNS",
    "TorsionMeasurements",
    "read_torsion",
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


def _distinct_in_order(values: np.ndarray) -> np.ndarray:
    """The distinct values of ``values`` in the order they first appear."""
    _, first = np.unique(values, return_index=True)
    return values[np.sort(first)]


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
        return _distinct_in_order(self.pressure)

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


def _header(
    cells: list[str],
    where: str,
    columns: dict[str, tuple[float, str]] = COLUMNS,
    required: tuple[str, ...] = _REQUIRED,
) -> list[str]:
    names = [c.strip() for c in cells]
    known = {k.lower(): k for k in columns}
    out = []
    for name in names:
        key = known.get(name.lower())
        if key is None:
            stem = name.lower().rsplit("_", 1)[0]
            hint = next((k for k in columns if k.rsplit("_", 1)[0].lower() == stem), None)
            fix = (
                f"give it as {hint!r} ({columns[hint][1]} are not accepted: the unit is "
                f"{hint.rsplit('_', 1)[1]})"
                if hint
                else f"the columns are {', '.join(columns)}"
            )
            raise MeasurementError(f"{where}: unknown column {name!r}; {fix}")
        if key in out:
            raise MeasurementError(f"{where}: column {key!r} appears twice")
        out.append(key)
    missing = [k for k in required if k not in out]
    if missing:
        optional = [k for k in columns if k not in required]
        raise MeasurementError(
            f"{where}: missing column(s) {', '.join(missing)}; the header must name "
            f"{', '.join(required)}"
            + (f" and optionally {', '.join(optional)}" if optional else "")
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


def _read_table(
    source: str | Path | bytes,
    name: str | None,
    columns: dict[str, tuple[float, str]],
    required: tuple[str, ...],
) -> tuple[str, list[tuple[int, dict[str, float]]]]:
    """The file's name for messages and its values by line, in the columns' units (nan =
    empty cell); checks size, line count, header and that every cell is a finite number."""
    text, src = _read_text(source, name)
    src = name or src
    lines = [
        (i + 1, ln)
        for i, ln in enumerate(text.splitlines())
        if ln.strip() and not ln.lstrip().startswith("#")
    ]
    if not lines:
        optional = "".join(f"[, {k}]" for k in columns if k not in required)
        raise MeasurementError(
            f"{src}: the file is empty; it needs a header "
            f"({', '.join(required)}{optional}) and lines "
            "of values"
        )
    if len(lines) - 1 > MAX_ROWS:
        raise MeasurementError(
            f"{src}: {len(lines) - 1} lines is more than the limit of {MAX_ROWS}"
        )
    delim = _delimiter(lines[0][1])
    reader = csv.reader(io.StringIO("\n".join(ln for _, ln in lines)), delimiter=delim)
    rows = list(reader)
    names = _header(rows[0], f"{src} line {lines[0][0]} (header)", columns, required)
    values: list[tuple[int, dict[str, float]]] = []
    for (line, _), cells in zip(lines[1:], rows[1:], strict=True):
        where = f"{src} line {line}"
        if len(cells) != len(names):
            raise MeasurementError(
                f"{where}: {len(cells)} values for {len(names)} columns ({', '.join(names)})"
            )
        v = {k: math.nan for k in columns}
        for key, cell in zip(names, cells, strict=True):
            v[key] = _number(cell, key, where)
        values.append((line, v))
    return src, values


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
    src, values = _read_table(source, name, COLUMNS, _REQUIRED)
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


# ---------------------------------------------------------------------- inflation test

#: Columns of an inflation test: pressure vs the growth of the belt radius from 0 bar.
INFLATION_COLUMNS: dict[str, tuple[float, str]] = {
    "pressure_bar": (1e5, "Pa"),
    "expansion_mm": (1e-3, "m"),
}
_MAX_EXPANSION_MM = 100.0  # beyond any tire's radial growth: given in µm
_MIN_MAX_EXPANSION_MM = 0.01  # a largest growth below 10 µm: given in metres


@dataclass(frozen=True, eq=False)
class InflationMeasurements:
    """Inflation test: belt radius growth from 0 bar at each pressure [SI].

    Attributes
    ----------
    pressure : ndarray
        Inflation pressure of each point [Pa], >= 0.
    expansion : ndarray
        Growth of the belt radius from its 0 bar radius [m], >= 0 (0 at 0 bar).
    line, source
        As in :class:`Measurements`.
    """

    pressure: np.ndarray
    expansion: np.ndarray
    line: np.ndarray
    source: str = "<data>"

    @classmethod
    def from_arrays(cls, pressure_Pa, expansion_m, source: str = "<data>") -> InflationMeasurements:
        """Build from SI arrays, with the checks of the CSV reader."""
        P = np.asarray(pressure_Pa, dtype=float).ravel()
        u = _column(expansion_m, P.size, "expansion_m")
        rows = [
            (i + 1, {"pressure_bar": P[i] / 1e5, "expansion_mm": u[i] * 1e3}) for i in range(P.size)
        ]
        _check_tests(rows, source, "point", _inflation_row)
        m = cls(P, u, np.zeros(P.size, dtype=int), source)
        _check_inflation(m)
        return m

    def __len__(self) -> int:
        return int(self.pressure.size)

    def to_csv(self) -> str:
        """The points as CSV text in the format :func:`read_inflation` reads."""
        rows = [", ".join(INFLATION_COLUMNS)]
        rows += [
            f"{P * 1e-5:.10g}, {u * 1e3:.10g}"
            for P, u in zip(self.pressure, self.expansion, strict=True)
        ]
        return "\n".join(rows) + "\n"

    def where(self, index: int) -> str:
        """``"inflation.csv line 7"`` (or ``"point 7"``) for error messages."""
        line = int(self.line[index])
        return f"{self.source} line {line}" if line else f"point {index + 1}"


def _pressure_problem(p: float) -> str | None:
    if math.isnan(p):
        return "pressure_bar is empty"
    if not 0.0 <= p <= _MAX_PRESSURE_BAR:
        return f"pressure_bar = {p:g} is out of range [0, {_MAX_PRESSURE_BAR:g}] bar" + (
            " (it looks like kPa or Pa: give bar, e.g. 2 for 200 kPa)"
            if p > _MAX_PRESSURE_BAR
            else ""
        )
    return None


def _inflation_row(v: dict[str, float]) -> str | None:
    p, u = v["pressure_bar"], v["expansion_mm"]
    if (msg := _pressure_problem(p)) is not None:
        return msg
    if math.isnan(u):
        return "expansion_mm is empty"
    if u < 0.0:
        return f"expansion_mm = {u:g} must be >= 0 (the growth of the belt radius from 0 bar, mm)"
    if u > _MAX_EXPANSION_MM:
        return f"expansion_mm = {u:g} is implausibly large (over {_MAX_EXPANSION_MM:g} mm; give mm)"
    if p == 0.0 and u != 0.0:
        return (
            f"expansion_mm = {u:g} at 0 bar: the expansion is the growth from 0 bar, so it is "
            "0 there"
        )
    return None


def _check_tests(
    rows: list[tuple[int, dict[str, float]]],
    source: str,
    label: str,
    check,
) -> None:
    """Line-by-line checks of an inflation or torsion table, as :func:`_check_rows`."""
    problems = []
    for line, v in rows:
        msg = check(v)
        if msg:
            where = f"{source} line {line}" if label == "line" else f"{label} {line}"
            problems.append(f"{where}: {msg}")
    if problems:
        more = f" (and {len(problems) - 1} more line(s) with problems)" if len(problems) > 1 else ""
        raise MeasurementError(problems[0] + more)


def _check_inflation(m: InflationMeasurements) -> None:
    if len(m) == 0:
        raise MeasurementError(
            f"{m.source}: no measurements (only a header); add lines of "
            f"{', '.join(INFLATION_COLUMNS)}"
        )
    if not np.any(m.pressure > 0.0):
        raise MeasurementError(
            f"{m.source}: only 0 bar points; the expansion is measured from 0 bar, so they "
            "carry no information: add points at pressures above 0"
        )
    largest = float(np.max(m.expansion))
    if 0.0 < largest < _MIN_MAX_EXPANSION_MM * 1e-3:
        i = int(np.argmax(m.expansion))
        raise MeasurementError(
            f"{m.where(i)}: the largest expansion_mm is {largest * 1e3:g}; that looks like "
            "metres: give millimetres (e.g. 0.39 for 0.00039 m)"
        )


def read_inflation(source: str | Path | bytes, name: str | None = None) -> InflationMeasurements:
    """Read and check an inflation-test CSV: ``pressure_bar, expansion_mm``.

    The expansion is the growth of the belt radius from its 0 bar radius (thesis 5.2: EA from
    "inflation pressure vs expansion"). Same format and rules as :func:`read_measurements`
    (header, separators, comments, limits, the line named); refused besides: an expansion
    < 0, over 100 mm ("give mm"), non-zero at 0 bar, a largest expansion below 0.01 mm
    ("looks like metres"), only 0 bar points.
    """
    src, values = _read_table(source, name, INFLATION_COLUMNS, tuple(INFLATION_COLUMNS))
    _check_tests(values, src, "line", _inflation_row)
    m = InflationMeasurements(
        pressure=np.array([v["pressure_bar"] for _, v in values]) * 1e5,
        expansion=np.array([v["expansion_mm"] for _, v in values]) * 1e-3,
        line=np.array([ln for ln, _ in values], dtype=int),
        source=src,
    )
    _check_inflation(m)
    return m


# ---------------------------------------------------------------------- torsion test

#: Columns of a torsion test: torque between rim and belt vs their relative rotation.
TORSION_COLUMNS: dict[str, tuple[float, str]] = {
    "pressure_bar": (1e5, "Pa"),
    "rotation_deg": (math.pi / 180.0, "rad"),
    "torque_Nm": (1.0, "N·m"),
}
_MAX_ROTATION_DEG = 30.0  # far beyond the small-rotation law (2.1.19)
_MIN_MAX_ROTATION_DEG = 0.1  # a largest rotation below 0.1°: given in radians
_MAX_TORQUE_NM = 1e5  # more than any tire's torsion test: given in N·mm


@dataclass(frozen=True, eq=False)
class TorsionMeasurements:
    """Torsion test: torque to rotate the belt relative to the rim, at each pressure [SI].

    Attributes
    ----------
    pressure : ndarray
        Inflation pressure of each point [Pa].
    rotation : ndarray
        Rotation of the belt relative to the rim [rad] (u_θ0 = R · rotation).
    torque : ndarray
        Torque between rim and belt [N·m], of the rotation's sign.
    line, source
        As in :class:`Measurements`.
    """

    pressure: np.ndarray
    rotation: np.ndarray
    torque: np.ndarray
    line: np.ndarray
    source: str = "<data>"

    @classmethod
    def from_arrays(
        cls, pressure_Pa, rotation_rad, torque_Nm, source: str = "<data>"
    ) -> TorsionMeasurements:
        """Build from SI arrays, with the checks of the CSV reader."""
        P = np.asarray(pressure_Pa, dtype=float).ravel()
        rot = _column(rotation_rad, P.size, "rotation_rad")
        T = _column(torque_Nm, P.size, "torque_Nm")
        rows = [
            (
                i + 1,
                {
                    "pressure_bar": P[i] / 1e5,
                    "rotation_deg": math.degrees(rot[i]),
                    "torque_Nm": T[i],
                },
            )
            for i in range(P.size)
        ]
        _check_tests(rows, source, "point", _torsion_row)
        m = cls(P, rot, T, np.zeros(P.size, dtype=int), source)
        _check_torsion(m)
        return m

    def __len__(self) -> int:
        return int(self.pressure.size)

    @property
    def pressures(self) -> np.ndarray:
        """Distinct pressures in the order they first appear [Pa]."""
        return _distinct_in_order(self.pressure)

    def to_csv(self) -> str:
        """The points as CSV text in the format :func:`read_torsion` reads."""
        rows = [", ".join(TORSION_COLUMNS)]
        rows += [
            f"{P * 1e-5:.10g}, {math.degrees(r):.10g}, {T:.10g}"
            for P, r, T in zip(self.pressure, self.rotation, self.torque, strict=True)
        ]
        return "\n".join(rows) + "\n"

    def where(self, index: int) -> str:
        """``"torsion.csv line 7"`` (or ``"point 7"``) for error messages."""
        line = int(self.line[index])
        return f"{self.source} line {line}" if line else f"point {index + 1}"


def _torsion_row(v: dict[str, float]) -> str | None:
    p, rot, T = v["pressure_bar"], v["rotation_deg"], v["torque_Nm"]
    if (msg := _pressure_problem(p)) is not None:
        return msg
    if math.isnan(rot):
        return "rotation_deg is empty"
    if abs(rot) > _MAX_ROTATION_DEG:
        return (
            f"rotation_deg = {rot:g} is out of range [-{_MAX_ROTATION_DEG:g}, "
            f"{_MAX_ROTATION_DEG:g}] degrees (the torsion law (2.1.19) is for small "
            "rotations; give degrees)"
        )
    if math.isnan(T):
        return "torque_Nm is empty"
    if abs(T) > _MAX_TORQUE_NM:
        return (
            f"torque_Nm = {T:g} is implausibly large (over {_MAX_TORQUE_NM:g} N·m; it looks "
            "like N·mm: give N·m)"
        )
    if T * rot < 0.0:
        return (
            f"torque_Nm = {T:g} and rotation_deg = {rot:g} have opposite signs (the torque "
            "turns the belt the way it rotates)"
        )
    return None


def _check_torsion(m: TorsionMeasurements) -> None:
    if len(m) == 0:
        raise MeasurementError(
            f"{m.source}: no measurements (only a header); add lines of "
            f"{', '.join(TORSION_COLUMNS)}"
        )
    largest = float(np.max(np.abs(m.rotation)))
    if largest == 0.0:
        raise MeasurementError(
            f"{m.source}: every rotation_deg is 0; K_θ needs points with a rotation"
        )
    if largest < math.radians(_MIN_MAX_ROTATION_DEG):
        i = int(np.argmax(np.abs(m.rotation)))
        raise MeasurementError(
            f"{m.where(i)}: the largest rotation_deg is {math.degrees(largest):g}; that looks "
            "like radians: give degrees (e.g. 1.5 for 0.026 rad)"
        )


def read_torsion(source: str | Path | bytes, name: str | None = None) -> TorsionMeasurements:
    """Read and check a torsion-test CSV: ``pressure_bar, rotation_deg, torque_Nm``.

    The torque rotates the belt relative to the rim (thesis 2.1.22, "torque vs rotation at
    several inflation pressures"). Same format and rules as :func:`read_measurements`;
    refused besides: a rotation beyond ±30°, a largest rotation below 0.1° ("looks like
    radians"), a torque over 1e5 N·m ("looks like N·mm"), a torque of the opposite sign to
    its rotation, no rotation other than 0.
    """
    src, values = _read_table(source, name, TORSION_COLUMNS, tuple(TORSION_COLUMNS))
    _check_tests(values, src, "line", _torsion_row)
    m = TorsionMeasurements(
        pressure=np.array([v["pressure_bar"] for _, v in values]) * 1e5,
        rotation=np.radians([v["rotation_deg"] for _, v in values]),
        torque=np.array([v["torque_Nm"] for _, v in values], dtype=float),
        line=np.array([ln for ln, _ in values], dtype=int),
        source=src,
    )
    _check_torsion(m)
    return m
