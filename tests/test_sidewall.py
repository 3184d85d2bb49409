"""Unit tests of tire2d_core.sidewall (thesis section 2.1): analytic facts, stated tolerances."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tire2d_core import sidewall as sw

P2 = 2.0e5  # 2 bar [Pa]


# ------------------------------------------------------------------------------------ geometry


@pytest.mark.parametrize("L, W", [(0.09, 0.02), (0.05, 0.01), (0.09, 0.045), (0.06, 0.05)])
def test_arctan_form_equals_printed_arccos_form_of_2_1_2(L, W):
    R, theta = sw.sidewall_geometry(L, W)
    theta_printed = 2.0 * np.arccos((L**2 - 4 * W**2) / (L**2 + 4 * W**2))
    assert theta == pytest.approx(theta_printed, rel=1e-13)
    assert R == pytest.approx((L**2 + 4 * W**2) / (8 * W), rel=1e-15)
    # chord from radius and angle closes the circle: L = 2 R sin(θ/2)
    assert 2 * R * math.sin(theta / 2) == pytest.approx(L, rel=1e-13)


def test_half_circle_geometry():
    R, theta = sw.sidewall_geometry(0.08, 0.04)
    assert R == pytest.approx(0.04, rel=1e-15)
    assert theta == pytest.approx(math.pi, rel=1e-15)
    assert sw.sidewall_arc_length(0.08, 0.04) == pytest.approx(0.04 * math.pi, rel=1e-15)


def test_arc_length_tends_to_chord_for_flat_sidewall():
    # s = L (1 + 8/3 (W/L)² + ...) for W ≪ L
    L, W = 0.09, 1e-6
    s = sw.sidewall_arc_length(L, W)
    assert s - L == pytest.approx(8.0 / 3.0 * W**2 / L, rel=1e-6)


# ------------------------------------------------------------------------ deformed membrane


def test_solved_W1_preserves_arc_length_across_the_whole_range():
    lo, hi = sw.membrane_displacement_range()
    d = np.linspace(lo, hi, 2001)[1:-1]
    L1, W1, R1, theta1 = sw.deformed_sidewall(d)
    s0 = sw.sidewall_arc_length(0.09, 0.02)
    # (2.1.1) with R, θ from the printed (2.1.2): tolerance 1e-12 relative
    theta_printed = 2.0 * np.arccos((L1**2 - 4 * W1**2) / (L1**2 + 4 * W1**2))
    ok = np.abs(np.cos(theta_printed / 2)) < 0.999  # arccos is ill-conditioned near ±1
    np.testing.assert_allclose(R1[ok] * theta_printed[ok], s0, rtol=1e-12)
    np.testing.assert_allclose(R1 * theta1, s0, rtol=1e-12)
    np.testing.assert_allclose(L1, 0.09 + d, rtol=0, atol=1e-17)  # (2.1.3)


@settings(max_examples=60, deadline=None)
@given(
    L=st.floats(0.01, 0.3),
    w_over_l=st.floats(0.02, 2.0),
    frac=st.floats(0.001, 0.999),
)
def test_arc_length_preserved_for_any_geometry(L, w_over_l, frac):
    W = w_over_l * L
    lo, hi = sw.membrane_displacement_range(L, W)
    d = lo + frac * (hi - lo)
    L1, W1, R1, theta1 = sw.deformed_sidewall(d, L, W)
    assert R1 * theta1 == pytest.approx(sw.sidewall_arc_length(L, W), rel=1e-12)
    assert W1 > 0


def test_zero_displacement_returns_inflated_shape():
    L1, W1, R1, theta1 = sw.deformed_sidewall(0.0)
    assert L1 == 0.09
    assert W1 == pytest.approx(0.02, rel=1e-14)


# ------------------------------------------------------------------------------ radial load


@pytest.mark.parametrize("L, W", [(0.09, 0.02), (0.12, 0.015), (0.07, 0.03), (0.05, 0.04)])
@pytest.mark.parametrize("P", [1.0e5, 2.5e5])
def test_load_at_zero_displacement_is_closed_form(L, W, P):
    expected = P * (L**2 - 4 * W**2) / (8 * W)
    assert sw.membrane_radial_load(0.0, P, L, W) == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("L, W", [(0.09, 0.02), (0.12, 0.015), (0.05, 0.04)])
def test_load_is_zero_exactly_at_half_circle(L, W):
    d_half = sw.half_circle_displacement(L, W)
    L1, W1, _, theta1 = sw.deformed_sidewall(d_half, L, W)
    assert L1 == pytest.approx(2 * W1, rel=1e-12)
    assert theta1 == pytest.approx(math.pi, rel=1e-12)
    F = sw.membrane_radial_load(d_half, P2, L, W)
    assert abs(F) < 1e-10 * P2 * L  # ≈ 0 to round-off relative to the scale P·L
    # sign change across it: compression beyond the half circle pushes the belt outward
    assert (
        sw.membrane_radial_load(d_half - 1e-4, P2, L, W)
        < 0
        < sw.membrane_radial_load(d_half + 1e-4, P2, L, W)
    )


def test_load_increases_monotonically_above_the_minimum():
    lo, hi = sw.membrane_displacement_range()
    d_min = sw.minimum_load_displacement()
    d = np.linspace(d_min, hi, 4001)[1:-1]
    F = sw.membrane_radial_load(d, P2)
    assert np.all(np.diff(F) > 0)
    # and the curve is convex there (tangent stiffness rises towards tension)
    assert np.all(np.diff(F, 2) > -1e-9 * np.abs(F[1:-1]).max())
    # below the minimum (sidewall nearly a closed circle) it decreases again
    d_low = np.linspace(lo, d_min, 201)[1:-1]
    assert np.all(np.diff(sw.membrane_normalized_load(d_low)) < 0)


def test_minimum_load_location_solves_x_tan_x_equals_minus_one():
    d_min = sw.minimum_load_displacement()
    _, _, _, theta1 = sw.deformed_sidewall(d_min)
    x = theta1 / 2
    assert x * math.tan(x) == pytest.approx(-1.0, rel=1e-10)
    h = 1e-5
    f = [sw.membrane_normalized_load(d_min + k * h) for k in (-1, 0, 1)]
    assert f[1] < f[0] and f[1] < f[2]


def test_load_grows_without_bound_as_cords_straighten():
    s0 = sw.sidewall_arc_length(0.09, 0.02)
    hi = sw.membrane_displacement_range()[1]
    eps = np.array([1e-3, 1e-5, 1e-7, 1e-9])
    F = sw.membrane_radial_load(hi - eps * s0, P2)
    assert np.all(np.diff(F) > 0)
    assert F[-1] > 1e3 * sw.membrane_radial_load(0.0, P2)
    # asymptote: s - L1 ≈ 8 W1²/(3 L1)  =>  F ≈ P s² / (8 sqrt(3 s (s - L1) / 8))
    asym = P2 * s0**2 / (8 * np.sqrt(3 * s0 * (eps * s0) / 8))
    np.testing.assert_allclose(F[1:], asym[1:], rtol=1e-4)


def test_normalized_load_is_load_over_pressure():
    d = np.linspace(-0.03, 0.005, 7)
    np.testing.assert_allclose(
        sw.membrane_radial_load(d, P2) / P2, sw.membrane_normalized_load(d), rtol=1e-15
    )
    assert np.all(sw.membrane_radial_load(d, 0.0) == 0.0)


def test_vectorized_shapes():
    d = np.zeros((2, 3))
    assert sw.membrane_radial_load(d, P2).shape == (2, 3)
    assert isinstance(sw.membrane_radial_load(0.001, P2), float)


# -------------------------------------------------------------------------------- validation


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(displacement=0.0, P=-1.0), "P"),
        (dict(displacement=0.0, P=float("nan")), "P"),
        (dict(displacement=0.0, P=P2, L=0.0), "L"),
        (dict(displacement=0.0, P=P2, L=-0.09), "L"),
        (dict(displacement=0.0, P=P2, W=0.0), "W"),
        (dict(displacement=0.0, P=P2, W=float("inf")), "W"),
        (dict(displacement=float("nan"), P=P2), "displacement"),
        (dict(displacement=0.0115, P=P2), "displacement"),
        (dict(displacement=[0.0, -0.09], P=P2), "displacement"),
    ],
)
def test_bad_inputs_raise_value_error_naming_parameter(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} .*allowed range"):
        sw.membrane_radial_load(**kwargs)


def test_displacement_error_gives_the_allowed_interval():
    lo, hi = sw.membrane_displacement_range()
    with pytest.raises(ValueError, match=rf"\({lo:g}, {hi:g}\) m"):
        sw.deformed_sidewall(hi)


# ------------------------------------------------------------------------------ bilinear fit


@pytest.mark.parametrize(
    "K_rT, K_rC, F_p", [(1e6, 3e5, 8125.0), (1e5, 0.0, 0.0), (2e6, 5e4, -300.0)]
)
def test_fit_bilinear_recovers_synthetic_coefficients(K_rT, K_rC, F_p):
    d = np.linspace(-0.03, 0.006, 37)
    F = F_p + K_rT * np.maximum(d, 0) + K_rC * np.minimum(d, 0)
    fit = sw.fit_bilinear(d, F)
    scale = max(abs(K_rT), abs(K_rC)) * 0.03 + abs(F_p)
    assert fit.K_rT == pytest.approx(K_rT, rel=1e-10, abs=1e-10 * scale / 0.006)
    assert fit.K_rC == pytest.approx(K_rC, rel=1e-10, abs=1e-10 * scale / 0.03)
    assert fit.F_p == pytest.approx(F_p, rel=1e-10, abs=1e-10 * scale)
    np.testing.assert_allclose(fit.load(d), F, rtol=0, atol=1e-10 * scale)
    pinned = sw.fit_bilinear(d, F, F_p=F_p)
    assert pinned.F_p == F_p
    assert pinned.K_rT == pytest.approx(K_rT, rel=1e-10, abs=1e-6)
    assert pinned.K_rC == pytest.approx(K_rC, rel=1e-10, abs=1e-6)


def test_bilinear_law_is_continuous_at_zero():
    fit = sw.BilinearSidewall(K_rT=1e6, K_rC=3e5, F_p=8125.0)
    assert fit.load(0.0) == 8125.0
    assert fit.load(1e-12) == pytest.approx(8125.0, abs=1e-5)
    assert fit.load(-1e-12) == pytest.approx(8125.0, abs=1e-6)
    assert fit.load([0.001, -0.001]) == pytest.approx([9125.0, 7825.0], rel=1e-14)
    assert fit.F_p_star(0.002) == pytest.approx(8125.0 - 600.0, rel=1e-14)  # (2.1.10)


def test_fit_bilinear_frozen():
    fit = sw.BilinearSidewall(1.0, 2.0, 3.0)
    with pytest.raises(AttributeError):
        fit.K_rT = 5.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "d, F, match",
    [
        ([0.001, 0.002, 0.003], [1.0, 2.0, 3.0], "displacement"),
        ([-0.001, 0.001], [1.0, 2.0], "displacement"),
        ([-0.001, 0.0, 0.001], [1.0, 2.0], "displacement and load"),
        ([-0.001, 0.0, 0.001], [1.0, float("nan"), 3.0], "load"),
    ],
)
def test_fit_bilinear_bad_inputs(d, F, match):
    with pytest.raises(ValueError, match=match):
        sw.fit_bilinear(d, F)


# ------------------------------------------------------------------------------ characterize


def test_characterize_default_range_and_pinned_F_p():
    c = sw.characterize_sidewall(P2)
    lo, hi = sw.default_displacement_range()
    assert c.displacement[0] == lo and c.displacement[-1] == hi
    assert lo < sw.half_circle_displacement() < 0 < hi < sw.membrane_displacement_range()[1]
    assert c.fit.F_p == pytest.approx(P2 * (0.09**2 - 4 * 0.02**2) / (8 * 0.02), rel=1e-15)
    np.testing.assert_allclose(c.load, P2 * c.normalized_load, rtol=1e-15)
    with pytest.raises(ValueError):
        c.load[0] = 1.0  # read-only curve


def test_characterize_free_fit_is_a_better_least_squares_fit():
    pinned = sw.characterize_sidewall(P2)
    free = sw.characterize_sidewall(P2, fix_F_p=False)
    r_pinned = np.sum((pinned.fit.load(pinned.displacement) - pinned.load) ** 2)
    r_free = np.sum((free.fit.load(free.displacement) - free.load) ** 2)
    assert r_free <= r_pinned


def test_characterize_scales_linearly_with_pressure():
    a = sw.characterize_sidewall(1e5).fit
    b = sw.characterize_sidewall(3e5).fit
    assert b.K_rT == pytest.approx(3 * a.K_rT, rel=1e-12)
    assert b.K_rC == pytest.approx(3 * a.K_rC, rel=1e-12)
    assert b.F_p == pytest.approx(3 * a.F_p, rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(P=-1.0), "P"),
        (dict(P=P2, L=0.0), "L"),
        (dict(P=P2, W=-0.01), "W"),
        (dict(P=P2, n=2), "n"),
        (dict(P=P2, displacement_range=(0.001, 0.005)), "displacement_range"),
        (dict(P=P2, displacement_range=(-0.02, 0.02)), "displacement_range"),
        (dict(P=P2, displacement_range=(-0.02, float("nan"))), "displacement_range"),
    ],
)
def test_characterize_bad_inputs(kwargs, name):
    with pytest.raises(ValueError, match=rf"^{name} "):
        sw.characterize_sidewall(**kwargs)


# ------------------------------------------------------------------ circumferential direction

SW, K_RT, F_P, B = 0.09, 1.0e6, 8125.0, 0.1829


def test_cord_loads_at_zero_rotation():
    q_r, q_t = sw.cord_loads_exact(0.0, SW, K_RT, F_P, B)
    assert q_r == pytest.approx(-F_P / B, rel=1e-15)
    assert q_t == 0.0


def test_cord_load_components_recombine():
    u = np.linspace(-0.02, 0.02, 9)
    q_r, q_t = sw.cord_loads_exact(u, SW, K_RT, F_P, B)
    q_c = sw.cord_load(u, SW, K_RT, F_P, B)
    np.testing.assert_allclose(np.hypot(q_r, q_t), np.abs(q_c), rtol=1e-14)
    np.testing.assert_allclose(q_t / q_r, u / SW, rtol=1e-14)  # cord along (u, SW)


def test_small_rotation_expansion_error_orders():
    u = 0.004 / 2.0 ** np.arange(5)
    ex_r, ex_t = sw.cord_loads_exact(u, SW, K_RT, F_P, B)
    ap_r, ap_t = sw.cord_loads_small_rotation(u, SW, K_RT, F_P, B)
    err_t = np.abs(ex_t - ap_t)
    err_r = np.abs(ex_r - ap_r)
    # q_θ: O(u³) -> ratio 8 when u halves; q_r: O(u⁴) -> ratio 16
    np.testing.assert_allclose(err_t[:-1] / err_t[1:], 8.0, rtol=0.01)
    np.testing.assert_allclose(err_r[:-2] / err_r[1:-1], 16.0, rtol=0.01)
    # and the leading q_θ error coefficient is (F_p - K_rT SW) u³ / (2 b SW³)
    lead = (F_P - K_RT * SW) * u**3 / (2 * B * SW**3)
    np.testing.assert_allclose(ex_t - ap_t, lead, rtol=0.01)


def test_k_theta_torque_round_trip():
    T = np.array([-50.0, 10.0, 123.4])
    u = np.array([-0.001, 0.0005, 0.003])
    K = sw.k_theta_from_torque(T, 0.3263, u)
    np.testing.assert_allclose(sw.torque_from_k_theta(K, 0.3263, u), T, rtol=1e-14)
    assert sw.k_theta_from_torque(2 * math.pi * 0.5**2 * 0.01, 0.5, 0.01) == pytest.approx(1.0)


def test_k_theta_pressure_relations():
    C = sw.pressure_coefficient(F_P, P2, SW)
    assert C == pytest.approx(F_P / (P2 * SW), rel=1e-15)
    # the pressure part C P of K_θ is the first-order q_θ stiffness F_p/SW of (2.1.19)
    _, q_t = sw.cord_loads_small_rotation(1e-3, SW, K_RT, F_P, B)
    assert C * P2 == pytest.approx(-q_t * B / 1e-3, rel=1e-14)
    P = np.array([0.0, 1e5, 2e5, 3e5])
    K = sw.k_theta_from_pressure(P, C, 3e4)
    np.testing.assert_allclose(K, C * P + 3e4, rtol=1e-15)
    C_fit, D_fit = sw.fit_k_theta_vs_pressure(P, K)
    assert C_fit == pytest.approx(C, rel=1e-10)
    assert D_fit == pytest.approx(3e4, rel=1e-10)


@pytest.mark.parametrize(
    "func, args, name",
    [
        (sw.pressure_coefficient, (F_P, 0.0, SW), "P"),
        (sw.pressure_coefficient, (F_P, P2, 0.0), "SW"),
        (sw.pressure_coefficient, (-1.0, P2, SW), "F_p"),
        (sw.k_theta_from_torque, (1.0, 0.0, 0.001), "R"),
        (sw.k_theta_from_torque, (1.0, 0.3, 0.0), "u_theta0"),
        (sw.k_theta_from_torque, (float("nan"), 0.3, 0.001), "torque"),
        (sw.torque_from_k_theta, (1.0, -0.3, 0.001), "R"),
        (sw.k_theta_from_pressure, (-1.0, 0.4, 0.0), "P"),
        (sw.k_theta_from_pressure, (1.0, -0.4, 0.0), "C"),
        (sw.k_theta_from_pressure, (1.0, 0.4, float("inf")), "D"),
        (sw.cord_loads_exact, (0.001, 0.0, K_RT, F_P, B), "SW"),
        (sw.cord_loads_exact, (0.001, SW, -1.0, F_P, B), "K_rT"),
        (sw.cord_loads_small_rotation, (0.001, SW, K_RT, F_P, 0.0), "b"),
        (sw.cord_load, (float("inf"), SW, K_RT, F_P, B), "u_theta0"),
        (sw.sidewall_geometry, (0.09, -0.02), "W"),
        (sw.half_circle_displacement, (float("nan"), 0.02), "L"),
    ],
)
def test_circumferential_bad_inputs(func, args, name):
    with pytest.raises(ValueError, match=rf"^{name} .*allowed range"):
        func(*args)


def test_solved_W1_matches_a_scalar_root_search_of_the_printed_2_1_5():
    """The all-points bisection against brentq on (2.1.5) as printed (arccos form), point by
    point, from the collapsed chord to nearly straight cords."""
    from scipy.optimize import brentq

    L0, W0 = 0.09, 0.02
    lhs = (L0**2 + 4 * W0**2) / W0 * math.acos((L0**2 - 4 * W0**2) / (L0**2 + 4 * W0**2))
    lo, hi = sw.membrane_displacement_range(L0, W0)
    d = np.r_[np.linspace(0.95 * lo, 0.95 * hi, 41), 0.999 * hi]
    _, W1, _, _ = sw.deformed_sidewall(d, L0, W0)
    for di, wi in zip(d, W1, strict=True):
        L1 = L0 + di

        def f(W, L1=L1):
            c = (L1**2 - 4 * W**2) / (L1**2 + 4 * W**2)
            return (L1**2 + 4 * W**2) / W * math.acos(c) - lhs  # (2.1.5)

        ref = brentq(f, 1e-9, 0.2, xtol=1e-18, rtol=1e-15)
        assert wi == pytest.approx(ref, rel=1e-10), di
