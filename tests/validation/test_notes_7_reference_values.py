"""Model notes §7: reference values, and the numbers the thesis quotes in its text.

The §7 table was produced by three independent solutions (the thesis's Taylor method at
50 digits, an exact m → ∞ solution and a finite-element discretization).  Each value is
checked to the digits the table gives: the tolerance is half a unit of the last digit.
"""

from __future__ import annotations

import math

import pytest

from tire2d_core import preset, solve


def _digits(text: str) -> tuple[float, float]:
    """Value and half a unit in its last printed digit."""
    value = float(text)
    decimals = len(text.split(".")[1]) if "." in text else 0
    return value, 0.5 * 10.0 ** (-decimals)


# case, θ_L [deg], law, θ_S [deg], D [mm], F [N], F_s [N], counter [mm], P* [Pa]
TABLE = [
    (
        "thesis-2bar",
        1.0,
        "bilinear",
        "30.95035",
        "2.90738",
        "443.607",
        "27.2296",
        "0.154876",
        "377.962",
    ),
    (
        "thesis-2bar",
        10.0,
        "bilinear",
        "31.67615",
        "24.14616",
        "4383.563",
        "271.1005",
        "1.522508",
        "3831.565",
    ),
    (
        "thesis-2bar",
        20.0,
        "bilinear",
        "34.10341",
        "49.07667",
        "8841.733",
        "721.8531",
        "3.903861",
        "9340.700",
    ),
    (
        "thesis-0bar",
        10.0,
        "three-region",
        "22.09454",
        "14.63636",
        "281.591",
        "452.4576",
        "0.00907",
        "8160.345",
    ),
    (
        "non-pneumatic",
        10.0,
        "bilinear",
        "46.65608",
        "22.62306",
        "1192.597",
        "1420.7304",
        "4.124545",
        "54185.274",
    ),
    (
        "non-pneumatic",
        20.0,
        "bilinear",
        "47.96221",
        "47.62891",
        "2234.503",
        "3496.2180",
        "10.008813",
        "147510.059",
    ),
]


@pytest.mark.parametrize("case,theta_L,law,theta_s,D,F,F_s,counter,p_star", TABLE)
def test_notes_7_table(case, theta_L, law, theta_s, D, F, F_s, counter, p_star):
    sol = solve(preset(case), theta_L, sidewall_law=law)
    checks = [
        ("θ_S [deg]", sol.theta_s_deg, theta_s),
        ("D [mm]", sol.deflection * 1e3, D),
        ("F [N]", sol.load, F),
        ("F_s [N]", sol.load_structural, F_s),
        ("counter-deflection [mm]", sol.counter_deflection * 1e3, counter),
        ("P* [Pa]", sol.p_star, p_star),
    ]
    for name, got, text in checks:
        want, tol = _digits(text)
        assert abs(got - want) <= tol, f"{case} {theta_L}°: {name} = {got!r}, table {text}"


def test_notes_5_thesis_0bar_bilinear_counter_deflection():
    """Notes §5: the true bilinear law changes the 0 bar counter-deflection to 0.00929 mm
    (extra sign changes near 135° and 152°), and D, F by about 1e-7 only."""
    three = solve(preset("thesis-0bar"), 10.0, sidewall_law="three-region")
    bil = solve(preset("thesis-0bar"), 10.0, sidewall_law="bilinear")
    want, tol = _digits("0.00929")
    assert abs(bil.counter_deflection * 1e3 - want) <= tol
    assert len(bil.switch_angles) == 3
    assert abs(math.degrees(bil.switch_angles[1]) - 135) < 3
    assert abs(math.degrees(bil.switch_angles[2]) - 152) < 3
    assert abs(bil.deflection / three.deflection - 1) < 1e-6
    assert abs(bil.load / three.load - 1) < 1e-6
    assert bil.region_kinds == ("contact", "compression", "tension")
    assert [r.kind for r in bil.regions] == [
        "contact",
        "compression",
        "tension",
        "compression",
        "tension",
    ]


def test_notes_7_linear_solution_thesis_2bar():
    """Without the correction (linear, at P): D = 24.17447 mm, F_s = 271.4182 N,
    N(θ_L) = 11721.09 N."""
    sol = solve(preset("thesis-2bar"), 10.0, corrected=False)
    for got, text in [
        (sol.deflection * 1e3, "24.17447"),
        (sol.load_structural, "271.4182"),
        (sol.N_edge, "11721.09"),
    ]:
        want, tol = _digits(text)
        assert abs(got - want) <= tol


def test_thesis_3_3_3_bifurcation_angle_and_radial_displacement():
    """Section 3.3.3: θ_S = 31.68° and u_r(θ_S) = 0.3904 mm (the inflated radius)."""
    sol = solve(preset("thesis-2bar"), 10.0)
    assert round(sol.theta_s_deg, 2) == 31.68
    linear = solve(preset("thesis-2bar"), 10.0, corrected=False)
    assert round(linear.u_r0 * 1e3, 4) == 0.3904


def test_thesis_3_3_4_3_total_load_4385_N():
    """Section 3.3.4.3: the total vertical load converges to 4.385 kN; notes §6 say the
    contact-area convention reproduces it "to 0.03 %" (a rounded figure: < 0.035 %)."""
    sol = solve(preset("thesis-2bar"), 10.0)
    assert abs(sol.load / 4385.0 - 1) < 3.5e-4


def test_thesis_3_5_deflections_inflated_and_deflated():
    """Section 3.5: δ = 24.1 mm inflated and 14.6 mm deflated at a 10° contact angle."""
    assert round(solve(preset("thesis-2bar"), 10.0).deflection * 1e3, 1) == 24.1
    assert round(solve(preset("thesis-0bar"), 10.0).deflection * 1e3, 1) == 14.6


def test_thesis_fig_3_17_non_pneumatic_deflection_22_6_mm():
    assert round(solve(preset("non-pneumatic"), 10.0).deflection * 1e3, 1) == 22.6


def test_thesis_2_5_15_normal_force_RbP():
    """(2.5.14)–(2.5.15): the inflated belt's hoop force N = R b P = 11.9 kN for R = 326.3 mm,
    b = 182.9 mm, P = 2 bar. The kernel's own N (its series solution at the top of the tire,
    extrapolated to θ_L → 0 from 0.25° and 0.5°) is R_i b P on the inflated ring it is solved
    on (notes §6): measured within 1.4e-6 (tested 3e-6); 11.95 kN, u_r0/R = 0.12 % above the
    thesis's R b P. The corrected N(θ_L) is that membrane force less the P* part (measured
    2e-16, tested 1e-12)."""
    p = preset("thesis-2bar")
    assert (p.R, p.b, p.P) == (0.3263, 0.1829, 2e5)  # the thesis's inputs of (2.5.15)
    N_top = [solve(p, t, n_theta=181).fields.N[-1] for t in (0.25, 0.5)]
    N0 = 2 * N_top[0] - N_top[1]  # linear in θ_L as θ_L → 0
    R_i = solve(p, 0.5).R_i
    assert N0 == pytest.approx(R_i * p.b * p.P, rel=3e-6)
    assert round(N0 / 1e3, 2) == 11.95
    sol = solve(p, 10.0)
    assert sol.N_edge == pytest.approx(sol.R_i * p.b * (p.P - sol.p_star), rel=1e-12)


def test_notes_7_mean_contact_pressure_2_09_bar():
    """Notes §7: the thesis's 'contact pressure 10 % above P' comes out ≈ 5 % (2.09 bar)."""
    sol = solve(preset("thesis-2bar"), 10.0)
    assert round(sol.mean_pressure / 1e5, 2) == 2.09
    assert sol.peak_pressure > sol.mean_pressure > preset("thesis-2bar").P


def test_notes_6_contact_area_reproduces_4385_better_than_chord():
    """Notes §6: A = b × flat patch gives the thesis's 4.385 kN to 0.03 %; b·2R sinθ_L
    would give 4.342 kN."""
    sol = solve(preset("thesis-2bar"), 10.0)
    p = preset("thesis-2bar")
    chord = 2 * p.b * sol.R_i * math.sin(sol.theta_L)
    F_chord = sol.load_structural + (p.P - sol.p_star) * chord
    assert round(F_chord / 1e3, 3) == 4.342
    assert abs(sol.load / 4385 - 1) < abs(F_chord / 4385 - 1)


def test_notes_6_theta_s_independent_of_P_b_Fp():
    """Notes §6: θ_S does not depend on P, b or F_p (the structural pressure P_s, the
    width and the pre-tension enter only through the scale of the solution, once the ring
    radius R_i = R + R²(P b − F_p)/EA is fixed)."""
    base = solve(preset("thesis-2bar"), 10.0)
    linear = solve(preset("thesis-2bar"), 10.0, corrected=False)
    assert linear.theta_s == pytest.approx(base.theta_s, abs=1e-12)
    p = preset("thesis-2bar")
    load = p.P * p.b - p.F_p  # keeps R_i
    for b, F_p in [(0.25, 0.0), (0.5, 1e4), (0.1829, 2e4)]:
        other = solve(p.replace(b=b, F_p=F_p, P=(load + F_p) / b), 10.0)
        assert other.R_i == pytest.approx(base.R_i, rel=1e-15)
        assert other.theta_s == pytest.approx(base.theta_s, abs=1e-10), (b, F_p)
