"""Newton solution of the ring on the sidewall foundation pressed on rigid flat ground.

Sequence (docs/fe.md): the stress-free ring is inflated first (the follower pressure and
F_p give a uniform expansion of the polygon, computed in closed form, so that the springs'
neutral radius r_inf is the model's own inflated radius); then the ground, a rigid line
y = −r_inf + D, is raised by D in increments.  Contact is frictionless and unilateral, by an
active set on the belt nodes: a node on the ground has its height prescribed (the
multiplier is the reaction of that dof), a node whose reaction pulls is released, a node
below the ground is added, until both hold.  Each increment starts from the previous
converged state extrapolated along the curve; a failed increment is halved.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from ..errors import Cancelled, ConvergenceError, InputError
from ..model.params import TireParams
from ..model.ring import inflation_displacement
from .beam import BEAM_LAWS, beam_forces
from .foundation import pressure_forces, spring_forces
from .membrane import (
    DEFAULT_SIDEWALLS,
    L_REFERENCE,
    SIDEWALL_LAWS,
    W_REFERENCE,
    MembraneSidewall,
    membrane_sidewall,
    normalized_pull,
)
from .mesh import DEFAULT_ELEMENTS, RingMesh, ring_mesh
from .results import FECurve, FESolution, SidewallInfo

__all__ = [
    "fe_solve",
    "fe_load_curve",
    "DEFAULT_ELEMENTS",
    "default_deflections",
    "max_deflection",
]

_MAX_NEWTON = 40
# the membrane's pull grows like 1/√(s0 − L − Δ) towards straight cords: Newton needs more
# (damped) iterations there when the sidewall is nearly flat (small W)
_MAX_NEWTON_MEMBRANE = 100
#: A deflection increment below this × R that fails at a membrane limit ends the solve there.
_LIMIT_RESOLUTION = 1e-4
_MAX_CONTACT_PASSES = 60
_MAX_HALVINGS = 12
_MAX_STEP = 0.02


def max_deflection(params: TireParams) -> float:
    """Largest ground displacement accepted, R/4 [m] (a half patch of about 40°, beyond
    the flat-contact tire the model describes)."""
    return 0.25 * params.R


def _check_deflection(params: TireParams, D: float, name: str = "deflection") -> float:
    try:
        D = float(D)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number in m, got {D!r}") from None
    top = max_deflection(params)
    if not math.isfinite(D) or not 0.0 < D <= top:
        raise InputError(
            f"{name} = {D:g} m is out of range; allowed range (0, {top:g}] m "
            f"(0 < D ≤ R/4 for R = {params.R:g} m)"
        )
    return D


def _check_elements(n_elements: int) -> int:
    if (
        isinstance(n_elements, bool)
        or not isinstance(n_elements, (int, np.integer))
        or not 16 <= n_elements <= 20_000
    ):
        raise InputError(
            f"n_elements = {n_elements!r} is out of range; allowed an integer "
            "16…20000 (elements on the half ring)"
        )
    return int(n_elements)


def _check_law(beam_law: str) -> str:
    if beam_law not in BEAM_LAWS:
        raise InputError(f"beam_law = {beam_law!r}; choose one of {', '.join(BEAM_LAWS)}")
    return beam_law


def _sidewall(
    params: TireParams, sidewall: str, L: float, W: float, count: int
) -> MembraneSidewall | None:
    """The membrane sidewall of ``sidewall="membrane"`` (checked), None for the springs."""
    if sidewall not in SIDEWALL_LAWS:
        raise InputError(f"sidewall = {sidewall!r}; choose one of {', '.join(SIDEWALL_LAWS)}")
    if sidewall == "springs":
        return None
    return membrane_sidewall(params.P, params.b, params.R, L, W, count)


@dataclass(frozen=True, eq=False)
class _Model:
    params: TireParams
    linear: bool
    beam_law: str
    sidewall: MembraneSidewall | None  # None: the entered springs
    F_p: float  # inflated sidewall pull [N/m]: params.F_p, or the membrane's
    K_theta: float  # circumferential stiffness [Pa]: params.K_theta (+ the membrane's C·P)
    mesh: RingMesh
    r_inf: float
    u_inf: np.ndarray  # inflated state
    K0: scipy.sparse.csr_matrix | None
    rows: np.ndarray
    cols: np.ndarray
    force_scale: float

    @property
    def p(self) -> TireParams:
        return self.params


def _build(
    params: TireParams,
    linear: bool,
    n_elements: int,
    beam_law: str = "centre-line",
    sidewall: MembraneSidewall | None = None,
) -> _Model:
    p = params
    if sidewall is None:
        if p.K_rT == 0.0 and p.K_theta == 0.0:
            raise InputError(
                "K_rT = 0 and K_theta = 0: the belt has no sidewall support where it moves "
                "outward (tension side); make K_rT or K_theta positive"
            )
        F_p, K_theta, K_r = p.F_p, p.K_theta, max(p.K_rT, p.K_rC)
    else:  # F_p from P and the geometry (2.1.7); K_θ = entered + C·P (2.1.20)
        F_p, K_theta = sidewall.F_p, p.K_theta + sidewall.K_theta_pressure
        K_r = sidewall.count * sidewall.P * float(normalized_pull(0.0, sidewall.L, sidewall.W)[1])
    # linear: the thesis's loaded problem on the inflated ring R_i (notes §6); nonlinear:
    # the stress-free uninflated ring R, inflated by the follower pressure.
    r_ref = p.R + inflation_displacement(p.R, p.P, p.b, F_p, p.EA) if linear else p.R
    mesh = ring_mesh(r_ref, n_elements)
    h = 0.5 * mesh.delta
    q = p.P * p.b * math.cos(h) - F_p * h / math.sin(h)
    if linear:  # uniform expansion of the polygon under the dead pressure (2.4.3)
        r_inf = r_ref + r_ref * r_ref * q / p.EA
    else:  # EA(λ − 1) = λ r_ref q: the follower pressure on the expanded polygon
        c = r_ref * q / p.EA
        if c >= 0.5:
            raise InputError(
                "P·b is too large for EA: the belt would stretch by more than "
                "100 % under inflation; lower P or raise EA"
            )
        r_inf = r_ref / (1.0 - c)
    u_inf = np.zeros(mesh.n_dofs)
    u_inf[0::3] = (r_inf / r_ref - 1.0) * mesh.X[:, 0]
    u_inf[1::3] = (r_inf / r_ref - 1.0) * mesh.X[:, 1]
    d = mesh.dofs
    beam_r = np.repeat(d, 6, axis=1).ravel()
    beam_c = np.tile(d, (1, 6)).ravel()
    nodes = np.arange(mesh.n_nodes)
    nd = np.column_stack([3 * nodes, 3 * nodes + 1])
    spr_r = np.repeat(nd, 2, axis=1).ravel()
    spr_c = np.tile(nd, (1, 2)).ravel()
    pd = d[:, [0, 1, 3, 4]]
    pr_r = np.repeat(pd, 4, axis=1).ravel()
    pr_c = np.tile(pd, (1, 4)).ravel()
    rows = np.concatenate([beam_r, spr_r, pr_r])
    cols = np.concatenate([beam_c, spr_c, pr_c])
    K0 = None
    if linear:
        _, Ke, _ = beam_forces(mesh, np.zeros(mesh.n_dofs), p.EA, p.GA, p.EI)
        K0 = scipy.sparse.coo_matrix(
            (Ke.ravel(), (beam_r, beam_c)), shape=(mesh.n_dofs,) * 2
        ).tocsr()
    scale = (
        max(p.GA, p.EI / r_ref**2, p.P * p.b * r_ref, K_r * r_ref**2, K_theta * r_ref**2, 1.0)
        * mesh.delta
    )
    return _Model(
        params=p,
        linear=linear,
        beam_law=beam_law,
        sidewall=sidewall,
        F_p=F_p,
        K_theta=K_theta,
        mesh=mesh,
        r_inf=r_inf,
        u_inf=u_inf,
        K0=K0,
        rows=rows,
        cols=cols,
        force_scale=scale,
    )


def _assemble(m: _Model, u: np.ndarray, tangent: bool = True):
    """Residual f_int − f_ext (without contact) and its tangent."""
    p, mesh = m.p, m.mesh
    n = mesh.n_dofs
    if m.linear:
        res = m.K0 @ u
        state = None
        Ke = None
    else:
        fe, Ke, state = beam_forces(mesh, u, p.EA, p.GA, p.EI, tangent=tangent, law=m.beam_law)
        res = np.zeros(n)
        np.add.at(res, mesh.dofs, fe)
    fs, dfs, stretch = spring_forces(
        mesh,
        u,
        r_inf=m.r_inf,
        F_p=m.F_p,
        K_rT=p.K_rT,
        K_rC=p.K_rC,
        K_theta=m.K_theta,
        linear=m.linear,
        radial=None if m.sidewall is None else m.sidewall.pull,
    )
    res[0::3] -= fs[:, 0]
    res[1::3] -= fs[:, 1]
    fp, dfp = pressure_forces(mesh, u, P=p.P, b=p.b, linear=m.linear)
    np.add.at(res, mesh.dofs[:, [0, 1, 3, 4]], -fp)
    if not tangent:
        return res, None
    parts = [-dfs.ravel()]
    parts.append(-dfp.ravel() if dfp is not None else np.zeros(16 * mesh.n_elements))
    if m.linear:
        K = (
            m.K0
            + scipy.sparse.coo_matrix(
                (
                    np.concatenate(parts),
                    (m.rows[36 * mesh.n_elements :], m.cols[36 * mesh.n_elements :]),
                ),
                shape=(n, n),
            ).tocsr()
        )
    else:
        K = scipy.sparse.coo_matrix(
            (np.concatenate([Ke.ravel(), *parts]), (m.rows, m.cols)), shape=(n, n)
        ).tocsr()
    return res, K


def _check_cancel(cancel: threading.Event | None) -> None:
    if cancel is not None and cancel.is_set():
        raise Cancelled("finite-element computation cancelled")


class _NotConverged(Exception):
    """A Newton solve or contact set failed; ``limit`` says which membrane limit a node was
    at (a dict of _near_limit) when that is why."""

    def __init__(self, message: str, limit: dict | None = None) -> None:
        super().__init__(message)
        self.limit = limit


def _stretch(m: _Model, u: np.ndarray) -> np.ndarray:
    """Radial displacement r − r_inf of every node [m] (as the sidewall law sees it)."""
    mesh = m.mesh
    if m.linear:
        th = mesh.theta
        return mesh.r_ref + u[0::3] * np.sin(th) - u[1::3] * np.cos(th) - m.r_inf
    return np.hypot(mesh.X[:, 0] + u[0::3], mesh.X[:, 1] + u[1::3]) - m.r_inf


def _inside(m: _Model, u: np.ndarray) -> bool:
    """All nodes strictly inside the membrane's range (−L, s0 − L)."""
    lo, hi = m.sidewall.limits
    d = _stretch(m, u)
    return bool(np.all(d > lo) and np.all(d < hi))


def _near_limit(m: _Model, u: np.ndarray) -> dict | None:
    """The node nearest a membrane limit if it is within 0.1 % of the range from it."""
    if m.sidewall is None:
        return None
    lo, hi = m.sidewall.limits
    d = _stretch(m, u)
    gap_lo, gap_hi = (d - lo) / (hi - lo), (hi - d) / (hi - lo)
    i_lo, i_hi = int(np.argmin(gap_lo)), int(np.argmin(gap_hi))
    if min(gap_lo[i_lo], gap_hi[i_hi]) > 1e-3:
        return None
    collapse = gap_lo[i_lo] <= gap_hi[i_hi]
    i = i_lo if collapse else i_hi
    return dict(
        collapse=collapse,
        node=i,
        theta_deg=float(np.degrees(m.mesh.theta[i])),
        stretch=float(d[i]),
        limit=lo if collapse else hi,
    )


def _newton(m: _Model, u: np.ndarray, fixed: np.ndarray, cancel) -> tuple[np.ndarray, int]:
    """Newton iterations with the dofs ``fixed`` held at their values in ``u``."""
    n = m.mesh.n_dofs
    free = np.ones(n, dtype=bool)
    free[fixed] = False
    tol = 1e-10 * m.mesh.r_ref  # about 1e3 × round-off of the positions
    if m.sidewall is not None and not _inside(m, u):
        raise _NotConverged("the start is outside the membrane's range", _near_limit(m, u))
    n_max = _MAX_NEWTON if m.sidewall is None else _MAX_NEWTON_MEMBRANE
    for it in range(1, n_max + 1):
        _check_cancel(cancel)
        res, K = _assemble(m, u)
        Kff = K[free][:, free].tocsc()
        try:
            du = scipy.sparse.linalg.splu(Kff).solve(-res[free])
        except RuntimeError as e:  # singular factor
            raise _NotConverged(str(e)) from None
        if not np.all(np.isfinite(du)):
            raise _NotConverged("non-finite Newton step")
        step = np.max(np.abs(du)) if du.size else 0.0
        if not m.linear and step > _MAX_STEP * m.mesh.r_ref:
            du *= _MAX_STEP * m.mesh.r_ref / step  # damped: a step moves < 2 % of R
        un = u.copy()
        un[free] += du
        if m.sidewall is not None:  # a membrane has a shape only on (−L, s0 − L): stay in
            for _ in range(60):
                if _inside(m, un):
                    break
                du *= 0.5
                un = u.copy()
                un[free] += du
            else:
                raise _NotConverged("a Newton step left the membrane's range", _near_limit(m, u))
        u = un
        if step <= tol:
            return u, it
    raise _NotConverged(f"Newton did not converge in {n_max} iterations", _near_limit(m, u))


def _equilibrium(
    m: _Model, u: np.ndarray, D: float, active: np.ndarray, cancel
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Contact by active set at ground displacement D: returns (u, active, reactions, its)."""
    mesh = m.mesh
    y_g = -m.r_inf + D
    ydof = 3 * np.arange(mesh.n_nodes) + 1
    seen: set[bytes] = set()
    single = False
    total = 0
    for _ in range(_MAX_CONTACT_PASSES):
        if not active.any():
            active = active.copy()
            active[0] = True
        u = u.copy()
        u[ydof[active]] = y_g - mesh.X[active, 1]
        fixed = np.concatenate([mesh.fixed, ydof[active]])
        u, its = _newton(m, u, fixed, cancel)
        total += its
        res, _ = _assemble(m, u, tangent=False)
        lam = np.where(active, res[ydof], 0.0)
        gap = mesh.X[:, 1] + u[ydof] - y_g
        lam_tol = 1e-10 * m.force_scale
        gap_tol = 1e-12 * mesh.r_ref
        pull = active & (lam < -lam_tol)
        below = ~active & (gap < -gap_tol)
        if not pull.any() and not below.any():
            return u, active, lam, total
        seen.add(active.tobytes())
        new = active.copy()
        if single:
            if pull.any():
                new[np.argmin(np.where(pull, lam, np.inf))] = False
            else:
                new[np.argmin(np.where(below, gap, np.inf))] = True
        else:
            new[pull] = False
            new[below] = True
        if new.tobytes() in seen:
            single = True
            new = active.copy()
            if pull.any():
                new[np.argmin(np.where(pull, lam, np.inf))] = False
            else:
                new[np.argmin(np.where(below, gap, np.inf))] = True
        active = new
    raise _NotConverged("the contact set did not settle")


@dataclass
class _State:
    D: float
    u: np.ndarray
    active: np.ndarray
    lam: np.ndarray


def _march(
    m: _Model, targets: Sequence[float], cancel, progress, first_step: float
) -> tuple[list[_State], int]:
    """Continuation through increasing ground displacements; one state per target."""
    mesh = m.mesh
    start = _State(0.0, m.u_inf.copy(), np.zeros(mesh.n_nodes, dtype=bool), np.zeros(mesh.n_nodes))
    history = [start]
    out: list[_State] = []
    iters = 0
    step = first_step
    for k, target in enumerate(targets):
        while history[-1].D < target:
            last = history[-1]
            Dn = min(target, last.D + step)
            if target - Dn < 1e-3 * step:
                Dn = target
            halvings = 0
            while True:
                u0 = last.u.copy()
                if len(history) > 1 and last.D > history[-2].D:  # secant predictor
                    prev = history[-2]
                    u0 += (last.u - prev.u) * (Dn - last.D) / (last.D - prev.D)
                    if m.sidewall is not None and not _inside(m, u0):
                        u0 = last.u.copy()  # the prediction left the membrane's range
                # the contact set grows from the last one (a first guess from the
                # penetration of the predicted shape over-constrains a pressurized ring)
                active = last.active.copy()
                try:
                    u, active, lam, its = _equilibrium(m, u0, Dn, active, cancel)
                    iters += its
                    break
                except _NotConverged as e:
                    halvings += 1
                    # at a membrane limit the increments would shrink towards it forever
                    # (each one halving the gap): stop within _LIMIT_RESOLUTION·R of it
                    if e.limit is not None and (
                        halvings > _MAX_HALVINGS or Dn - last.D < _LIMIT_RESOLUTION * m.p.R
                    ):
                        raise InputError(_limit_message(m, target, last, e.limit)) from None
                    if halvings > _MAX_HALVINGS:
                        raise ConvergenceError(
                            f"the finite-element solve did not converge at D = {Dn:.5g} m "
                            f"({e}); try more elements or a smaller deflection"
                        ) from None
                    step = 0.5 * (Dn - last.D)  # halve the increment that failed
                    Dn = last.D + step
            history = [*history[-1:], _State(Dn, u, active, lam)]
            if halvings == 0:
                step *= 1.5
        out.append(history[-1])
        if progress is not None:
            progress(k + 1, len(targets))
    return out, iters


def _limit_message(m: _Model, target: float, last: _State, at: dict) -> str:
    """One line: the deflection asked for, the one reached and the membrane limit there
    (the node's stretch in the last converged state)."""
    sw = m.sidewall
    reached = last.D
    at = {**at, "stretch": float(_stretch(m, last.u)[at["node"]])}
    what = (
        f"the sidewall chord at Θ = {at['theta_deg']:.1f}° collapses (r − r_inf = "
        f"{at['stretch']:.5g} m, limit −L = {at['limit']:.5g} m; a longer sidewall_L takes more)"
        if at["collapse"]
        else f"the sidewall cords at Θ = {at['theta_deg']:.1f}° are straight (r − r_inf = "
        f"{at['stretch']:.5g} m, limit s0 − L = {at['limit']:.5g} m; a larger sidewall_W "
        "takes more)"
    )
    return (
        f"deflection = {target:.5g} m is beyond what the membrane sidewall (L = {sw.L:g} m, "
        f"W = {sw.W:g} m) can take: the solve reached D = {reached:.5g} m, where {what}; "
        f"allowed range (0, {reached:.5g}] m for this design"
    )


def _edge(m: _Model, st: _State, x: np.ndarray, pressure: np.ndarray) -> tuple[float, float]:
    """Patch edge (x_e [m], reference angle [rad]) refined within the last node on the
    ground: its tributary strip (half an element either side) is taken as covered in the
    proportion of its pressure to the pressure extrapolated linearly from the two nodes
    before it.  (Converges at O(h²) to the analytical patch in the linear model and
    smoothly with the mesh in the nonlinear one; a √gap extrapolation from the free side
    does not, because the discrete gap opens with a kink at the last contact node.)"""
    mesh = m.mesh
    a = int(np.nonzero(st.active)[0].max())
    if a == 0 or a + 1 >= mesh.n_nodes:
        frac = 1.0
    else:
        full = pressure[a - 1] if a == 1 else 2.0 * pressure[a - 1] - pressure[a - 2]
        if full <= 0.0:
            full = pressure[a - 1]
        frac = min(max(pressure[a] / full, 0.0), 1.0) if full > 0.0 else 1.0
    if a == 0:
        h = x[1] - x[0]
        return float(0.5 * h), float(0.5 * mesh.delta)
    h = 0.5 * (x[min(a + 1, mesh.n_nodes - 1)] - x[a - 1])
    return float(x[a] + (frac - 0.5) * h), float(mesh.theta[a] + (frac - 0.5) * mesh.delta)


def _solution(m: _Model, st: _State, iters: int) -> FESolution:
    p, mesh = m.p, m.mesh
    u = st.u
    x = mesh.X[:, 0] + u[0::3]
    y = mesh.X[:, 1] + u[1::3]
    if m.linear:
        er = np.column_stack([np.sin(mesh.theta), -np.cos(mesh.theta)])
        radial = (
            mesh.r_ref + np.einsum("ij,ij->i", np.column_stack([u[0::3], u[1::3]]), er) - m.r_inf
        )
        N, Q, M = _linear_resultants(m, u)
    else:
        radial = np.hypot(x, y) - m.r_inf
        _, _, state = beam_forces(mesh, u, p.EA, p.GA, p.EI, tangent=False, law=m.beam_law)
        N, Q, M = state.N, state.Q, state.M
    res, _ = _assemble(m, u, tangent=False)
    res[3 * np.nonzero(st.active)[0] + 1] -= st.lam[st.active]
    res[mesh.fixed] = 0.0
    load = 2.0 * float(np.sum(st.lam))
    wr = mesh.r_ref if m.linear else m.r_inf
    pressure = np.where(st.active, st.lam / (p.b * wr * mesh.weight), 0.0)
    xe, th_e = _edge(m, st, x, pressure)
    arrays = dict(
        theta=mesh.theta,
        x=x,
        y=y,
        radial=radial,
        phi=u[2::3],
        pressure=pressure,
        in_contact=st.active.copy(),
        theta_mid=0.5 * (mesh.theta[:-1] + mesh.theta[1:]),
        N=N,
        V=-Q,
        M=M,
    )
    for arr in arrays.values():
        arr.flags.writeable = False
    return FESolution(
        params=p,
        linear=m.linear,
        beam_law=m.beam_law,
        n_elements=mesh.n_elements,
        sidewall=_sidewall_info(m),
        deflection=st.D,
        load=load,
        counter_deflection=float(y[-1] - m.r_inf),
        contact_length=2.0 * xe,
        theta_L=th_e,
        r_inf=m.r_inf,
        ground_y=-m.r_inf + st.D,
        residual=float(np.max(np.abs(res)) / m.force_scale),
        iterations=iters,
        **arrays,
    )


def _sidewall_info(m: _Model) -> SidewallInfo:
    sw = m.sidewall
    if sw is None:
        return SidewallInfo("springs", m.F_p, m.K_theta)
    return SidewallInfo("membrane", m.F_p, m.K_theta, L=sw.L, W=sw.W, count=sw.count)


def _linear_resultants(m: _Model, u: np.ndarray):
    """N, Q, M of the small-displacement ring: the linearized strains B0 u, with the total
    normal force including the inflation part (notes §2: N = N_s + R(P b − F_p))."""
    p, mesh = m.p, m.mesh
    ue = u[mesh.dofs]
    t = np.column_stack(
        [np.cos(mesh.theta[:-1] + 0.5 * mesh.delta), np.sin(mesh.theta[:-1] + 0.5 * mesh.delta)]
    )
    nn = np.column_stack([-t[:, 1], t[:, 0]])
    da = (ue[:, 3:5] - ue[:, 0:2]) / mesh.L0
    pm = 0.5 * (ue[:, 2] + ue[:, 5])
    g1 = np.einsum("ij,ij->i", t, da)
    g2 = np.einsum("ij,ij->i", nn, da) - pm
    kap = (ue[:, 5] - ue[:, 2]) / mesh.L0
    return p.EA * g1, p.GA * g2, p.EI * kap


def fe_solve(
    params: TireParams,
    deflection: float,
    *,
    linear: bool = False,
    n_elements: int = DEFAULT_ELEMENTS,
    beam_law: str = "centre-line",
    sidewall: str = "springs",
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
    cancel: threading.Event | None = None,
) -> FESolution:
    """Finite-element solution of the tire pressed on flat ground by D.

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    deflection : float
        Ground displacement D from the inflated unloaded tire [m], 0 < D ≤ R/4.
    linear : bool
        Geometric nonlinearity off: small displacements about the inflated ring with the
        pressure as in the thesis's linear model (default False: geometrically exact,
        follower pressure).
    n_elements : int
        Elements on the half ring (default 360, 0.5° each).
    beam_law : str
        Finite-strain law of the belt: ``"centre-line"`` (default; normal force along the
        centre line, the cords) or ``"reissner"`` (along the section normal; unstable under
        an inflation tension above GA).  They differ only at finite shear (docs/fe.md).
    sidewall : str
        Radial sidewall law: ``"springs"`` (default; the entered F_p, K_r^T, K_r^C of the
        notes' §3 law) or ``"membrane"`` (the exact inflated inextensible membrane of thesis
        2.1: pull ``sidewalls·P·g(Δ; L, W)``, F_p = sidewalls·P(L² − 4W²)/(8W), and K_θ plus
        its pressure part F_p/L of (2.1.20); the entered F_p, K_r^T, K_r^C are not used).
        The membrane needs P > 0.
    sidewall_L, sidewall_W : float
        Chord and sagitta of the inflated membrane sidewall [m], 0 < W < L/2, L < R
        (default the thesis's reference sidewall (2.1.8), 90 mm and 20 mm).
    sidewalls : int
        Membrane sidewalls the 2-D model lumps, 1 or 2 (default 2: a tire has two).
    cancel : threading.Event or None
        Set it to stop the computation (raises :class:`Cancelled`).

    Returns
    -------
    FESolution

    Raises
    ------
    ValueError
        Invalid input (names the parameter and the allowed range), also a deflection beyond
        what the membrane sidewall can take (names the deflection reached and the limit).
    ConvergenceError
        Newton or the contact set did not converge.
    """
    if not isinstance(params, TireParams):
        raise InputError(f"params must be a TireParams, got {type(params).__name__}")
    D = _check_deflection(params, deflection)
    sw = _sidewall(params, sidewall, sidewall_L, sidewall_W, sidewalls)
    m = _build(params, bool(linear), _check_elements(n_elements), _check_law(beam_law), sw)
    first = D if linear else min(D, 0.02 * params.R)
    states, iters = _march(m, [D], cancel, None, first)
    return _solution(m, states[-1], iters)


def default_deflections(params: TireParams, n_points: int = 20) -> np.ndarray:
    """``n_points`` equal steps up to the analytical (P*-corrected) deflection at θ_L = 20°
    [m] (the range of the dashboard's load curves), capped at R/4."""
    from ..model.solver import solve

    top = min(solve(params, 20.0, n_theta=3).deflection, max_deflection(params))
    return top * np.arange(1, n_points + 1) / n_points


def fe_load_curve(
    params: TireParams,
    deflections: Sequence[float] | None = None,
    *,
    linear: bool = False,
    n_elements: int = DEFAULT_ELEMENTS,
    beam_law: str = "centre-line",
    sidewall: str = "springs",
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
    n_points: int = 20,
    progress: Callable[[int, int], None] | None = None,
    cancel: threading.Event | None = None,
) -> FECurve:
    """Load and counter-deflection over increasing ground displacements, by continuation.

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    deflections : sequence of float or None
        Ground displacements D [m] (each in (0, R/4]; solved in increasing order); None:
        :func:`default_deflections` with ``n_points``.
    linear, n_elements, beam_law, sidewall, sidewall_L, sidewall_W, sidewalls, cancel
        As in :func:`fe_solve`.
    n_points : int
        Number of points when ``deflections`` is None.
    progress : callable or None
        Called as ``progress(done, total)`` after each point.

    Returns
    -------
    FECurve
    """
    if not isinstance(params, TireParams):
        raise InputError(f"params must be a TireParams, got {type(params).__name__}")
    sw = _sidewall(params, sidewall, sidewall_L, sidewall_W, sidewalls)
    if deflections is None:
        if (
            isinstance(n_points, bool)
            or not isinstance(n_points, (int, np.integer))
            or not 1 <= n_points <= 1000
        ):
            raise InputError(f"n_points = {n_points!r} is out of range; allowed 1…1000")
        deflections = default_deflections(params, int(n_points))
    Ds = np.array([_check_deflection(params, d, "deflections") for d in deflections])
    if Ds.size == 0:
        raise InputError("deflections is empty; give at least one value in (0, R/4] m")
    m = _build(params, bool(linear), _check_elements(n_elements), _check_law(beam_law), sw)
    order = np.argsort(Ds)
    first = float(Ds[order[0]]) if linear else min(float(Ds[order[0]]), 0.02 * params.R)
    states, _ = _march(m, [float(Ds[i]) for i in order], cancel, progress, first)
    sols = [_solution(m, s, 0) for s in states]
    cols = np.empty((5, Ds.size))
    for i, s in zip(order, sols, strict=True):
        cols[:, i] = (s.deflection, s.load, s.counter_deflection, s.contact_length, s.theta_L)
    for c in cols:
        c.flags.writeable = False
    return FECurve(
        params=params,
        linear=bool(linear),
        beam_law=m.beam_law,
        n_elements=m.mesh.n_elements,
        sidewall=_sidewall_info(m),
        deflection=cols[0],
        load=cols[1],
        counter_deflection=cols[2],
        contact_length=cols[3],
        theta_L=cols[4],
    )
