"""Every parameter over its whole range: finite, self-consistent answers or a clear error.

Property-based (hypothesis) over the ranges of notes §1, and every parameter at either end
of its range for each preset.  "Correct" is checked by the equations themselves: the
contact condition, vertical equilibrium (2.5.12), u_r = u_r0 at the region boundaries and
the sign of u_r − u_r0 in each region (the bilinear law), load and deflection increasing
with θ_L.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tire2d_core import (
    PRESETS,
    ConvergenceError,
    TireParams,
    fields_at,
    load_curve,
    parameter_specs,
    preset,
    solve,
)
from tire2d_core.model.ring import loaded_ring


def _check_solution(sol):
    p = sol.params
    for name in (
        "deflection",
        "load",
        "load_structural",
        "p_star",
        "counter_deflection",
        "contact_length",
        "mean_pressure",
        "peak_pressure",
        "N_edge",
    ):
        assert math.isfinite(getattr(sol, name)), name
    for name in ("u_r", "u_theta", "phi", "N", "V", "M", "pressure", "x", "y", "curvature"):
        assert np.all(np.isfinite(getattr(sol.fields, name))), name
    assert sol.deflection > 0
    # flat patch: the contact condition (2.5.6)
    t = np.linspace(0, sol.theta_L, 9)
    f = fields_at(sol, t)
    v = f.u_theta * np.sin(t) - f.u_r * np.cos(t)
    assert np.abs(v - (sol.delta - sol.R_i * (1 - np.cos(t)))).max() <= 1e-9 * sol.deflection
    # bilinear law: u_r = u_r0 at each switch, and the sign agrees in each region
    # (1e-7: over the whole range a switch may sit at a near-tangential sign change, where
    # its position, not the solution, is uncertain; the presets are held to 1e-11 in
    # tests/validation)
    scale = np.abs(sol.fields.u_r - sol.u_r0).max()
    for a in sol.switch_angles:
        assert abs(fields_at(sol, [a]).u_r[0] - sol.u_r0) <= 1e-7 * scale
    for r in sol.regions[1:]:
        tt = np.linspace(r.start, r.end, 40)[2:-2]
        dev = fields_at(sol, tt).u_r - sol.u_r0
        tol = 1e-7 * scale
        if r.kind == "compression":
            assert np.all(dev <= tol), (r, dev.max())
        else:
            assert np.all(dev >= -tol), (r, dev.min())
    # vertical equilibrium of the structural (uncorrected) contact region is closed by
    # F_s = 2 R_i b ∫ p: check the load against the pressure integral
    x, w = np.polynomial.legendre.leggauss(150)  # resolves edge layers of stiff belts
    tq = sol.theta_L * (x + 1) / 2
    pq = fields_at(sol, tq).pressure - (p.P - sol.p_star if sol.corrected else 0.0)
    F_s = 2 * sol.R_i * p.b * np.sum(w * sol.theta_L / 2 * pq)
    assert F_s == pytest.approx(sol.load_structural, rel=1e-8, abs=1e-9 * abs(sol.load))


def _extremes():
    out = []
    for name in PRESETS:
        base = preset(name)
        for spec in parameter_specs():
            for value in (spec.minimum, spec.maximum):
                if spec.name == "F_p":
                    value = min(value, base.P * base.b)
                out.append(pytest.param(name, spec.name, value, id=f"{name}-{spec.name}={value:g}"))
    return out


@pytest.mark.parametrize("case,name,value", _extremes())
def test_each_parameter_at_either_end_of_its_range(case, name, value):
    params = preset(case).replace(**{name: value})
    if params.K_rT == params.K_theta == 0.0:
        with pytest.raises(ValueError, match="no sidewall support"):
            solve(params, 10.0)
        return
    for theta_L in (0.5, 10.0, 30.0):
        sol = solve(params, theta_L, n_theta=73)
        _check_solution(sol)


_LOG = {s.name: s for s in parameter_specs()}


def _value(name):
    s = _LOG[name]
    if s.log:
        lo = math.log10(max(s.minimum, s.log_floor))
        strat = st.floats(lo, math.log10(s.maximum)).map(lambda e: 10.0**e)
        if s.minimum == 0.0:
            strat = st.one_of(st.just(0.0), strat)
        return strat
    return st.floats(s.minimum, s.maximum)


@st.composite
def tire_params(draw):
    values = {
        n: draw(_value(n)) for n in ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "P", "R", "b")
    }
    values["F_p"] = draw(st.floats(0.0, 1.0)) * values["P"] * values["b"]
    if values["K_rT"] == values["K_theta"] == 0.0:  # rejected with a clear message
        values["K_rT"] = 1e5
    return TireParams(**values)


@settings(
    max_examples=60,
    deadline=None,
    derandomize=True,  # the same examples in every CI run; what they found is tested by name
    suppress_health_check=[HealthCheck.too_slow],
)
@given(params=tire_params(), theta_L=st.floats(0.5, 30.0))
def test_property_finite_and_equations_satisfied(params, theta_L):
    try:
        sol = solve(params, theta_L, n_theta=73)
    except ConvergenceError as e:  # allowed, but it must say what failed
        assert "θ_L" in str(e) or "contact region" in str(e)
        return
    _check_solution(sol)


@settings(
    max_examples=25,
    deadline=None,
    derandomize=True,  # the same examples in every CI run; what they found is tested by name
    suppress_health_check=[HealthCheck.too_slow],
)
@given(params=tire_params())
def test_property_load_and_deflection_increase_with_theta_L(params):
    angles = [1.0, 4.0, 8.0, 12.0, 16.0, 20.0]
    try:
        curve = load_curve(params, angles, corrected=False)
    except ConvergenceError:
        return
    assert np.all(np.diff(curve.deflection) > 0)
    assert np.all(np.diff(curve.load_structural) > 0)


def test_corrected_load_increases_with_theta_L_for_presets():
    for name in PRESETS:
        curve = load_curve(preset(name))
        assert np.all(np.diff(curve.deflection) > 0), name
        assert np.all(np.diff(curve.load) > 0), name


def test_warnings_flag_results_outside_the_model_assumptions():
    bad = solve(preset("non-pneumatic").replace(GA=10.0), 30.0)
    assert any("negative" in w for w in bad.warnings)
    # inside every range: no warning at all
    assert solve(preset("thesis-0bar"), 10.0).warnings == ()
    assert solve(preset("thesis-2bar"), 10.0, corrected=False).warnings == ()
    # the 2 bar tire's P*-corrected load is 94 % membrane term, beyond the 25 % the nonlinear
    # FE with these springs supports (docs/solver.md, validity): that, and only that, is said
    (only,) = solve(preset("thesis-2bar"), 10.0).warnings
    assert only.startswith("the membrane term (P − P*)·A of the P* correction carries 93.8 %")


def test_a_free_ring_on_the_compression_side_with_nan_eigenvectors_is_solved():
    """K_θ = K_r^C = 0 makes the compression region's A defective (±i and 0, each double).
    For this design LAPACK's eigenvectors came with an inverse of inf and NaN that LAPACK
    did not report as singular, the NaN passed the eigenvector condition test, and every
    solve failed ("the loaded ring's linear system gave non-finite values"; found by the
    property test above).  The condition test now refuses NaN, so the region takes the
    Schur form and its exponential's Chebyshev table, as the non-pneumatic preset's does."""
    p = TireParams(
        EA=1e5, EI=10.0, GA=10.0, K_theta=0.0, K_rT=1e5, K_rC=0.0, F_p=0.0, P=0.0, R=0.5, b=1.0
    )
    assert loaded_ring(p).props["compression"]._modes is None  # not taken as modal
    for theta_L in (0.5, 1.0, 10.0):
        _check_solution(solve(p, theta_L, n_theta=73))


def test_a_free_ring_with_an_inverse_near_the_float_limit_warns_nothing():
    """The same kind of design, whose eigenvectors' inverse has finite entries near 1e308:
    their column sums overflowed ("RuntimeWarning: overflow encountered in reduce", found
    by the property test above); an entry that large now refuses the eigenvectors before
    any sum."""
    p = TireParams(
        EA=1e5,
        EI=10**2.75,
        GA=10**1.5,
        K_theta=0.0,
        K_rT=1e5,
        K_rC=0.0,
        F_p=0.125,
        P=1.0,
        R=0.5,
        b=0.5,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        _check_solution(solve(p, 1.0, n_theta=73))
