"""tire2d_core: analytical 2-D model of a tire on flat ground (T. R. Lewis's thesis).

The public API::

    from tire2d_core import TireParams, preset, solve, load_curve

All quantities are SI inside the core. See ``README.md`` and ``docs/`` for the model.
"""

from .params import PRESETS, THETA_L_SPEC, ParamSpec, TireParams, parameter_specs, preset
from .results import Fields, LoadCurve, Region, Solution

__all__ = [
    "PRESETS",
    "THETA_L_SPEC",
    "ParamSpec",
    "TireParams",
    "parameter_specs",
    "preset",
    "Fields",
    "LoadCurve",
    "Region",
    "Solution",
]
