"""The continuous bilinear sidewall spring (2.1.9)-(2.1.10) and its fit to the membrane curve.

``F ≈ F_p + K_rT max(Δ, 0) + K_rC min(Δ, 0)`` about the inflated position (model notes §3);
:func:`characterize_sidewall` samples :func:`~tire2d_core.sidewall.membrane.membrane_radial_load`
(Fig. 2.2) and fits it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ._checks import _array, _out, _scalar
from .membrane import (
    L_REFERENCE,
    W_REFERENCE,
    half_circle_displacement,
    membrane_displacement_range,
    membrane_normalized_load,
)

__all__ = [
    "BilinearSidewall",
    "SidewallCharacterization",
    "fit_bilinear",
    "default_displacement_range",
    "characterize_sidewall",
]

# Default sampling of the membrane curve by :func:`characterize_sidewall` (see
# :func:`default_displacement_range`).
_COMPRESSION_PAST_HALF_CIRCLE = 1.5
_TENSION_SLACK_FRACTION = 0.5
_DEFAULT_N = 401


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
