"""Hoppe's thin ring (J. reine angew. Math. 73, 1871; in Love, A Treatise on the Mathematical
Theory of Elasticity, 4th ed., 1927, §293; Soedel, Vibrations of Shells and Plates, 3rd ed.,
2004, the ring's in-plane modes): the extensible, shear-rigid ring without rotary inertia,
foundation or pressure has, per n, the two roots λ of

    λ² − (1 + n²)(1 + k n²) λ + k n²(n² − 1)² = 0,   λ = ω² ρA R²/EA,  k = EI/(EA R²).

tire2d's free ring (tire2d_core.dynamics.ring) tends to them as GA → ∞ and ρI → 0."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from tire2d_core.dynamics import BeltMass
from tire2d_core.dynamics.ring import classify, foundation, ring_matrices, solve_ring

R, B = 0.3263, 0.1829


def _ring(**kw):
    base = dict(EA=1e7, EI=6.0, GA=800.0, K_theta=0.0, K_rT=0.0, K_rC=0.0, F_p=0.0, P=0.0)
    base.update(kw)
    return SimpleNamespace(R=R, b=B, **base)


def _omega(p, mass, n):
    n = np.asarray(n)
    fnd = foundation(p, "mean")
    K, M, _ = ring_matrices(n, p, mass, fnd)
    om, vecs = solve_ring(n, K, M)
    return om, classify(vecs, n.astype(float), p, mass, fnd)


def test_thin_ring_classical_frequencies():
    """Extensible Euler–Bernoulli ring without foundation, pressure or rotary inertia (GA →
    ∞, ρI → 0): λ² − (1 + n²)(1 + k n²) λ + k n²(n² − 1)² = 0 with λ = ω² ρA R²/EA and
    k = EI/(EA R²) (Hoppe's ring; e.g. Soedel, Vibrations of Shells and Plates, ch. on rings)."""
    mass = BeltMass(3.0, 1e-9)
    p = _ring(GA=1e10)
    n = np.arange(1, 16)
    om, lab = _omega(p, mass, n)
    k = p.EI / (p.EA * R**2)
    bq = (1 + n**2) * (1 + k * n**2)
    c = k * n**2 * (n**2 - 1) ** 2
    lam_lo = (bq - np.sqrt(bq**2 - 4 * c)) / 2
    lam_hi = (bq + np.sqrt(bq**2 - 4 * c)) / 2
    to_w = np.sqrt(p.EA / (mass.rho_A * R**2))
    flex = om[lab == 0]
    ext = om[lab == 1]
    np.testing.assert_allclose(flex[1:], to_w * np.sqrt(lam_lo[1:]), rtol=1e-6)
    np.testing.assert_allclose(ext, to_w * np.sqrt(lam_hi), rtol=1e-6)
    assert flex[0] < 1e-6 * flex[1]  # n = 1 flexural: the rigid translation


def test_rigid_ring_limit():
    """A stiff belt on the sidewall is the rigid ring of the SWIFT/MF-Swift tire models: its
    translation (n = 1) at ω² = a(K_r + K_θ)/(2R ρA) and its rotation (n = 0, the wind-up
    mode) at ω² = a K_θ/(R(ρA + ρI/a²)): the relations docs/dynamics.md uses to compare
    with published rigid-ring frequencies."""
    mass = BeltMass(3.43, 5.6e-5)
    p = _ring(EA=1e11, GA=1e11, EI=1e4, K_rT=1.4e6, K_rC=1.4e6, K_theta=2.4e5, P=2e5)
    fnd = foundation(p, "mean")
    a = fnd.radius
    om, lab = _omega(p, mass, [0, 1])
    trans = a * (1.4e6 + 2.4e5) / (2 * R * mass.rho_A)
    rot = a * 2.4e5 / (R * (mass.rho_A + mass.rho_I / a**2))
    np.testing.assert_allclose(om[1][lab[1] == 0][0] ** 2, trans, rtol=1e-4)
    np.testing.assert_allclose(om[0][lab[0] == 0][0] ** 2, rot, rtol=1e-9)
