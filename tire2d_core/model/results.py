"""Result types of the solver. SI units throughout; every attribute's unit is in brackets."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .params import TireParams
from .validity import Validity, assumption_warnings, finite_or_none

__all__ = ["Region", "Fields", "Solution", "LoadCurve", "REGION_CODES"]

#: Integer codes used in :attr:`Fields.region`.
REGION_CODES = {"contact": 0, "compression": 1, "tension": 2}


@dataclass(frozen=True)
class Region:
    """One angular interval of the half tire (0 ≤ θ ≤ π) with one sidewall law.

    Attributes
    ----------
    kind : str
        ``"contact"``, ``"compression"`` (u_r < u_r0, stiffness K_r^C) or ``"tension"``
        (u_r > u_r0, stiffness K_r^T).
    start, end : float
        Interval [rad]; the other half of the tire is the mirror image.
    """

    kind: str
    start: float
    end: float


@dataclass(frozen=True, eq=False)
class Fields:
    """Fields around the whole tire, on a grid of θ from −π to π.

    θ = 0 is the centre of contact. All arrays have the shape of ``theta``.

    Attributes
    ----------
    theta : ndarray
        Angle from the centre of contact [rad].
    u_r : ndarray
        Radial displacement of the belt from the (uninflated) reference ring [m]
        (the inflated tire has u_r = u_r0).
    u_theta : ndarray
        Circumferential displacement of the belt mid-line [m].
    phi : ndarray
        Cross-section rotation [rad].
    N : ndarray
        Total normal (hoop) force in the belt, including the inflation part [N].
    V : ndarray
        Transverse shear force [N].
    M : ndarray
        Bending moment [N·m].
    pressure : ndarray
        Ground contact pressure on the belt [Pa]; zero outside the contact patch.
    x, y : ndarray
        Deformed belt mid-line, eq. (3.5.2) rotated so that the wheel centre is the origin,
        x is horizontal along the ground and y is vertical, up [m]:
        x = (R_i + u_r) sinθ + u_θ cosθ, y = −(R_i + u_r) cosθ + u_θ sinθ.
        The ground is the line y = :attr:`Solution.ground_y`.
    curvature : ndarray
        Curvature of the deformed mid-line, eq. (3.5.3) [1/m] (1/R_i on the undeformed ring,
        0 on a flat patch).
    region : ndarray of int
        :data:`REGION_CODES` of the region each point lies in.
    """

    theta: np.ndarray
    u_r: np.ndarray
    u_theta: np.ndarray
    phi: np.ndarray
    N: np.ndarray
    V: np.ndarray
    M: np.ndarray
    pressure: np.ndarray
    x: np.ndarray
    y: np.ndarray
    curvature: np.ndarray
    region: np.ndarray


@dataclass(frozen=True, eq=False)
class Solution:
    """The loaded tire for one prescribed contact half-angle θ_L.

    With ``corrected=True`` (the default of :func:`tire2d_core.solve`) the scalar results
    and fields follow the P* correction of thesis section 2.6 (model notes §6): structural
    solution at the pressure P* that makes N(θ_L) = 0, then the membrane part (P − P*)
    added to the load, the contact pressure and N.

    Attributes
    ----------
    params : TireParams
        The inputs.
    theta_L : float
        Contact half-angle [rad].
    corrected : bool
        Whether the P* correction was applied.
    sidewall_law : str
        ``"bilinear"`` (true bilinear law, any number of sign changes of u_r − u_r0) or
        ``"three-region"`` (thesis: tension everywhere beyond θ_S).
    m : int or None
        Number of pressure terms of the thesis's finite series, None for the converged
        (m → ∞) solution.
    deflection : float
        D, vertical deflection from the inflated unloaded tire [m].
    delta : float
        δ, vertical ground displacement measured from the uninflated radius [m] (D = δ + u_r0).
    load : float
        F, total vertical load [N] (corrected: F_s + (P − P*)·A, eq. (3.5.6)).
    load_structural : float
        F_s = 2 R_i b ∫₀^θ_L p dθ, vertical load of the structural solution [N].
    p_star : float
        P*, pressure at which the belt normal force vanishes at the contact edge [Pa]
        (computed also when ``corrected`` is False).
    theta_s : float
        Bifurcation angle θ_S, first root of u_r = u_r0 beyond θ_L [rad] (nan if none).
    switch_angles : tuple of float
        All sign changes of u_r − u_r0 on (θ_L, π) used by the sidewall law [rad].
    counter_deflection : float
        u_r(π) − u_r0, radial growth at the top of the tire [m].
    contact_length : float
        Length of the flat patch of the deformed belt [m].
    contact_area : float
        A = b × contact_length [m²].
    mean_pressure, peak_pressure : float
        Mean over the patch (average over θ) and maximum of the contact pressure [Pa].
    N_edge : float
        Total belt normal force at the contact edge N(θ_L) [N].
    u_r0 : float
        Radial expansion of the loaded problem's ring under inflation, eq. (2.4.3) with R_i [m].
    R_i : float
        Radius of the inflated ring the loaded problem is solved on, R + u_r0(R, P) [m].
    regions : tuple of Region
        The regions of the half tire 0 ≤ θ ≤ π, in order.
    fields : Fields
        Fields on the grid of :func:`tire2d_core.solve`: ``n_theta`` uniform points over
        [−π, π] plus 41 points across each half of the patch and the region boundaries
        (so ``len(fields.theta) > n_theta``).
    warnings : tuple of str
        Where the result leaves the model's assumptions: the solver's detailed warnings (a
        negative contact pressure at the patch edge, a negative corrected load) followed by
        the other :attr:`assumption_warnings`; empty when none.
    validity : Validity
        The validity figures (inflation strain, belt strain, rotation, D/R, …) of
        :mod:`tire2d_core.model.validity`.
    """

    params: TireParams
    theta_L: float
    corrected: bool
    sidewall_law: str
    m: int | None
    deflection: float
    delta: float
    load: float
    load_structural: float
    p_star: float
    theta_s: float
    switch_angles: tuple[float, ...]
    counter_deflection: float
    contact_length: float
    contact_area: float
    mean_pressure: float
    peak_pressure: float
    N_edge: float
    u_r0: float
    R_i: float
    regions: tuple[Region, ...]
    fields: Fields = field(repr=False)
    warnings: tuple[str, ...] = ()
    validity: Validity | None = None

    @property
    def assumption_warnings(self) -> tuple[str, ...]:
        """Short phrases, one per validity figure outside the model's assumptions, each with
        the figure and its threshold, e.g. "inflation stretches the belt by 12 % of R
        (> 5 %)" (empty when all are inside)."""
        return () if self.validity is None else assumption_warnings(self.validity)

    @property
    def ground_y(self) -> float:
        """Height of the ground line in the :class:`Fields` x–y frame, −(R_i − δ) [m]."""
        return -(self.R_i - self.delta)

    @property
    def theta_L_deg(self) -> float:
        """Contact half-angle [deg]."""
        return float(np.degrees(self.theta_L))

    @property
    def theta_s_deg(self) -> float:
        """Bifurcation angle [deg]."""
        return float(np.degrees(self.theta_s))

    @property
    def region_kinds(self) -> tuple[str, ...]:
        """Distinct region kinds present, e.g. ``("contact", "compression", "tension")``."""
        seen: list[str] = []
        for r in self.regions:
            if r.kind not in seen:
                seen.append(r.kind)
        return tuple(seen)

    def scalars(self) -> dict[str, float | str | int | None]:
        """Scalar results in SI under stable names (used by the CLI's ``--json``)."""
        return {
            "theta_L_deg": self.theta_L_deg,
            "theta_s_deg": self.theta_s_deg,
            "switch_angles_deg": [float(np.degrees(a)) for a in self.switch_angles],
            "deflection_m": self.deflection,
            "delta_m": self.delta,
            "load_N": self.load,
            "load_structural_N": self.load_structural,
            "counter_deflection_m": self.counter_deflection,
            "p_star_Pa": self.p_star,
            "contact_length_m": self.contact_length,
            "contact_area_m2": self.contact_area,
            "mean_contact_pressure_Pa": self.mean_pressure,
            "peak_contact_pressure_Pa": self.peak_pressure,
            "N_edge_N": self.N_edge,
            "u_r0_m": self.u_r0,
            "R_i_m": self.R_i,
            "corrected": self.corrected,
            "sidewall_law": self.sidewall_law,
            "m": self.m,
            "regions": ",".join(self.region_kinds),
            "warnings": list(self.warnings),
        }

    def to_dict(self) -> dict[str, object]:
        """:meth:`scalars` plus ``assumption_warnings``, ``validity`` (the figures of
        :class:`Validity`) and ``params``; every non-finite number is None, so the result is
        strict JSON (``json.dumps(..., allow_nan=False)`` works)."""
        out: dict[str, object] = dict(self.scalars())
        out["assumption_warnings"] = list(self.assumption_warnings)
        out["validity"] = None if self.validity is None else self.validity.to_dict()
        out["params"] = self.params.to_dict()
        return finite_or_none(out)


@dataclass(frozen=True, eq=False)
class LoadCurve:
    """Scalar results over a sweep of contact half-angles (one entry per angle).

    Attributes
    ----------
    params : TireParams
        The inputs.
    theta_L : ndarray
        Contact half-angles [rad].
    deflection : ndarray
        D [m].
    load : ndarray
        F [N] (corrected when ``corrected``).
    load_structural : ndarray
        F_s [N].
    counter_deflection : ndarray
        u_r(π) − u_r0 [m].
    p_star : ndarray
        P* [Pa].
    theta_s : ndarray
        θ_S [rad].
    contact_length : ndarray
        Flat patch length [m].
    corrected : bool
        Whether the P* correction was applied.
    validity : tuple of Validity
        The validity figures at each angle (see :class:`Solution`).
    """

    params: TireParams
    theta_L: np.ndarray
    deflection: np.ndarray
    load: np.ndarray
    load_structural: np.ndarray
    counter_deflection: np.ndarray
    p_star: np.ndarray
    theta_s: np.ndarray
    contact_length: np.ndarray
    corrected: bool
    validity: tuple[Validity, ...] = ()

    @property
    def theta_L_deg(self) -> np.ndarray:
        """Contact half-angles [deg]."""
        return np.degrees(self.theta_L)

    @property
    def assumption_warnings(self) -> tuple[tuple[str, ...], ...]:
        """Per angle, the short phrases of :attr:`Solution.assumption_warnings`."""
        return tuple(assumption_warnings(v) for v in self.validity)
