"""Sidewall characterization (thesis section 2.1).

Radial behaviour (2.1.1)-(2.1.9)
    The sidewall is an inextensible membrane whose meridian is a circular arc of chord ``L``
    (radial, from bead to belt) and sagitta ``W`` (the axial bulge), Fig. 2.1.  A radial
    displacement ``Δ = u_r - u_r0`` of the belt from its inflated position changes the chord
    to ``L1 = L0 + Δ``; the bulge ``W1`` follows from the preserved arc length.  The membrane
    tension ``T = P R1`` then gives the radial load on the belt, which is approximated by a
    continuous bilinear spring about ``Δ = 0`` (model notes §3).

Circumferential behaviour (2.1.12)-(2.1.22)
    Rotating the belt by ``u_θ0`` stretches and tilts the sidewall cords; the tilt turns part
    of the inflation tension into a circumferential load, so ``K_θ = C P + D``.

Sign conventions
    * ``displacement`` ``Δ = u_r - u_r0`` [m] is positive outward (the belt moves away from the
      rim, the chord lengthens, the cords straighten: *tension* side).
    * :func:`membrane_radial_load` returns ``F = -q_r b`` [N/m], the load the sidewall exerts
      on the belt per unit circumferential length, **positive when it pulls the belt inward**
      (tension positive).  It is the load of the one membrane of (2.1.7); the thesis does not
      multiply by the number of sidewalls and neither does this module.
    * The bilinear law is ``F ≈ F_p + K_rT max(Δ, 0) + K_rC min(Δ, 0)``, i.e.
      ``q_r b = -F`` is the sidewall part of ``q_r = P - F_p/b - K_r (u_r - u_r0)/b``.
    * Cord loads of (2.1.14)-(2.1.19) are loads on the belt per unit belt area [Pa], positive
      radially outward and in the direction of positive ``u_θ0``, as in the thesis.

All quantities are SI: m, Pa, N/m, N·m.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from ..errors import InputError

__all__ = [
    "L_REFERENCE",
    "W_REFERENCE",
    "BilinearSidewall",
    "SidewallCharacterization",
    "sidewall_geometry",
    "sidewall_arc_length",
    "membrane_displacement_range",
    "half_circle_displacement",
    "minimum_load_displacement",
    "deformed_sidewall",
    "membrane_radial_load",
    "membrane_normalized_load",
    "fit_bilinear",
    "default_displacement_range",
    "characterize_sidewall",
    "k_theta_from_pressure",
    "pressure_coefficient",
    "fit_k_theta_vs_pressure",
    "k_theta_from_torque",
    "torque_from_k_theta",
    "cord_load",
    "cord_loads_exact",
    "cord_loads_small_rotation",
]

#: Chord of the thesis's reference sidewall (2.1.8) [m].
L_REFERENCE = 0.090
#: Sagitta (bulge width) of the thesis's reference sidewall (2.1.8) [m].
W_REFERENCE = 0.020

# Default sampling of the membrane curve by :func:`characterize_sidewall` (see
# :func:`default_displacement_range`).
_COMPRESSION_PAST_HALF_CIRCLE = 1.5
_TENSION_SLACK_FRACTION = 0.5
_DEFAULT_N = 401


# --------------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------------
# Geometry of the circular-arc sidewall
# --------------------------------------------------------------------------------------------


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


def _solve_W1(L1: float, s0: float) -> float:
    """W1 > 0 with arc length s(L1, W1) = s0, for 0 < L1 < s0."""

    # s(L1, W) increases strictly from L1 (W -> 0) to infinity; at W = s0/2 the arc, longer
    # than twice the distance from an end to its apex, is longer than s0: a valid bracket.
    def f(W1: float) -> float:
        return float(_arc_length(L1, W1)) - s0  # (2.1.5)

    return brentq(f, 0.0, 0.5 * s0, xtol=1e-300, rtol=4.0 * np.finfo(float).eps, maxiter=500)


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
    W1 = np.array([_solve_W1(x, s0) for x in L1.ravel()]).reshape(L1.shape)  # (2.1.4)-(2.1.5)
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


# --------------------------------------------------------------------------------------------
# Bilinear fit (2.1.9), continuous about the inflated position (model notes §3)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BilinearSidewall:
    """Continuous bilinear sidewall spring about the inflated position (2.1.9).

    ``F(Δ) = F_p + K_rT max(Δ, 0) + K_rC min(Δ, 0)`` with ``F = −q_r b`` (tension positive)
    and ``Δ = u_r − u_r0``.

    Attributes
    ----------
    K_rT : float
        Radial stiffness in tension, ``Δ > 0`` [Pa] (N/m per m).
    K_rC : float
        Radial stiffness in compression, ``Δ < 0`` [Pa].
    F_p : float
        Load at the inflated position ``Δ = 0``, the cord tension due to inflation [N/m].
    """

    K_rT: float
    K_rC: float
    F_p: float

    def load(self, displacement: ArrayLike) -> np.ndarray | float:
        """Bilinear load ``F`` [N/m] (tension positive) at ``displacement`` ``Δ`` [m]."""
        d = _array("displacement", displacement, "m")
        return _out(self.F_p + self.K_rT * np.maximum(d, 0.0) + self.K_rC * np.minimum(d, 0.0))

    def F_p_star(self, u_r0: float) -> float:
        """``F_p* = F_p − K_rC u_r0`` [N/m], the load at the uninflated position (2.1.10).

        Parameters
        ----------
        u_r0 : float
            Radial inflation displacement of the belt [m], >= 0.
        """
        u_r0 = _scalar("u_r0", u_r0, "m", minimum=0.0)
        return self.F_p - self.K_rC * u_r0


def fit_bilinear(
    displacement: ArrayLike, load: ArrayLike, F_p: float | None = None
) -> BilinearSidewall:
    """Least-squares fit of the continuous bilinear law ``F ≈ F_p + K_rT Δ⁺ + K_rC Δ⁻``.

    Parameters
    ----------
    displacement : array_like
        Radial displacements ``Δ = u_r − u_r0`` [m], 1-D; at least one > 0 and one < 0.
    load : array_like
        Sidewall load ``F = −q_r b`` [N/m] (tension positive) at each displacement.
    F_p : float, optional
        If given, the load at ``Δ = 0`` [N/m] is held at this value and only the two
        stiffnesses are fitted; otherwise all three coefficients are fitted.

    Returns
    -------
    BilinearSidewall
        ``K_rT`` [Pa], ``K_rC`` [Pa], ``F_p`` [N/m]; the law is continuous at ``Δ = 0``.

    Raises
    ------
    ValueError
        For non-finite values, mismatched lengths, or data without points on both sides of
        ``Δ = 0`` (the fit would be undetermined).
    """
    d = _array("displacement", displacement, "m")
    F = _array("load", load, "N/m")
    if d.ndim != 1 or F.shape != d.shape:
        raise InputError(
            f"displacement and load must be 1-D of equal length, got shapes {d.shape} and {F.shape}"
        )
    n_pos, n_neg = int((d > 0).sum()), int((d < 0).sum())
    if n_pos < 1 or n_neg < 1 or (F_p is None and d.size < 3):
        raise InputError(
            f"displacement must contain at least one value > 0 m and one < 0 m (and >= 3 "
            f"points when F_p is fitted); got {n_pos} positive, {n_neg} negative, "
            f"{d.size} points"
        )
    dp, dn = np.maximum(d, 0.0), np.minimum(d, 0.0)
    if F_p is None:
        A = np.column_stack([np.ones_like(d), dp, dn])
        coef, *_ = np.linalg.lstsq(A, F, rcond=None)
        F_p_fit, K_rT, K_rC = (float(c) for c in coef)
    else:
        F_p_fit = _scalar("F_p", F_p, "N/m")
        # The two columns have disjoint support: independent 1-D least squares.
        r = F - F_p_fit
        K_rT = float(dp @ r / (dp @ dp))
        K_rC = float(dn @ r / (dn @ dn))
    return BilinearSidewall(K_rT=K_rT, K_rC=K_rC, F_p=F_p_fit)  # (2.1.9), continuous form


@dataclass(frozen=True)
class SidewallCharacterization:
    """Sampled membrane curve (Fig. 2.2) and its bilinear fit.

    Attributes
    ----------
    P : float
        Inflation pressure [Pa].
    L : float
        Chord of the inflated sidewall [m].
    W : float
        Sagitta of the inflated sidewall [m].
    displacement : ndarray
        Sampled radial displacements ``u_r − u_r0`` [m].
    load : ndarray
        Membrane load ``F = −q_r b`` [N/m], tension positive.
    normalized_load : ndarray
        ``F / P`` [m] (Fig. 2.2).
    fit : BilinearSidewall
        Bilinear fit of ``load`` over ``displacement``.
    """

    P: float
    L: float
    W: float
    displacement: np.ndarray
    load: np.ndarray
    normalized_load: np.ndarray
    fit: BilinearSidewall


def default_displacement_range(
    L: float = L_REFERENCE, W: float = W_REFERENCE
) -> tuple[float, float]:
    """Default displacement range sampled by :func:`characterize_sidewall` [m].

    Compression down to 1.5 × the half-circle displacement (the sidewall well past a half
    circle, where the load has changed sign), tension up to half of the remaining slack
    ``R θ − L`` (beyond that the load grows like ``1/W1`` towards the straight-cord
    singularity, which no bilinear spring can follow). Both limits are clipped to stay inside
    :func:`membrane_displacement_range`.

    Parameters
    ----------
    L : float, default 0.090
        Chord of the inflated sidewall [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall [m]. Must be > 0.

    Returns
    -------
    lower, upper : float
        Displacement range [m]; for L = 90 mm, W = 20 mm about (−38.1 mm, +5.7 mm).
    """
    lo, hi = membrane_displacement_range(L, W)
    d_half = half_circle_displacement(L, W)
    upper = _TENSION_SLACK_FRACTION * hi
    if d_half < 0.0:
        lower = max(_COMPRESSION_PAST_HALF_CIRCLE * d_half, 0.5 * (lo + d_half))
    else:
        # Inflated shape already past a half circle: sample as much compression as tension
        # slack allows, within the chord's collapse.
        lower = max(-hi, 0.5 * lo)
    return float(lower), float(upper)


def characterize_sidewall(
    P: float,
    L: float = L_REFERENCE,
    W: float = W_REFERENCE,
    displacement_range: Sequence[float] | None = None,
    n: int = _DEFAULT_N,
    fix_F_p: bool = True,
) -> SidewallCharacterization:
    """Sample the membrane sidewall curve and fit the bilinear spring to it.

    Parameters
    ----------
    P : float
        Inflation pressure [Pa]. Must be >= 0.
    L : float, default 0.090
        Chord of the inflated sidewall [m]. Must be > 0.
    W : float, default 0.020
        Sagitta of the inflated sidewall [m]. Must be > 0.
    displacement_range : (float, float), optional
        ``(lower, upper)`` displacements [m] with ``lower < 0 < upper`` inside
        :func:`membrane_displacement_range`; default :func:`default_displacement_range`.
    n : int, default 401
        Number of equally spaced samples [-], >= 3.
    fix_F_p : bool, default True
        Hold ``F_p`` at the exact membrane load at ``Δ = 0``, ``P (L² − 4W²)/(8W)`` (the
        thesis's definition of ``F_p``, "the normalized radial load of the inflated sidewall
        at u_r − u_r0 = 0"), fitting only the stiffnesses; if False all three are fitted.

    Returns
    -------
    SidewallCharacterization
        The sampled curve and its :class:`BilinearSidewall` fit.
    """
    P = _scalar("P", P, "Pa", minimum=0.0)
    L = _scalar("L", L, "m", minimum=0.0, strict=True)
    W = _scalar("W", W, "m", minimum=0.0, strict=True)
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 3:
        raise InputError(f"n = {n!r} is out of range; allowed range: integer n >= 3")
    if displacement_range is None:
        lower, upper = default_displacement_range(L, W)
    else:
        try:
            lower, upper = (float(v) for v in displacement_range)
        except (TypeError, ValueError):
            raise InputError(
                f"displacement_range must be (lower, upper) in m, got {displacement_range!r}"
            ) from None
        lo, hi = membrane_displacement_range(L, W)
        if not (math.isfinite(lower) and math.isfinite(upper) and lo < lower < 0.0 < upper < hi):
            raise InputError(
                f"displacement_range = ({lower:g}, {upper:g}) m is out of range; allowed: "
                f"{lo:g} < lower < 0 < upper < {hi:g} m"
            )
    d = np.linspace(lower, upper, n)
    Fn = np.asarray(membrane_normalized_load(d, L, W))
    F = P * Fn
    F_p = P * (L**2 - 4.0 * W**2) / (8.0 * W) if fix_F_p else None
    fit = fit_bilinear(d, F, F_p=F_p)
    for a in (d, F, Fn):
        a.flags.writeable = False
    return SidewallCharacterization(
        P=P, L=L, W=W, displacement=d, load=F, normalized_load=Fn, fit=fit
    )


# --------------------------------------------------------------------------------------------
# Circumferential stiffness (2.1.14)-(2.1.22)
# --------------------------------------------------------------------------------------------


def k_theta_from_pressure(P: ArrayLike, C: float, D: float) -> np.ndarray | float:
    """Circumferential sidewall stiffness as a function of inflation pressure (2.1.20).

    Parameters
    ----------
    P : array_like
        Inflation pressure [Pa], >= 0.
    C : float
        Pressure coefficient ``F_p / (P SW)`` [-] (2.1.21), >= 0.
    D : float
        Structural (zero-pressure) stiffness [Pa], >= 0.

    Returns
    -------
    float or ndarray
        ``K_θ = C P + D`` [Pa].
    """
    P = _array("P", P, "Pa", minimum=0.0)
    C = _scalar("C", C, "-", minimum=0.0)
    D = _scalar("D", D, "Pa", minimum=0.0)
    return _out(C * P + D)  # (2.1.20)


def pressure_coefficient(F_p: float, P: float, SW: float) -> float:
    """Pressure coefficient of the circumferential stiffness, ``C = F_p / (P SW)`` (2.1.21).

    Parameters
    ----------
    F_p : float
        Sidewall cord tension from inflation, load per unit circumferential length [N/m], >= 0.
    P : float
        Inflation pressure at which ``F_p`` holds [Pa], > 0.
    SW : float
        Sidewall cord length between its ends [m], > 0.

    Returns
    -------
    float
        ``C`` [-] (Pa per Pa).
    """
    F_p = _scalar("F_p", F_p, "N/m", minimum=0.0)
    P = _scalar("P", P, "Pa", minimum=0.0, strict=True)
    SW = _scalar("SW", SW, "m", minimum=0.0, strict=True)
    return F_p / (P * SW)  # (2.1.21)


def fit_k_theta_vs_pressure(P: ArrayLike, K_theta: ArrayLike) -> tuple[float, float]:
    """Least-squares line ``K_θ = C P + D`` through measured stiffnesses (2.1.20).

    With ``SW`` known, ``F_p = C P SW`` (2.1.21): the thesis's route from torque tests at
    several pressures to ``F_p``.

    Parameters
    ----------
    P : array_like
        Inflation pressures [Pa], >= 0, at least two distinct values.
    K_theta : array_like
        Circumferential stiffness at each pressure [Pa] (e.g. from :func:`k_theta_from_torque`).

    Returns
    -------
    C : float
        Pressure coefficient [-].
    D : float
        Structural stiffness [Pa].
    """
    P = _array("P", P, "Pa", minimum=0.0)
    K = _array("K_theta", K_theta, "Pa")
    if P.ndim != 1 or K.shape != P.shape or np.unique(P).size < 2:
        raise InputError(
            f"P and K_theta must be 1-D of equal length with at least two distinct "
            f"pressures, got shapes {P.shape}, {K.shape}"
        )
    A = np.column_stack([P, np.ones_like(P)])
    (C, D), *_ = np.linalg.lstsq(A, K, rcond=None)
    return float(C), float(D)


def k_theta_from_torque(torque: ArrayLike, R: float, u_theta0: ArrayLike) -> np.ndarray | float:
    """Circumferential stiffness from a torque-rotation test (2.1.22).

    Parameters
    ----------
    torque : array_like
        Torque applied between rim and belt [N·m].
    R : float
        Belt radius [m], > 0.
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m], non-zero.

    Returns
    -------
    float or ndarray
        ``K_θ = T / (2π R² u_θ0)`` [Pa].
    """
    T = _array("torque", torque, "N·m")
    R = _scalar("R", R, "m", minimum=0.0, strict=True)
    u = _array("u_theta0", u_theta0, "m")
    if (u == 0.0).any():
        raise InputError("u_theta0 = 0 m is out of range; allowed range: u_theta0 != 0 m")
    return _out(T / (2.0 * np.pi * R**2 * u))  # (2.1.22)


def torque_from_k_theta(K_theta: ArrayLike, R: float, u_theta0: ArrayLike) -> np.ndarray | float:
    """Torque that rotates the belt by ``u_θ0``, the inverse of (2.1.22).

    Parameters
    ----------
    K_theta : array_like
        Circumferential stiffness [Pa].
    R : float
        Belt radius [m], > 0.
    u_theta0 : array_like
        Circumferential displacement of the belt [m].

    Returns
    -------
    float or ndarray
        ``T = 2π R² K_θ u_θ0`` [N·m].
    """
    K = _array("K_theta", K_theta, "Pa")
    R = _scalar("R", R, "m", minimum=0.0, strict=True)
    u = _array("u_theta0", u_theta0, "m")
    return _out(2.0 * np.pi * R**2 * K * u)  # (2.1.22)


def _cord_args(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> tuple[np.ndarray, float, float, float, float]:
    u = _array("u_theta0", u_theta0, "m")
    SW = _scalar("SW", SW, "m", minimum=0.0, strict=True)
    K_rT = _scalar("K_rT", K_rT, "Pa", minimum=0.0)
    F_p = _scalar("F_p", F_p, "N/m", minimum=0.0)
    b = _scalar("b", b, "m", minimum=0.0, strict=True)
    return u, SW, K_rT, F_p, b


def cord_load(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> np.ndarray | float:
    """Load along the sidewall cords after a belt rotation, (2.1.14)-(2.1.16).

    Parameters
    ----------
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m].
    SW : float
        Sidewall cord length between its ends (end-to-end distance) [m], > 0.
    K_rT : float
        Radial sidewall stiffness in tension [Pa], >= 0.
    F_p : float
        Cord tension from inflation [N/m], >= 0.
    b : float
        Tire width [m], > 0.

    Returns
    -------
    float or ndarray
        ``q_cord = −K_rT ΔSW / b − F_p / b`` [Pa], ``ΔSW = √(u_θ0² + SW²) − SW``; negative =
        the cords pull the belt towards the rim.
    """
    u, SW, K_rT, F_p, b = _cord_args(u_theta0, SW, K_rT, F_p, b)
    dSW = np.hypot(u, SW) - SW  # (2.1.15)
    return _out(-K_rT * dSW / b - F_p / b)  # (2.1.14), (2.1.16)


def cord_loads_exact(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> tuple[np.ndarray | float, np.ndarray | float]:
    """Radial and circumferential components of the de-radialized cord load (2.1.17)-(2.1.18).

    Parameters
    ----------
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m].
    SW : float
        Sidewall cord length between its ends [m], > 0.
    K_rT : float
        Radial sidewall stiffness in tension [Pa], >= 0.
    F_p : float
        Cord tension from inflation [N/m], >= 0.
    b : float
        Tire width [m], > 0.

    Returns
    -------
    q_r_prime : float or ndarray
        Radial load on the belt after the rotation [Pa] (positive outward).
    q_theta : float or ndarray
        Circumferential load on the belt [Pa] (positive along ``u_θ0``; it opposes it).
    """
    u, SW, K_rT, F_p, b = _cord_args(u_theta0, SW, K_rT, F_p, b)
    h = np.hypot(u, SW)
    stretch = (h - SW) / h
    q_r = -K_rT * SW / b * stretch - F_p / b * SW / h  # (2.1.18)
    q_t = -K_rT * u / b * stretch - F_p / b * u / h  # (2.1.18)
    return _out(q_r), _out(q_t)


def cord_loads_small_rotation(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> tuple[np.ndarray | float, np.ndarray | float]:
    """Leading-order terms of the cord loads for ``u_θ0 ≪ SW`` (2.1.19).

    Parameters
    ----------
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m].
    SW : float
        Sidewall cord length between its ends [m], > 0.
    K_rT : float
        Radial sidewall stiffness in tension [Pa], >= 0.
    F_p : float
        Cord tension from inflation [N/m], >= 0.
    b : float
        Tire width [m], > 0.

    Returns
    -------
    q_r : float or ndarray
        ``−F_p/b + (F_p − K_rT SW) u_θ0² / (2 b SW²)`` [Pa], error ``O(u_θ0⁴)``.
    q_theta : float or ndarray
        ``−(F_p / SW) u_θ0 / b`` [Pa], error ``O(u_θ0³)``; the pressure part of ``K_θ`` is
        ``F_p / SW`` [Pa].
    """
    u, SW, K_rT, F_p, b = _cord_args(u_theta0, SW, K_rT, F_p, b)
    q_r = -F_p / b + (F_p - K_rT * SW) / SW**2 * u**2 / (2.0 * b)  # (2.1.19)
    q_t = -(F_p / SW) * u / b  # (2.1.19)
    return _out(q_r), _out(q_t)
