"""The Python API of the solver: options, caching, immutability, errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tire2d_core import (
    DEFAULT_CURVE_DEG,
    M_CHOICES,
    REGION_CODES,
    ConvergenceError,
    fields_at,
    load_curve,
    preset,
    solve,
)


def test_solve_is_cached_and_results_immutable():
    a = solve(preset("thesis-2bar"), 10.0)
    b = solve(preset("thesis-2bar"), 10.0)
    assert a is b
    with pytest.raises(ValueError):
        a.fields.u_r[0] = 1.0
    with pytest.raises(AttributeError):
        a.load = 0.0  # type: ignore[misc]


def test_fields_cover_the_circle_and_include_boundaries():
    sol = solve(preset("thesis-2bar"), 10.0, n_theta=181)
    t = sol.fields.theta
    assert t[0] == pytest.approx(-np.pi) and t[-1] == pytest.approx(np.pi)
    assert np.all(np.diff(t) > 0)
    for b in [sol.theta_L, *sol.switch_angles]:
        assert np.min(np.abs(t - b)) < 1e-15 and np.min(np.abs(t + b)) < 1e-15
    assert np.count_nonzero(np.abs(t) <= sol.theta_L) >= 81
    codes = sol.fields.region
    assert set(np.unique(codes)) == set(REGION_CODES.values())
    assert np.all(sol.fields.pressure[np.abs(t) > sol.theta_L] == 0)


def test_fields_at_matches_grid_fields():
    sol = solve(preset("thesis-0bar"), 12.0)
    f = fields_at(sol, sol.fields.theta)
    for name in ("u_r", "u_theta", "phi", "N", "V", "M", "pressure", "x", "y"):
        np.testing.assert_allclose(
            getattr(f, name),
            getattr(sol.fields, name),
            rtol=1e-13,
            atol=1e-13 * np.abs(getattr(f, name)).max(),
        )
    with pytest.raises(ValueError):
        fields_at(sol, [4.0])


def test_deformed_shape_circle_ground_and_curvature():
    sol = solve(preset("thesis-2bar"), 10.0)
    f = sol.fields
    top = np.argmin(np.abs(f.theta - np.pi))
    assert f.y[top] == pytest.approx(sol.R_i + f.u_r[top], rel=1e-12)
    patch = np.abs(f.theta) <= sol.theta_L
    np.testing.assert_allclose(f.y[patch], sol.ground_y, atol=1e-12)
    assert sol.ground_y == pytest.approx(-(sol.R_i - sol.delta))
    away = np.abs(f.theta) > 2.5
    np.testing.assert_allclose(f.curvature[away], 1 / sol.R_i, rtol=0.02)
    assert sol.contact_length == pytest.approx(
        2 * (f.x[np.argmin(np.abs(f.theta - sol.theta_L))]), rel=1e-12
    )


def test_linear_and_corrected_share_displacement_shape():
    cor = solve(preset("thesis-2bar"), 10.0)
    lin = solve(preset("thesis-2bar"), 10.0, corrected=False)
    assert cor.p_star == pytest.approx(lin.p_star, rel=1e-12)
    ratio = cor.deflection / lin.deflection
    assert cor.counter_deflection / lin.counter_deflection == pytest.approx(ratio, rel=1e-12)
    assert cor.theta_s == pytest.approx(lin.theta_s, abs=1e-12)
    assert abs(cor.N_edge - cor.R_i * cor.params.b * (cor.params.P - cor.p_star)) < 1e-6


def test_load_curve_defaults_and_consistency():
    curve = load_curve(preset("thesis-2bar"))
    assert len(curve.theta_L) == 40 and np.allclose(curve.theta_L_deg, DEFAULT_CURVE_DEG)
    assert curve.theta_L_deg[0] == pytest.approx(0.5) and curve.theta_L_deg[-1] == 20.0
    for i in (0, 19, 39):
        sol = solve(preset("thesis-2bar"), float(curve.theta_L_deg[i]))
        assert curve.load[i] == pytest.approx(sol.load, rel=1e-12)
        assert curve.deflection[i] == pytest.approx(sol.deflection, rel=1e-12)
        assert curve.counter_deflection[i] == pytest.approx(sol.counter_deflection, rel=1e-10)
        assert curve.theta_s[i] == pytest.approx(sol.theta_s, abs=1e-10)
    assert load_curve(preset("thesis-2bar")) is curve


def test_load_curve_any_order_of_angles():
    c = load_curve(preset("thesis-2bar"), [15.0, 5.0, 10.0])
    assert list(c.theta_L_deg) == pytest.approx([15.0, 5.0, 10.0])
    assert c.load[1] < c.load[2] < c.load[0]


@pytest.mark.parametrize(
    "kwargs,needle",
    [
        (dict(theta_L_deg=0.0), "theta_L_deg"),
        (dict(theta_L_deg=31.0), "theta_L_deg"),
        (dict(m=13), "m = 13"),
        (dict(m=-1), "m = -1"),
        (dict(m=2.5), "m = 2.5"),
        (dict(sidewall_law="quadratic"), "sidewall_law"),
        (dict(n_theta=2), "n_theta"),
    ],
)
def test_invalid_options_raise_value_error(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        solve(preset("thesis-2bar"), **kwargs)


def test_invalid_params_object():
    with pytest.raises(ValueError, match="TireParams"):
        solve({"EA": 1e7}, 10.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="empty"):
        load_curve(preset("thesis-2bar"), [])


def test_no_support_is_a_clear_error():
    p = preset("non-pneumatic").replace(K_rT=0.0)
    with pytest.raises(ValueError, match="no sidewall support.*K_rT or K_theta"):
        solve(p, 10.0)
    assert solve(preset("thesis-2bar").replace(K_rT=0.0), 10.0).load > 0  # K_θ supports


def test_every_offered_m_solves():
    for m in M_CHOICES:
        assert solve(preset("non-pneumatic"), 10.0, m=m).load > 0


def test_finite_series_too_stiff_is_a_clear_error():
    from tire2d_core.model.ring import RingCoefficients
    from tire2d_core.model.series import series_contact_family

    stiff = RingCoefficients(R=1.0, F0=1.0, a=1e-6, s=1.0, e=1e12, k_theta=1e6, k_rT=1e6, k_rC=1e6)
    with pytest.raises(ConvergenceError, match="finite series"):
        series_contact_family(stiff, 0.5, 12)


def test_stiffest_corner_still_solves():
    p = preset("thesis-2bar").replace(EI=0.1, GA=1e5, R=1.5)
    exact = solve(p, 30.0)
    assert exact.load > 0
    assert abs(solve(p, 30.0, m=12).load / exact.load - 1) < 1e-2


def test_scalars_are_json_ready():
    import json

    s = solve(preset("thesis-2bar"), 10.0).scalars()
    assert json.loads(json.dumps(s))["regions"] == "contact,compression,tension"


@pytest.mark.parametrize("load", [0.0, -12.5])
def test_a_corrected_load_that_is_not_positive_is_flagged(load):
    """The warning for a P*-corrected load ≤ 0 (F = F_s + (P − P*)A of (3.5.6) with P* far
    above P). No design found in the allowed box reaches it (about 4000 random designs at
    θ_L 0.5–30°, and the corners of the stiffness box: the smallest corrected load found was
    0.34 N, at F_p = P·b with EI, GA and the springs at their minima), so the check is fed a
    solved design with its load replaced."""
    from tire2d_core.model import solver

    sol = solve(preset("thesis-2bar"), 10.0)
    assert not any("not positive" in w for w in solver._warnings(sol, p_min=1.0))
    bad = solver._warnings(dataclasses.replace(sol, load=load), p_min=1.0)
    assert bad == (
        f"the corrected load is not positive (F = {load:.4g} N): the P* correction of thesis "
        "section 2.6 is outside its range here; compare the linear solution",
    )
