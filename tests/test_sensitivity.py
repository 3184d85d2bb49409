"""Sensitivity API (tire2d_core.studies.sensitivity): sweeps, solves at a deflection,
sensitivities."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tire2d_core import load_curve, preset
from tire2d_core.studies.sensitivity import (
    DEFAULT_FACTORS,
    normalized_sensitivities,
    parameter_sweep,
    solve_at_counter_deflection,
    solve_at_deflection,
)


def test_sweep_default_five_levels_half_to_double():
    p = preset("thesis-2bar")
    sw = parameter_sweep(p, "GA")
    assert list(sw.factors) == pytest.approx(DEFAULT_FACTORS)
    assert sw.factors[0] == 0.5 and sw.factors[-1] == 2.0 and len(sw.curves) == 5
    assert list(sw.values) == pytest.approx([400, 565.685, 800, 1131.371, 1600], rel=1e-6)
    base = load_curve(p)
    np.testing.assert_allclose(sw.curves[2].load, base.load, rtol=1e-14)
    # stiffer shear belt: less load at the same contact angle sweep's deflections? compare
    # at equal deflection through interpolation of each curve
    D = 0.02
    loads = [np.interp(D, c.deflection, c.load) for c in sw.curves]
    assert loads == sorted(loads, reverse=True)  # S(GA) < 0 at 2 bar (4.2.1)


def test_sweep_errors_name_the_parameter():
    p = preset("thesis-2bar")
    with pytest.raises(ValueError, match="K_rC is 0 in this design"):
        parameter_sweep(p, "K_rC")
    with pytest.raises(ValueError, match=r"level ×2 of R: R = 3 m is out of range"):
        parameter_sweep(p.replace(R=1.5), "R", factors=(1.0, 2.0))
    with pytest.raises(ValueError, match="unknown parameter"):
        parameter_sweep(p, "stiffness")
    with pytest.raises(ValueError, match="positive"):
        parameter_sweep(p, "EI", factors=(0.0, 1.0))


def test_solve_at_deflection_and_counter_deflection_invert_the_solver():
    p = preset("thesis-0bar")
    sol = solve_at_deflection(p, 0.010)
    assert sol.deflection == pytest.approx(0.010, rel=1e-10)
    other = solve_at_counter_deflection(p, sol.counter_deflection)
    assert other.theta_L == pytest.approx(sol.theta_L, rel=1e-8)
    with pytest.raises(ValueError, match="deflection = 1 m is outside"):
        solve_at_deflection(p, 1.0)


@pytest.mark.parametrize("name", ["EI", "GA", "K_theta", "P", "R"])
def test_sensitivities_agree_with_finite_differences(name):
    """The central difference in ln p (step 1e-3) against an independent central difference
    of ±2 % (its O(0.02²) truncation: measured differences ≤ 7e-6, 3.0e-5 for K_theta and
    9.1e-5 for R at a counter-deflection, on sensitivities of 0.002–1.4; tolerance 2e-4)."""
    p = preset("thesis-2bar")
    D = 0.02
    s = normalized_sensitivities(p, D, names=(name,))[0]
    up = p.replace(**{name: getattr(p, name) * 1.02})
    down = p.replace(**{name: getattr(p, name) / 1.02})
    step = 2 * math.log(1.02)
    direct = math.log(solve_at_deflection(up, D).load / solve_at_deflection(down, D).load) / step
    assert s.load_at_deflection == pytest.approx(direct, rel=0, abs=2e-4)
    c0 = solve_at_deflection(p, D).counter_deflection
    g1 = solve_at_counter_deflection(up, c0).load
    g0 = solve_at_counter_deflection(down, c0).load
    assert s.load_at_counter_deflection == pytest.approx(math.log(g1 / g0) / step, rel=0, abs=2e-4)


def test_zero_base_value_has_zero_sensitivity_and_bounds_use_one_sided_steps():
    p = preset("thesis-2bar")
    s = {x.name: x for x in normalized_sensitivities(p.replace(EA=1e8), 0.02, names=("K_rC", "EA"))}
    assert s["K_rC"].load_at_deflection == 0.0
    assert math.isfinite(s["EA"].load_at_deflection)  # EA at its maximum
    with pytest.raises(ValueError, match="rel_step"):
        normalized_sensitivities(p, 0.02, rel_step=0.0)
