"""In-plane vibration of the tire (issue 23): the layer above the kernel, the sidewall
package and the FE.

* :func:`free_modes`: the free inflated tire in closed form per wavenumber n (the
  prestressed Timoshenko ring on the sidewall foundation, follower pressure), three
  labelled branches per n with their shapes;
* :func:`loaded_modes`: the tire on the ground, linearized about the FE's converged static
  contact state (tangent stiffness, consistent mass, the patch held on the ground);
* :func:`campbell`: the rolling free ring's ground-frame frequencies against speed, forward
  and backward waves, and the standing-wave speed;
* the belt's mass inputs :class:`BeltMass` (its specs :func:`mass_specs`, which are
  ``tire2d_core.RHO_A_SPEC`` and ``RHO_I_SPEC`` of ``model/params.py``) and the presets'
  defaults :func:`mass_preset`.

See ``docs/dynamics.md``.  Public names are imported on first use (PEP 562), as in
``tire2d_core``: the mass specs need no scipy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_attributes

if TYPE_CHECKING:
    from .loaded import SYMMETRIES, LoadedModes, fe_free_modes, loaded_modes
    from .mass import MASS_PRESETS, BeltMass, mass_preset, mass_specs
    from .ring import BRANCHES, SIDEWALL_TANGENTS, Foundation, FreeModes, foundation, free_modes
    from .rolling import Campbell, campbell

_SOURCES = {
    **dict.fromkeys(
        ("MASS_PRESETS", "BeltMass", "mass_preset", "mass_specs"),
        ".mass",
    ),
    **dict.fromkeys(
        ("BRANCHES", "SIDEWALL_TANGENTS", "Foundation", "FreeModes", "foundation", "free_modes"),
        ".ring",
    ),
    **dict.fromkeys(("SYMMETRIES", "LoadedModes", "fe_free_modes", "loaded_modes"), ".loaded"),
    **dict.fromkeys(("Campbell", "campbell"), ".rolling"),
}

__all__ = [
    "BRANCHES",
    "MASS_PRESETS",
    "SIDEWALL_TANGENTS",
    "SYMMETRIES",
    "BeltMass",
    "Campbell",
    "Foundation",
    "FreeModes",
    "LoadedModes",
    "campbell",
    "fe_free_modes",
    "foundation",
    "free_modes",
    "loaded_modes",
    "mass_preset",
    "mass_specs",
]


__getattr__, __dir__ = lazy_attributes(__name__, _SOURCES, __all__)
