"""Validity figures and assumption warnings (issue 22): each figure against an independent
calculation, and over the whole allowed box either inside its range or warned.

The figures are maxima and minima of the exact fields; here they are recomputed from
``fields_at`` on a grid twice as fine as the figures' own (which is a subset
of it, so the figure can only be at most the finer maximum, and at least the coarse one) and
from the closed forms (2.4.3) and D/R.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tire2d_core import ConvergenceError, TireParams, fields_at, load_curve, preset, solve
from tire2d_core.model.params import parameter_specs
from tire2d_core.model.validity import (
    MEMBRANE_SHARE_MIN,
    THRESHOLDS,
    Validity,
    assumption_warnings,
)


def _fine(sol, n: int = 1441) -> object:
    t = np.unique(
        np.concatenate(
            [
                np.linspace(0.0, np.pi, n),
                np.linspace(0.0, sol.theta_L, 161),
                [r.end for r in sol.regions],
            ]
        )
    )
    return t, fields_at(sol, t)


def check_figures(sol) -> None:
    """The figures of ``sol`` against independent calculations."""
    p, v = sol.params, sol.validity
    # (2.4.3) on R at the true P: the inflated ring the solver uses is R_i = R + u_r0(R, P)
    closed = p.R * (p.P * p.b - p.F_p) / p.EA
    assert v.inflation_strain == pytest.approx(closed, rel=1e-12, abs=1e-300)
    assert v.inflation_strain == pytest.approx((sol.R_i - p.R) / p.R, rel=1e-9, abs=1e-15)
    assert v.deflection_ratio == pytest.approx(sol.deflection / p.R, rel=1e-12)
    assert v.load == sol.load
    t, f = _fine(sol)
    coarse = sol.fields
    for figure, fine_max, coarse_max in (
        ("belt_strain", np.max(np.abs(f.N)) / p.EA, np.max(np.abs(coarse.N)) / p.EA),
        ("rotation", np.max(np.abs(f.phi)), np.max(np.abs(coarse.phi))),
        ("shear_angle", np.max(np.abs(f.V)) / p.GA, np.max(np.abs(coarse.V)) / p.GA),
    ):
        value = getattr(v, figure)
        assert coarse_max * (1 - 1e-9) <= value <= fine_max * (1 + 1e-9) + 1e-300, figure
        # and close to the fine maximum (the grid is 0.25° apart: a smooth maximum is
        # missed by O(grid²) of its curvature)
        assert value == pytest.approx(fine_max, rel=2e-3, abs=1e-12 * (1 + fine_max)), figure
    patch = np.abs(t) <= sol.theta_L
    p_min = float(np.min(f.pressure[patch]))
    scale = max(abs(sol.mean_pressure), abs(p_min), 1.0)
    assert v.min_contact_pressure >= p_min - 1e-9 * scale
    assert v.min_contact_pressure == pytest.approx(p_min, abs=2e-3 * scale)
    if sol.mean_pressure > 0:
        assert v.contact_pressure_ratio == pytest.approx(
            v.min_contact_pressure / sol.mean_pressure, rel=1e-12
        )
    if sol.load > 0:
        assert v.membrane_share == pytest.approx(
            (sol.load - sol.load_structural) / sol.load, rel=1e-12
        )
    assert v.theta_s_found == math.isfinite(sol.theta_s)


def check_warned(sol) -> None:
    """Each figure is inside its range (thresholds applied here, independently of the
    solver's checks) or ``sol.warnings`` and ``sol.assumption_warnings`` say so."""
    v = sol.validity
    outside = [
        k for k, limit in THRESHOLDS.items() if k != "membrane_share" and not getattr(v, k) <= limit
    ]
    if v.membrane_share > THRESHOLDS["membrane_share"] or v.membrane_share < MEMBRANE_SHARE_MIN:
        outside.append("membrane_share")
    if v.min_contact_pressure < 0:
        outside.append("min_contact_pressure")
    if sol.load <= 0:
        outside.append("load")
    if not math.isfinite(sol.theta_s):
        outside.append("theta_s_found")
    assert len(sol.assumption_warnings) == len(outside), (outside, sol.assumption_warnings)
    # every short phrase is in warnings, except those the solver's own detailed warnings
    # (negative pressure, non-positive load) already give in full
    detailed = {"min_contact_pressure": "contact pressure is negative", "load": "load is not"}
    for key in outside:
        assert any(detailed.get(key, "\0") in w for w in sol.warnings) or any(
            w in sol.warnings for w in sol.assumption_warnings
        )
    assert set(sol.warnings) >= {
        w
        for w in sol.assumption_warnings
        if "contact pressure is negative" not in w and "load is not positive" not in w
    }
    if not outside:
        assert sol.assumption_warnings == ()


@pytest.mark.parametrize("name", ["thesis-2bar", "thesis-0bar", "non-pneumatic"])
@pytest.mark.parametrize("theta", [2.0, 10.0, 20.0])
def test_figures_of_the_presets(name, theta):
    sol = solve(preset(name), theta)
    check_figures(sol)
    check_warned(sol)


def test_thesis_2bar_inflation_strain_is_the_closed_form():
    """Table 3.1: u_r0/R = R·P·b/EA = 0.3263 · 2e5 · 0.1829 / 1e7 = 1.19361e-3."""
    assert solve(preset("thesis-2bar"), 10.0).validity.inflation_strain == pytest.approx(
        0.3263 * 2e5 * 0.1829 / 1e7, rel=1e-12
    )


def test_the_issue_design_is_warned_for_its_inflation_strain():
    """Issue 22: EA = 204 kN with P·b ≈ 19.5 kN/m on R = 1.33 m stretches the belt by
    R(P·b − F_p)/EA = 12.4 % under inflation alone."""
    p = TireParams(
        EA=204000, EI=22.4, GA=10.5, K_theta=1.44e6, K_rT=7.74e6, K_rC=443000,
        F_p=456, P=99300, R=1.33, b=0.196,
    )  # fmt: skip
    sol = solve(p, 5.0)
    assert sol.validity.inflation_strain == pytest.approx(1.33 * (99300 * 0.196 - 456) / 204000)
    assert sol.validity.inflation_strain > 0.12
    assert any("inflation stretches the belt by 12.4 % of R" in w for w in sol.warnings)
    check_figures(sol)
    check_warned(sol)


def test_to_dict_is_strict_json_with_nulls():
    v = Validity(
        inflation_strain=0.0,
        belt_strain=math.inf,
        rotation=0.1,
        shear_angle=0.1,
        deflection_ratio=-0.5,
        min_contact_pressure=-1.0,
        contact_pressure_ratio=math.nan,
        load=-3.0,
        membrane_share=math.nan,
        theta_s_found=False,
    )
    d = v.to_dict()
    assert d["belt_strain"] is None and d["membrane_share"] is None
    assert d["theta_s_found"] is False and d["rotation"] == 0.1
    json.dumps(d, allow_nan=False)
    w = assumption_warnings(v)
    assert any("hoop strain" in x for x in w)  # inf is outside, not silently inside
    assert any("negative on the patch" in x for x in w)
    assert any("not positive" in x for x in w)
    assert any("θ_S" in x for x in w)
    sol = solve(preset("thesis-2bar"), 10.0)
    out = sol.to_dict()
    json.dumps(out, allow_nan=False)
    assert out["validity"]["inflation_strain"] == sol.validity.inflation_strain
    assert out["assumption_warnings"] == list(sol.assumption_warnings)


@pytest.mark.parametrize("m", [None, 6])
@pytest.mark.parametrize("name", ["non-pneumatic", "thesis-2bar", "thesis-0bar"])
def test_load_curve_points_carry_the_solves_figures(name, m):
    """A curve's figures are evaluated for all its angles at once (each region kind's
    points in one evaluation, the patches' by Chebyshev degree); a solve's alone."""
    p = preset(name)
    angles = [25.0, 2.0, 10.0, 0.5, 14.0]
    curve = load_curve(p, angles, m=m)
    assert len(curve.validity) == len(angles)
    for theta, v, w in zip(
        curve.theta_L_deg, curve.validity, curve.assumption_warnings, strict=True
    ):
        sol = solve(p, float(theta), m=m)
        # the curve's batched patch solve and warm-started switches agree to round-off
        for key, value in sol.validity.to_dict().items():
            assert getattr(v, key) == pytest.approx(value, rel=1e-9, abs=1e-12), key
        assert [x.split(" (")[0] for x in w] == [x.split(" (")[0] for x in sol.assumption_warnings]
    if name == "non-pneumatic" and m is None:
        assert not curve.assumption_warnings[2]  # FE within 2.5 % at 10° (docs/fe.md)
        assert any("deflection is" in w for w in curve.assumption_warnings[0])  # D/R at 25°


def _box_params(draw) -> TireParams:
    values = {}
    for s in parameter_specs():
        if s.name == "F_p":
            continue
        u = draw(st.floats(0.0, 1.0))
        if s.log:
            lo = s.minimum if s.minimum > 0 else s.log_floor
            # the bound itself at u = 1 (exp(log(x)) may exceed x by an ulp, which
            # TireParams rightly refuses), as studies/sampling.py's ranges do
            v = math.exp(math.log(lo) + u * math.log(s.maximum / lo))
            values[s.name] = s.maximum if u >= 1.0 else min(v, s.maximum)
        else:
            values[s.name] = s.minimum + u * (s.maximum - s.minimum)
    values["F_p"] = draw(st.floats(0.0, 1.0)) * values["P"] * values["b"]
    return TireParams(**values)


@st.composite
def box_designs(draw):
    return _box_params(draw), draw(st.floats(0.5, 20.0))


@settings(
    max_examples=12,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(box_designs())
def test_whole_box_results_are_finite_and_inside_or_warned(design):
    params, theta = design
    try:
        sol = solve(params, theta, n_theta=73)
    except ConvergenceError:
        return  # a clear error, not a result
    for name in ("deflection", "load", "load_structural", "p_star", "contact_length"):
        assert math.isfinite(getattr(sol, name)), name
    assert math.isfinite(sol.counter_deflection) and math.isfinite(sol.mean_pressure)
    v = sol.validity
    for name in ("inflation_strain", "belt_strain", "rotation", "shear_angle"):
        assert math.isfinite(getattr(v, name)) and getattr(v, name) >= 0.0, name
    assert math.isfinite(v.deflection_ratio) and math.isfinite(v.min_contact_pressure)
    assert math.isfinite(v.membrane_share) or v.load <= 0
    assert math.isfinite(v.contact_pressure_ratio) or sol.mean_pressure <= 0
    assert all(np.all(np.isfinite(getattr(sol.fields, k))) for k in ("u_r", "phi", "N", "V"))
    check_figures(sol)
    check_warned(sol)
    json.dumps(sol.to_dict(), allow_nan=False)


@pytest.mark.parametrize("name", ["thesis-2bar", "non-pneumatic"])
@pytest.mark.parametrize("n_theta", [3, 73, 1001])
def test_a_solves_figures_do_not_depend_on_its_fields_grid(name, n_theta):
    """A solve evaluates its fields' points and the figures' fixed points in one go; the
    figures are the maxima over the fixed points only (a finer fields grid, 1001 points,
    would otherwise raise them by the grid error, ~1e-5 of themselves)."""
    p = preset(name)
    ref = solve(p, 10.0).validity.to_dict()
    for key, value in solve(p, 10.0, n_theta=n_theta).validity.to_dict().items():
        assert value == pytest.approx(ref[key], rel=1e-12, abs=1e-300), key
