"""tire2d_core: analytical 2-D model of a tire on flat ground (T. R. Lewis's thesis).

The public API::

    from tire2d_core import TireParams, preset, solve, load_curve

    sol = solve(preset("thesis-2bar"), theta_L_deg=10.0)
    sol.deflection, sol.load          # [m], [N]
    solve(preset("thesis-2bar"), load=4000.0)   # or deflection=0.02: the θ_L that gives it
    curve = load_curve(preset("thesis-2bar"))
    modes = free_modes(preset("thesis-2bar"), rho_A=3.43, rho_I=5.6e-5)  # docs/dynamics.md

All quantities are SI inside the core. See ``README.md`` and ``docs/`` for the model.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._lazy import lazy_attributes

if TYPE_CHECKING:
    from .dynamics.loaded import LoadedModes, loaded_modes
    from .dynamics.mass import BeltMass, mass_preset
    from .dynamics.ring import FreeModes, free_modes
    from .dynamics.rolling import Campbell, campbell
    from .errors import ConvergenceError
    from .model.params import (
        PRESET_TITLES,
        PRESETS,
        RHO_A_SPEC,
        RHO_I_SPEC,
        THETA_L_SPEC,
        ParamSpec,
        TireParams,
        parameter_specs,
        preset,
    )
    from .model.results import REGION_CODES, Fields, LoadCurve, Region, Solution
    from .model.solver import (
        DEFAULT_CURVE_DEG,
        M_CHOICES,
        SIDEWALL_LAWS,
        fields_at,
        load_curve,
        solve,
        theta_L_for,
    )

#: Where each public name lives. They are imported on first use (PEP 562), so that
#: ``import tire2d_core.cli`` or ``tire2d sidewall`` does not pay for the solver's imports
#: (scipy.fft, scipy.optimize: about half a second); ``from tire2d_core import solve`` works
#: as before.
_SOURCES = {
    "ConvergenceError": ".errors",
    **dict.fromkeys(("BeltMass", "mass_preset"), ".dynamics.mass"),
    **dict.fromkeys(("FreeModes", "free_modes"), ".dynamics.ring"),
    **dict.fromkeys(("LoadedModes", "loaded_modes"), ".dynamics.loaded"),
    **dict.fromkeys(("Campbell", "campbell"), ".dynamics.rolling"),
    **dict.fromkeys(
        (
            "PRESET_TITLES",
            "PRESETS",
            "RHO_A_SPEC",
            "RHO_I_SPEC",
            "THETA_L_SPEC",
            "ParamSpec",
            "TireParams",
            "parameter_specs",
            "preset",
        ),
        ".model.params",
    ),
    **dict.fromkeys(
        ("REGION_CODES", "Fields", "LoadCurve", "Region", "Solution"), ".model.results"
    ),
    **dict.fromkeys(
        (
            "DEFAULT_CURVE_DEG",
            "M_CHOICES",
            "SIDEWALL_LAWS",
            "fields_at",
            "load_curve",
            "solve",
            "theta_L_for",
        ),
        ".model.solver",
    ),
}

__all__ = [
    "BeltMass",
    "Campbell",
    "ConvergenceError",
    "DEFAULT_CURVE_DEG",
    "Fields",
    "FreeModes",
    "LoadCurve",
    "LoadedModes",
    "M_CHOICES",
    "PRESETS",
    "PRESET_TITLES",
    "ParamSpec",
    "REGION_CODES",
    "RHO_A_SPEC",
    "RHO_I_SPEC",
    "Region",
    "SIDEWALL_LAWS",
    "Solution",
    "THETA_L_SPEC",
    "TireParams",
    "campbell",
    "fields_at",
    "free_modes",
    "load_curve",
    "loaded_modes",
    "mass_preset",
    "parameter_specs",
    "preset",
    "solve",
    "theta_L_for",
]


__getattr__, __dir__ = lazy_attributes(__name__, _SOURCES, __all__)
