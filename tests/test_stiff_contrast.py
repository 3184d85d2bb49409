"""Stiff-contrast designs (issue 22): the solution satisfies its equations and continuity.

Stiff sidewalls with a soft shear (or a large radius) make the support regions' modes grow
by e^(hundreds) over a region; the solver scales every mode at its own end so that none
grows (docs/solver.md).  Checked here independently of that formulation, as in
tests/validation/test_thesis_3_3_equations_hold.py: residuals of the governing equations
(3.2.1)/(2.2.20) from fourth-order central differences of :func:`tire2d_core.fields_at`,
continuity of all six states at θ_L and at every switch, symmetry at π, the flat patch, and
u_r = u_r0 at every switch.  The difference step is scaled to the fastest mode λ of the
design (λH = 0.02), so the truncation (λH)⁴/30 ≈ 5e-9 and the round-off ε/(λH) stay far
below the 1e-6 asserted.
"""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core import TireParams, fields_at, solve
from tire2d_core.model.ring import loaded_ring

DESIGNS = {
    # the 25 s profile (θ_L = 22°: D < 0, outside the theory, but a linear solution)
    "issue-profile": dict(
        EA=1e5, EI=1.0, GA=10.0, K_theta=0.0, K_rT=1e5, K_rC=1.98e6, F_p=0.0,
        P=9.84e5, R=1.108, b=0.569,
    ),
    # the link that froze the server
    "issue-link": dict(
        EA=204000.0, EI=22.4, GA=10.5, K_theta=1440000.0, K_rT=7740000.0, K_rC=443000.0,
        F_p=456.0, P=99300.0, R=1.33, b=0.196,
    ),
    # the regression set's slowest design before the change (15 s), and one with 13 switches
    "box-66": dict(
        EA=107292.90174370067, EI=24.03733127501177, GA=19.11623930009893,
        K_theta=3330360.826771597, K_rT=5430211.975892669, K_rC=182.59998861721223,
        P=876667.2186974569, R=0.6161314468965314, b=0.6708805959980562,
        F_p=275778.92157571646,
    ),
    "box-110": dict(
        EA=31060088.250438273, EI=0.3537840567448464, GA=1053.0346295479148,
        K_theta=1807571.7348487312, K_rT=443.0315730837616, K_rC=117038.79268909706,
        P=634775.6052423813, R=1.1913357039689443, b=0.955516820816462,
        F_p=539088.3947349277,
    ),
    # the one design of the regression set whose old answer was measurably off (residual of
    # the equations 2.3e-7 of its forces, second switch 2.6e-5 rad away; the new: 2e-11)
    "box-63": dict(
        EA=7857053.459983131, EI=0.17216383141264044, GA=214.10115030465315,
        K_theta=15949.47599819332, K_rT=337.9301489357734, K_rC=8310192.558146509,
        P=778967.5420852364, R=0.901289379960613, b=0.35640481879663255,
        F_p=216107.87376359556,
    ),
    # the bilinear fixed-point fallback found its regions with the switches not yet roots
    # (1.3e-6 of max |w| off, second switch 3e-3 rad away) and was refused until polished
    "box-109": dict(
        EA=46463669.89686289, EI=14.949420178709547, GA=54825.96846599574,
        K_theta=1041.9874321930827, K_rT=829.7212940936233, K_rC=1078082.0110997644,
        P=13221.639513306127, R=0.7051952022861044, b=0.989645433495403,
        F_p=3118.7835105181616,
    ),
}  # fmt: skip
CASES = [
    ("issue-profile", 22.0),
    ("issue-profile", 5.0),
    ("issue-link", 16.9),
    ("box-66", 7.44478060898513),
    ("box-110", 4.991473728864458),
    ("box-63", 0.5298374302722748),
    ("box-109", 2.229221544958576),
]


def _solve(case: str, theta_L: float):
    p = TireParams(**DESIGNS[case])
    sol = solve(p, theta_L, corrected=False)
    growth = max(prop.growth for prop in loaded_ring(p).props.values())
    return sol, min(1e-4, 0.02 / growth)


def _residuals(sol, theta, kind, H):
    p = sol.params
    R, b = sol.R_i, p.b
    f = [fields_at(sol, theta + k * H) for k in (-2, -1, 0, 1, 2)]
    names = ("u_r", "u_theta", "phi", "N", "V", "M")
    y = {n: getattr(f[2], n) for n in names}
    d = {
        n: (getattr(f[0], n) - 8 * getattr(f[1], n) + 8 * getattr(f[3], n) - getattr(f[4], n))
        / (12 * H)
        for n in names
    }
    K_r = p.K_rT if kind == "tension" else p.K_rC
    pr = f[2].pressure if kind == "contact" else 0.0 * theta
    q_r = p.P - p.F_p / b - K_r * (y["u_r"] - sol.u_r0) / b - pr * np.cos(theta)
    q_t = -p.K_theta * y["u_theta"] / b + pr * np.sin(theta)
    force = max(np.abs(y["N"]).max(), np.abs(y["V"]).max())
    return {
        "N' + V = -R b q_theta": (d["N"] + y["V"] + R * b * q_t, force),
        "N - V' = R b q_r": (y["N"] - d["V"] - R * b * q_r, force),
        "M' = R V": (d["M"] - R * y["V"], R * force),
        "N = EA(u_t' + u_r)/R": (y["N"] - p.EA * (d["u_theta"] + y["u_r"]) / R, force),
        "V = GA(u_r' - u_t + R phi)/R": (
            y["V"] - p.GA * (d["u_r"] - y["u_theta"] + R * y["phi"]) / R,
            force,
        ),
        "M = EI phi'/R": (y["M"] - p.EI * d["phi"] / R, max(np.abs(y["M"]).max(), R * force)),
    }


@pytest.mark.parametrize("case,theta_L", CASES)
def test_governing_equations_hold_in_every_region(case, theta_L):
    sol, H = _solve(case, theta_L)
    checked = 0
    for r in sol.regions:
        if r.end - r.start <= 10 * H:
            continue
        theta = np.linspace(r.start + 3 * H, r.end - 3 * H, 41)
        for name, (res, scale) in _residuals(sol, theta, r.kind, H).items():
            assert np.abs(res).max() <= 1e-6 * scale, f"{case} {r.kind}: {name}"
        checked += 1
    assert checked >= 2


def test_box_63_equations_hold_where_the_old_solver_was_off():
    """tests/test_box_regression.py compares box-63 with the old solver at that solver's own
    error: here the new solution satisfies the equations to 1e-8 of its forces (above the
    truncation of the differences, 5e-9), which the old one (2.3e-7) did not."""
    sol, H = _solve("box-63", 0.5298374302722748)
    for r in sol.regions:
        if r.end - r.start <= 10 * H:
            continue
        theta = np.linspace(r.start + 3 * H, r.end - 3 * H, 41)
        for name, (res, scale) in _residuals(sol, theta, r.kind, H).items():
            assert np.abs(res).max() <= 1e-8 * scale, f"box-63 {r.kind}: {name}"


@pytest.mark.parametrize("case,theta_L", CASES)
def test_states_continuous_at_theta_L_and_every_switch(case, theta_L):
    """Each side extrapolated linearly to the boundary from 1 and 2 nm-rad away (the slopes
    are steep: V′ carries the whole contact pressure), then compared."""
    sol, _ = _solve(case, theta_L)
    e = 1e-9
    for t in [sol.theta_L, *sol.switch_angles]:
        f = fields_at(sol, [t - 2 * e, t - e, t + e, t + 2 * e])
        for name in ("u_r", "u_theta", "phi", "N", "V", "M"):
            v = getattr(f, name)
            left, right = 2 * v[1] - v[0], 2 * v[2] - v[3]
            scale = np.abs(getattr(sol.fields, name)).max()
            assert abs(left - right) <= 1e-9 * scale, f"{case}: {name} jumps at {np.degrees(t)}°"


@pytest.mark.parametrize("case,theta_L", CASES)
def test_symmetry_flat_patch_and_switch_roots(case, theta_L):
    sol, _ = _solve(case, theta_L)
    top = fields_at(sol, [np.pi])
    for name in ("u_theta", "phi", "V"):
        assert abs(getattr(top, name)[0]) <= 1e-10 * np.abs(getattr(sol.fields, name)).max()
    t = np.linspace(0, sol.theta_L, 25)
    f = fields_at(sol, t)
    v = f.u_theta * np.sin(t) - f.u_r * np.cos(t)
    target = sol.delta - sol.R_i * (1 - np.cos(t))
    assert np.abs(v - target).max() <= 1e-10 * max(abs(sol.deflection), sol.R_i * 1e-3)
    dev = np.abs(sol.fields.u_r - sol.u_r0).max()
    for s in sol.switch_angles:
        assert abs(fields_at(sol, [s]).u_r[0] - sol.u_r0) <= 1e-10 * dev
