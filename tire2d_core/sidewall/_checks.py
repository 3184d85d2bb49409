"""Argument checks shared by the sidewall modules: finite numbers in range, or InputError."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError


def _scalar(
    name: str, value: float, unit: str, *, minimum: float = -math.inf, strict: bool = False
) -> float:
    """``value`` as a finite float ``>= minimum`` (``> minimum`` if ``strict``) or ValueError."""
    op = ">" if strict else ">="
    allowed = f"{name} {op} {minimum:g} {unit}" if math.isfinite(minimum) else "finite"
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(
            f"{name} must be a number in {unit}, got {value!r}; allowed range: {allowed}"
        ) from None
    if not math.isfinite(x):
        raise InputError(f"{name} = {x} is not a finite number; allowed range: {allowed}")
    if (x <= minimum) if strict else (x < minimum):
        raise InputError(f"{name} = {x:g} {unit} is out of range; allowed range: {allowed}")
    return x


def _array(
    name: str, value: ArrayLike, unit: str, *, minimum: float = -math.inf, strict: bool = False
) -> np.ndarray:
    """``value`` as a finite float array with every element ``>= minimum`` (or ``>``)."""
    op = ">" if strict else ">="
    allowed = f"{name} {op} {minimum:g} {unit}" if math.isfinite(minimum) else "finite"
    try:
        x = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(
            f"{name} must be numbers in {unit}, got {value!r}; allowed range: {allowed}"
        ) from None
    bad = ~np.isfinite(x)
    if bad.any():
        raise InputError(
            f"{name} = {x[bad].flat[0]} is not a finite number; allowed range: {allowed}"
        )
    bad = (x <= minimum) if strict else (x < minimum)
    if bad.any():
        raise InputError(
            f"{name} = {x[bad].flat[0]:g} {unit} is out of range; allowed range: {allowed}"
        )
    return x


def _out(x: np.ndarray) -> np.ndarray | float:
    """Return a Python float for 0-d results, the array otherwise."""
    return float(x) if x.ndim == 0 else x
