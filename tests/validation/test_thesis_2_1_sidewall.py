"""Validation of tire2d_core.sidewall against the cases of thesis section 2.1.

Reference sidewall (2.1.8): L = 90 mm, W = 20 mm; Fig. 2.2 plots F/P against u_r − u_r0.
Independent checks solve the printed (2.1.5) with mpmath at 40 digits.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

from tire2d_core import sidewall as sw

L0, W0 = 0.090, 0.020  # (2.1.8) [m]
P_2BAR = 2.0e5  # [Pa]


def _mp_solve_2_1_5(delta: float) -> mp.mpf:
    """W1 from (2.1.5) exactly as printed (arccos form), at 40 digits."""
    with mp.workdps(40):
        L, W, d = mp.mpf(L0), mp.mpf(W0), mp.mpf(delta)

        def side(L_, W_):
            return (L_**2 + 4 * W_**2) / W_ * mp.acos((L_**2 - 4 * W_**2) / (L_**2 + 4 * W_**2))

        lhs = side(L, W)
        return (
            mp.findroot(lambda dW: side(L + d, W + dW) - lhs, (-0.019, 0.05), solver="anderson") + W
        )


def test_fig_2_1_reference_sidewall_L90_W20_geometry_2_1_2():
    R, theta = sw.sidewall_geometry(L0, W0)
    assert R == pytest.approx(0.060625, rel=1e-15)  # (8100 + 1600)/160 mm
    assert theta == pytest.approx(2 * math.acos(6500 / 9700), rel=1e-14)
    assert sw.sidewall_arc_length(L0, W0) == pytest.approx(0.060625 * theta, rel=1e-15)


@pytest.mark.parametrize("delta", [-0.035, -0.02543, -0.01, 0.003, 0.0095])
def test_eq_2_1_5_reference_sidewall_L90_W20_W1_matches_mpmath(delta):
    W1_ref = float(_mp_solve_2_1_5(delta))
    _, W1, _, _ = sw.deformed_sidewall(delta, L0, W0)
    assert W1 == pytest.approx(W1_ref, rel=1e-12)
    L1 = L0 + delta
    F_ref = P_2BAR * (L1**2 - 4 * W1_ref**2) / (8 * W1_ref)  # (2.1.6)-(2.1.7)
    assert sw.membrane_radial_load(delta, P_2BAR) == pytest.approx(F_ref, rel=1e-11, abs=1e-9)


def test_fig_2_2_reference_sidewall_L90_W20_positive_load_at_zero_displacement():
    # "a non-zero positive load at zero displacement": F_p/P = (L² − 4W²)/(8W) = 40.625 mm
    assert sw.membrane_normalized_load(0.0) == pytest.approx(0.040625, rel=1e-14)
    assert sw.membrane_radial_load(0.0, P_2BAR) == pytest.approx(8125.0, rel=1e-14)


def test_fig_2_2_reference_sidewall_L90_W20_crosses_zero_at_half_circle():
    # "the load crossing the horizontal axis ... occurs when L = 2W"
    s0 = sw.sidewall_arc_length(L0, W0)
    d_half = 2 * s0 / math.pi - L0
    assert sw.half_circle_displacement() == pytest.approx(d_half, rel=1e-15)
    assert d_half == pytest.approx(-0.0254344, abs=1e-7)
    assert abs(sw.membrane_normalized_load(d_half)) < 1e-14
    assert (
        sw.membrane_normalized_load(d_half - 1e-3) < 0 < sw.membrane_normalized_load(d_half + 1e-3)
    )


def test_fig_2_2_reference_sidewall_L90_W20_monotone_and_unbounded_in_tension():
    lo, hi = sw.membrane_displacement_range()
    assert lo == -L0
    assert hi == pytest.approx(sw.sidewall_arc_length(L0, W0) - L0, rel=1e-15)
    assert hi == pytest.approx(0.0114194, abs=1e-7)  # 11.4 mm of slack
    d = np.linspace(-0.045, hi - 1e-9, 3001)
    F = sw.membrane_normalized_load(d)
    assert np.all(np.diff(F) > 0)
    assert F[-1] > 100.0  # F/P > 100 m, i.e. > 2e7 N/m at 2 bar
    with pytest.raises(ValueError, match="displacement"):
        sw.membrane_normalized_load(hi)


def test_fig_2_2_reference_sidewall_L90_W20_tension_much_stiffer_than_compression():
    # "the sidewall being significantly stiffer in tension than in compression"
    h = 1e-6

    def slope(d):
        return (sw.membrane_radial_load(d + h, P_2BAR) - sw.membrane_radial_load(d - h, P_2BAR)) / (
            2 * h
        )

    assert slope(0.005) > 9 * slope(-0.025)  # tangent stiffness ratio 9.5
    fit = sw.characterize_sidewall(P_2BAR).fit
    assert fit.K_rT > 3 * fit.K_rC
    free = sw.characterize_sidewall(P_2BAR, fix_F_p=False).fit
    assert free.K_rT > 5 * free.K_rC


def test_eq_2_1_9_bilinear_fit_reference_sidewall_L90_W20_at_2bar():
    """The default characterization (401 equally spaced samples from 1.5 × the half-circle
    displacement to half the slack, F_p pinned at (2.1.7)'s 8125 N/m) against the same fit
    done here: samples from (2.1.5) solved with mpmath, and the least squares in closed form
    (with F_p fixed the two sides decouple: K = Σ Δ (F − F_p) / Σ Δ² over each side).
    Measured agreement 3.6e-15 (tested 1e-13); K_r^T = 972.4 kPa, K_r^C = 307.6 kPa."""
    c = sw.characterize_sidewall(P_2BAR)
    R0 = (L0**2 + 4 * W0**2) / (8 * W0)  # (2.1.2)
    s0 = R0 * 2 * math.acos((L0**2 - 4 * W0**2) / (L0**2 + 4 * W0**2))
    lo, hi = 1.5 * (2 * s0 / math.pi - L0), 0.5 * (s0 - L0)
    assert sw.default_displacement_range() == pytest.approx((lo, hi), rel=1e-14)
    d = np.linspace(lo, hi, 401)
    W1 = np.array([float(_mp_solve_2_1_5(x)) for x in d])
    F = P_2BAR * ((L0 + d) ** 2 - 4 * W1**2) / (8 * W1)  # (2.1.6)-(2.1.7)
    F_p = P_2BAR * (L0**2 - 4 * W0**2) / (8 * W0)
    assert F_p == 8125.0 and c.fit.F_p == pytest.approx(F_p, rel=1e-14)
    side = {"T": d > 0, "C": d < 0}
    K = {k: np.sum(d[m] * (F[m] - F_p)) / np.sum(d[m] ** 2) for k, m in side.items()}
    # round-off level (measured 3.6e-15, 4.4e-16); 1e-13 leaves room for summation order
    assert c.fit.K_rT == pytest.approx(K["T"], rel=1e-13)
    assert c.fit.K_rC == pytest.approx(K["C"], rel=1e-13)
    # the bilinear law passes through the inflated state and brackets the curve's tangent
    assert c.fit.load(0.0) == pytest.approx(sw.membrane_radial_load(0.0, P_2BAR), rel=1e-14)
    assert c.fit.K_rC < 3.5513 * P_2BAR < c.fit.K_rT  # dF/dΔ at 0 = 3.5513 P


def test_eq_2_1_19_small_rotation_reference_sidewall_2bar():
    # SW = L0 (end-to-end distance), F_p and K_rT from the 2 bar characterization
    fit = sw.characterize_sidewall(P_2BAR).fit
    b = 0.1829
    u = 0.002 / 2.0 ** np.arange(4)
    ex_r, ex_t = sw.cord_loads_exact(u, L0, fit.K_rT, fit.F_p, b)
    ap_r, ap_t = sw.cord_loads_small_rotation(u, L0, fit.K_rT, fit.F_p, b)
    e_t = np.abs(ex_t - ap_t)
    e_r = np.abs(ex_r - ap_r)
    np.testing.assert_allclose(e_t[:-1] / e_t[1:], 8.0, rtol=0.01)
    np.testing.assert_allclose(e_r[:-1] / e_r[1:], 16.0, rtol=0.01)
    # within a linear context q_r does not change: second order is tiny at u = 0.25 mm
    assert abs(ex_r[-1] + fit.F_p / b) < 1e-4 * fit.F_p / b


def test_eq_2_1_20_to_2_1_22_k_theta_from_torque_tests_at_several_pressures():
    # Membrane F_p is proportional to P, so C = F_p/(P SW) (2.1.21) is pressure independent
    # and K_θ = C P + D (2.1.20) is a straight line; recover it from synthetic torque tests.
    SW, R, D = L0, 0.3263, 6.0e4
    C1 = sw.pressure_coefficient(sw.characterize_sidewall(1e5).fit.F_p, 1e5, SW)
    C2 = sw.pressure_coefficient(sw.characterize_sidewall(P_2BAR).fit.F_p, P_2BAR, SW)
    assert C1 == pytest.approx(C2, rel=1e-14)
    assert C2 == pytest.approx(0.040625 / 0.090, rel=1e-14)
    P = np.array([0.0, 1e5, 2e5, 2.5e5])
    u = 0.001
    torque = sw.torque_from_k_theta(sw.k_theta_from_pressure(P, C2, D), R, u)
    K = sw.k_theta_from_torque(torque, R, u)  # (2.1.22)
    C_fit, D_fit = sw.fit_k_theta_vs_pressure(P, K)
    assert C_fit == pytest.approx(C2, rel=1e-10)
    assert D_fit == pytest.approx(D, rel=1e-10)
    # "one can easily calculate the value of F_p": F_p = C P SW
    assert C_fit * P_2BAR * SW == pytest.approx(8125.0, rel=1e-10)
