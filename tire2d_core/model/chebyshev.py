"""Chebyshev collocation tools on an interval [a, b] (points of the second kind)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.fft import dct

__all__ = [
    "points",
    "diff_matrix",
    "cc_weights",
    "interp_matrix",
    "coefficients",
    "last_coefficients",
]


def points(n: int, a: float, b: float) -> np.ndarray:
    """n+1 Chebyshev points of the second kind on [a, b], increasing from a to b."""
    return a + (b - a) * _unit_points(n)


@lru_cache(maxsize=64)
def _unit_points(n: int) -> np.ndarray:
    """(x + 1)/2 of the points x = −cos(π k/n) on [−1, 1] (cached: a solve asks for the
    same few degrees a dozen times)."""
    x = (-np.cos(np.pi * np.arange(n + 1) / n) + 1.0) / 2.0
    x.flags.writeable = False
    return x


@lru_cache(maxsize=64)
def _bary_weights(n: int) -> np.ndarray:
    """Barycentric weights of :func:`points`: (−1)^k, halved at both ends."""
    wk = (-1.0) ** np.arange(n + 1)
    wk[0] *= 0.5
    wk[-1] *= 0.5
    wk.flags.writeable = False
    return wk


def diff_matrix(n: int, a: float, b: float) -> np.ndarray:
    """Differentiation matrix on :func:`points` (Trefethen, *Spectral Methods in MATLAB*)."""
    return _diff_unit(n) * (2.0 / (b - a))


@lru_cache(maxsize=32)
def _diff_unit(n: int) -> np.ndarray:
    x = -np.cos(np.pi * np.arange(n + 1) / n)
    c = np.ones(n + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    d -= np.diag(d.sum(axis=1))
    d.flags.writeable = False
    return d


def cc_weights(n: int, a: float, b: float) -> np.ndarray:
    """Clenshaw–Curtis quadrature weights on :func:`points`."""
    return _cc_unit(n) * (b - a) / 2.0


@lru_cache(maxsize=32)
def _cc_unit(n: int) -> np.ndarray:
    theta = np.pi * np.arange(n + 1) / n
    w = np.zeros(n + 1)
    v = np.ones(n - 1)
    if n % 2 == 0:
        w[0] = w[n] = 1.0 / (n * n - 1)
        for k in range(1, n // 2):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
        v -= np.cos(n * theta[1:-1]) / (n * n - 1)
    else:
        w[0] = w[n] = 1.0 / (n * n)
        for k in range(1, (n - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k * k - 1)
    w[1:-1] = 2.0 * v / n
    w.flags.writeable = False
    return w


def interp_matrix(n: int, a: float, b: float | np.ndarray, t: np.ndarray) -> np.ndarray:
    """Matrix mapping values on :func:`points` to values at ``t`` (barycentric formula).
    ``b`` may be an array, one interval end per point of ``t`` (the rows of many intervals'
    matrices at once)."""
    b = np.asarray(b, dtype=float)
    xk = points(n, a, b[:, None] if b.ndim else b)
    t = np.asarray(t, dtype=float)
    diff = t[:, None] - xk
    exact = diff == 0.0
    rows = exact.any(axis=1)
    has_exact = rows.any()
    if has_exact:
        diff[exact] = 1.0
    m = _bary_weights(n) / diff
    m /= m.sum(axis=1, keepdims=True)
    if has_exact:
        m[rows] = exact[rows].astype(float)
    return m


@lru_cache(maxsize=32)
def _last_rows(n: int) -> np.ndarray:
    eye = np.eye(n + 1)
    rows = coefficients(eye)[-2:]
    rows.flags.writeable = False
    return rows


def last_coefficients(values: np.ndarray) -> np.ndarray:
    """The last two Chebyshev coefficients (axis 0 of values), by a cached matrix."""
    return np.tensordot(_last_rows(values.shape[0] - 1), values, axes=(1, 0))


def coefficients(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Chebyshev coefficients of the interpolant through values on :func:`points`."""
    v = np.moveaxis(values, axis, 0)
    n = v.shape[0] - 1
    c = dct(v[::-1], type=1, axis=0) / n
    c[0] /= 2.0
    c[-1] /= 2.0
    return np.moveaxis(c, 0, axis)
