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

Modules
    :mod:`.membrane` — geometry, arc length, deformed shape and load of the membrane
    (2.1.1)-(2.1.8); :mod:`.bilinear` — the bilinear spring (2.1.9)-(2.1.10), its fit and
    :func:`characterize_sidewall`; :mod:`.torsion` — the K_θ relations, torque and cord loads
    (2.1.12)-(2.1.22); :mod:`.summary` — all of it for one sidewall at one pressure
    (:func:`sidewall_summary`, what ``tire2d sidewall`` prints).
"""

from .bilinear import (
    BilinearSidewall,
    SidewallCharacterization,
    characterize_sidewall,
    default_displacement_range,
    fit_bilinear,
)
from .membrane import (
    L_REFERENCE,
    W_REFERENCE,
    deformed_sidewall,
    half_circle_displacement,
    membrane_displacement_range,
    membrane_normalized_load,
    membrane_radial_load,
    minimum_load_displacement,
    sidewall_arc_length,
    sidewall_geometry,
)
from .summary import SidewallSummary, sidewall_summary
from .torsion import (
    cord_load,
    cord_loads_exact,
    cord_loads_small_rotation,
    fit_k_theta_vs_pressure,
    k_theta_from_pressure,
    k_theta_from_torque,
    pressure_coefficient,
    torque_from_k_theta,
)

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
    "SidewallSummary",
    "sidewall_summary",
]
