"""The finite-element reference model (issue 4): linear limit against the analytical
solution, mesh convergence, consistency of the tangent, objectivity, equilibrium, a classical
large-deformation case (ring buckling), continuation, cancellation, bad input."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from tire2d_core import TireParams, preset, solve
from tire2d_core.errors import Cancelled
from tire2d_core.fe import fe_load_curve, fe_solve
from tire2d_core.fe import solve as fes
from tire2d_core.fe.beam import BEAM_LAWS, beam_forces
from tire2d_core.fe.foundation import pressure_forces, spring_forces
from tire2d_core.fe.mesh import ring_mesh

PRESETS = ("thesis-2bar", "thesis-0bar", "non-pneumatic")


# ------------------------------------------------------------------ linear vs analytical
# Relative differences FE (linear, 360 elements) / analytical linear − 1, measured at
# c1bf09b: contact length and θ_L ≤ 2.2e-4 everywhere; the load F_s and the counter-deflection
# per case below. They are discretization errors, O(h²) (docs/fe.md), so halving the mesh
# quadruples them. Each tolerance is the measured value × 2, rounded up; the 0.5 % the
# issue asked for is 10–300 times looser than what is achieved.
LINEAR_TOL = {  # (preset, θ_L): (load, counter-deflection); measured in the comment
    ("thesis-2bar", 5.0): (1.2e-4, 7e-5),  # 5.6e-5, 3.5e-5
    ("thesis-2bar", 10.0): (9e-5, 7e-5),  # 4.4e-5, 3.1e-5
    ("thesis-2bar", 20.0): (7e-5, 3e-5),  # 3.2e-5, 1.3e-5
    ("thesis-0bar", 5.0): (6e-5, 4e-4),  # 2.8e-5, −2.0e-4
    ("thesis-0bar", 10.0): (5e-5, 5e-4),  # 2.1e-5, −2.5e-4
    ("thesis-0bar", 20.0): (3e-5, 1.3e-3),  # 1.5e-5, −6.2e-4 (0.016 µm of 0.026 mm)
    ("non-pneumatic", 5.0): (2e-5, 2.1e-5),  # 8.3e-6, 1.0e-5
    ("non-pneumatic", 10.0): (2e-5, 2.1e-5),  # 8.6e-6, 1.1e-5
    ("non-pneumatic", 20.0): (2.1e-5, 3e-6),  # 1.0e-5, 1.4e-6
}


@pytest.mark.parametrize("name", PRESETS)
@pytest.mark.parametrize("theta_L", [5.0, 10.0, 20.0])
def test_linear_fe_matches_analytical_linear(name, theta_L):
    """Geometric nonlinearity off, at the analytical deflection: the FE finds the same
    contact patch, and the same load and counter-deflection, to the measured differences
    of LINEAR_TOL with a margin of 2 (the issue asked for 0.5 %)."""
    p = preset(name)
    ana = solve(p, theta_L, corrected=False)
    fe = fe_solve(p, ana.deflection, linear=True, n_elements=360)
    tol_load, tol_counter = LINEAR_TOL[(name, theta_L)]
    assert fe.contact_length == pytest.approx(ana.contact_length, rel=5e-4)  # ≤ 2.2e-4
    assert fe.theta_L_deg == pytest.approx(theta_L, rel=5e-4)  # ≤ 2.1e-4
    assert fe.load == pytest.approx(ana.load_structural, rel=tol_load)
    assert fe.counter_deflection == pytest.approx(ana.counter_deflection, rel=tol_counter)
    assert fe.residual < 1e-8


@pytest.mark.parametrize(
    "name, tol_D, tol_load, tol_counter",
    [  # measured at c1bf09b: D, F_s, counter-deflection
        ("thesis-2bar", 3.5e-4, 5.2e-4, 4.8e-4),  # 1.7e-4, 2.6e-4, 2.4e-4
        ("thesis-0bar", 1.5e-4, 2.5e-4, 3.2e-4),  # 7.4e-5, 1.2e-4, −1.6e-4
        ("non-pneumatic", 1e-4, 1.3e-4, 1.4e-4),  # 4.9e-5, 6.5e-5, 6.6e-5
    ],
)
def test_linear_fe_at_the_same_contact_length(name, tol_D, tol_load, tol_counter):
    """Ground displacement chosen so the FE's contact length equals the analytical one
    (secant iteration): then D, F_s and the counter-deflection agree to twice the measured
    differences (all ≤ 2.6e-4)."""
    p = preset(name)
    ana = solve(p, 10.0, corrected=False)
    D0, D1 = 0.97 * ana.deflection, 1.03 * ana.deflection
    f0 = fe_solve(p, D0, linear=True, n_elements=360)
    f1 = fe_solve(p, D1, linear=True, n_elements=360)
    for _ in range(8):
        g0, g1 = f0.contact_length - ana.contact_length, f1.contact_length - ana.contact_length
        if abs(g1) < 1e-7 * ana.contact_length or g1 == g0:
            break
        D2 = D1 - g1 * (D1 - D0) / (g1 - g0)
        f0, f1 = f1, fe_solve(p, D2, linear=True, n_elements=360)
        D0, D1 = D1, D2
    assert f1.contact_length == pytest.approx(ana.contact_length, rel=1e-5)
    assert f1.deflection == pytest.approx(ana.deflection, rel=tol_D)
    assert f1.load == pytest.approx(ana.load_structural, rel=tol_load)
    assert f1.counter_deflection == pytest.approx(ana.counter_deflection, rel=tol_counter)


# ------------------------------------------------------------------ element and tangent
def _model(name: str, linear: bool = False, n: int = 24, law: str = "centre-line"):
    return fes._build(preset(name), linear, n, law)


@pytest.mark.parametrize("law", BEAM_LAWS)
@pytest.mark.parametrize("name", ["thesis-2bar", "non-pneumatic"])
def test_tangent_matches_finite_differences_of_the_residual(name, law):
    m = _model(name, law=law)
    rng = np.random.default_rng(1)
    u = m.u_inf + 2e-3 * rng.standard_normal(m.mesh.n_dofs)
    _, K = fes._assemble(m, u)
    K = K.toarray()
    h = 1e-7
    Kfd = np.empty_like(K)
    for j in range(u.size):
        e = np.zeros(u.size)
        e[j] = h
        up, um = fes._assemble(m, u + e, False)[0], fes._assemble(m, u - e, False)[0]
        Kfd[:, j] = (up - um) / (2 * h)
    assert np.max(np.abs(K - Kfd)) < 1e-7 * np.max(np.abs(K))


def test_rigid_rotation_strains_nothing():
    """Objectivity: the reference ring turned by 40° as a rigid body has no strain."""
    mesh = ring_mesh(0.3, 36)
    a = np.radians(40.0)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    u = np.zeros(mesh.n_dofs)
    xy = mesh.X @ rot.T - mesh.X
    u[0::3], u[1::3], u[2::3] = xy[:, 0], xy[:, 1], a
    f, _, st = beam_forces(mesh, u, 1e7, 800.0, 6.0)
    assert np.max(np.abs(st.N)) < 1e-6 and np.max(np.abs(st.Q)) < 1e-6
    assert np.max(np.abs(st.M)) < 1e-9 and np.max(np.abs(f)) < 1e-6


def _min_eig_inflated(law: str) -> float:
    m = _model("thesis-2bar", n=90, law=law)
    _, K = fes._assemble(m, m.u_inf)
    free = np.ones(m.mesh.n_dofs, dtype=bool)
    free[m.mesh.fixed] = False
    K = K.toarray()[np.ix_(free, free)]
    return float(np.min(np.linalg.eigvals(K).real))


def test_reissner_law_makes_the_inflated_belt_unstable_centre_line_law_does_not():
    """Why the centre-line law: under the inflation tension N ≈ 12 kN > GA = 800 N,
    Reissner's measures let a section turn against the centre line for free."""
    assert _min_eig_inflated("centre-line") > 0.0
    assert _min_eig_inflated("reissner") < 0.0


@pytest.mark.parametrize(
    "name, tol",  # measured: 4.4e-4, 1.2e-4; tolerance twice that, rounded up
    [("thesis-0bar", 9e-4), ("non-pneumatic", 2.5e-4)],
)
def test_both_laws_share_the_linear_limit(name, tol):
    p = preset(name)
    a = fe_solve(p, 2e-5, n_elements=180)
    b = fe_solve(p, 2e-5, n_elements=180, beam_law="reissner")
    assert b.load == pytest.approx(a.load, rel=tol)


def test_inflated_state_is_in_equilibrium_at_the_thesis_radius():
    p = preset("thesis-2bar")
    m = fes._build(p, False, 360)
    res, _ = fes._assemble(m, m.u_inf, tangent=False)
    free = np.ones(m.mesh.n_dofs, dtype=bool)
    free[m.mesh.fixed] = False
    # round-off of EA(|x′| − 1): positions to 1e-16 R over an element 1e-2 R long
    assert np.max(np.abs(res[free])) < 1e-8 * p.R * p.b * p.P
    # (2.4.3) u_r0 = R²(P b − F_p)/EA, up to the geometric terms O(u_r0/R) and the mesh
    u_r0 = p.R**2 * p.P * p.b / p.EA
    assert m.r_inf - p.R == pytest.approx(u_r0, rel=3e-3)


def test_ring_under_external_follower_pressure_buckles_at_3EI_over_R3():
    """Classical large-deformation check of the geometric stiffness and the follower load:
    a ring under hydrostatic external pressure q buckles (n = 2) at q = 3EI/R³ (nearly
    inextensible, shear-rigid ring)."""
    R, EA, GA, EI, n = 0.3, 1e8, 1e5, 1.0, 180
    mesh = ring_mesh(R, n)
    free = np.ones(mesh.n_dofs, dtype=bool)
    free[mesh.fixed] = False

    def min_eig(q: float) -> float:
        lam = 1.0 / (1.0 + R * q / EA)  # uniform contraction
        u = np.zeros(mesh.n_dofs)
        u[0::3], u[1::3] = (lam - 1) * mesh.X[:, 0], (lam - 1) * mesh.X[:, 1]
        _, Ke, _ = beam_forces(mesh, u, EA, GA, EI)
        K = np.zeros((mesh.n_dofs,) * 2)
        for e in range(n):
            K[np.ix_(mesh.dofs[e], mesh.dofs[e])] += Ke[e]
        _, dfp = pressure_forces(mesh, u, P=-q, b=1.0, linear=False)
        for e in range(n):
            idx = mesh.dofs[e][[0, 1, 3, 4]]
            K[np.ix_(idx, idx)] -= dfp[e]
        _, dfs, _ = spring_forces(
            mesh, u, r_inf=lam * R, F_p=0.0, K_rT=1e-3, K_rC=1e-3, K_theta=0.0, linear=False
        )
        for k in range(mesh.n_nodes):
            idx = [3 * k, 3 * k + 1]
            K[np.ix_(idx, idx)] -= dfs[k]
        Kf = K[np.ix_(free, free)]
        return float(np.min(np.linalg.eigvalsh(0.5 * (Kf + Kf.T))))

    q_cr = 3 * EI / R**3
    assert min_eig(0.97 * q_cr) > 0.0
    assert min_eig(1.03 * q_cr) < 0.0


# ------------------------------------------------------------------ nonlinear solutions
@pytest.mark.parametrize("name", ["thesis-2bar", "non-pneumatic"])
def test_nonlinear_solution_is_in_global_vertical_equilibrium(name):
    """The ground load equals the pull of the sidewall springs on the belt (the pressure on
    the closed belt has no resultant): checked from the spring forces, not the reactions."""
    p = preset(name)
    fe = fe_solve(p, solve(p, 10.0).deflection, n_elements=180)
    m = fes._build(p, False, 180)
    u = np.zeros(m.mesh.n_dofs)
    u[0::3], u[1::3] = fe.x - m.mesh.X[:, 0], fe.y - m.mesh.X[:, 1]
    fs, _, _ = spring_forces(
        m.mesh,
        u,
        r_inf=m.r_inf,
        F_p=p.F_p,
        K_rT=p.K_rT,
        K_rC=p.K_rC,
        K_theta=p.K_theta,
        linear=False,
    )
    fp, _ = pressure_forces(m.mesh, u, P=p.P, b=p.b, linear=False)
    assert abs(2 * fp[:, [1, 3]].sum()) < 1e-9 * p.P * p.b * p.R + 1e-9
    assert -2 * fs[:, 1].sum() == pytest.approx(fe.load, rel=1e-8)
    assert fe.residual < 1e-7


@pytest.mark.parametrize("name", ["thesis-0bar", "non-pneumatic"])
def test_nonlinear_tends_to_linear_at_small_deflection(name):
    """Unpressurized presets: the geometrically exact model's tangent at the reference is
    the linear model, so their difference vanishes like D."""
    p = preset(name)
    diffs = []
    for D in (2e-5, 2e-4):
        nl = fe_solve(p, D, n_elements=180)
        lin = fe_solve(p, D, linear=True, n_elements=180)
        diffs.append(abs(nl.load / lin.load - 1.0))
    assert diffs[0] < 1e-3
    assert 5.0 < diffs[1] / diffs[0] < 20.0  # ∝ D


def test_nonlinear_converges_with_the_mesh():
    p = preset("non-pneumatic")
    D = solve(p, 10.0).deflection
    loads = [fe_solve(p, D, n_elements=n).load for n in (90, 180, 360, 720)]
    d = np.abs(np.diff(loads))
    assert d[0] > d[2] and abs(loads[-1] - loads[-2]) < 1e-4 * loads[-1]


def test_symmetry_sections_carry_no_shear():
    """V is odd about θ = 0 and θ = π: at the first and last element mid-points (h/2 from
    the symmetry sections) it is O(h), halving when the mesh is refined."""
    p = preset("thesis-2bar")
    a, b = (fe_solve(p, 0.02, n_elements=n) for n in (180, 360))
    for end in (0, -1):
        assert b.V[end] / a.V[end] == pytest.approx(0.5, abs=0.02)
    assert abs(b.V[0]) < 0.1 * np.max(np.abs(b.V))
    assert b.phi[0] == 0.0 and b.phi[-1] == 0.0 and b.x[0] == 0.0 and b.x[-1] == 0.0


def test_curve_by_continuation_equals_direct_solves():
    p = preset("thesis-0bar")
    calls = []
    curve = fe_load_curve(
        p, [0.004, 0.008, 0.012], n_elements=180, progress=lambda i, n: calls.append((i, n))
    )
    assert calls == [(1, 3), (2, 3), (3, 3)]
    direct = fe_solve(p, 0.012, n_elements=180)
    assert curve.load[-1] == pytest.approx(direct.load, rel=1e-7)
    assert curve.counter_deflection[-1] == pytest.approx(direct.counter_deflection, rel=1e-6)
    assert np.all(np.diff(curve.load) > 0)


def test_cancel_stops_the_computation():
    ev = threading.Event()
    ev.set()
    with pytest.raises(Cancelled):
        fe_load_curve(preset("thesis-2bar"), n_points=5, cancel=ev)


@pytest.mark.parametrize(
    "name, tol",  # measured at c1bf09b: 2.8e-5, 6.7e-5, 1.8e-4 (O(h²): 1.1e-4 … 6.9e-4 at 180)
    [("non-pneumatic", 6e-5), ("thesis-0bar", 1.4e-4), ("thesis-2bar", 4e-4)],
)
def test_linear_contact_pressure_is_the_analytical_one(name, tol):
    """The FE's contact pressure (from its contact forces) against the analytical linear
    solution's q_g at the same θ, over the inner 80 % of the patch (the edge node carries a
    partial share), relative to the peak: twice the difference measured at 360 elements."""
    p = preset(name)
    ana = solve(p, 10.0, corrected=False, n_theta=721)
    fe = fe_solve(p, ana.deflection, linear=True, n_elements=360)
    inner = fe.theta < 0.8 * np.radians(10.0)
    q = np.interp(fe.theta[inner], ana.fields.theta, ana.fields.pressure)
    assert np.max(np.abs(fe.pressure[inner] - q)) < tol * np.max(ana.fields.pressure)
    assert np.all(fe.pressure[~fe.in_contact] == 0.0)


@pytest.mark.parametrize(
    "bad, text",
    [
        (dict(deflection=-0.01), "deflection = -0.01 m is out of range; allowed range (0, "),
        (dict(deflection=0.2), "deflection = 0.2 m is out of range"),
        (dict(deflection=0.01, n_elements=3), "n_elements = 3 is out of range"),
    ],
)
def test_bad_input_names_the_parameter_and_range(bad, text):
    with pytest.raises(ValueError, match=None) as e:
        fe_solve(preset("thesis-2bar"), **bad)
    assert text in str(e.value)


def test_no_tension_side_support_is_rejected():
    with pytest.raises(ValueError, match="K_rT = 0 and K_theta = 0"):
        fe_solve(TireParams(K_rT=0.0, K_theta=0.0), 0.01)
