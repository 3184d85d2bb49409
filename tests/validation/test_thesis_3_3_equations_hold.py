"""Thesis section 3.3: the solution satisfies its equations, region by region.

Figures 3.1–3.3 plot the residuals of the governing equations (3.2.1) in the contact,
compression-support and tension-support regions; 3.3.3 shows symmetry and continuity; the
bifurcation angle satisfies u_r(θ_S) = u_r0 (2.5.11); (2.5.12) is vertical equilibrium of
the contact region.  The residuals here are computed independently of the solver's
formulation: from the dimensional fields at θ ± h (fourth-order central differences of
:func:`tire2d_core.fields_at`), in the thesis's own equations with the misprints fixed
(notes §2: (2.2.20) resultants, R b in (3.2.1)).  As in the thesis these checks are of the
structural (linear) solution, before the P* superposition.
"""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core import fields_at, preset, solve

H = 1e-4  # finite-difference step [rad]
CASES = [
    ("thesis-2bar", 10.0),
    ("thesis-2bar", 20.0),
    ("thesis-0bar", 10.0),
    ("non-pneumatic", 10.0),
    ("thesis-2bar", 1.0),
]


def _derivatives(sol, theta):
    f = [fields_at(sol, theta + k * H) for k in (-2, -1, 0, 1, 2)]
    names = ("u_r", "u_theta", "phi", "N", "V", "M")
    val = {n: getattr(f[2], n) for n in names}
    der = {
        n: (getattr(f[0], n) - 8 * getattr(f[1], n) + 8 * getattr(f[3], n) - getattr(f[4], n))
        / (12 * H)
        for n in names
    }
    return f[2], val, der


def _residuals(sol, theta, kind):
    p = sol.params
    R, b = sol.R_i, p.b
    K_r = p.K_rT if kind == "tension" else p.K_rC
    fld, y, d = _derivatives(sol, theta)
    pr = fld.pressure if kind == "contact" else 0.0 * theta
    # sidewall (notes §3) + ground (notes §4) loads per unit belt area
    q_r = p.P - p.F_p / b - K_r * (y["u_r"] - sol.u_r0) / b - pr * np.cos(theta)
    q_t = -p.K_theta * y["u_theta"] / b + pr * np.sin(theta)
    EA, EI, GA = p.EA, p.EI, p.GA
    eqs = {
        # (3.2.1) with R b (notes §2)
        "N' + V = -R b q_theta": (d["N"] + y["V"] + R * b * q_t, np.abs(y["N"]).max()),
        "N - V' = R b q_r": (y["N"] - d["V"] - R * b * q_r, np.abs(y["N"]).max()),
        "M' = R V": (d["M"] - R * y["V"], R * np.abs(y["V"]).max()),
        # (2.2.20) resultants in terms of displacements
        "N = EA(u_t' + u_r)/R": (y["N"] - EA * (d["u_theta"] + y["u_r"]) / R, np.abs(y["N"]).max()),
        "V = GA(u_r' - u_t + R phi)/R": (
            y["V"] - GA * (d["u_r"] - y["u_theta"] + R * y["phi"]) / R,
            np.abs(y["V"]).max(),
        ),
        "M = EI phi'/R": (y["M"] - EI * d["phi"] / R, np.abs(y["M"]).max()),
    }
    return eqs


def _region_points(sol, kind, n=9):
    out = []
    for r in sol.regions:
        if r.kind == kind and r.end - r.start > 10 * H:
            out.append(np.linspace(r.start + 3 * H, r.end - 3 * H, n))
    return np.concatenate(out)


@pytest.mark.parametrize("case,theta_L", CASES)
@pytest.mark.parametrize("kind", ["contact", "compression", "tension"])
def test_fig_3_1_to_3_3_governing_equations_in_each_region(case, theta_L, kind):
    sol = solve(preset(case), theta_L, corrected=False)
    theta = _region_points(sol, kind)
    for name, (res, scale) in _residuals(sol, theta, kind).items():
        # finite-difference truncation H⁴·y⁽⁵⁾ and round-off ε/H bound the residual
        assert np.abs(res).max() <= 1e-7 * scale, f"{case} {kind}: {name}"


@pytest.mark.parametrize("case,theta_L", CASES)
def test_fig_3_6_3_7_continuity_at_theta_L_and_theta_S(case, theta_L):
    """Displacements, rotation, N, V, M continuous at every region boundary (C⁰)."""
    sol = solve(preset(case), theta_L, corrected=False)
    eps = 1e-11
    bounds = [sol.theta_L] + list(sol.switch_angles)
    grid = sol.fields
    for t in bounds:
        left, right = fields_at(sol, [t - eps]), fields_at(sol, [t + eps])
        for name in ("u_r", "u_theta", "phi", "N", "V", "M"):
            a, c = getattr(left, name)[0], getattr(right, name)[0]
            y = getattr(grid, name)
            slope = np.abs(np.gradient(y, grid.theta)).max()
            # a jump is anything beyond round-off and the change over the 2ε gap
            tol = 1e-11 * np.abs(y).max() + 4 * eps * slope
            assert abs(a - c) <= tol, f"{case}: {name} jumps at {np.degrees(t)}°"


@pytest.mark.parametrize("case,theta_L", CASES)
def test_fig_3_6_displacements_C1_at_boundaries(case, theta_L):
    """Section 3.3.3: the displacements are C¹ continuous."""
    sol = solve(preset(case), theta_L, corrected=False)
    h = 1e-6
    for t in [sol.theta_L] + list(sol.switch_angles):
        f = fields_at(sol, [t - 2 * h, t - h, t, t + h, t + 2 * h])
        for name in ("u_r", "u_theta"):
            v = getattr(f, name)
            left = (3 * v[2] - 4 * v[1] + v[0]) / (2 * h)
            right = (-3 * v[2] + 4 * v[3] - v[4]) / (2 * h)
            scale = np.abs(getattr(sol.fields, name)).max()
            assert abs(left - right) <= 1e-5 * scale, f"{case}: {name}′ at {np.degrees(t)}°"


@pytest.mark.parametrize("case,theta_L", CASES)
def test_eq_2_5_4_symmetry_at_0_and_pi(case, theta_L):
    """u_θ, φ and V vanish at the centre of contact and at the top; fields are even/odd."""
    sol = solve(preset(case), theta_L)
    f = fields_at(sol, [0.0, np.pi])
    scale = {n: np.abs(getattr(sol.fields, n)).max() for n in ("u_theta", "phi", "V")}
    for name in ("u_theta", "phi", "V"):
        assert np.abs(getattr(f, name)).max() <= 1e-10 * scale[name], name
    t = np.linspace(0.01, 3.1, 37)
    plus, minus = fields_at(sol, t), fields_at(sol, -t)
    for name, parity in [
        ("u_r", 1),
        ("u_theta", -1),
        ("phi", -1),
        ("N", 1),
        ("V", -1),
        ("M", 1),
        ("pressure", 1),
    ]:
        np.testing.assert_allclose(
            getattr(minus, name),
            parity * getattr(plus, name),
            rtol=0,
            atol=1e-12 * (1 + np.abs(getattr(plus, name)).max()),
        )


@pytest.mark.parametrize("case,theta_L", CASES)
@pytest.mark.parametrize("law", ["bilinear", "three-region"])
def test_eq_2_5_11_u_r_equals_u_r0_at_theta_S(case, theta_L, law):
    sol = solve(preset(case), theta_L, sidewall_law=law)
    for t in sol.switch_angles:
        f = fields_at(sol, [t])
        assert abs(f.u_r[0] - sol.u_r0) <= 1e-11 * np.abs(sol.fields.u_r - sol.u_r0).max()
    # and the sign of u_r − u_r0 matches each region's sidewall law
    for r in sol.regions[1:]:
        t = np.linspace(r.start, r.end, 50)[1:-1]
        dev = fields_at(sol, t).u_r - sol.u_r0
        if r.kind == "compression":
            assert np.all(dev < 0) or law == "three-region"
        else:
            assert np.all(dev > 0) or law == "three-region"


def test_thesis_fig_3_6_three_region_law_misses_sign_changes_at_0bar():
    """Notes §5: the three-region law keeps K_r^T where u_r < u_r0 near 135°–152° at 0 bar."""
    sol = solve(preset("thesis-0bar"), 10.0, sidewall_law="three-region")
    t = np.radians(np.linspace(136, 151, 16))
    assert np.all(fields_at(sol, t).u_r < sol.u_r0)


@pytest.mark.parametrize("case,theta_L", CASES)
def test_eq_2_5_12_vertical_equilibrium_of_the_contact_region(case, theta_L):
    sol = solve(preset(case), theta_L, corrected=False)
    p = sol.params
    R, b = sol.R_i, p.b
    x, w = np.polynomial.legendre.leggauss(40)
    t = sol.theta_L * (x + 1) / 2
    w = w * sol.theta_L / 2
    f = fields_at(sol, t)
    q_r = p.P - p.F_p / b - p.K_rC * (f.u_r - sol.u_r0) / b - f.pressure * np.cos(t)
    q_t = -p.K_theta * f.u_theta / b + f.pressure * np.sin(t)
    F_r = 2 * np.sum(w * R * b * q_r * np.cos(t))  # (2.5.13)
    F_t = 2 * np.sum(w * R * b * q_t * np.sin(t))
    e = fields_at(sol, [sol.theta_L])
    total = -F_r + F_t + 2 * e.N[0] * np.sin(sol.theta_L) - 2 * e.V[0] * np.cos(sol.theta_L)
    assert abs(total) <= 1e-9 * (abs(F_r) + abs(e.N[0]))
    # F_s is the integral of the ground pressure (notes §4)
    assert sol.load_structural == pytest.approx(2 * R * b * np.sum(w * f.pressure), rel=1e-12)


@pytest.mark.parametrize("case,theta_L", CASES)
def test_eq_2_5_6_contact_condition_and_flat_patch(case, theta_L):
    """The converged solution satisfies the contact condition exactly: a flat patch."""
    sol = solve(preset(case), theta_L)
    t = np.linspace(0, sol.theta_L, 25)
    f = fields_at(sol, t)
    v = f.u_theta * np.sin(t) - f.u_r * np.cos(t)
    target = sol.delta - sol.R_i * (1 - np.cos(t))
    assert np.abs(v - target).max() <= 1e-12 * sol.deflection
    assert np.abs(f.y - sol.ground_y).max() <= 1e-12 * sol.R_i
    assert np.abs(f.curvature).max() <= 1e-8 / sol.R_i
    assert np.all(f.pressure > 0)


def test_contact_edge_has_no_concentrated_force():
    """Notes §4: the m → ∞ limit has all six states continuous at θ_L — no point force —
    so the vertical shear V jumps by nothing at the edge (checked above); here: the
    pressure stays bounded and positive up to the edge."""
    sol = solve(preset("thesis-2bar"), 10.0)
    t = np.linspace(0, sol.theta_L, 200)
    p = fields_at(sol, t).pressure
    assert np.all(np.isfinite(p)) and p.min() > 0
    assert p.max() < 3 * sol.mean_pressure
