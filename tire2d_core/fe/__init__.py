"""Geometrically nonlinear finite-element reference model of the tire (issue 4).

The belt as geometrically exact shear-deformable beam elements with the same EA, EI, GA on
the symmetric half ring, the sidewall as the same bilinear/circumferential springs to the
rim centre, inflation as a follower pressure applied first, and frictionless unilateral
contact with the rigid flat ground found by an active set.  ``linear=True`` switches
geometric nonlinearity off (the thesis's linear model).  See ``docs/fe.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_attributes

if TYPE_CHECKING:
    from .membrane import DEFAULT_SIDEWALLS, SIDEWALL_LAWS, MembraneSidewall, membrane_sidewall
    from .mesh import DEFAULT_ELEMENTS
    from .results import FECurve, FESolution, SidewallInfo
    from .solve import default_deflections, fe_load_curve, fe_solve, max_deflection

#: Where each public name lives, imported on first use (PEP 562, as in ``tire2d_core``):
#: the ``tire2d`` parser reads the FE's defaults from :mod:`.mesh` and :mod:`.membrane`
#: without importing the solver and scipy.sparse.
_SOURCES = {
    "DEFAULT_ELEMENTS": ".mesh",
    **dict.fromkeys(
        ("DEFAULT_SIDEWALLS", "SIDEWALL_LAWS", "MembraneSidewall", "membrane_sidewall"),
        ".membrane",
    ),
    **dict.fromkeys(("FECurve", "FESolution", "SidewallInfo"), ".results"),
    **dict.fromkeys(
        ("default_deflections", "fe_load_curve", "fe_solve", "max_deflection"), ".solve"
    ),
}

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


__getattr__, __dir__ = lazy_attributes(__name__, _SOURCES, __all__)
