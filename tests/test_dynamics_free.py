"""The free inflated tire's closed-form modes (tire2d_core.dynamics.ring) against exact limits.

Each limit is written here from its own source (the inextensible
ring, the n = 0 modes, the follower-pressure ring's buckling load), not from the module's
matrices; out-of-range stiffnesses (GA, EA → ∞) go through the module's internal functions
with a plain namespace, since TireParams caps them at the model's working range.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from tire2d_core import RHO_A_SPEC, RHO_I_SPEC, preset
from tire2d_core.dynamics import (
    MASS_PRESETS,
    BeltMass,
    free_modes,
    mass_preset,
    mass_specs,
)
from tire2d_core.dynamics.ring import classify, foundation, ring_matrices, solve_ring
from tire2d_core.errors import InputError, OutOfRangeError

R, B = 0.3263, 0.1829


def _ring(**kw):
    base = dict(EA=1e7, EI=6.0, GA=800.0, K_theta=0.0, K_rT=0.0, K_rC=0.0, F_p=0.0, P=0.0)
    base.update(kw)
    return SimpleNamespace(R=R, b=B, **base)


def _omega(p, mass, n, sidewall="mean"):
    """ω [rad/s] (N, 3) and the labels of a namespace design."""
    n = np.asarray(n)
    fnd = foundation(p, sidewall)
    K, M, _ = ring_matrices(n, p, mass, fnd)
    om, vecs = solve_ring(n, K, M)
    return om, classify(vecs, n.astype(float), p, mass, fnd), fnd


def test_inextensible_shear_rigid_limit():
    """EA, GA → ∞: ω² = EI n²(n² − 1)² / (R⁴ [ρA(n² + 1) + ρI (n² − 1)²/R²]), rotary
    inertia included (u = −w′... the inextensible ring: U = −W/n, φ = (u − w′)/R)."""
    mass = BeltMass(3.43, 5.6e-5)
    p = _ring(EA=1e11, GA=1e11)
    n = np.arange(2, 12)
    om, lab, _ = _omega(p, mass, n)
    exact = (
        p.EI
        * n**2
        * (n**2 - 1) ** 2
        / (R**4 * (mass.rho_A * (n**2 + 1) + mass.rho_I * (n**2 - 1) ** 2 / R**2))
    )
    np.testing.assert_allclose(om[lab == 0] ** 2, exact, rtol=1e-6)


def test_inextensible_limit_keeps_shear():
    """EA → ∞ with finite GA: the inextensible Timoshenko ring, two fields (W, Φ) with
    U = −W/n: T = ½ R [ρA W²(1 + 1/n²) + ρI Φ²], 2Π = GA R((n² − 1)W/(n R) − Φ)² + EI n²Φ²/R."""
    mass = BeltMass(3.43, 5.6e-5)
    GA, EI = 800.0, 6.0
    p = _ring(EA=1e12, GA=GA, EI=EI)
    for n in (2, 3, 5, 8):
        om, lab, _ = _omega(p, mass, [n])
        c = (n * n - 1) / (n * R)
        K = GA * R * np.array([[c * c, -c], [-c, 1.0]]) + np.diag([0.0, EI * n * n / R])
        M = np.diag([mass.rho_A * R * (1 + 1 / n**2), mass.rho_I * R])
        exact = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
        assert om[0][lab[0] == 0][0] == pytest.approx(exact[0], rel=1e-6)
        assert om[0][lab[0] == 2][0] == pytest.approx(exact[1], rel=1e-6)


@pytest.mark.parametrize("K_r", [0.0, 1e5, 1.4e6])
def test_breathing_mode_unpressurized(K_r):
    """n = 0, P = 0: ω² = (EA/R² + k_r)/ρA (the issue's form; k_r = K_r per unit length)."""
    p = preset("thesis-0bar").replace(K_rT=K_r, K_rC=K_r)
    fm = free_modes(p, 3.43, 5.6e-5, n_max=0)
    w2 = (p.EA / p.R**2 + K_r) / 3.43
    assert 2 * math.pi * fm.frequency(0, "extensional") == pytest.approx(math.sqrt(w2), rel=1e-12)


def test_breathing_mode_pressurized_is_lower_by_Pb_over_R():
    """With the follower pressure the breathing has −P b/R more: the pressure's outward push
    grows with the circumference it acts on (a = inflated radius, R the ring's own):
    ω² = (EA/R² + K_r a/R − P b/R)/ρA.  The issue's (EA/R² + k_r)/ρA is the P = 0 form."""
    p = preset("thesis-2bar")
    fm = free_modes(p, 3.43, 5.6e-5, n_max=0)
    a = fm.foundation.radius
    K_r = 0.5 * (p.K_rT + p.K_rC)
    w2 = (p.EA / p.R**2 + K_r * a / p.R - p.P * p.b / p.R) / 3.43
    assert (2 * math.pi * fm.frequency(0, "extensional")) ** 2 == pytest.approx(w2, rel=1e-12)
    issue = (p.EA / p.R**2 + K_r) / 3.43
    assert w2 / issue - 1 == pytest.approx(-p.P * p.b * p.R / p.EA, rel=0.01)  # −0.12 %


def test_rotation_mode():
    """n = 0 rotation: ω² = K_θ/(ρA + ρI/R²) for a shear-rigid belt (GA → ∞), unchanged by
    the pressure (a K_θ/(R(ρA + ρI/a²)) with the inflated a); with finite GA the (u, φ) pair
    is the 2 × 2 problem [a K_θ + GA R/a², −GA R/a; −GA R/a, GA R] = ω² R diag(ρA, ρI)."""
    mass = BeltMass(3.43, 5.6e-5)
    for P in (0.0, 2e5):
        p = _ring(K_theta=6e4, GA=1e11, P=P)
        om, lab, fnd = _omega(p, mass, [0])
        a = fnd.radius
        exact = a * 6e4 / (R * (mass.rho_A + mass.rho_I / a**2))
        assert om[0][lab[0] == 0][0] ** 2 == pytest.approx(exact, rel=1e-8)
    exact_rigid = 6e4 / (mass.rho_A + mass.rho_I / R**2)
    p = preset("thesis-0bar").replace(K_theta=6e4)
    fm = free_modes(p, mass.rho_A, mass.rho_I, n_max=0)
    K = np.array([[R * 6e4 + p.GA * R / R**2, -p.GA], [-p.GA, p.GA * R]])
    M = np.diag([mass.rho_A * R, mass.rho_I * R])
    exact = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    f = fm.f_Hz[0] * 2 * math.pi
    assert fm.frequency(0, "flexural") * 2 * math.pi == pytest.approx(exact[0], rel=1e-10)
    assert fm.frequency(0, "shear") * 2 * math.pi == pytest.approx(exact[1], rel=1e-10)
    assert f[0] ** 2 < exact_rigid  # the shear compliance lowers it
    assert f[0] ** 2 == pytest.approx(exact_rigid, rel=1e-3)


def test_pressure_stiffening_is_the_follower_load_ring():
    """Inextensible, shear-rigid ring under internal follower pressure (hoop force N₀):
    ω² = [EI(n² − 1)²/(R a²) + (N₀/a)(n² − 1)] n² / (ρA R (n² + 1)), the form whose external
    pressure buckling load is the hydrostatic 3EI/R³ (n = 2).  Stiffening for n ≥ 2, none at
    n = 1 (translation), and the ratio to the unpressurized ring as the formula says."""
    mass = BeltMass(3.43, 1e-9)
    n = np.arange(1, 11)
    p0 = _ring(EA=1e11, GA=1e11)
    p2 = _ring(EA=1e11, GA=1e11, P=2e5)
    om0, lab0, _ = _omega(p0, mass, n)
    om2, lab2, fnd = _omega(p2, mass, n)
    a, N0 = fnd.radius, fnd.hoop_force
    assert N0 == pytest.approx(2e5 * B * a, rel=1e-12)
    assert a / R - 1 == pytest.approx(2e5 * B * R / p2.EA, rel=1e-6)
    exact = (
        (p2.EI * (n**2 - 1) ** 2 / (R * a**2) + N0 / a * (n**2 - 1))
        * n**2
        / (mass.rho_A * R * (n**2 + 1))
    )
    w2 = om2[lab2 == 0] ** 2
    np.testing.assert_allclose(w2[1:], exact[1:], rtol=1e-6)
    assert w2[0] < 1e-9 * w2[1]  # n = 1: still the free translation
    assert np.all(om2[lab2 == 0][1:] > om0[lab0 == 0][1:])


@pytest.mark.parametrize(
    "corner",
    [
        dict(GA=1e5, EI=0.1, EA=1e8, rho_A=100.0, rho_I=1e-9),
        dict(GA=10.0, EI=1e3, EA=1e5, rho_A=0.05, rho_I=1.0),
        dict(GA=1e5, EI=1e3, EA=1e8, rho_A=0.05, rho_I=1e-9, K_theta=0.0, K_rT=0.0),
    ],
)
def test_accurate_at_the_corners_of_the_box(corner):
    """Every branch to 1e-9 of the same 3 × 3 problems solved at 50 digits (mpmath), where
    the branches are up to 10¹⁶ apart in ω²."""
    mp = pytest.importorskip("mpmath")
    mp.mp.dps = 50
    rho_A, rho_I = corner.pop("rho_A"), corner.pop("rho_I")
    p = preset("thesis-2bar").replace(**corner)
    fm = free_modes(p, rho_A, rho_I, n_max=20)
    K, M, _ = ring_matrices(fm.n, p, fm.mass, fm.foundation)
    for k in range(21):
        s = [1 / mp.sqrt(mp.mpf(m)) for m in M]
        A = mp.matrix(3, 3)
        for i in range(3):
            for j in range(3):
                A[i, j] = mp.mpf(K[k, i, j]) * s[i] * s[j]
        exact = sorted(float(mp.sqrt(max(e, 0))) for e in mp.eigsy(A, eigvals_only=True))
        np.testing.assert_allclose(fm.omega[k], exact, rtol=1e-9, atol=1e-9 * exact[1])


def test_branches_labelled_once_each_and_ascending():
    for name in MASS_PRESETS:
        m = mass_preset(name)
        fm = free_modes(preset(name), m.rho_A, m.rho_I, n_max=30)
        assert fm.f_Hz.shape == (31, 3)
        assert np.all(np.diff(fm.f_Hz, axis=1) >= 0)
        for row in fm.branch:
            assert sorted(row) == ["extensional", "flexural", "shear"]
        line = fm.branch_f_Hz("flexural")
        assert line.shape == (31,) and line[5] == fm.frequency(5, "flexural")


def test_labels_follow_the_physics_in_the_thin_limit():
    """Extensional modes are mostly tangential (U ≈ n W), flexural ones nearly inextensible
    (U ≈ −W/n), the shear mode mostly section rotation."""
    fm = free_modes(preset("thesis-2bar"), 3.43, 5.6e-5, n_max=8)
    a = fm.foundation.radius
    for n in range(2, 9):
        W, U, Phi = fm.amplitudes[n][list(fm.branch[n]).index("flexural")]
        assert U / W == pytest.approx(-1 / n, rel=0.05)
        W, U, Phi = fm.amplitudes[n][list(fm.branch[n]).index("extensional")]
        assert abs(U) > abs(W)
        W, U, Phi = fm.amplitudes[n][list(fm.branch[n]).index("shear")]
        assert abs(a * Phi) == pytest.approx(1.0)


def test_shapes_satisfy_the_eigenproblem():
    p = preset("thesis-2bar")
    m = mass_preset("thesis-2bar")
    fm = free_modes(p, m.rho_A, m.rho_I, n_max=6)
    K, M, _ = ring_matrices(fm.n, p, m, fm.foundation)
    for k in range(7):
        for j in range(3):
            x = fm.amplitudes[k, j]
            r = K[k] @ x - fm.omega[k, j] ** 2 * M * x
            assert np.linalg.norm(r) <= 1e-9 * np.linalg.norm(K[k]) * np.linalg.norm(x)
    th = np.linspace(0, 2 * np.pi, 9)
    ur, ut, phi = fm.shape(3, "flexural", th)
    W, U, Phi = fm.amplitudes[3][list(fm.branch[3]).index("flexural")]
    np.testing.assert_allclose(ur, W * np.cos(3 * th))
    np.testing.assert_allclose(ut, U * np.sin(3 * th))
    assert max(abs(W), abs(U), fm.foundation.radius * abs(Phi)) == pytest.approx(1.0)


def test_sidewall_linearizations_bound_the_mean():
    p = preset("thesis-2bar").replace(K_rC=2e4)
    fs = {
        s: free_modes(p, 3.43, 5.6e-5, sidewall=s).f_Hz for s in ("compression", "mean", "tension")
    }
    assert np.all(fs["compression"] <= fs["mean"] + 1e-9)
    assert np.all(fs["mean"] <= fs["tension"] + 1e-9)
    mem = free_modes(p, 3.43, 5.6e-5, sidewall="membrane")
    assert mem.foundation.K_r == pytest.approx(2 * 2e5 * 3.5524, rel=2e-3)  # 710 kPa each
    assert mem.foundation.F_p == pytest.approx(2 * 8125.0)


def test_mass_specs_and_validation():
    assert RHO_A_SPEC.unit == "kg/m" and RHO_I_SPEC.unit == "kg·m"
    assert mass_specs() == (RHO_A_SPEC, RHO_I_SPEC)
    for bad in (0.0, -1.0):
        with pytest.raises(OutOfRangeError, match="rho_A .* must be positive"):
            BeltMass(bad, 1e-4)
    with pytest.raises(InputError, match="rho_I = nan is not a finite number"):
        BeltMass(3.0, float("nan"))
    with pytest.raises(OutOfRangeError, match=r"rho_A = 1000 kg/m is out of range"):
        BeltMass(1000.0, 1e-4)
    with pytest.raises(InputError, match="rho_A must be a number"):
        BeltMass("heavy", 1e-4)
    with pytest.raises(InputError, match="n_max"):
        free_modes(preset("thesis-2bar"), 3.0, 1e-4, n_max=-1)
    with pytest.raises(InputError, match="sidewall"):
        free_modes(preset("thesis-2bar"), 3.0, 1e-4, sidewall="stiff")
    with pytest.raises(InputError, match="membrane sidewall needs"):
        free_modes(preset("thesis-0bar"), 3.0, 1e-4, sidewall="membrane")
    assert set(MASS_PRESETS) == {"thesis-2bar", "thesis-0bar", "non-pneumatic"}
