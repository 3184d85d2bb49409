"""Where a solution lies relative to the assumptions of the thesis's linear theory.

The thesis's model (Chapter 2) is a *linear*, small-strain, small-rotation ring: the strain
and curvature relations (2.2.3)–(2.2.4) and the constitutive law (2.2.10)–(2.2.11) are linear
in the displacements, the loaded problem is solved about the inflated ring (2.4.3), and only
the normal force's vertical component at the patch edge is corrected for large rotation
(section 2.6, the P* correction; its step 3 adds the membrane solution for P − P*). The
region structure of section 2.5 (contact, compression up to θ_S, tension beyond) must
exist, and the contact pressure must push (frictionless unilateral contact, 2.5.1).

Every :class:`~tire2d_core.model.results.Solution` carries the figures that measure how far
it is from those assumptions (:class:`Validity`) and, for each figure outside its range,
a short phrase with the figure and the threshold (:func:`assumption_warnings`)::

    sol = solve(params, 5.0)
    sol.validity.inflation_strain        # u_r0/R = R(P·b − F_p)/EA [-]
    sol.validity.to_dict()               # JSON-ready, non-finite numbers as None
    sol.assumption_warnings   # ("inflation stretches the belt by 12 % of R (> 5 %)", ...)
    sol.warnings                         # the solver's detailed warnings + those phrases
    curve = load_curve(params)
    curve.validity[i], curve.assumption_warnings[i]   # per angle

The thresholds are :data:`THRESHOLDS`; their reasons and the evidence they were chosen from
(a geometrically nonlinear FE comparison over random designs, ``benchmarks/validity_fe.py``)
are in ``docs/solver.md``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

__all__ = [
    "Validity",
    "THRESHOLDS",
    "MEMBRANE_SHARE_MIN",
    "COLUMNS",
    "assumption_warnings",
    "validity_checks",
    "validity_columns",
    "finite_or_none",
]

#: Largest value of each figure inside the model's assumptions (docs/solver.md gives the
#: reasons and the FE evidence): inflation strain u_r0/R [-], belt strain max|N|/EA [-],
#: rotation max|φ| [rad], shear angle max|V|/GA [rad], deflection D/R [-], and the share of
#: the load carried by the P* correction's membrane term, (F − F_s)/F [-]. Below
#: :data:`MEMBRANE_SHARE_MIN` the correction removes more than the load itself.
#: A negative contact pressure, a non-positive load and no θ_S are always outside.
THRESHOLDS: dict[str, float] = {
    "inflation_strain": 0.05,
    "belt_strain": 0.05,
    "rotation": 0.35,
    "shear_angle": 0.35,
    "deflection_ratio": 0.2,
    "membrane_share": 0.25,
}
#: Smallest membrane share (F − F_s)/F inside the assumptions [-] (P* > P: the correction
#: subtracts (P* − P)·A from F_s; beyond F_s = 2F the result is a small difference).
MEMBRANE_SHARE_MIN = -1.0


@dataclass(frozen=True)
class Validity:
    """The validity figures of one solution (thesis Chapter 2's linear, small-rotation theory).

    Attributes
    ----------
    inflation_strain : float
        u_r0/R = R(P·b − F_p)/EA, the belt's hoop strain from inflation alone at the true
        pressure P, eq. (2.4.3) on the uninflated radius R [-].
    belt_strain : float
        Largest |N|/EA around the ring, N the total hoop force of :attr:`Fields.N` (inflation
        part included; P*-corrected when the solution is) [-].
    rotation : float
        Largest cross-section rotation |φ| around the ring [rad].
    shear_angle : float
        Largest transverse shear strain |V|/GA around the ring [rad].
    deflection_ratio : float
        D/R, deflection from the inflated tire over the uninflated belt radius [-].
    min_contact_pressure : float
        Smallest contact pressure on the patch [Pa]; negative: the belt pulls on the ground.
    contact_pressure_ratio : float
        Smallest over mean contact pressure on the patch [-] (nan if the mean is not
        positive); near 0 the patch barely touches somewhere.
    load : float
        Vertical load F [N] (P*-corrected when the solution is).
    membrane_share : float
        (F − F_s)/F, the part of the load the P* correction's membrane term (P − P*)·A
        carries (section 2.6, step 3) [-]; 0 for an uncorrected solution, nan if F ≤ 0.
    theta_s_found : bool
        Whether the bifurcation angle θ_S (first root of u_r = u_r0 beyond θ_L, or θ_L when
        the belt is outside the inflated radius from the patch edge on) exists.
    """

    inflation_strain: float
    belt_strain: float
    rotation: float
    shear_angle: float
    deflection_ratio: float
    min_contact_pressure: float
    contact_pressure_ratio: float
    load: float
    membrane_share: float
    theta_s_found: bool

    def to_dict(self) -> dict[str, float | bool | None]:
        """The figures by name (SI), non-finite numbers as None (JSON ``null``)."""
        return finite_or_none(asdict(self))


#: Column names (SI unit in the name) of the numeric figures in tables and CSV files.
COLUMNS: dict[str, str] = {
    "inflation_strain": "inflation_strain",
    "belt_strain": "belt_strain",
    "rotation": "rotation_rad",
    "shear_angle": "shear_angle_rad",
    "deflection_ratio": "deflection_ratio",
    "min_contact_pressure": "min_contact_pressure_Pa",
    "contact_pressure_ratio": "contact_pressure_ratio",
    "membrane_share": "membrane_share",
}


def validity_columns(validities: Sequence[Validity]) -> dict[str, list[float]]:
    """The numeric figures of several solutions as columns named by :data:`COLUMNS`."""
    return {col: [float(getattr(v, f)) for v in validities] for f, col in COLUMNS.items()}


def validity_checks(v: Validity) -> list[tuple[str, str]]:
    """``(figure, phrase)`` for every figure of ``v`` outside :data:`THRESHOLDS`, in a fixed
    order; the phrase states the figure and the threshold."""
    t = THRESHOLDS
    out: list[tuple[str, str]] = []

    def pct(x: float) -> str:
        return f"{100.0 * x:.3g} %"

    if not v.inflation_strain <= t["inflation_strain"]:
        out.append(
            (
                "inflation_strain",
                f"inflation stretches the belt by {pct(v.inflation_strain)} of R "
                f"(> {pct(t['inflation_strain'])})",
            )
        )
    if not v.belt_strain <= t["belt_strain"]:
        out.append(
            (
                "belt_strain",
                f"the belt's hoop strain N/EA reaches {pct(v.belt_strain)} "
                f"(> {pct(t['belt_strain'])})",
            )
        )
    if not v.rotation <= t["rotation"]:
        out.append(
            (
                "rotation",
                f"the belt's sections rotate by up to {math.degrees(v.rotation):.3g}° "
                f"(> {math.degrees(t['rotation']):.3g}°)",
            )
        )
    if not v.shear_angle <= t["shear_angle"]:
        out.append(
            (
                "shear_angle",
                f"the belt shears by up to {math.degrees(v.shear_angle):.3g}° "
                f"(> {math.degrees(t['shear_angle']):.3g}°)",
            )
        )
    if not v.deflection_ratio <= t["deflection_ratio"]:
        out.append(
            (
                "deflection_ratio",
                f"the deflection is {pct(v.deflection_ratio)} of R "
                f"(> {pct(t['deflection_ratio'])})",
            )
        )
    share = v.membrane_share
    if share > t["membrane_share"]:
        out.append(
            (
                "membrane_share",
                f"the membrane term (P − P*)·A of the P* correction carries {pct(share)} of "
                f"the load (> {pct(t['membrane_share'])}): it assumes the sidewall acts as an "
                "inflated membrane (thesis 2.6, step 3), not as these springs",
            )
        )
    elif share < MEMBRANE_SHARE_MIN:
        out.append(
            (
                "membrane_share",
                f"the P* correction (P − P*)·A takes away {pct(-share)} of the load "
                f"(> {pct(-MEMBRANE_SHARE_MIN)}): F is a small difference of large terms",
            )
        )
    if not v.min_contact_pressure >= 0.0:
        out.append(
            (
                "min_contact_pressure",
                f"the contact pressure is negative on the patch "
                f"(down to {v.min_contact_pressure * 1e-5:.3g} bar < 0)",
            )
        )
    if not v.load > 0.0:
        out.append(("load", f"the load is not positive (F = {v.load:.4g} N ≤ 0)"))
    if not v.theta_s_found:
        out.append(
            (
                "theta_s_found",
                "no bifurcation angle θ_S: the belt is inside its inflated radius all round",
            )
        )
    return out


def assumption_warnings(v: Validity) -> tuple[str, ...]:
    """Short phrases, one per figure of ``v`` outside the model's assumptions (empty when
    every figure is inside)."""
    return tuple(phrase for _, phrase in validity_checks(v))


def finite_or_none(value: Any) -> Any:
    """``value`` with every non-finite float (also inside dicts, lists, tuples and numpy
    arrays/scalars) replaced by None, ready for strict JSON."""
    if isinstance(value, dict):
        return {k: finite_or_none(x) for k, x in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_or_none(x) for x in value]
    if isinstance(value, np.ndarray):
        return [finite_or_none(x) for x in value.tolist()]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value
