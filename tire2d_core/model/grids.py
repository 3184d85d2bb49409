"""Uniform grids: :func:`numpy.linspace` for two float ends, the same values bit for bit
without its generic machinery (array conversion, dtypes, axes: some 10 µs a call, and a
solve makes five)."""

from __future__ import annotations

import numpy as np

__all__ = ["linspace"]


def linspace(start: float, stop: float, num: int) -> np.ndarray:
    """``numpy.linspace(start, stop, num)`` (endpoint included), its arithmetic repeated:
    k·step + start with step = (stop − start)/(num − 1), the last point ``stop`` itself."""
    start, stop = float(start), float(stop)
    y = np.arange(num, dtype=float)
    delta = stop - start
    if num > 1:
        step = delta / (num - 1)
        if step == 0.0:  # numpy's handling of denormal steps (gh-5437)
            y /= num - 1
            y *= delta
        else:
            y *= step
    else:
        y *= delta
    y += start
    if num > 1:
        y[-1] = stop
    return y
