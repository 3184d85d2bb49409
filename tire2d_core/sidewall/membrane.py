"""The inextensible membrane sidewall, (2.1.1)-(2.1.8): geometry, arc length, deformed shape
and radial load.

The meridian is a circular arc of chord ``L`` and sagitta ``W`` (Fig. 2.1); a radial
displacement ``Δ = u_r − u_r0`` of the belt changes the chord to ``L0 + Δ`` and the bulge follows
from the preserved arc length; the tension ``T = P R1`` gives the load ``F = −q_r b`` on the belt
(tension positive).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ._checks import _array, _out, _scalar

__all__ = [
    "L_REFERENCE",
    "W_REFERENCE",
    "sidewall_geometry",
    "sidewall_arc_length",
    "membrane_displacement_range",
    "half_circle_displacement",
    "minimum_load_displacement",
    "deformed_sidewall",
    "membrane_radial_load",
    "membrane_normalized_load",
]

#: Chord of the thesis's reference sidewall (2.1.8) [m].
L_REFERENCE = 0.090
#: Sagitta (bulge width) of the thesis's reference sidewall (2.1.8) [m].
W_REFERENCE = 0.020


def sidewall_geometry(L: ArrayLike, W: ArrayLike) -> tuple[np.ndarray | float, np.ndarray | float]:
    """Radius and central angle of a circular-arc sidewall from its chord and sagitta.

    Parameters
    ----------
    L : array_like
        Chord, the straight distance between the sidewall's ends [m]. Must be > 0.
    W : array_like
        Sagitta, the bulge of the arc from its chord [m]. Must be > 0; ``W > L/2`` is an arc
        longer than a half circle.

    Returns
    -------
    R : float or ndarray
        Radius of the arc [m], ``R = (L² + 4W²) / (8W)``.
    theta : float or ndarray
        Central angle of the arc [rad], in (0, 2π).

    Notes
    -----
    The angle is evaluated as ``θ = 4 arctan(2W/L)``, identical to the thesis's
    ``θ = 2 arccos((L² − 4W²)/(L² + 4W²))`` (since ``cos 2x = (1 − tan²x)/(1 + tan²x)``) but
    accurate to round-off also for nearly straight sidewalls, where ``arccos`` near 1 is not.
    """
    L = _array("L", L, "m", minimum=0.0, strict=True)
    W = _array("W", W, "m", minimum=0.0, strict=True)
    R = (L**2 + 4.0 * W**2) / (8.0 * W)  # (2.1.2)
    theta = 4.0 * np.arctan(2.0 * W / L)  # (2.1.2), = 2 arccos((L²-4W²)/(L²+4W²))
    return _out(R), _out(theta)


def _arc_length(L: np.ndarray | float, W: np.ndarray | float) -> np.ndarray | float:
    # R θ with R, θ of (2.1.2) in the arctan form, accurate for any W/L; W -> 0 gives L.
    L = np.asarray(L, dtype=float)
    W = np.asarray(W, dtype=float)
    tiny = W < 1e-150 * L  # (W/L)² correction below round-off; avoids 0/0 and overflow
    Ws = np.where(tiny, 1.0, W)
    s = (L**2 + 4.0 * Ws**2) / (8.0 * Ws) * 4.0 * np.arctan(2.0 * Ws / L)
    return np.where(tiny, L, s)


def sidewall_arc_length(L: ArrayLike, W: ArrayLike) -> np.ndarray | float:
    """Arc length ``R θ`` of the sidewall, the length of its inextensible cords [m].

    Parameters
    ----------
    L : array_like
        Chord [m]. Must be > 0.
    W : array_like
        Sagitta [m]. Must be > 0.

    Returns
    -------
    float or ndarray
        Arc length ``R θ`` [m] (the quantity preserved by (2.1.1)).
    """
    L = _array("L", L, "m", minimum=0.0, strict=True)
    W = _array("W", W, "m", minimum=0.0, strict=True)
    return _out(np.asarray(_arc_length(L, W)))


def membrane_displacement_range(
    L: float = L_REFERENCE, W: float = W_REFERENCE
) -> tuple[float, float]:
    """Open interval of radial displacements for which the membrane sidewall has a shape.

    Parameters
    ----------
    L : float, default 0.090
        Chord of the inflated sidewall ``L0`` [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall ``W0`` [m]. Must be > 0.

    Returns
    -------
    lower : float
        ``-L0`` [m]: the chord collapses to zero.
    upper : float
        ``R0 θ0 - L0`` [m]: the chord equals the arc length (cords fully straight; the load
        grows without bound as the displacement approaches it).
    """
    L = _scalar("L", L, "m", minimum=0.0, strict=True)
    W = _scalar("W", W, "m", minimum=0.0, strict=True)
    return -L, float(_arc_length(L, W)) - L


def half_circle_displacement(L: float = L_REFERENCE, W: float = W_REFERENCE) -> float:
    """Displacement at which the deformed sidewall is a half circle (``L1 = 2 W1``) [m].

    There the end of the sidewall is parallel to the belt and the radial load is zero
    (Fig. 2.2): ``π L1 / 2 = R0 θ0``, so ``Δ = 2 R0 θ0 / π − L0``.

    Parameters
    ----------
    L : float, default 0.090
        Chord of the inflated sidewall ``L0`` [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall ``W0`` [m]. Must be > 0.

    Returns
    -------
    float
        Radial displacement ``u_r − u_r0`` of zero load [m] (negative when ``W0 < L0/2``).
    """
    L = _scalar("L", L, "m", minimum=0.0, strict=True)
    W = _scalar("W", W, "m", minimum=0.0, strict=True)
    return 2.0 * float(_arc_length(L, W)) / math.pi - L


# Root of x tan x = -1 on (π/2, π): half central angle at which F/P = s cos(x) / (2x) is least.
_X_MIN_LOAD = 2.798386045783887


def minimum_load_displacement(L: float = L_REFERENCE, W: float = W_REFERENCE) -> float:
    """Displacement below which the membrane load stops decreasing with compression [m].

    With the arc length ``s = R θ`` fixed, ``F / P = s cos(θ/2) / θ``, which is least where
    ``x tan x = −1``, ``x = θ/2 ≈ 2.7984`` (the sidewall nearly a closed circle). The load
    increases monotonically with the displacement on ``(minimum_load_displacement, R θ − L)``
    and decreases on ``(−L, minimum_load_displacement)``.

    Parameters
    ----------
    L : float, default 0.090
        Chord of the inflated sidewall ``L0`` [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall ``W0`` [m]. Must be > 0.

    Returns
    -------
    float
        ``Δ = s sin(x)/x − L0`` [m]; about −77.8 mm for L = 90 mm, W = 20 mm.
    """
    L = _scalar("L", L, "m", minimum=0.0, strict=True)
    W = _scalar("W", W, "m", minimum=0.0, strict=True)
    s0 = float(_arc_length(L, W))
    return s0 * math.sin(_X_MIN_LOAD) / _X_MIN_LOAD - L


def _check_displacement(displacement: ArrayLike, L: float, W: float) -> np.ndarray:
    d = _array("displacement", displacement, "m")
    lo, hi = membrane_displacement_range(L, W)
    bad = (d <= lo) | (d >= hi)
    if bad.any():
        raise InputError(
            f"displacement = {d[bad].flat[0]:g} m is out of range: the membrane sidewall with "
            f"L = {L:g} m, W = {W:g} m has a shape only for -L < displacement < R·θ - L, i.e. "
            f"allowed range ({lo:g}, {hi:g}) m (open; at the upper end the cords are straight)"
        )
    return d


def _solve_W1(L1: np.ndarray, s0: float) -> np.ndarray:
    """W1 > 0 with arc length s(L1, W1) = s0 for each 0 < L1 < s0, all at once (bisection).

    s(L1, W) increases strictly from L1 (W -> 0) to infinity; at W = s0/2 the arc, longer
    than twice the distance from an end to its apex, is longer than s0: a valid bracket. The
    bracket is halved for every point together until it is within 4 ulp (brentq's rtol
    4·eps) — about 55 halvings for the shapes of Fig. 2.2, a few ms for 401 points instead of
    401 scalar root searches.
    """
    lo = np.zeros_like(L1)
    hi = np.full_like(L1, 0.5 * s0)
    tol = 4.0 * np.finfo(float).eps
    for _ in range(1100):  # from s0/2 down to the smallest normal float
        mid = 0.5 * (lo + hi)
        longer = np.asarray(_arc_length(L1, mid)) > s0  # (2.1.5)
        hi = np.where(longer, mid, hi)
        lo = np.where(longer, lo, mid)
        if np.all(hi - lo <= tol * hi):
            break
    return 0.5 * (lo + hi)


def deformed_sidewall(
    displacement: ArrayLike, L: float = L_REFERENCE, W: float = W_REFERENCE
) -> tuple[np.ndarray | float, ...]:
    """Shape of the inextensible sidewall after a radial displacement of the belt.

    Parameters
    ----------
    displacement : array_like
        Radial displacement ``Δ = u_r − u_r0`` of the belt from its inflated position [m],
        positive outward. Allowed range ``(−L, R θ − L)`` (see
        :func:`membrane_displacement_range`).
    L : float, default 0.090
        Chord of the inflated sidewall ``L0`` [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall ``W0`` [m]. Must be > 0.

    Returns
    -------
    L1 : float or ndarray
        Deformed chord ``L0 + Δ`` [m] (2.1.3).
    W1 : float or ndarray
        Deformed sagitta ``W0 + ΔW`` [m] (2.1.4), the root of (2.1.5).
    R1 : float or ndarray
        Deformed radius [m] (2.1.2).
    theta1 : float or ndarray
        Deformed central angle [rad] (2.1.2).

    Raises
    ------
    ValueError
        For non-finite or out-of-range inputs; the message names the allowed range.
    """
    L = _scalar("L", L, "m", minimum=0.0, strict=True)
    W = _scalar("W", W, "m", minimum=0.0, strict=True)
    d = _check_displacement(displacement, L, W)
    s0 = float(_arc_length(L, W))  # R0 θ0, preserved by (2.1.1)
    L1 = L + d  # (2.1.3)
    W1 = _solve_W1(L1, s0)  # (2.1.4)-(2.1.5)
    R1 = (L1**2 + 4.0 * W1**2) / (8.0 * W1)  # (2.1.2)
    theta1 = 4.0 * np.arctan(2.0 * W1 / L1)  # (2.1.2)
    return _out(L1), _out(W1), _out(R1), _out(theta1)


def membrane_normalized_load(
    displacement: ArrayLike, L: float = L_REFERENCE, W: float = W_REFERENCE
) -> np.ndarray | float:
    """Normalized radial load ``F / P`` of the membrane sidewall, as plotted in Fig. 2.2 [m].

    Parameters
    ----------
    displacement : array_like
        Radial displacement ``Δ = u_r − u_r0`` of the belt [m], positive outward; allowed
        range ``(−L, R θ − L)``.
    L : float, default 0.090
        Chord of the inflated sidewall [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall [m]. Must be > 0.

    Returns
    -------
    float or ndarray
        ``F / P = R1 cos(θ1/2) = (L1² − 4 W1²) / (8 W1)`` [m]; positive = tension (the
        sidewall pulls the belt inward), zero at the half circle ``L1 = 2 W1``.
    """
    L1, W1, R1, theta1 = deformed_sidewall(displacement, L, W)
    # -q_r b / P = R1 cos(θ1/2), (2.1.6)-(2.1.7); cos(θ1/2) = (L1²-4W1²)/(L1²+4W1²).
    L1 = np.asarray(L1)
    W1 = np.asarray(W1)
    return _out((L1**2 - 4.0 * W1**2) / (8.0 * W1))


def membrane_radial_load(
    displacement: ArrayLike, P: float, L: float = L_REFERENCE, W: float = W_REFERENCE
) -> np.ndarray | float:
    """Radial load of an inextensible membrane sidewall on the belt, (2.1.1)-(2.1.7).

    Parameters
    ----------
    displacement : array_like
        Radial displacement ``Δ = u_r − u_r0`` of the belt from its inflated position [m],
        positive outward. Allowed range ``(−L, R θ − L)``: at ``−L`` the chord vanishes, at
        ``R θ − L`` the cords are straight and the load is unbounded.
    P : float
        Inflation pressure [Pa]. Must be >= 0.
    L : float, default 0.090
        Chord of the inflated sidewall ``L0`` [m] (reference tire (2.1.8)). Must be > 0.
    W : float, default 0.020
        Sagitta (bulge width) of the inflated sidewall ``W0`` [m]. Must be > 0.

    Returns
    -------
    float or ndarray
        ``F = −q_r b = P R1 cos(θ1/2) = P (L1² − 4 W1²) / (8 W1)`` [N/m], the radial load per
        unit circumferential length of one sidewall on the belt, **positive when the sidewall
        pulls the belt inward** (tension). It increases monotonically with the displacement
        above :func:`minimum_load_displacement` (nearly a closed circle, far beyond any
        physical compression).

    Raises
    ------
    ValueError
        For non-finite or out-of-range inputs, naming the parameter and the allowed range.

    See Also
    --------
    membrane_normalized_load : ``F / P`` [m], Fig. 2.2.
    """
    P = _scalar("P", P, "Pa", minimum=0.0)
    T_over_P = np.asarray(membrane_normalized_load(displacement, L, W))
    return _out(P * T_over_P)  # T = P R1 (2.1.6); q_r b = -T cos(θ1/2) (2.1.7)
