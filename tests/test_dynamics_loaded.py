"""Modes from the FE (tire2d_core.dynamics.loaded): the free inflated tire converges to the
closed form, the ground's constraints interlace, the tangent is the load curve's slope."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from tire2d_core import preset
from tire2d_core.dynamics import free_modes, mass_preset
from tire2d_core.dynamics.loaded import (
    _build,
    _eigen,
    _fixed_dofs,
    _static,
    fe_free_modes,
    loaded_modes,
    mass_matrix,
    tangent,
)
from tire2d_core.errors import Cancelled, InputError
from tire2d_core.fe import fe_solve

RHO_A, RHO_I = 3.43, 5.6e-5


def _closed_form_list(fm, k):
    """The k lowest closed-form frequencies [Hz] as the half-ring FE sees them: each n ≥ 1
    twice (its symmetric and antisymmetric copy), n = 0 once."""
    f = [fm.f_Hz[0, j] for j in range(3)]
    f += [x for row in fm.f_Hz[1:] for x in row for _ in (0, 1)]
    return np.sort(f)[:k]


@pytest.mark.parametrize(
    ("name", "law"),
    [
        ("thesis-2bar", "mean"),
        ("thesis-0bar", "mean"),
        ("non-pneumatic", "mean"),
        ("thesis-2bar", "membrane"),
    ],
)
def test_fe_free_modes_converge_to_the_closed_form_at_second_order(name, law):
    p = preset(name)
    m = mass_preset(name)
    exact = _closed_form_list(free_modes(p, m.rho_A, m.rho_I, n_max=40, sidewall=law), 12)
    errs = []
    for ne in (45, 90, 180, 360):
        om, _ = fe_free_modes(p, m.rho_A, m.rho_I, n_modes=12, n_elements=ne, sidewall=law)
        f = om / (2 * np.pi)
        scale = exact[exact > 1e-6 * exact[-1]]
        err = np.abs(f - exact)[exact > 1e-6 * exact[-1]] / scale
        errs.append(err.max())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert errs[-1] < 2e-4, errs
    assert np.all((orders > 1.8) & (orders < 2.3)), (errs, orders)


def test_fe_free_modes_symmetry_labels():
    """Each n ≥ 1 frequency comes once symmetric and once antisymmetric; the breathing
    (n = 0 extensional) is symmetric, the rotation antisymmetric."""
    p = preset("thesis-0bar")
    om, sym = fe_free_modes(p, RHO_A, RHO_I, n_modes=120, n_elements=180)
    fm = free_modes(p, RHO_A, RHO_I, n_max=10)
    f = om / (2 * np.pi)
    assert f[-1] > fm.frequency(0, "extensional")
    for branch, family in (("flexural", "antisymmetric"), ("extensional", "symmetric")):
        near = np.abs(f - fm.frequency(0, branch)) < 1e-3 * fm.frequency(0, branch)
        assert list(np.array(sym)[near]) == [family]
    for n in (2, 3):
        near = np.abs(f - fm.frequency(n, "flexural")) < 1e-3 * f.max()
        assert sorted(np.array(sym)[near]) == ["antisymmetric", "symmetric"]


def _loaded_model(name="thesis-2bar", D=0.02, n_elements=180):
    p = preset(name)
    model = _build(p, False, n_elements, "centre-line", None)
    st = _static(model, D, None, None)
    K = tangent(model, st.u, 0.5 * (p.K_rT + p.K_rC))
    return model, st, 0.5 * (K + K.T), mass_matrix(model, mass_preset(name))


@pytest.mark.parametrize("symmetry", ["symmetric", "antisymmetric"])
def test_constraints_interlace_with_the_prestress_fixed(symmetry):
    """Cauchy: holding r more dofs of the same (K, M) puts λ_i ≤ λ_i^c ≤ λ_{i+r}."""
    model, st, K, M = _loaded_model()
    none = np.zeros_like(st.active)
    base = _fixed_dofs(model, none, symmetry, slip=False)
    k = 24
    lam, _ = _eigen(K, M, base, k + 14, "free")
    one = np.zeros_like(st.active)
    one[2] = True  # one patch node's height
    lam1, _ = _eigen(K, M, _fixed_dofs(model, one, symmetry, slip=True), k, "one node")
    tol = 1e-9 * lam.max()
    assert np.all(lam[:k] <= lam1 + tol) and np.all(lam1 <= lam[1 : k + 1] + tol)
    fixed = _fixed_dofs(model, st.active, symmetry, slip=False)
    r = len(fixed) - len(base)
    lam_c, _ = _eigen(K, M, fixed, k, "patch")
    assert np.all(lam[:k] <= lam_c + tol) and np.all(lam_c <= lam[r : k + r] + tol)
    assert np.all(lam_c > lam[:k] * (1 + 1e-6))  # the patch does stiffen every mode here


def test_tangent_reproduces_the_slope_of_the_load_curve():
    p = preset("thesis-2bar")
    lm = loaded_modes(p, RHO_A, RHO_I, deflection=0.02, n_elements=180, n_modes=2)
    h = 2e-6
    lo = fe_solve(p, 0.02 - h, n_elements=180)
    hi = fe_solve(p, 0.02 + h, n_elements=180)
    assert np.array_equal(lo.in_contact, hi.in_contact)  # one smooth piece of the curve
    slope = (hi.load - lo.load) / (2 * h)
    assert lm.vertical_stiffness == pytest.approx(slope, rel=1e-4)
    assert lm.load == pytest.approx(fe_solve(p, 0.02, n_elements=180).load, rel=1e-9)


def test_loaded_modes_results():
    p = preset("thesis-2bar")
    done = []
    lm = loaded_modes(p, RHO_A, RHO_I, deflection=0.02, progress=lambda i, n: done.append((i, n)))
    assert done == [(1, 3), (2, 3), (3, 3)]
    assert len(lm.f_Hz) == 20 and np.all(np.diff(lm.f_Hz) >= 0)
    assert set(lm.symmetry) == {"symmetric", "antisymmetric"}
    assert lm.asymmetry < 1e-6
    assert lm.shapes.shape == (20, 3, 2 * lm.n_elements)
    for s, shape in zip(lm.symmetry, lm.shapes, strict=True):
        ux, uy, _ = shape
        assert max(np.abs(ux).max(), np.abs(uy).max()) == pytest.approx(1.0)
        # mirror: node i at Θ and node 2n − 2 − i at −Θ (Θ = 0 is index n − 1)
        n = lm.n_elements
        right = slice(n, 2 * n - 1)
        left = slice(n - 2, None, -1)
        sx = -1 if s == "symmetric" else 1
        np.testing.assert_allclose(ux[left], sx * ux[right], atol=1e-12)
        np.testing.assert_allclose(uy[left], -sx * uy[right], atol=1e-12)
    on_ground = lm.y < lm.y.min() + 1e-9
    for shape in lm.shapes:  # stuck patch: no motion of the nodes on the ground
        assert np.abs(shape[:2, on_ground]).max() < 1e-12
    slip = loaded_modes(p, RHO_A, RHO_I, deflection=0.02, slip=True)
    assert np.all(slip.f_Hz <= lm.f_Hz * (1 + 1e-9))  # fewer constraints, lower modes
    rows = lm.rows()
    assert rows[0].keys() == {"f_Hz", "symmetry"}
    assert len(lm.dominant_n) == 20 and lm.dominant_n[2:6] == (2, 2, 3, 3)


def test_dominant_wavenumber_of_a_shape():
    from tire2d_core.dynamics.loaded import _dominant_n

    theta = np.linspace(-np.pi, np.pi, 720, endpoint=False)
    for n in (0, 1, 4, 9):
        ur, ut = np.cos(n * theta), -np.sin(n * theta) / max(n, 1)
        ux = ur * np.sin(theta) + ut * np.cos(theta)
        uy = -ur * np.cos(theta) + ut * np.sin(theta)
        shape = np.stack([ux, uy, 0 * ux])[None]
        assert _dominant_n(theta, shape) == (n,)


def test_prescribed_load_and_angle():
    p = preset("thesis-2bar")
    lm = loaded_modes(p, RHO_A, RHO_I, load=2000.0, n_modes=4, n_elements=180)
    assert lm.load == pytest.approx(2000.0, rel=1e-6)
    from tire2d_core import solve

    th = loaded_modes(p, RHO_A, RHO_I, theta_L_deg=5.0, n_modes=4, n_elements=180)
    assert th.deflection == pytest.approx(solve(p, 5.0).deflection, rel=1e-9)


def test_bad_input_and_cancel():
    p = preset("thesis-2bar")
    with pytest.raises(InputError, match="exactly one"):
        loaded_modes(p, RHO_A, RHO_I)
    with pytest.raises(InputError, match="exactly one"):
        loaded_modes(p, RHO_A, RHO_I, deflection=0.01, load=100.0)
    with pytest.raises(InputError, match="deflection"):
        loaded_modes(p, RHO_A, RHO_I, deflection=0.5)
    with pytest.raises(InputError, match="rho_A"):
        loaded_modes(p, -1.0, RHO_I, deflection=0.01)
    with pytest.raises(InputError, match="sidewall = 'stiff'"):
        loaded_modes(p, RHO_A, RHO_I, deflection=0.01, sidewall="stiff")
    with pytest.raises(InputError, match="membrane sidewall needs"):
        loaded_modes(preset("thesis-0bar"), RHO_A, RHO_I, deflection=0.01, sidewall="membrane")
    with pytest.raises(InputError, match="n_modes"):
        loaded_modes(p, RHO_A, RHO_I, deflection=0.01, n_modes=0)
    ev = threading.Event()
    ev.set()
    with pytest.raises(Cancelled):
        loaded_modes(p, RHO_A, RHO_I, deflection=0.01, cancel=ev)
