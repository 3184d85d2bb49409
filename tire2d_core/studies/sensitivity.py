"""Sensitivity studies in the form of thesis Chapter 4 (Figs. 4.1–4.13).

* :func:`parameter_sweep` varies one input over levels (default ×0.5 … ×2, five levels) and
  returns the load–deflection and load–counter-deflection curves of each level.
* :func:`normalized_sensitivities` gives ∂ln F/∂ln p for each input p, at a chosen deflection
  (the shift of the load–deflection curve) and at the counter-deflection the base design has
  there (the shift of the load–counter-deflection curve), by central differences in ln p.

The solver is linear in each region, so these derivatives are smooth; an input whose base
value is 0 has sensitivity 0 (p ∂F/∂p → 0 as p → 0).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..errors import InputError
from ..model.params import THETA_L_MAX_DEG, TireParams, parameter_specs
from ..model.results import LoadCurve, Solution
from ..model.solver import load_curve, solve

__all__ = [
    "SENSITIVITY_NAMES",
    "DEFAULT_FACTORS",
    "ParameterSweep",
    "Sensitivity",
    "parameter_sweep",
    "solve_at_deflection",
    "solve_at_counter_deflection",
    "normalized_sensitivities",
]

#: The inputs a sensitivity study covers: the seven stiffnesses, P, R and b.
SENSITIVITY_NAMES: tuple[str, ...] = (
    "EA",
    "EI",
    "GA",
    "K_theta",
    "K_rT",
    "K_rC",
    "F_p",
    "P",
    "R",
    "b",
)
#: Default levels of :func:`parameter_sweep`: ×0.5 … ×2 in equal ratios.
DEFAULT_FACTORS: tuple[float, ...] = (0.5, 2**-0.5, 1.0, 2**0.5, 2.0)

_THETA_MIN, _THETA_MAX = 0.05, THETA_L_MAX_DEG  # bracket of the contact half-angle [deg]


@dataclass(frozen=True, eq=False)
class ParameterSweep:
    """Curves of one input varied over levels (one figure of thesis Chapter 4).

    Attributes
    ----------
    name : str
        The varied input (a :class:`TireParams` field).
    factors : ndarray
        Level / base value [-].
    values : ndarray
        The input's value at each level [SI unit of the input].
    curves : tuple of LoadCurve
        Load vs deflection and counter-deflection at each level.
    """

    name: str
    factors: np.ndarray
    values: np.ndarray
    curves: tuple[LoadCurve, ...]


@dataclass(frozen=True)
class Sensitivity:
    """Normalized sensitivities of one input.

    Attributes
    ----------
    name : str
        The input.
    load_at_deflection : float
        ∂ln F/∂ln p at the chosen deflection D [-]: +1 means 1 % more of the input carries
        1 % more load at the same deflection.
    load_at_counter_deflection : float
        ∂ln F/∂ln p at the counter-deflection the base design has at D [-].
    base_value : float
        The input's value in the base design [SI unit of the input]; where it is 0 both
        sensitivities are 0 and the input was not varied.
    """

    name: str
    load_at_deflection: float
    load_at_counter_deflection: float
    base_value: float


def _spec(name: str):
    specs = {s.name: s for s in parameter_specs()}
    if name not in specs:
        raise InputError(f"unknown parameter {name!r}; choose one of {', '.join(specs)}")
    return specs[name]


def parameter_sweep(
    params: TireParams,
    name: str,
    factors: Sequence[float] = DEFAULT_FACTORS,
    theta_L_deg: Sequence[float] | None = None,
    **options: object,
) -> ParameterSweep:
    """Vary one input over ``factors`` × its base value (thesis Figs. 4.1–4.13).

    Parameters
    ----------
    params : TireParams
        Base design [SI].
    name : str
        Input to vary.
    factors : sequence of float
        Levels relative to the base value [-] (default ×0.5 … ×2, five levels).
    theta_L_deg : sequence of float or None
        Contact half-angles of each curve [deg] (None: the default 40 angles).
    **options
        Passed to :func:`tire2d_core.load_curve` (``m``, ``corrected``, ``sidewall_law``).

    Raises
    ------
    ValueError
        If the base value is 0 (no levels to form), or a level leaves the input's range.
    """
    spec = _spec(name)
    base = getattr(params, name)
    if base == 0.0:
        raise InputError(
            f"{name} is 0 in this design, so every level (a multiple of it) is 0; "
            f"give {name} a positive value first (range {spec.range_text()})"
        )
    f = np.asarray(factors, dtype=float)
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0.0):
        raise InputError(
            f"factors must be positive numbers, got [{', '.join(f'{float(k):g}' for k in factors)}]"
        )
    curves = []
    for k in f:
        try:
            level = params.replace(**{name: float(base * k)})
        except ValueError as e:
            raise InputError(f"level ×{k:g} of {name}: {e}") from None
        curves.append(load_curve(level, theta_L_deg, **options))
    values = base * f
    for a in (f, values):
        a.flags.writeable = False
    return ParameterSweep(name=name, factors=f, values=values, curves=tuple(curves))


def _solve_at(params: TireParams, target: float, attr: str, **options: object) -> Solution:
    def gap(theta_deg: float) -> float:
        return getattr(solve(params, theta_deg, n_theta=3, **options), attr) - target

    lo, hi = gap(_THETA_MIN), gap(_THETA_MAX)
    if not lo <= 0.0 <= hi:
        sol_lo = getattr(solve(params, _THETA_MIN, n_theta=3, **options), attr)
        sol_hi = getattr(solve(params, _THETA_MAX, n_theta=3, **options), attr)
        raise InputError(
            f"{attr} = {target:g} m is outside what θ_L in [{_THETA_MIN}, {_THETA_MAX}] deg "
            f"gives for this design ([{sol_lo:g}, {sol_hi:g}] m)"
        )
    theta = brentq(gap, _THETA_MIN, _THETA_MAX, xtol=1e-12, rtol=1e-13)
    return solve(params, theta, n_theta=3, **options)


def solve_at_deflection(params: TireParams, deflection_m: float, **options: object) -> Solution:
    """The loaded tire at a prescribed deflection D [m] (θ_L found by Brent's method).

    Raises ``ValueError`` if no θ_L in [0.05°, 30°] gives that deflection.
    """
    return _solve_at(params, float(deflection_m), "deflection", **options)


def solve_at_counter_deflection(
    params: TireParams, counter_deflection_m: float, **options: object
) -> Solution:
    """The loaded tire at a prescribed counter-deflection u_r(π) − u_r0 [m]."""
    return _solve_at(params, float(counter_deflection_m), "counter_deflection", **options)


def _log_derivative(params: TireParams, name: str, rel_step: float, load) -> float:
    spec = _spec(name)
    base = getattr(params, name)
    if base == 0.0:
        return 0.0
    lo_v, hi_v = base * math.exp(-rel_step), base * math.exp(rel_step)
    upper = spec.maximum if name != "F_p" else min(spec.maximum, params.P * params.b)
    if hi_v > upper:
        hi_v = base
    if lo_v < spec.minimum:
        lo_v = base
    f_hi = load(params.replace(**{name: hi_v}))
    f_lo = load(params.replace(**{name: lo_v}))
    return (math.log(f_hi) - math.log(f_lo)) / (math.log(hi_v) - math.log(lo_v))


def normalized_sensitivities(
    params: TireParams,
    deflection_m: float,
    names: Sequence[str] = SENSITIVITY_NAMES,
    rel_step: float = 1e-3,
    **options: object,
) -> tuple[Sensitivity, ...]:
    """∂ln F/∂ln p of each input at a chosen deflection, for a tornado chart.

    Parameters
    ----------
    params : TireParams
        Base design [SI].
    deflection_m : float
        Deflection D at which the load–deflection curves are compared [m].
    names : sequence of str
        Inputs (default: the seven stiffnesses, P, R and b).
    rel_step : float
        Step in ln p of the central differences [-].
    **options
        Passed to :func:`tire2d_core.solve`.
    """
    if not 0.0 < rel_step < 0.5:
        raise InputError(f"rel_step = {rel_step!r} is out of range; allowed (0, 0.5)")
    base = solve_at_deflection(params, deflection_m, **options)
    counter = base.counter_deflection
    out = []
    for name in names:
        s_d = _log_derivative(
            params, name, rel_step, lambda p: solve_at_deflection(p, deflection_m, **options).load
        )
        s_c = _log_derivative(
            params,
            name,
            rel_step,
            lambda p: solve_at_counter_deflection(p, counter, **options).load,
        )
        out.append(
            Sensitivity(
                name=name,
                load_at_deflection=s_d,
                load_at_counter_deflection=s_c,
                base_value=float(getattr(params, name)),
            )
        )
    return tuple(out)
