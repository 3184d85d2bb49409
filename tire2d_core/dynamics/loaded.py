"""In-plane modes of the loaded tire: the FE linearized about its static contact state.

The static state is the geometrically nonlinear FE's converged solution on flat ground
(:func:`tire2d_core.fe.fe_solve`: inflation by the follower pressure, then the ground raised
by D, frictionless unilateral contact).  About it (docs/dynamics.md):

* **stiffness**: the FE's consistent tangent at that state, material and geometric (the
  element tangent with the prestress N, Q), the follower pressure's load stiffness and the
  sidewall's, each node on its active branch of the bilinear law (K_r^T above r_inf, K_r^C
  below; a node exactly at r_inf, as every node of the unloaded tire, takes the kink's
  linearization ``sidewall`` of :func:`tire2d_core.dynamics.free_modes`); or, with
  ``sidewall="membrane"``, the membrane sidewall's smooth tangent (the FE's membrane law).
  The circumferential spring of the FE is not derived from a potential (a force along the
  current e_θ), so the loaded tangent has a small skew part (∝ the spring force); it is
  dropped, (K + Kᵀ)/2, for the symmetric eigen-solve and its size is reported
  (``asymmetry``);
* **mass**: consistent, linear two-node elements on the stress-free reference chords L0:
  ρA L0/6 [[2, 1], [1, 2]] on x and y, ρI L0/6 [[2, 1], [1, 2]] on the section angle;
* **the patch**: the nodes on the ground in the static state are held on it, a bilateral
  normal constraint (δy = 0); tangentially they stick (δx = 0, default) or slip freely
  (``slip=True``);
* **symmetry**: the static state is symmetric about the contact centre, so the modes
  split: symmetric ones on the half ring with x and ψ fixed at Θ = 0 and π (the static
  FE's conditions), antisymmetric ones with y fixed there.  Both are solved (sparse
  shift-invert Lanczos, scipy ``eigsh``) and merged in ascending order.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from ..errors import Cancelled, ConvergenceError, InputError
from ..fe.beam import beam_forces
from ..fe.foundation import pressure_forces, spring_forces
from ..fe.membrane import DEFAULT_SIDEWALLS, L_REFERENCE, W_REFERENCE
from ..fe.mesh import DEFAULT_ELEMENTS
from ..fe.solve import (
    _build,
    _check_deflection,
    _check_elements,
    _equilibrium,
    _march,
    _Model,
    _NotConverged,
    _sidewall,
    _State,
)
from ..model.params import TireParams, validate_theta_L_deg
from .mass import BeltMass
from .ring import SIDEWALL_TANGENTS

__all__ = ["SYMMETRIES", "LoadedModes", "loaded_modes", "fe_free_modes", "DEFAULT_MODES"]

#: Labels of a mode's symmetry about the vertical line through the centre of contact.
SYMMETRIES = ("symmetric", "antisymmetric")
#: Modes returned by default (the lowest, both symmetries together).
DEFAULT_MODES = 20
_KINK = 1e-9  # |r − r_inf| below this × R: the node is at the kink of the bilinear law


def _kink_stiffness(params: TireParams, sidewall: str) -> float:
    return {
        "mean": 0.5 * (params.K_rT + params.K_rC),
        "tension": params.K_rT,
        "compression": params.K_rC,
    }[sidewall]


def tangent(m: _Model, u: np.ndarray, K_kink: float) -> scipy.sparse.csr_matrix:
    """The FE's tangent stiffness at displacement ``u`` [N/m], the bilinear sidewall on each
    node's active branch and ``K_kink`` [Pa] at a node on the kink (unsymmetric)."""
    p, mesh = m.p, m.mesh
    _, Ke, _ = beam_forces(mesh, u, p.EA, p.GA, p.EI, tangent=True, law=m.beam_law)
    if m.sidewall is None:
        tol = _KINK * p.R

        def radial(stretch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            K_r = np.where(stretch > tol, p.K_rT, np.where(stretch < -tol, p.K_rC, K_kink))
            return m.F_p + K_r * stretch, K_r

    else:
        radial = m.sidewall.pull
    _, dfs, _ = spring_forces(
        mesh,
        u,
        r_inf=m.r_inf,
        F_p=m.F_p,
        K_rT=p.K_rT,
        K_rC=p.K_rC,
        K_theta=m.K_theta,
        linear=False,
        radial=radial,
    )
    _, dfp = pressure_forces(mesh, u, P=p.P, b=p.b, linear=False)
    data = np.concatenate([Ke.ravel(), -dfs.ravel(), -dfp.ravel()])
    n = mesh.n_dofs
    return scipy.sparse.coo_matrix((data, (m.rows, m.cols)), shape=(n, n)).tocsr()


def mass_matrix(m: _Model, mass: BeltMass) -> scipy.sparse.csr_matrix:
    """Consistent mass matrix of the half ring [kg, kg·m²] (module docstring)."""
    mesh = m.mesh
    L0 = mesh.L0
    e = np.array([[2.0, 1.0], [1.0, 2.0]]) * (L0 / 6.0)
    rows, cols, vals = [], [], []
    for k, rho in ((0, mass.rho_A), (1, mass.rho_A), (2, mass.rho_I)):
        i = mesh.dofs[:, k]
        j = mesh.dofs[:, 3 + k]
        for a, b, w in ((i, i, e[0, 0]), (i, j, e[0, 1]), (j, i, e[1, 0]), (j, j, e[1, 1])):
            rows.append(a)
            cols.append(b)
            vals.append(np.full(a.shape, rho * w))
    n = mesh.n_dofs
    return scipy.sparse.coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    ).tocsr()


def _fixed_dofs(m: _Model, active: np.ndarray, symmetry: str, slip: bool) -> np.ndarray:
    mesh = m.mesh
    last = 3 * mesh.n_elements
    ends = mesh.fixed if symmetry == "symmetric" else np.array([1, last + 1])
    nodes = np.nonzero(active)[0]
    ground = [3 * nodes + 1] if slip else [3 * nodes + 1, 3 * nodes]
    return np.unique(np.concatenate([ends, *ground]))


def _eigen(
    K: scipy.sparse.csr_matrix,
    M: scipy.sparse.csr_matrix,
    fixed: np.ndarray,
    k: int,
    what: str,
) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` lowest ω² [s⁻²] and mode vectors (full dof vectors) of the symmetric pencil
    (K, M) with the dofs ``fixed`` held."""
    n = K.shape[0]
    free = np.ones(n, dtype=bool)
    free[fixed] = False
    Kf = K[free][:, free]
    Mf = M[free][:, free]
    k = min(k, Kf.shape[0] - 2)
    # shift below zero: a rigid-body mode (K_θ = 0) makes K singular
    scale = abs(Kf.diagonal()).max() / Mf.diagonal().max()
    sigma = -1e-6 * scale
    try:
        lam, vec = scipy.sparse.linalg.eigsh(Kf.tocsc(), k=k, M=Mf.tocsc(), sigma=sigma)
    except (RuntimeError, scipy.sparse.linalg.ArpackError) as e:
        raise ConvergenceError(f"the eigen-solve of the {what} modes failed ({e})") from None
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    if lam[0] < -1e-8 * scale:
        raise InputError(
            f"the {what} tangent stiffness is not positive (ω² = {lam[0]:.4g} s⁻²): the "
            "static state is unstable, it has no natural frequencies"
        )
    full = np.zeros((n, len(lam)))
    full[free] = vec
    return np.clip(lam, 0.0, None), full


def _full_ring(m: _Model, vec: np.ndarray, symmetric: bool):
    """A half-ring dof vector as full-ring node arrays (u_x, u_y, φ), angles −π+Δ … π."""
    n = m.mesh.n_elements
    ux, uy, ph = vec[0::3], vec[1::3], vec[2::3]
    left = np.arange(n - 1, 0, -1)
    sx, sy = (-1.0, 1.0) if symmetric else (1.0, -1.0)
    return (
        np.concatenate([sx * ux[left], ux]),
        np.concatenate([sy * uy[left], uy]),
        np.concatenate([sx * ph[left], ph]),
    )


@dataclass(frozen=True, eq=False)
class LoadedModes:
    """In-plane modes of the tire held on the ground, about the FE's static state (SI).

    Full-ring node arrays run over the reference angles ``theta`` = −π + Δ … π (Θ from the
    centre of contact, counter-clockwise; the rim centre at the origin, y up).

    Attributes
    ----------
    params : TireParams
    mass : BeltMass
    deflection : float
        Ground displacement D of the static state from the inflated tire [m].
    load : float
        The FE's vertical load at it [N].
    contact_length : float
        The static patch's length [m].
    contact_nodes : int
        Nodes held on the ground (half ring, the centre node included).
    slip : bool
        Patch nodes free to slide (True) or stuck (False).
    n_elements : int
        Elements on the half ring.
    sidewall : str
        The sidewall choice (``"mean"``, ``"tension"``, ``"compression"``: the bilinear
        springs on their active branches; ``"membrane"``).
    omega : ndarray
        Angular frequencies [rad/s], ascending.
    symmetry : tuple of str
        ``"symmetric"`` or ``"antisymmetric"`` about the contact centre, per mode.
    theta : ndarray
        Reference angle of each full-ring node [rad].
    x, y : ndarray
        Static (loaded) node positions [m].
    shapes : ndarray, shape (modes, 3, nodes)
        (u_x [m], u_y [m], φ [rad]) of each mode, scaled to max(|u_x|, |u_y|) = 1.
    dominant_n : tuple of int
        Each mode's strongest circumferential harmonic n of (u_r, u_θ) around the ring (the
        wavenumber to draw it at beside the free modes).
    vertical_stiffness : float
        dF/dD of the static state from the tangent with the patch sliding, the FE's static
        contact [N/m] (the slope of its load–deflection curve at D).
    asymmetry : float
        ‖K − Kᵀ‖/‖K‖ (Frobenius, free dofs) of the tangent before symmetrizing.
    """

    params: TireParams
    mass: BeltMass
    deflection: float
    load: float
    contact_length: float
    contact_nodes: int
    slip: bool
    n_elements: int
    sidewall: str
    omega: np.ndarray
    symmetry: tuple[str, ...]
    theta: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    shapes: np.ndarray = field(repr=False)
    dominant_n: tuple[int, ...] = ()
    vertical_stiffness: float = 0.0
    asymmetry: float = 0.0

    @property
    def f_Hz(self) -> np.ndarray:
        """Frequencies [Hz], ascending."""
        return self.omega / (2.0 * math.pi)

    def rows(self) -> list[dict[str, object]]:
        """``[{"f_Hz": f, "symmetry": s}, ...]`` ascending (the CLI's JSON)."""
        return [
            {"f_Hz": float(f), "symmetry": s} for f, s in zip(self.f_Hz, self.symmetry, strict=True)
        ]


def _check_modes(n_modes: int) -> int:
    if (
        isinstance(n_modes, bool)
        or not isinstance(n_modes, (int, np.integer))
        or not 1 <= n_modes <= 200
    ):
        raise InputError(f"n_modes = {n_modes!r} is out of range; allowed an integer 1…200")
    return int(n_modes)


def _check_cancel(cancel: threading.Event | None) -> None:
    if cancel is not None and cancel.is_set():
        raise Cancelled("modal computation cancelled")


def _load_of(st: _State) -> float:
    return 2.0 * float(np.sum(st.lam))


def _vertical_stiffness(m: _Model, K: scipy.sparse.csr_matrix, active: np.ndarray) -> float:
    """dF/dD [N/m]: the patch nodes' heights moved by δD, the rest in equilibrium (sliding
    patch, symmetric half ring), F = 2 Σ reactions."""
    mesh = m.mesh
    n = mesh.n_dofs
    c = 3 * np.nonzero(active)[0] + 1
    fixed = np.concatenate([mesh.fixed, c])
    free = np.ones(n, dtype=bool)
    free[fixed] = False
    du = np.zeros(n)
    du[c] = 1.0
    rhs = -(K[free][:, c] @ np.ones(len(c)))
    du[free] = scipy.sparse.linalg.spsolve(K[free][:, free].tocsc(), rhs)
    return 2.0 * float(np.sum((K @ du)[c]))


def _static(
    m: _Model,
    deflection: float | None,
    load: float | None,
    cancel: threading.Event | None,
) -> tuple[_State, float]:
    """The static state at a ground displacement, or carrying a load (Newton on D with the
    tangent's dF/dD); returns it and the kink stiffness placeholder."""
    p = m.p
    if deflection is not None:
        first = min(deflection, 0.02 * p.R)
        states, _ = _march(m, [deflection], cancel, None, first)
        return states[-1]
    # prescribed load: start at the analytical model's deflection for it, then Newton on D
    from ..fe.solve import max_deflection
    from ..model.solver import solve

    top = max_deflection(p)
    try:
        D = min(solve(p, load=load, n_theta=3).deflection, top)
    except ValueError:
        D = 0.5 * top
    st = _march(m, [D], cancel, None, min(D, 0.02 * p.R))[0][-1]
    for _ in range(30):
        F = _load_of(st)
        if abs(F - load) <= 1e-8 * load:
            return st
        k = _vertical_stiffness(m, tangent(m, st.u, 0.5 * (p.K_rT + p.K_rC)), st.active)
        Dn = st.D + (load - F) / k
        if not 0.0 < Dn <= top:
            Dn = min(max(Dn, 0.5 * st.D), top)
            if Dn == st.D:
                raise InputError(
                    f"load = {load:g} N is out of reach of the FE model: it carries "
                    f"{F:g} N at its largest deflection {top:g} m (R/4)"
                )
        try:
            u, active, lam, _ = _equilibrium(m, st.u, Dn, st.active.copy(), cancel)
            st = _State(Dn, u, active, lam)
        except _NotConverged:
            st = _march(m, [Dn], cancel, None, min(Dn, 0.02 * p.R))[0][-1]
    raise ConvergenceError(f"the FE state carrying load = {load:g} N was not found")


def _common(params, rho_A, rho_I, n_elements, sidewall, L, W, count):
    if not isinstance(params, TireParams):
        raise InputError(f"params must be a TireParams, got {type(params).__name__}")
    mass = BeltMass(rho_A, rho_I)
    if sidewall not in SIDEWALL_TANGENTS:
        raise InputError(f"sidewall = {sidewall!r}; choose one of {', '.join(SIDEWALL_TANGENTS)}")
    sw = _sidewall(params, "membrane" if sidewall == "membrane" else "springs", L, W, count)
    K_kink = _kink_stiffness(params, sidewall) if sw is None else 0.0
    m = _build(params, False, _check_elements(n_elements), "centre-line", sw)
    return mass, m, K_kink


def _modes(m, mass, u, active, K_kink, slip, n_modes, cancel, progress, step0, total):
    K = tangent(m, u, K_kink)
    M = mass_matrix(m, mass)
    Ks = 0.5 * (K + K.T)
    results = []
    for i, sym in enumerate(SYMMETRIES):
        _check_cancel(cancel)
        fixed = _fixed_dofs(m, active, sym, slip)
        lam, vec = _eigen(Ks, M, fixed, n_modes, f"{sym} loaded" if active.any() else sym)
        results.append((sym, lam, vec))
        if progress is not None:
            progress(step0 + i + 1, total)
    free = np.ones(m.mesh.n_dofs, dtype=bool)
    free[m.mesh.fixed] = False
    Kf = K[free][:, free]
    skew = scipy.sparse.linalg.norm(Kf - Kf.T) / scipy.sparse.linalg.norm(Kf)
    lam = np.concatenate([r[1] for r in results])
    sym = [s for s, lam_s, _ in results for _ in lam_s]
    shapes = []
    for s, _, vec in results:
        for j in range(vec.shape[1]):
            ux, uy, ph = _full_ring(m, vec[:, j], s == "symmetric")
            big = max(np.max(np.abs(ux)), np.max(np.abs(uy)))
            idx = np.argmax(np.maximum(np.abs(ux), np.abs(uy)))
            sign = np.sign(ux[idx] if abs(ux[idx]) >= abs(uy[idx]) else uy[idx]) or 1.0
            shapes.append(np.stack([ux, uy, ph]) * (sign / big))
    order = np.argsort(lam, kind="stable")[:n_modes]
    return (
        np.sqrt(lam[order]),
        tuple(sym[i] for i in order),
        np.array(shapes)[order],
        K,
        float(skew),
    )


def _dominant_n(theta: np.ndarray, shapes: np.ndarray) -> tuple[int, ...]:
    """Strongest harmonic of the radial and circumferential displacement of each shape
    (nodes equally spaced in Θ around the full ring)."""
    s, c = np.sin(theta), np.cos(theta)
    ur = shapes[:, 0] * s[None] - shapes[:, 1] * c[None]  # e_r = (sin Θ, −cos Θ)
    ut = shapes[:, 0] * c[None] + shapes[:, 1] * s[None]  # e_θ = (cos Θ, sin Θ)
    power = np.abs(np.fft.rfft(ur, axis=1)) ** 2 + np.abs(np.fft.rfft(ut, axis=1)) ** 2
    return tuple(int(k) for k in np.argmax(power, axis=1))


def _positions(m: _Model, u: np.ndarray):
    mesh = m.mesh
    x = mesh.X[:, 0] + u[0::3]
    y = mesh.X[:, 1] + u[1::3]
    n = mesh.n_elements
    left = np.arange(n - 1, 0, -1)
    theta = np.concatenate([-mesh.theta[left], mesh.theta])
    return theta, np.concatenate([-x[left], x]), np.concatenate([y[left], y])


def loaded_modes(
    params: TireParams,
    rho_A: float,
    rho_I: float,
    *,
    deflection: float | None = None,
    load: float | None = None,
    theta_L_deg: float | None = None,
    slip: bool = False,
    n_modes: int = DEFAULT_MODES,
    n_elements: int = DEFAULT_ELEMENTS,
    sidewall: str = "mean",
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
    progress: Callable[[int, int], None] | None = None,
    cancel: threading.Event | None = None,
) -> LoadedModes:
    """Natural frequencies and shapes of the tire pressed on the ground (module docstring).

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    rho_A, rho_I : float
        Belt mass per unit length [kg/m] and rotary inertia per unit length [kg·m].
    deflection, load, theta_L_deg : float or None
        Exactly one: the FE's ground displacement D [m] (0 < D ≤ R/4); the load [N] the FE
        state carries; or a contact half-angle [deg], for which the static state is the FE
        at the analytical model's (P*-corrected) deflection D(θ_L), as the dashboard's FE
        check compares them.
    slip : bool
        Patch nodes slide freely along the ground (True) or stick (False, default).
    n_modes : int
        Lowest modes returned, both symmetries together (default 20).
    n_elements : int
        Elements on the half ring (default 360, the FE check's mesh).
    sidewall : str
        As in :func:`~tire2d_core.dynamics.free_modes`: ``"mean"`` (default), ``"tension"``,
        ``"compression"`` (the FE with the entered bilinear springs; nodes off the inflated
        radius use their branch, the value is the linearization of a node exactly on it) or
        ``"membrane"`` (the FE with thesis 2.1's membrane sidewall, ``fe_solve(sidewall=
        "membrane")``).
    sidewall_L, sidewall_W, sidewalls
        The membrane's chord and sagitta [m] and count, as in :func:`tire2d_core.fe.fe_solve`.
    progress : callable or None
        Called as ``progress(done, total)`` after the static solve and each eigen-solve.
    cancel : threading.Event or None
        Set it to stop the computation (raises :class:`~tire2d_core.errors.Cancelled`).

    Returns
    -------
    LoadedModes
    """
    given = [v is not None for v in (deflection, load, theta_L_deg)]
    if sum(given) != 1:
        raise InputError("give exactly one of deflection [m], load [N] and theta_L_deg [deg]")
    n_modes = _check_modes(n_modes)
    mass, m, K_kink = _common(
        params, rho_A, rho_I, n_elements, sidewall, sidewall_L, sidewall_W, sidewalls
    )
    if theta_L_deg is not None:
        from ..model.solver import solve

        validate_theta_L_deg(theta_L_deg)
        deflection = solve(params, theta_L_deg, n_theta=3).deflection
    if deflection is not None:
        deflection = _check_deflection(params, deflection)
    if load is not None:
        try:
            load = float(load)
        except (TypeError, ValueError):
            raise InputError(f"load must be a number in N, got {load!r}") from None
        if not math.isfinite(load) or load <= 0.0:
            raise InputError(f"load = {load:g} N is out of range; allowed a positive load")
    _check_cancel(cancel)
    st = _static(m, deflection, load, cancel)
    if progress is not None:
        progress(1, 3)
    omega, sym, shapes, K, skew = _modes(
        m, mass, st.u, st.active, K_kink, bool(slip), n_modes, cancel, progress, 1, 3
    )
    theta, x, y = _positions(m, st.u)
    from ..fe.solve import _solution

    sol = _solution(m, st, 0)
    for arr in (omega, theta, x, y, shapes):
        arr.flags.writeable = False
    return LoadedModes(
        params=params,
        mass=mass,
        deflection=st.D,
        load=_load_of(st),
        contact_length=sol.contact_length,
        contact_nodes=int(st.active.sum()),
        slip=bool(slip),
        n_elements=m.mesh.n_elements,
        sidewall=sidewall,
        omega=omega,
        symmetry=sym,
        theta=theta,
        x=x,
        y=y,
        shapes=shapes,
        dominant_n=_dominant_n(theta, shapes),
        vertical_stiffness=_vertical_stiffness(m, K, st.active),
        asymmetry=skew,
    )


def fe_free_modes(
    params: TireParams,
    rho_A: float,
    rho_I: float,
    *,
    n_modes: int = DEFAULT_MODES,
    n_elements: int = DEFAULT_ELEMENTS,
    sidewall: str = "mean",
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
) -> tuple[np.ndarray, tuple[str, ...]]:
    """The FE's modes of the free inflated tire (no ground): ω [rad/s] ascending and their
    symmetry labels; the independent check of :func:`free_modes` (docs/dynamics.md)."""
    n_modes = _check_modes(n_modes)
    mass, m, K_kink = _common(
        params, rho_A, rho_I, n_elements, sidewall, sidewall_L, sidewall_W, sidewalls
    )
    none = np.zeros(m.mesh.n_nodes, dtype=bool)
    omega, sym, _, _, _ = _modes(m, mass, m.u_inf, none, K_kink, False, n_modes, None, None, 0, 2)
    omega.flags.writeable = False
    return omega, sym
