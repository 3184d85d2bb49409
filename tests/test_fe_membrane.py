"""The FE with the membrane sidewall of thesis 2.1 (issue 13): the law and its tangent against
the sidewall module and finite differences, the inflated state with F_p(P), mesh convergence,
global equilibrium, the membrane limit of the belt, P = 0, the membrane's limits, bad input."""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core import preset, solve
from tire2d_core.errors import InputError
from tire2d_core.fe import fe_load_curve, fe_solve, membrane_sidewall
from tire2d_core.fe import solve as fes
from tire2d_core.fe.foundation import pressure_forces, spring_forces
from tire2d_core.fe.membrane import normalized_pull
from tire2d_core.sidewall import membrane_displacement_range, membrane_normalized_load

P2 = preset("thesis-2bar")
GEOMETRIES = [(0.090, 0.020), (0.060, 0.025), (0.120, 0.010)]


def _model(p=P2, linear=False, n=24, L=0.09, W=0.02, count=2):
    return fes._build(p, linear, n, "centre-line", membrane_sidewall(p.P, p.b, p.R, L, W, count))


def _u(m, fe):
    u = np.zeros(m.mesh.n_dofs)
    u[0::3], u[1::3] = fe.x - m.mesh.X[:, 0], fe.y - m.mesh.X[:, 1]
    u[2::3] = fe.phi
    return u


# ------------------------------------------------------------------ the law
@pytest.mark.parametrize("L, W", GEOMETRIES)
def test_pull_is_the_sidewall_modules_membrane_load(L, W):
    """The closed-form g(Δ) = s0 cos x/(2x) equals sidewall.membrane_normalized_load
    (root of (2.1.5) by brentq) over the whole range, up to 1e-6 of the straight-cord end
    (where both are limited by the conditioning of s0 − L − Δ)."""
    lo, hi = membrane_displacement_range(L, W)
    d = np.concatenate([np.linspace(lo, hi, 41)[1:-1], hi - (hi - lo) * np.logspace(-6, -2, 5)])
    g, _ = normalized_pull(d, L, W)
    ref = np.array([membrane_normalized_load(x, L, W) for x in d])
    assert np.max(np.abs(g - ref) / np.maximum(np.abs(ref), 1e-3 * L)) < 1e-9


@pytest.mark.parametrize("L, W", GEOMETRIES)
def test_tangent_of_the_pull_matches_finite_differences(L, W):
    lo, hi = membrane_displacement_range(L, W)
    d = np.linspace(lo, hi, 31)[1:-1]
    h = 1e-7 * (hi - lo)
    _, dg = normalized_pull(d, L, W)
    fd = (normalized_pull(d + h, L, W)[0] - normalized_pull(d - h, L, W)[0]) / (2 * h)
    assert np.max(np.abs(dg - fd) / np.abs(dg)) < 1e-6
    # towards straight cords the pull is unbounded, like 1/√(s0 − L − Δ)
    g_end, dg_end = normalized_pull(np.array([hi - 1e-9 * L, hi - 1e-7 * L]), L, W)
    assert g_end[0] / g_end[1] == pytest.approx(10.0, rel=1e-3)
    assert dg_end[0] > dg_end[1] > 0.0


def test_inflated_pull_is_F_p_of_the_issue():
    """F_p = P(L² − 4W²)/(8W) = 8125 N/m per sidewall at 2 bar, L = 90 mm, W = 20 mm."""
    one = membrane_sidewall(2e5, P2.b, P2.R, 0.09, 0.02, 1)
    assert one.F_p == pytest.approx(8125.0, rel=1e-12)
    assert one.pull(np.array([0.0]))[0][0] == pytest.approx(8125.0, rel=1e-12)
    assert membrane_sidewall(2e5, P2.b, P2.R, 0.09, 0.02, 2).F_p == pytest.approx(16250.0)
    assert one.K_theta_pressure == pytest.approx(8125.0 / 0.09)  # F_p/SW (2.1.21), SW = L


@pytest.mark.parametrize("linear", [False, True])
@pytest.mark.parametrize("count", [1, 2])
def test_assembled_tangent_matches_finite_differences(linear, count):
    m = _model(linear=linear, count=count)
    rng = np.random.default_rng(3)
    u = m.u_inf + 1e-3 * rng.standard_normal(m.mesh.n_dofs)
    _, K = fes._assemble(m, u)
    K = K.toarray()
    h = 1e-8
    Kfd = np.empty_like(K)
    for j in range(u.size):
        e = np.zeros(u.size)
        e[j] = h
        Kfd[:, j] = (fes._assemble(m, u + e, False)[0] - fes._assemble(m, u - e, False)[0]) / (
            2 * h
        )
    assert np.max(np.abs(K - Kfd)) < 1e-7 * np.max(np.abs(K))


# ------------------------------------------------------------------ inflated state
@pytest.mark.parametrize("count", [1, 2])
def test_inflated_state_is_in_equilibrium_with_F_p_of_P(count):
    """The membrane's F_p(P) enters the closed-form inflation: the inflated polygon is in
    equilibrium with it, r_inf − R = R²(P b − F_p)/EA (2.4.3) up to O(u_r0/R), and K_θ is
    the entered value plus the pressure part F_p/L (2.1.20)."""
    m = fes._build(P2, False, 360, sidewall=membrane_sidewall(P2.P, P2.b, P2.R, 0.09, 0.02, count))
    F_p = count * P2.P * (0.09**2 - 4 * 0.02**2) / (8 * 0.02)
    assert m.F_p == pytest.approx(F_p, rel=1e-14)
    assert m.K_theta == pytest.approx(P2.K_theta + F_p / 0.09, rel=1e-14)
    res, _ = fes._assemble(m, m.u_inf, tangent=False)
    free = np.ones(m.mesh.n_dofs, dtype=bool)
    free[m.mesh.fixed] = False
    assert np.max(np.abs(res[free])) < 1e-8 * P2.R * P2.b * P2.P
    assert m.r_inf - P2.R == pytest.approx(P2.R**2 * (P2.P * P2.b - F_p) / P2.EA, rel=3e-3)
    # the springs' inflated radius is a different one: F_p = 0 there
    assert fes._build(P2, False, 360).r_inf > m.r_inf


# ------------------------------------------------------------------ loaded solutions
def test_mesh_convergence_is_second_order():
    """The curve's mean load over 32 deflections (averaging the node-by-node advance of
    the patch edge, which adds an oscillation of about 1e-4 pointwise) converges at order 2
    (observed 1.9): successive differences fall by about 4 per halving of the element."""
    Ds = np.linspace(0.024 / 32, 0.024, 32)
    means = [
        np.mean(fe_load_curve(P2, Ds, sidewall="membrane", n_elements=n).load)
        for n in (45, 90, 180, 360)
    ]
    d = np.abs(np.diff(means))
    assert d[0] > d[1] > d[2]
    order = -np.polyfit(np.log([1.0, 2.0, 4.0]), np.log(d), 1)[0]
    assert 1.6 < order < 2.6, order
    assert d[2] < 2e-4 * means[-1]


@pytest.mark.parametrize("count", [1, 2])
def test_sidewall_forces_sum_to_the_ground_load(count):
    """Global equilibrium from the sidewall forces (not the reactions): the pressure on the
    closed belt has no resultant, the membrane sidewalls carry the whole ground load."""
    fe = fe_solve(
        P2, solve(P2, 10.0).deflection, sidewall="membrane", sidewalls=count, n_elements=180
    )
    m = _model(n=180, count=count)
    u = _u(m, fe)
    fs, _, _ = spring_forces(
        m.mesh, u, r_inf=m.r_inf, F_p=m.F_p, K_rT=0.0, K_rC=0.0, K_theta=m.K_theta,
        linear=False, radial=m.sidewall.pull,
    )  # fmt: skip
    fp, _ = pressure_forces(m.mesh, u, P=P2.P, b=P2.b, linear=False)
    assert abs(2 * fp[:, [1, 3]].sum()) < 1e-9 * P2.P * P2.b * P2.R
    assert -2 * fs[:, 1].sum() == pytest.approx(fe.load, rel=1e-8)
    assert fe.residual < 1e-7
    assert fe.sidewall.law == "membrane" and fe.sidewall.count == count


def test_membrane_limit_of_the_belt():
    """EI, GA → 0: the belt transmits nothing at the patch edge, so the ground carries the
    air pressure on the patch less the sidewalls' pull on it, F = P·b·ℓ − F_sw,patch.
    (F/(P·b·ℓ) itself tends to 1 − F_sw,patch/(P·b·ℓ), 0.921 here: the membrane sidewall is
    still in tension under the patch, (2.1.7) is zero only at the half circle, Δ = −25 mm.)"""
    errs, lit = [], []
    for EI, GA in ((6.0, 800.0), (1.0, 100.0), (0.1, 10.0)):
        p = P2.replace(EI=EI, GA=GA)
        fe = fe_solve(p, 0.02, sidewall="membrane", n_elements=360)
        m = _model(p, n=360)
        fs, _, _ = spring_forces(
            m.mesh, _u(m, fe), r_inf=m.r_inf, F_p=m.F_p, K_rT=0.0, K_rC=0.0,
            K_theta=m.K_theta, linear=False, radial=m.sidewall.pull,
        )  # fmt: skip
        pull = 2 * fs[fe.in_contact, 1].sum()  # upward, on the nodes on the ground
        Pbl = p.P * p.b * fe.contact_length
        errs.append(abs(fe.load / (Pbl - pull) - 1.0))
        lit.append(fe.load / Pbl)
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 5e-3
    assert errs[0] > 0.03  # the thesis belt is not a membrane
    assert 0.85 < lit[-1] < 0.97


def test_two_sidewalls_carry_more_and_continuation_equals_a_direct_solve():
    Ds = [0.01, 0.02]
    one = fe_load_curve(P2, Ds, sidewall="membrane", sidewalls=1, n_elements=180)
    two = fe_load_curve(P2, Ds, sidewall="membrane", sidewalls=2, n_elements=180)
    assert np.all(two.load > one.load) and np.all(np.diff(two.load) > 0)
    assert np.all(two.counter_deflection < one.counter_deflection)
    direct = fe_solve(P2, 0.02, sidewall="membrane", n_elements=180)
    assert two.load[-1] == pytest.approx(direct.load, rel=1e-7)
    assert two.sidewall == direct.sidewall


def test_json_scalars_say_which_sidewall():
    s = fe_solve(P2, 0.01, sidewall="membrane", sidewalls=1, n_elements=90).scalars()
    assert s["sidewall"] == "membrane" and s["sidewalls"] == 1
    assert s["sidewall_L_m"] == 0.09 and s["sidewall_W_m"] == 0.02
    assert s["sidewall_F_p_N_per_m"] == pytest.approx(8125.0)
    assert fe_solve(P2, 0.01, n_elements=90).scalars()["sidewall"] == "springs"


# ------------------------------------------------------------------ limits and bad input
def test_p_zero_with_the_membrane_is_a_clear_error():
    """Documented choice: at P = 0 the membrane's tension T = P·R1 carries nothing, so the
    law is refused (the springs are the uninflated tire's sidewall)."""
    with pytest.raises(InputError, match=r"P = 0 Pa: the membrane sidewall needs .* P > 0"):
        fe_solve(preset("thesis-0bar"), 0.01, sidewall="membrane")
    with pytest.raises(InputError, match="P > 0"):
        fe_load_curve(preset("non-pneumatic"), sidewall="membrane")


def test_deflection_beyond_chord_collapse_names_the_deflection_reached():
    """L = 30 mm: the chord under the patch centre collapses at about D = 30 mm."""
    with pytest.raises(InputError) as e:
        fe_solve(P2, 0.05, sidewall="membrane", sidewall_L=0.03, sidewall_W=0.005, n_elements=90)
    msg = str(e.value)
    assert "\n" not in msg
    assert msg.startswith("deflection = 0.05 m is beyond what the membrane sidewall")
    assert "chord at Θ = 0.0° collapses" in msg and "limit −L = -0.03 m" in msg
    reached = float(msg.split("reached D = ")[1].split(" m")[0])
    assert 0.028 < reached < 0.0305
    assert f"allowed range (0, {reached:.5g}] m" in msg
    fe_solve(
        P2, 0.98 * reached, sidewall="membrane", sidewall_L=0.03, sidewall_W=0.005, n_elements=90
    )


def test_straight_cord_message():
    """At the straight-cord end the message names that limit (s0 − L) and the node."""
    m = _model(n=24)
    lo, hi = m.sidewall.limits
    u = m.u_inf.copy()
    k = 12
    scale = (m.r_inf + hi - 1e-6 * hi) / m.r_inf
    u[3 * k] = m.mesh.X[k, 0] * (m.r_inf / m.mesh.r_ref) * scale - m.mesh.X[k, 0]
    u[3 * k + 1] = m.mesh.X[k, 1] * (m.r_inf / m.mesh.r_ref) * scale - m.mesh.X[k, 1]
    at = fes._near_limit(m, u)
    assert at is not None and not at["collapse"] and at["theta_deg"] == pytest.approx(90.0)
    msg = fes._limit_message(m, 0.04, fes._State(0.031, u, None, None), at)
    assert "cords at Θ = 90.0° are straight" in msg and f"limit s0 − L = {hi:.5g} m" in msg
    assert "reached D = 0.031 m" in msg and "allowed range (0, 0.031] m" in msg


@pytest.mark.parametrize(
    "kw, text",
    [
        (dict(sidewall_W=0.0), "sidewall_W = 0 m is out of range; allowed range (0, 0.045) m"),
        (dict(sidewall_W=-0.01), "sidewall_W = -0.01 m is out of range; allowed range (0, 0.045)"),
        (dict(sidewall_W=0.045), "sidewall_W = 0.045 m is out of range; allowed range (0, 0.045)"),
        (dict(sidewall_L=0.03, sidewall_W=0.02), "allowed range (0, 0.015) m"),
        (dict(sidewall_L=0.0), "sidewall_L = 0 m is out of range; allowed range (0, 0.3263) m"),
        (dict(sidewall_L=0.5), "sidewall_L = 0.5 m is out of range"),
        (dict(sidewall_L=float("nan")), "sidewall_L = nan is not a finite number"),
        (dict(sidewalls=3), "sidewalls = 3 is out of range; allowed 1 or 2"),
        (dict(sidewall_W=0.004), "allowed at most b = 182.9 mm"),
        (dict(sidewall="shell"), "sidewall = 'shell'; choose one of springs, membrane"),
    ],
)
def test_bad_sidewall_input_names_the_value_and_range(kw, text):
    kw = {"sidewall": "membrane", **kw}
    for call in (lambda: fe_solve(P2, 0.01, **kw), lambda: fe_load_curve(P2, [0.01], **kw)):
        with pytest.raises(InputError) as e:
            call()
        assert text in str(e.value) and "\n" not in str(e.value)
