"""Prescribing the load or the deflection instead of the contact half-angle.

The thesis prescribes θ_L; an engineer knows the load ("at 4 kN") or the deflection. Both
are functions of θ_L (load and deflection grow with θ_L for the designs of the thesis), so
the θ_L that gives a prescribed value is a 1-D root on θ_L ∈ [0.5°, 30°]:

* a bracket from the values on a grid of 50 angles (load curves, :data:`BRACKET_DEG`), which
  also gives the reachable range and tells whether the value is reached once, several times
  (not monotone: the P*-corrected load can fall, or be negative, for some designs) or not at
  all;
* Brent's method (``scipy.optimize.brentq``) inside the bracket to round-off in θ_L, then a
  check that the solution reproduces the prescribed value to :data:`RELATIVE_TOLERANCE`.

This module holds only the root find and its messages; :func:`tire2d_core.model.solver.solve`
supplies the grid and the function of θ_L.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from ..errors import ConvergenceError, InputError, OutOfRangeError

__all__ = [
    "PRESCRIBED",
    "THETA_L_RANGE_DEG",
    "BRACKET_DEG",
    "RELATIVE_TOLERANCE",
    "check_prescribed",
    "find_theta_L",
]

#: What can be prescribed besides θ_L: name -> (symbol, SI unit, engineering unit, scale).
PRESCRIBED: dict[str, tuple[str, str, str, float]] = {
    "load": ("F", "N", "kN", 1e-3),
    "deflection": ("D", "m", "mm", 1e3),
}
#: The contact half-angles a prescribed load or deflection is looked for in [deg].
THETA_L_RANGE_DEG = (0.5, 30.0)
#: The bracketing grid [deg]: the default load curve's 40 angles (0.5°–20° in steps of 0.5°,
#: so its solves are shared with the dashboard's curve) and 10 more up to 30° in steps of 1°.
BRACKET_DEG: tuple[tuple[float, ...], tuple[float, ...]] = (
    tuple(np.linspace(0.5, 20.0, 40).tolist()),
    tuple(np.linspace(20.0, 30.0, 11)[1:].tolist()),
)
#: |value(θ_L) − prescribed| / prescribed after the root find (as consistent as a θ_L solve).
RELATIVE_TOLERANCE = 1e-9


def check_prescribed(quantity: str, value: float) -> float:
    """Validate a prescribed load [N] or deflection [m]: a finite positive number."""
    symbol, unit, _, _ = PRESCRIBED[quantity]
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{quantity} must be a number in {unit}, got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise OutOfRangeError(
            f"{quantity} = {v:g} {unit} is out of range: the prescribed {quantity} {symbol} "
            f"must be a positive number of {unit}",
            quantity=quantity,
            value=v,
            unit=unit,
            low=0.0,
            high=math.inf,
        )
    return v


def _text(quantity: str, x: float) -> str:
    _, unit, eng, scale = PRESCRIBED[quantity]
    return f"{x:.6g} {unit} ({x * scale:.4g} {eng})"


def _shape_note(quantity: str, theta_deg: np.ndarray, values: np.ndarray) -> str:
    """What is unusual about the curve (not monotone, not positive), for the messages."""
    notes = []
    k = int(np.argmax(values))
    if k < len(values) - 1:
        notes.append(
            f"the {quantity} is not monotone in θ_L for this design: it peaks at "
            f"{_text(quantity, values[k])} at θ_L ≈ {theta_deg[k]:.3g}°"
        )
    if np.min(values) <= 0.0:
        last = float(theta_deg[np.nonzero(values <= 0.0)[0][-1]])
        what = (
            "the P*-corrected load is outside the correction's range (thesis section 2.6); "
            "compare the linear solution"
            if quantity == "load"
            else "the model is outside its assumptions there"
        )
        notes.append(f"it is not positive up to θ_L ≈ {last:.3g}° ({what})")
    return "; ".join(notes)


def find_theta_L(
    quantity: str,
    target: float,
    theta_deg: Sequence[float],
    values: Sequence[float],
    evaluate: Callable[[float], float],
) -> float:
    """The contact half-angle [rad] at which ``quantity`` equals ``target``.

    Parameters
    ----------
    quantity : str
        ``"load"`` [N] or ``"deflection"`` [m].
    target : float
        The prescribed value (validated with :func:`check_prescribed`).
    theta_deg, values : sequence of float
        The bracketing grid [deg], increasing from 0.5° to 30°, and the quantity there.
    evaluate : callable
        The quantity at a contact half-angle [rad], computed as :func:`solve` computes it.

    Raises
    ------
    InputError
        The value is not reached for θ_L ∈ [0.5°, 30°] (the message names the reachable
        range), or is reached at several θ_L (the curve is not monotone).
    ConvergenceError
        The root find did not reach :data:`RELATIVE_TOLERANCE`.
    """
    th = np.asarray(theta_deg, dtype=float)
    g = np.array(values, dtype=float)
    memo: dict[float, float] = {}

    def residual(theta_L: float) -> float:
        """value(θ_L) − target, each angle [rad] solved once."""
        if theta_L not in memo:
            memo[theta_L] = evaluate(theta_L) - target
        return memo[theta_L]

    # a value within the root find's tolerance of the target counts as reaching it
    tol = RELATIVE_TOLERANCE * abs(target)
    crossings = _crossings(g - target, tol)
    if not crossings:
        # the grid comes from a warm-started sweep that agrees with single solves to
        # round-off: the ends as solve gives them, so that the range named is exactly what
        # solve reaches, ends included
        g[0] = residual(math.radians(th[0])) + target
        g[-1] = residual(math.radians(th[-1])) + target
        crossings = _crossings(g - target, tol)
    lo_deg, hi_deg = THETA_L_RANGE_DEG
    if not crossings:
        note = _shape_note(quantity, th, g)
        low, high = float(np.min(g)), float(np.max(g))
        detail = "for this design" + (f" ({note})" if note else "")
        raise OutOfRangeError(
            f"{quantity} = {_text(quantity, target)} is out of reach: θ_L from {lo_deg:g}° to "
            f"{hi_deg:g}° gives {_text(quantity, low)} to {_text(quantity, high)} " + detail,
            quantity=quantity,
            value=target,
            unit=PRESCRIBED[quantity][1],
            low=low,
            high=high,
            what="out of reach",
            allowed=f"θ_L from {lo_deg:g}° to {hi_deg:g}° gives",
            detail=detail,
        )
    if len(crossings) > 1:
        r = g - target
        where = ", ".join(
            f"{th[i] + (th[min(i + 1, len(g) - 1)] - th[i]) * _fraction(r, i):.3g}°"
            for i in crossings
        )
        note = _shape_note(quantity, th, g)
        raise InputError(
            f"{quantity} = {_text(quantity, target)} is reached at more than one θ_L "
            f"(≈ {where}): {note or 'the curve is not monotone'}; prescribe θ_L instead"
        )
    i = crossings[0]
    a, b = math.radians(th[i]), math.radians(th[min(i + 1, len(g) - 1)])
    fa, fb = residual(a), residual(b)
    # a target within round-off of a grid value may need a wider bracket (see above)
    if abs(fa) > tol and abs(fb) > tol and (fa < 0.0) == (fb < 0.0):
        a = math.radians(th[max(i - 1, 0)])
        b = math.radians(th[min(i + 2, len(g) - 1)])
        fa, fb = residual(a), residual(b)
    if abs(fa) <= tol:
        root = a
    elif abs(fb) <= tol:
        root = b
    elif (fa < 0.0) == (fb < 0.0):
        raise ConvergenceError(
            f"could not bracket {quantity} = {_text(quantity, target)} between θ_L = "
            f"{math.degrees(a):.4g}° and {math.degrees(b):.4g}°"
        )
    else:
        # here, not at the top: the `tire2d` parser reads THETA_L_RANGE_DEG from this module
        # and scipy.optimize takes longer to import than `tire2d sidewall` to run
        from scipy.optimize import brentq

        root = brentq(residual, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps)
    miss = abs(residual(root)) / target
    if not miss <= RELATIVE_TOLERANCE:
        raise ConvergenceError(
            f"the θ_L for {quantity} = {_text(quantity, target)} was found only to a relative "
            f"error of {miss:.2g} (θ_L ≈ {math.degrees(root):.6g}°)"
        )
    return float(root)


def _crossings(r: np.ndarray, tol: float) -> list[int]:
    """Grid cells [i, i + 1] over which the residual r changes sign, and the first and the
    last cell when |r| ≤ tol at the grid's first or last point: the target is the value at
    0.5° or 30° itself, to round-off (a target taken from a solve there may fall just
    outside the sweep's value, and a curve that comes back to it is then not monotone)."""
    below = r < 0.0
    out = [i for i in range(len(r) - 1) if below[i] != below[i + 1]]
    if abs(r[0]) <= tol and out[:1] != [0]:
        out.insert(0, 0)
    last = len(r) - 2
    if last >= 0 and abs(r[-1]) <= tol and out[-1:] != [last]:
        out.append(last)
    return out


def _fraction(r: np.ndarray, i: int) -> float:
    """Where between grid points i and i + 1 the residual r crosses zero (linear)."""
    if i + 1 >= len(r) or r[i] == r[i + 1]:
        return 0.0
    return float(r[i] / (r[i] - r[i + 1]))
