"""Sampling specs for design-space sweeps: ranges per parameter, Latin hypercube or grid.

A spec is plain data (a JSON object, see :func:`parse_spec`)::

    {"method": "lhs", "n": 1000, "seed": 1, "base": "thesis-2bar",
     "ranges": {"EI": {"min": 1, "max": 50, "scale": "log"},
                "P":  {"min": 1e5, "max": 3e5}}}

Values are SI under the :class:`tire2d_core.TireParams` names. Every check takes the
parameter's allowed range and its log/linear default from :func:`tire2d_core.parameter_specs`
(the one source of truth); a bad spec raises :class:`SpecError` naming the problem and the fix.
Parameters without a range come from the base preset.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import SpecError
from ..model.params import PRESETS, ParamSpec, TireParams, parameter_specs, preset

__all__ = [
    "ParamRange",
    "SamplingSpec",
    "parse_spec",
    "sample_values",
    "METHODS",
    "SCALES",
    "MAX_DESIGNS",
]

#: Sampling methods: Latin hypercube and full-factorial grid.
METHODS = ("lhs", "grid")
#: Scales of a range: values spaced evenly in the value or in its logarithm.
SCALES = ("linear", "log")
#: Largest sweep a spec may ask for (the issue's upper end, 10^7 designs).
MAX_DESIGNS = 10_000_000


@dataclass(frozen=True)
class ParamRange:
    """The range one parameter is sampled over.

    Attributes
    ----------
    name : str
        A :class:`TireParams` field.
    minimum, maximum : float
        Bounds [SI unit of the parameter], inside its allowed range, ``minimum < maximum``.
    scale : str
        ``"linear"`` or ``"log"`` (log needs ``minimum > 0``).
    levels : int or None
        Grid only: number of values of this parameter (None: from ``n``).
    """

    name: str
    minimum: float
    maximum: float
    scale: str
    levels: int | None = None

    def map(self, u: np.ndarray) -> np.ndarray:
        """Values [SI] for unit coordinates ``u`` in [0, 1] (0 → minimum, 1 → maximum)."""
        if self.scale == "log":
            lo, hi = math.log(self.minimum), math.log(self.maximum)
            v = np.exp(lo + u * (hi - lo))
        else:
            v = self.minimum + u * (self.maximum - self.minimum)
        # the bounds exactly (exp(log(x)) may differ from x in the last ulp)
        v = np.where(u <= 0.0, self.minimum, np.where(u >= 1.0, self.maximum, v))
        return np.clip(v, self.minimum, self.maximum)


@dataclass(frozen=True)
class SamplingSpec:
    """A validated sampling spec (build it with :func:`parse_spec`).

    Attributes
    ----------
    method : str
        ``"lhs"`` (Latin hypercube: each range cut into ``n`` equal strata, one sample per
        stratum, strata paired at random) or ``"grid"`` (full factorial; the first range
        varies slowest).
    n : int
        Number of designs.
    seed : int
        Seed of the Latin hypercube (numpy's PCG64); unused by the grid.
    base : str
        Preset the parameters without a range come from.
    ranges : tuple of ParamRange
        In the order given.
    """

    method: str
    n: int
    seed: int
    base: str
    ranges: tuple[ParamRange, ...]

    def to_dict(self) -> dict[str, Any]:
        """The spec as JSON-ready data (what :func:`parse_spec` reads back)."""
        ranges: dict[str, dict[str, Any]] = {}
        for r in self.ranges:
            entry: dict[str, Any] = {"min": r.minimum, "max": r.maximum, "scale": r.scale}
            if r.levels is not None:
                entry["levels"] = r.levels
            ranges[r.name] = entry
        return {
            "method": self.method,
            "n": self.n,
            "seed": self.seed,
            "base": self.base,
            "ranges": ranges,
        }


def _number(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SpecError(f"{where} must be a number (SI units), got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise SpecError(f"{where} = {value} is not a finite number")
    return value


def _integer(where: str, value: Any, lowest: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise SpecError(f"{where} must be an integer, got {value!r}")
    if int(value) < lowest:
        raise SpecError(f"{where} = {int(value)} must be at least {lowest}")
    return int(value)


def _parse_range(name: str, entry: Any, specs: Mapping[str, ParamSpec]) -> ParamRange:
    if name not in specs:
        raise SpecError(f"ranges: unknown parameter {name!r}; known: {', '.join(specs)}")
    spec = specs[name]
    if not isinstance(entry, Mapping):
        raise SpecError(
            f"ranges.{name} must be an object like "
            f'{{"min": ..., "max": ..., "scale": "log"}}, got {entry!r}'
        )
    unknown = set(entry) - {"min", "max", "scale", "levels"}
    if unknown:
        raise SpecError(
            f"ranges.{name}: unknown key(s) {sorted(unknown)}; allowed: min, max, scale, levels"
        )
    for key in ("min", "max"):
        if key not in entry:
            raise SpecError(
                f"ranges.{name}: missing {key!r} (SI, allowed range {spec.range_text()})"
            )
    lo = _number(f"ranges.{name}.min", entry["min"])
    hi = _number(f"ranges.{name}.max", entry["max"])
    for key, v in (("min", lo), ("max", hi)):
        if not spec.minimum <= v <= spec.maximum:
            raise SpecError(
                f"ranges.{name}.{key} = {v:g} {spec.unit} is outside the allowed "
                f"range of {name}, {spec.range_text()}"
            )
    if not lo < hi:
        raise SpecError(
            f"ranges.{name}: min = {lo:g} must be less than max = {hi:g} "
            f"(a fixed value belongs in the base design, not in a range)"
        )
    scale = entry.get("scale", "log" if spec.log else "linear")
    if scale not in SCALES:
        raise SpecError(f"ranges.{name}.scale = {scale!r}; choose one of {', '.join(SCALES)}")
    if scale == "log" and lo <= 0.0:
        raise SpecError(
            f"ranges.{name}: a log scale needs min > 0, got min = {lo:g}; use "
            f'"scale": "linear" or a positive min'
        )
    levels = entry.get("levels")
    if levels is not None:
        levels = _integer(f"ranges.{name}.levels", levels, 2)
    return ParamRange(name=name, minimum=lo, maximum=hi, scale=scale, levels=levels)


def _grid_levels(ranges: tuple[ParamRange, ...], n: int | None) -> tuple[int, ...]:
    given = [r.levels for r in ranges]
    if all(g is not None for g in given):
        total = math.prod(given)  # type: ignore[arg-type]
        if n is not None and n != total:
            raise SpecError(
                f"grid: n = {n} but the levels given multiply to {total}; drop n or make them agree"
            )
        return tuple(given)  # type: ignore[arg-type]
    if any(g is not None for g in given):
        missing = [r.name for r in ranges if r.levels is None]
        raise SpecError(
            f"grid: give 'levels' for every range or for none (missing for {', '.join(missing)})"
        )
    if n is None:
        raise SpecError("grid: give n (a k-th power for k ranges) or 'levels' per range")
    k = len(ranges)
    per = round(n ** (1.0 / k))
    if per**k != n or per < 2:
        lower = max(2, math.floor(n ** (1.0 / k)))
        options = sorted({lower**k, (lower + 1) ** k})
        raise SpecError(
            f"grid: n = {n} is not L**{k} for an integer L ≥ 2 (L levels for "
            f"each of the {k} ranges); use n = {' or '.join(map(str, options))}, "
            "or give 'levels' per range"
        )
    return (per,) * k


def parse_spec(data: Mapping[str, Any]) -> SamplingSpec:
    """Validate a sampling spec (a parsed JSON object); raise :class:`SpecError` if bad.

    Keys: ``method`` (``"lhs"`` default, or ``"grid"``), ``n`` (number of designs; for a grid
    optional when every range has ``levels``), ``seed`` (integer, default 0), ``base``
    (preset, default ``"thesis-2bar"``), ``ranges`` (object: parameter name → ``{"min",
    "max", "scale", "levels"}``; ``scale`` defaults to the parameter's own log/linear flag).
    """
    if not isinstance(data, Mapping):
        raise SpecError(f"a sampling spec must be a JSON object, got {type(data).__name__}")
    unknown = set(data) - {"method", "n", "seed", "base", "ranges"}
    if unknown:
        raise SpecError(
            f"unknown key(s) {sorted(unknown)} in the spec; allowed: method, n, seed, base, ranges"
        )
    method = data.get("method", "lhs")
    if method not in METHODS:
        raise SpecError(f"method = {method!r}; choose one of {', '.join(METHODS)}")
    base = data.get("base", "thesis-2bar")
    if base not in PRESETS:
        raise SpecError(f"base = {base!r} is not a preset; choose one of {', '.join(PRESETS)}")
    seed = _integer("seed", data.get("seed", 0), 0)
    raw = data.get("ranges")
    if not isinstance(raw, Mapping) or not raw:
        raise SpecError(
            "ranges: give at least one parameter range, e.g. "
            '"ranges": {"EI": {"min": 1, "max": 50}}'
        )
    specs = {s.name: s for s in parameter_specs()}
    ranges = tuple(_parse_range(name, entry, specs) for name, entry in raw.items())
    n = data.get("n")
    if n is not None:
        n = _integer("n", n, 1)
    if method == "grid":
        levels = _grid_levels(ranges, n)
        ranges = tuple(
            ParamRange(r.name, r.minimum, r.maximum, r.scale, lv)
            for r, lv in zip(ranges, levels, strict=True)
        )
        n = math.prod(levels)
    else:
        if n is None:
            raise SpecError("n: give the number of designs of the Latin hypercube")
        if any(r.levels is not None for r in ranges):
            raise SpecError("'levels' is for method \"grid\"; a Latin hypercube takes n")
    if n > MAX_DESIGNS:
        raise SpecError(
            f"n = {n} designs is more than the {MAX_DESIGNS:.0e} a sweep takes; split the study"
        )
    return SamplingSpec(method=method, n=n, seed=seed, base=base, ranges=ranges)


def _latin_hypercube(n: int, d: int, seed: int) -> np.ndarray:
    """n points in [0, 1)^d, one in each of n equal strata per dimension (McKay et al. 1979)."""
    rng = np.random.default_rng(seed)
    u = np.empty((n, d))
    for j in range(d):
        u[:, j] = (rng.permutation(n) + rng.random(n)) / n
    return u


def sample_values(spec: SamplingSpec) -> np.ndarray:
    """The designs of a spec: an (n, 10) array of SI values in :func:`parameter_specs` order.

    Parameters without a range take the base preset's value. A sampled design may still be
    invalid as a whole (e.g. F_p > P·b): such designs are recorded as errors by the sweep.
    """
    names = [s.name for s in parameter_specs()]
    base: TireParams = preset(spec.base)
    out = np.tile(np.array([getattr(base, nm) for nm in names]), (spec.n, 1))
    if spec.method == "lhs":
        u = _latin_hypercube(spec.n, len(spec.ranges), spec.seed)
        for j, r in enumerate(spec.ranges):
            out[:, names.index(r.name)] = r.map(u[:, j])
    else:
        axes = [r.map(np.linspace(0.0, 1.0, r.levels)) for r in spec.ranges]  # type: ignore[arg-type]
        mesh = np.meshgrid(*axes, indexing="ij")
        for r, m in zip(spec.ranges, mesh, strict=True):
            out[:, names.index(r.name)] = m.ravel()
    return out
