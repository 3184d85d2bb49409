"""Geometrically nonlinear finite-element reference model of the tire (issue 4).

The belt as geometrically exact shear-deformable beam elements with the same EA, EI, GA on
the symmetric half ring, the sidewall as the same bilinear/circumferential springs to the
rim centre, inflation as a follower pressure applied first, and frictionless unilateral
contact with the rigid flat ground found by an active set.  ``linear=True`` switches
geometric nonlinearity off (the thesis's linear model).  See ``docs/fe.md``.
"""

from .membrane import DEFAULT_SIDEWALLS, SIDEWALL_LAWS, MembraneSidewall, membrane_sidewall
from .results import FECurve, FESolution, SidewallInfo
from .solve import (
    DEFAULT_ELEMENTS,
    default_deflections,
    fe_load_curve,
    fe_solve,
    max_deflection,
)

__all__ = [
    "DEFAULT_ELEMENTS",
    "DEFAULT_SIDEWALLS",
    "SIDEWALL_LAWS",
    "MembraneSidewall",
    "SidewallInfo",
    "membrane_sidewall",
    "FECurve",
    "FESolution",
    "default_deflections",
    "fe_load_curve",
    "fe_solve",
    "max_deflection",
]
