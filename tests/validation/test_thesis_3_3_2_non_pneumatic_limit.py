"""Thesis section 3.3.2 (Fig. 3.4): as K_θ → 0 the pneumatic model meets the
non-pneumatic (Tweel) model, K_θ = 0, which the thesis's decoupled equations cannot take
directly (notes §8: in a first-order formulation K_θ = 0 is not special)."""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core import fields_at, preset, solve

K_THETA = [1e2, 1e1, 1.0, 1e-1, 1e-2, 1e-4, 1e-6]


def _rel(a, b):
    return a / b - 1.0


def test_fig_3_4_k_theta_to_zero_converges_linearly_to_the_tweel_model():
    p = preset("non-pneumatic")
    tweel = solve(p, 10.0, corrected=False)
    # first-order sensitivity from the smallest well-resolved step
    ref = solve(p.replace(K_theta=1.0), 10.0, corrected=False)
    slope = {
        k: _rel(getattr(ref, k), getattr(tweel, k))
        for k in ("deflection", "load_structural", "counter_deflection")
    }
    for kt in K_THETA:
        sol = solve(p.replace(K_theta=kt), 10.0, corrected=False)
        for k, s1 in slope.items():
            d = _rel(getattr(sol, k), getattr(tweel, k))
            # linear in K_θ with a second-order remainder, plus round-off
            assert abs(d - s1 * kt) <= 1e-3 * abs(s1) * kt + 3e-11, (kt, k, d, s1 * kt)


def test_fig_3_4_radial_deformation_and_pressure_profiles_converge():
    p = preset("non-pneumatic")
    tweel = solve(p, 10.0)
    theta = np.linspace(-np.pi, np.pi, 181)
    patch = np.linspace(0, tweel.theta_L, 21)
    prev = None
    for kt in [1e4, 1e3, 1e2, 1e1]:
        sol = solve(p.replace(K_theta=kt), 10.0)
        du = np.abs(fields_at(sol, theta).u_r - fields_at(tweel, theta).u_r).max()
        dp = np.abs(fields_at(sol, patch).pressure - fields_at(tweel, patch).pressure).max()
        if prev is not None:
            assert du < 0.2 * prev[0] and dp < 0.2 * prev[1]
        prev = (du, dp)
    assert prev[0] < 1e-4 * tweel.deflection  # at K_θ = 10 Pa


def test_k_theta_zero_is_solved_directly_and_satisfies_equilibrium():
    sol = solve(preset("non-pneumatic"), 10.0)
    assert np.isfinite(sol.load) and sol.load > 0
    assert sol.region_kinds == ("contact", "compression", "tension")
    # no circumferential support: the patch carries F = F_s + (0 − P*) A, with P* > 0
    assert sol.p_star > 0 and sol.load < sol.load_structural


@pytest.mark.parametrize("K_rC", [0.0, 1e4])
def test_k_theta_zero_with_and_without_compression_stiffness(K_rC):
    sol = solve(preset("non-pneumatic").replace(K_rC=K_rC), 10.0)
    assert np.all(np.isfinite(sol.fields.u_r))
