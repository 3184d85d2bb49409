"""The inflated inextensible membrane sidewall of thesis section 2.1 as the FE's radial law.

Each sidewall is the circular-arc membrane of Fig. 2.1: chord ``L`` (bead to belt, radial) and
sagitta ``W`` in the inflated state, cords of fixed length ``s0 = R0 θ0`` (2.1.1).  A radial
displacement ``Δ = r − r_inf`` of a belt node from the inflated radius makes the chord
``L + Δ`` (2.1.3); with ``x`` the half central angle of the deformed arc,

    L + Δ = s0 sin(x)/x,   pull per unit length  T cos x = P R1 cos x = P s0 cos(x)/(2x)

((2.1.5)-(2.1.7); ``R1 = s0/(2x)``).  So the radial pull of one sidewall is ``P·g(Δ)`` with
``g = s0 cos(x)/(2x)`` [m] and, in closed form, ``dg/dΔ = (x sin x + cos x)/(2(sin x − x cos x))``
(the consistent tangent).  ``x`` is found from ``1 − sin(x)/x = (s0 − L − Δ)/s0`` by a
bracketed Newton iteration, with series for small ``x`` so that the straight-cord end
(``Δ → s0 − L``, ``x → 0``, the pull unbounded) keeps full precision.  The same load as
:func:`tire2d_core.sidewall.membrane_radial_load` (tested to round-off), but vectorized: the
FE evaluates it at every node in every Newton iteration.

Limits: ``−L < Δ < s0 − L`` (chord collapse, straight cords).  The 2-D model lumps
``count`` sidewalls (default 2, a tire has two; ``docs/fe.md``): the pull is ``count·P·g``,
its inflated value ``F_p = count·P(L² − 4W²)/(8W)`` (2.1.7 at Δ = 0), and the circumferential
stiffness gets the pressure part ``C·P = F_p/SW`` of (2.1.20)-(2.1.21) with the cords' end-to-end
distance ``SW = L``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..sidewall import L_REFERENCE, W_REFERENCE, membrane_displacement_range, sidewall_arc_length

__all__ = [
    "SIDEWALL_LAWS",
    "DEFAULT_SIDEWALLS",
    "L_REFERENCE",
    "W_REFERENCE",
    "MembraneSidewall",
    "membrane_sidewall",
    "check_membrane_geometry",
    "normalized_pull",
]

#: Sidewall laws of the FE: the entered springs (notes §3) or the membrane of thesis 2.1.
SIDEWALL_LAWS = ("springs", "membrane")
#: Sidewalls the 2-D model lumps by default: a tire has two, each the membrane of Fig. 2.1.
DEFAULT_SIDEWALLS = 2

_SMALL = 0.5  # below this half angle [rad] the series of 1 − sinc and sin − x cos are used


def _one_minus_sinc(x: np.ndarray) -> np.ndarray:
    """1 − sin(x)/x without cancellation at small x."""
    x2 = x * x
    inner = 1.0 - x2 / 72.0 * (1.0 - x2 / 110.0 * (1.0 - x2 / 156.0))
    series = x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0 * inner))
    with np.errstate(invalid="ignore", divide="ignore"):
        direct = 1.0 - np.sin(x) / x
    return np.where(x < _SMALL, series, direct)


def _sin_minus_x_cos(x: np.ndarray) -> np.ndarray:
    """sin x − x cos x (= x³/3 − x⁵/30 + …) without cancellation at small x."""
    x2 = x * x
    inner = 1.0 - x2 / 54.0 * (1.0 - x2 / 88.0 * (1.0 - x2 / 130.0))
    series = x2 * x / 3.0 * (1.0 - x2 / 10.0 * (1.0 - x2 / 28.0 * inner))
    return np.where(x < _SMALL, series, np.sin(x) - x * np.cos(x))


def _half_angle(e: np.ndarray) -> np.ndarray:
    """x in (0, π) with 1 − sin(x)/x = e, for 0 < e < 1 (bracketed Newton)."""
    lo = np.zeros_like(e)
    hi = np.full_like(e, math.pi)
    x = np.minimum(np.sqrt(6.0 * e) * (1.0 + 0.15 * e), math.pi / (2.0 - e))
    for _ in range(60):
        f = _one_minus_sinc(x) - e
        lo = np.where(f < 0.0, x, lo)
        hi = np.where(f > 0.0, x, hi)
        step = f * (x * x) / _sin_minus_x_cos(x)  # d(1 − sinc)/dx > 0 on (0, π)
        done = np.abs(step) <= 1e-8 * x  # quadratic: the step after it is below round-off
        xn = x - step
        out = ~done & ~((xn > lo) & (xn < hi))
        x = np.where(out, 0.5 * (lo + hi), xn)
        if done.all():
            break
    return x


def normalized_pull(displacement: np.ndarray, L: float, W: float) -> tuple[np.ndarray, np.ndarray]:
    """Pull of one membrane sidewall per unit pressure, ``g = F/P`` [m], and ``dg/dΔ`` [-].

    ``displacement`` Δ = r − r_inf [m] must lie in ``(−L, s0 − L)`` (not checked here; see
    :meth:`MembraneSidewall.pull`).  ``g`` is (2.1.7)'s ``R1 cos(θ1/2)``, positive = the
    sidewall pulls the belt towards the rim.
    """
    d = np.asarray(displacement, dtype=float)
    s0 = float(sidewall_arc_length(L, W))
    e = (s0 - L - d) / s0  # 1 − L1/s0 (2.1.3), exact near the straight-cord end
    x = _half_angle(e)
    c, s = np.cos(x), np.sin(x)
    g = s0 * c / (2.0 * x)  # T cos(θ1/2) / P = R1 cos x, R1 = s0/(2x) (2.1.1)-(2.1.7)
    dg = (x * s + c) / (2.0 * _sin_minus_x_cos(x))  # (dg/dx)/(dL1/dx)
    return g, dg


def check_membrane_geometry(
    L: float,
    W: float,
    R: float,
    *,
    names: tuple[str, str] = ("sidewall_L", "sidewall_W"),
    scale: float = 1.0,
    unit: str = "m",
) -> tuple[float, float]:
    """``(L, W)`` [m] if the inflated sidewall is a membrane that pulls the belt in:
    0 < L < R (the bead inside the belt) and 0 < W < L/2 (less than a half circle, L > 2W);
    otherwise an :class:`InputError` naming the value and the allowed range.  ``names``,
    ``scale`` and ``unit`` say how the values are shown (the CLI's ``--sidewall-L-mm``)."""
    nL, nW = names
    vals = []
    for name, v in ((nL, L), (nW, W)):
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise InputError(f"{name} must be a number in {unit}, got {v!r}") from None
        if not math.isfinite(v):
            raise InputError(f"{name} = {v} is not a finite number")
        vals.append(v)
    L, W = vals
    if not 0.0 < L < R:
        raise InputError(
            f"{nL} = {L * scale:g} {unit} is out of range; allowed range "
            f"(0, {R * scale:g}) {unit} (the sidewall chord, bead to belt, is shorter than "
            f"the belt radius R = {R * scale:g} {unit})"
        )
    if not 0.0 < W < 0.5 * L:
        raise InputError(
            f"{nW} = {W * scale:g} {unit} is out of range; allowed range "
            f"(0, {0.5 * L * scale:g}) {unit} (0 < W < L/2 for {nL} = {L * scale:g} {unit}: "
            "at L = 2W the inflated sidewall is a half circle and pulls nothing)"
        )
    return L, W


@dataclass(frozen=True)
class MembraneSidewall:
    """``count`` inflated membrane sidewalls of chord ``L`` and sagitta ``W`` [m] at pressure
    ``P`` [Pa]: the FE's radial law (module docstring)."""

    L: float
    W: float
    count: int
    P: float

    @property
    def arc_length(self) -> float:
        """Cord length s0 = R0 θ0 [m] (2.1.1)."""
        return float(sidewall_arc_length(self.L, self.W))

    @property
    def limits(self) -> tuple[float, float]:
        """Open range of Δ = r − r_inf [m]: (−L, s0 − L), chord collapse to straight cords."""
        return membrane_displacement_range(self.L, self.W)

    @property
    def F_p(self) -> float:
        """Inflated pull on the belt, count·P(L² − 4W²)/(8W) [N/m] (2.1.7 at Δ = 0)."""
        return self.count * self.P * (self.L**2 - 4.0 * self.W**2) / (8.0 * self.W)

    @property
    def K_theta_pressure(self) -> float:
        """Pressure part of the circumferential stiffness, C·P = F_p/SW with SW = L [Pa]
        ((2.1.20)-(2.1.21))."""
        return self.F_p / self.L

    def pull(self, stretch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Radial pull per unit length [N/m] and its derivative [Pa] at Δ = ``stretch`` [m];
        ``ValueError`` if a Δ is outside :attr:`limits` (the FE keeps its iterates inside)."""
        lo, hi = self.limits
        if np.any(stretch <= lo) or np.any(stretch >= hi):
            raise ValueError("membrane sidewall evaluated outside its range")
        g, dg = normalized_pull(stretch, self.L, self.W)
        k = self.count * self.P
        return k * g, k * dg


def membrane_sidewall(
    P: float, b: float, R: float, L: float, W: float, count: int
) -> MembraneSidewall:
    """The checked :class:`MembraneSidewall` for a design of pressure ``P`` [Pa], width ``b``
    and radius ``R`` [m]; InputError naming the value and the allowed range otherwise."""
    if not P > 0.0:
        raise InputError(
            f"P = {P:g} Pa: the membrane sidewall needs an inflation pressure P > 0 (its "
            "tension T = P·R1 carries the load, at P = 0 it carries nothing); use "
            "sidewall='springs' for an uninflated or non-pneumatic tire"
        )
    L, W = check_membrane_geometry(L, W, R)
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count not in (1, 2):
        raise InputError(f"sidewalls = {count!r} is out of range; allowed 1 or 2")
    sw = MembraneSidewall(L=L, W=W, count=int(count), P=float(P))
    if sw.F_p > P * b:
        raise InputError(
            f"sidewalls × (L² − 4W²)/(8W) = {sw.F_p / P * 1e3:.4g} mm is out of range; allowed "
            f"at most b = {b * 1e3:.4g} mm (F_p = {sw.F_p:.4g} N/m ≤ P·b: the sidewalls "
            "cannot pull harder than the air pushes); raise sidewall_W or lower sidewall_L"
        )
    return sw
