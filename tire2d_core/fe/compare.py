"""FE against the analytical model at equal deflection (the tables of docs/fe.md).

For a contact half-angle θ_L the P*-corrected analytical solution gives a deflection D; the
FE (geometrically exact) is solved at that D, with the entered sidewall springs and, for an
inflated tire, with the membrane sidewall of thesis 2.1 (two sidewalls, the default, and
one), and the analytical *linear* solution (no P*) at the θ_L that gives the same D.  Loads,
counter-deflections and contact lengths are then compared at equal D, the quantity the FE
prescribes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..errors import ConvergenceError, InputError
from ..model.params import THETA_L_MAX_DEG, TireParams
from ..model.solver import solve
from .membrane import DEFAULT_SIDEWALLS
from .solve import DEFAULT_ELEMENTS, fe_load_curve

__all__ = ["ComparisonRow", "compare_with_analytical", "linear_at_deflection"]


@dataclass(frozen=True)
class ComparisonRow:
    """One deflection: FE (nonlinear) vs analytical corrected and linear [SI].

    ``*_fe`` use the entered springs, ``*_membrane`` the membrane sidewall of thesis 2.1
    with two sidewalls, ``*_membrane_1`` with one (nan when P = 0: no membrane law)."""

    theta_L_deg: float  # of the corrected analytical solution
    deflection: float
    load_fe: float
    load_corrected: float
    load_linear: float
    counter_fe: float
    counter_corrected: float
    counter_linear: float
    length_fe: float
    length_corrected: float
    theta_L_fe_deg: float
    load_fe_reissner: float  # nan where that law has no solution (inflated belt)
    load_membrane: float = float("nan")
    counter_membrane: float = float("nan")
    length_membrane: float = float("nan")
    load_membrane_1: float = float("nan")
    counter_membrane_1: float = float("nan")


def linear_at_deflection(params: TireParams, D: float):
    """The analytical linear (uncorrected) solution whose deflection is D [m]."""

    def f(t: float) -> float:
        return solve(params, t, corrected=False, n_theta=3).deflection - D

    lo, hi = 0.05, THETA_L_MAX_DEG
    if f(hi) < 0.0:
        raise InputError(f"D = {D:g} m is beyond the analytical model's θ_L ≤ {THETA_L_MAX_DEG:g}°")
    t = scipy.optimize.brentq(f, lo, hi, xtol=1e-10)
    return solve(params, t, corrected=False, n_theta=3)


def compare_with_analytical(
    params: TireParams,
    theta_L_deg: Sequence[float] = (5, 10, 15, 20),
    *,
    n_elements: int = DEFAULT_ELEMENTS,
    with_reissner: bool = False,
) -> list[ComparisonRow]:
    """FE vs analytical at the corrected deflections of the given θ_L [deg]; with
    ``with_reissner`` also the FE load with Reissner's finite-strain law.  For P > 0 also
    the FE with the membrane sidewall (reference geometry, two sidewalls and one)."""
    cor = [solve(params, t, n_theta=3) for t in theta_L_deg]
    Ds = [s.deflection for s in cor]
    curve = fe_load_curve(params, Ds, n_elements=n_elements)
    nan = np.full(len(Ds), np.nan)
    mem = {1: (nan, nan, nan), DEFAULT_SIDEWALLS: (nan, nan, nan)}
    if params.P > 0.0:
        for count in mem:
            c = fe_load_curve(
                params, Ds, n_elements=n_elements, sidewall="membrane", sidewalls=count
            )
            mem[count] = (c.load, c.counter_deflection, c.contact_length)
    reissner = np.full(len(Ds), np.nan)
    if with_reissner:
        try:
            reissner = fe_load_curve(params, Ds, n_elements=n_elements, beam_law="reissner").load
        except ConvergenceError:  # unstable under an inflation tension above GA
            pass
    rows = []
    for i, s in enumerate(cor):
        lin = linear_at_deflection(params, s.deflection)
        rows.append(
            ComparisonRow(
                theta_L_deg=float(theta_L_deg[i]),
                deflection=s.deflection,
                load_fe=float(curve.load[i]),
                load_corrected=s.load,
                load_linear=lin.load,
                counter_fe=float(curve.counter_deflection[i]),
                counter_corrected=s.counter_deflection,
                counter_linear=lin.counter_deflection,
                length_fe=float(curve.contact_length[i]),
                length_corrected=s.contact_length,
                theta_L_fe_deg=float(np.degrees(curve.theta_L[i])),
                load_fe_reissner=float(reissner[i]),
                load_membrane=float(mem[DEFAULT_SIDEWALLS][0][i]),
                counter_membrane=float(mem[DEFAULT_SIDEWALLS][1][i]),
                length_membrane=float(mem[DEFAULT_SIDEWALLS][2][i]),
                load_membrane_1=float(mem[1][0][i]),
                counter_membrane_1=float(mem[1][1][i]),
            )
        )
    return rows
