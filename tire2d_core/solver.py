"""Loaded tire: regions, bifurcation angle, P* correction, results (thesis 2.4–2.6).

Public entry points are :func:`solve` (one contact half-angle) and :func:`load_curve`
(a sweep).  Both are cached: :class:`TireParams` is hashable and results are immutable.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .contact import ContactFamily, exact_contact_families, exact_contact_family
from .errors import ConvergenceError
from .params import TireParams, validate_theta_L_deg
from .results import REGION_CODES, Fields, LoadCurve, Region, Solution
from .ring import Propagator, RingCoefficients, inflation_displacement, system_matrix
from .support import SupportSolution, solve_support

__all__ = ["solve", "load_curve", "fields_at", "DEFAULT_CURVE_DEG", "M_CHOICES",
           "SIDEWALL_LAWS"]

#: Default sweep of :func:`load_curve`: 40 angles from 0.5° to 20°.
DEFAULT_CURVE_DEG: tuple[float, ...] = tuple(np.linspace(0.5, 20.0, 40).tolist())
#: Sidewall laws: the true bilinear law (default) and the thesis's three regions.
SIDEWALL_LAWS = ("bilinear", "three-region")
#: Finite-series term counts offered (m + 1 cosine terms); None is the converged solution.
M_CHOICES: tuple[int, ...] = tuple(range(0, 13))

_SCAN_STEP = math.radians(0.5)
#: Newton step [rad] below which a switch angle is accepted. The solution depends on a
#: switch only through ∫ w over the step, so its error is O(step²) ≈ 1e-16 relative.
_SWITCH_TOL = 1e-7
_MAX_ITER = 60


@dataclass(frozen=True, eq=False)
class _Model:
    """Everything about one parameter set that does not depend on θ_L."""

    params: TireParams
    R_i: float
    coef: RingCoefficients
    props: dict[str, Propagator]


@lru_cache(maxsize=256)
def _model(params: TireParams) -> _Model:
    if params.K_rT == 0.0 and params.K_theta == 0.0:
        raise ValueError(
            "K_rT = 0 and K_theta = 0: the belt has no sidewall support where it moves "
            "outward (tension side); make K_rT or K_theta positive")
    # Notes §6: the loaded problem is solved on the inflated ring R_i = R + u_r0(R, P).
    R_i = params.R + inflation_displacement(params.R, params.P, params.b, params.F_p,
                                            params.EA)
    coef = RingCoefficients.from_params(params.EA, params.EI, params.GA, params.K_theta,
                                        params.K_rT, params.K_rC, R_i)
    props = {kind: Propagator(system_matrix(coef, coef.k_r(kind)))
             for kind in ("compression", "tension")}
    return _Model(params=params, R_i=R_i, coef=coef, props=props)


def _family(model: _Model, theta_L: float, m: int | None) -> ContactFamily:
    if m is None:
        return exact_contact_family(model.coef, theta_L)
    from .series import series_contact_family

    return series_contact_family(model.coef, theta_L, m)


# ---------------------------------------------------------------- sidewall regions


def _w_and_slope(sup: SupportSolution, coef: RingCoefficients, node: int) -> tuple[float,
                                                                                  float]:
    y = sup.Y[node]
    return float(y[0]), float(y[1] - y[2] + coef.s * y[4])   # w, w′ = u − φ + V R/GA


def _scan_roots(sup: SupportSolution, model: _Model, lo: float, hi: float,
                step: float = _SCAN_STEP) -> list[float]:
    """Approximate sign changes of w on (lo, hi): scan every 0.5° of the exact solution
    (a sign change narrower than that is not resolved),
    then linear interpolation (the switch iteration refines them to round-off)."""
    if hi - lo <= 1e-9:
        return []
    n = max(2, int(math.ceil((hi - lo) / step)) + 1)
    t = np.linspace(lo, hi, n)
    w = sup.evaluate_w(t, model.props)
    # the ends are region boundaries where w = 0 up to round-off: ignore their sign
    tol = 1e-12 * max(float(np.max(np.abs(w))), 1e-300)
    w[np.abs(w) <= tol] = 0.0
    nz = np.flatnonzero(w)
    i, j = nz[:-1], nz[1:]
    change = w[i] * w[j] < 0.0
    i, j = i[change], j[change]
    return (t[i] - w[i] * (t[j] - t[i]) / (w[j] - w[i])).tolist()


def _flip(kind: str) -> str:
    return "tension" if kind == "compression" else "compression"


def _drop_region(s: list[float], kind: str, i: int) -> tuple[list[float], str]:
    """Remove region i (between boundaries i and i+1 of θ_L, s…, π)."""
    if i == 0:                                      # first region vanishes at θ_L
        return s[1:], _flip(kind)
    if i == len(s):                                 # last region vanishes at π
        return s[:-1], kind
    return s[:i - 1] + s[i + 1:], kind              # a region between two switches


def _coupled_step(model: _Model, family: ContactFamily, s: list[float], kind: str,
                  w: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Newton step for the switch vector with the full Jacobian ∂w(s_i)/∂s_j."""
    h = 1e-7
    J = np.empty((len(s), len(s)))
    for j in range(len(s)):
        t = list(s)
        t[j] += h
        try:
            sup = solve_support(family, model.props, t, kind)
        except ConvergenceError:
            return fallback
        J[:, j] = (sup.Y[sup.boundary_nodes[1:-1], 0] - w) / h
    try:
        step = np.linalg.solve(J, -w)
    except np.linalg.LinAlgError:
        return fallback
    return step if np.all(np.isfinite(step)) else fallback


def _newton_switches(model: _Model, family: ContactFamily, switches: list[float],
                     first_kind: str, max_iter: int = _MAX_ITER
                     ) -> tuple[SupportSolution, list[float], str]:
    """Move each switch to the root of w of the solution it defines.

    The sensitivity of the solution to a switch angle is proportional to w there, so at
    the fixed point ∂w(s_i)/∂s_j = 0 for i ≠ j and ∂w(s_i)/∂s_i = w′(s_i): the diagonal
    Newton step is the exact Newton step there and converges quadratically.  Steps are
    damped to keep the switches ordered; two switches that meet (a region that vanishes)
    are removed, and so is a first switch that reaches θ_L (the first region's kind flips).
    """
    theta_L = family.theta_L
    s = list(switches)
    kind = first_kind
    prev = None
    for it in range(max_iter):
        gaps = np.diff(np.concatenate([[theta_L], s, [np.pi]]))
        if s and gaps.min() < 1e-7:                 # a vanishing region (< 6e-6 deg): drop it
            i = int(np.argmin(gaps))
            s, kind = _drop_region(s, kind, i)
            continue
        sup = solve_support(family, model.props, s, kind)
        if not s:
            return sup, s, kind
        sig = np.concatenate([sup.Y[0], sup.Y[-1]])
        if prev is not None and np.max(np.abs(sig - prev)) <= 1e-14 * np.max(np.abs(sig)):
            # the solution no longer moves: fine if what is left is a negligible dip
            if _violation(sup, model) < _VIOLATION_TOL:
                return sup, s, kind
            break
        prev = sig
        slope = np.array([_w_and_slope(sup, model.coef, node)
                          for node in sup.boundary_nodes[1:-1]])
        w, wp = slope[:, 0], slope[:, 1]
        step = np.where(wp != 0.0, -w / np.where(wp != 0.0, wp, 1.0), 0.0)
        if len(s) > 1 and it >= 4:
            # coupled switches far from the fixed point: full Newton, Jacobian by differences
            step = _coupled_step(model, family, s, kind, w, step)
        old = np.asarray(s)
        alpha = 1.0
        while alpha > 1e-6:
            cand = old + alpha * step
            bounds = np.concatenate([[theta_L], cand, [np.pi]])
            if np.all(np.diff(bounds) > 0.0):
                break
            alpha *= 0.5
        else:
            gaps = np.diff(np.concatenate([[theta_L], old, [np.pi]]))
            s, kind = _drop_region(s, kind, int(np.argmin(gaps)))
            prev = None
            continue
        if alpha == 1.0 and np.max(np.abs(step)) < _SWITCH_TOL:
            return sup, cand.tolist(), kind
        s = cand.tolist()
    raise ConvergenceError(
        f"sidewall regions did not converge at θ_L = {math.degrees(theta_L):.4g}° "
        f"(switch angles {[round(math.degrees(x), 4) for x in s]} deg): the bilinear "
        "sidewall law has no consistent set of regions found for these inputs")


def _regions(model: _Model, family: ContactFamily, law: str,
             guess: list[float] | None) -> tuple[SupportSolution, list[float], bool]:
    """Self-consistent sidewall regions for the given law.

    Three-region law (thesis): compression on (θ_L, θ_S), tension on (θ_S, π), θ_S the
    first root of u_r = u_r0.  Bilinear law (notes §5): start from the three-region
    solution, add every further sign change of u_r − u_r0 as a region boundary and iterate
    until the regions and the signs agree.  The flag says whether the returned regions were
    already verified against a full sign scan of the returned solution.
    """
    sup, s, further = _three_region(model, family, guess[:1] if guess else None)
    if law == "three-region":
        return sup, s, True
    kind = sup.kinds[0]
    w0 = float(sup.Y[0, 0])
    if not further and ((w0 <= 0.0) == (kind == "compression") or abs(w0) < 1e-13):
        return sup, s, True            # the three-region solution is self-consistent
    cand = s + further
    if guess and len(guess) > 1 and s:
        cand = [s[0], *guess[1:]]
    try:
        return (*_bilinear_newton(model, family, cand, kind), False)
    except ConvergenceError:
        return (*_bilinear_fixed_point(model, family, sup), False)


def _violation(sup: SupportSolution, model: _Model) -> float:
    """Largest |w| where its sign contradicts the region's law, relative to max |w|
    (scanned every 0.5°): 0 for a self-consistent solution."""
    lo = sup.boundaries[0]
    n = max(2, int(math.ceil((np.pi - lo) / _SCAN_STEP)) + 1)
    t = np.linspace(lo, np.pi, n)
    w = sup.evaluate_w(t, model.props)
    scale = float(np.abs(w).max())
    if scale == 0.0:
        return 0.0
    region = np.clip(np.searchsorted(sup.boundaries, t, side="right") - 1, 0,
                     len(sup.kinds) - 1)
    tension = np.array([k == "tension" for k in sup.kinds])[region]
    bad = np.where(tension, -w, w)
    return float(max(bad.max(), 0.0)) / scale


#: A solution whose sign violations of u_r − u_r0 stay below this (relative) is accepted:
#: a dip that shallow changes nothing measurable and may open and close as switches move.
_VIOLATION_TOL = 1e-9


def _consistent(model: _Model, sup: SupportSolution, s: list[float], kind: str
                ) -> tuple[bool, list[float], bool]:
    roots = _scan_roots(sup, model, sup.boundaries[0], np.pi)
    w0 = float(sup.Y[0, 0])
    kind_ok = (w0 <= 0.0) == (kind == "compression") or abs(w0) < 1e-13
    same = len(roots) == len(s) and np.allclose(roots, s, rtol=0.0, atol=2 * _SCAN_STEP)
    return kind_ok and same, roots, kind_ok


def _bilinear_newton(model: _Model, family: ContactFamily, cand: list[float], kind: str
                     ) -> tuple[SupportSolution, list[float]]:
    for _ in range(_MAX_ITER):
        sup, s, kind = _newton_switches(model, family, cand, kind)
        ok, roots, kind_ok = _consistent(model, sup, s, kind)
        if ok:
            return sup, s
        if _violation(sup, model) < _VIOLATION_TOL:
            return sup, s          # only a negligible (tangential) dip is unresolved
        if not kind_ok:
            kind = _flip(kind)
        cand = roots
    raise ConvergenceError(
        f"sidewall regions (bilinear law) did not settle at θ_L = "
        f"{math.degrees(family.theta_L):.4g}°")


def _bilinear_fixed_point(model: _Model, family: ContactFamily, sup: SupportSolution
                          ) -> tuple[SupportSolution, list[float]]:
    """Fallback: switches ← roots of the current solution, until nothing changes (robust
    when a shallow dip of u_r − u_r0 opens or closes between two switches)."""
    theta_L = family.theta_L
    roots = _refine_roots(model, sup, _scan_roots(sup, model, theta_L, np.pi))
    for _ in range(4 * _MAX_ITER):
        kind = "compression" if float(sup.Y[0, 0]) <= 0.0 else "tension"
        sup = solve_support(family, model.props, roots, kind)
        new = _refine_roots(model, sup, _scan_roots(sup, model, theta_L, np.pi))
        settled = len(new) == len(roots) and (
            not roots or np.max(np.abs(np.subtract(new, roots))) < 1e-9)
        if settled or _violation(sup, model) < _VIOLATION_TOL:
            return sup, roots
        roots = new
    raise ConvergenceError(
        f"sidewall regions (bilinear law) did not settle at θ_L = {math.degrees(theta_L):.4g}°")


def _three_region(model: _Model, family: ContactFamily, guess: list[float] | None
                  ) -> tuple[SupportSolution, list[float], list[float]]:
    """Thesis's law: compression on (θ_L, θ_S), tension on (θ_S, π), θ_S = first root.

    Returns the solution, [θ_S] (empty if there is no compression region or no sign
    change) and the further sign changes of u_r − u_r0 beyond θ_S (for the bilinear law).

    Fast path: Newton from a guess (the first root of a one-law solution, or the previous
    angle of a sweep).  If that does not give a consistent θ_S, θ_S is bracketed on a grid
    of F(s) = w(s) of the solution switching at s, and found by Brent's method.
    """
    theta_L = family.theta_L
    p = model.params
    if not guess:
        start = "tension" if p.K_rT >= p.K_rC else "compression"
        sup0 = solve_support(family, model.props, [], start)
        roots = _scan_roots(sup0, model, theta_L, np.pi, 4 * _SCAN_STEP)   # a first guess
        guess = roots[:1] if roots else [theta_L + 0.5 * _SCAN_STEP]
    try:
        sup, s, kind = _newton_switches(model, family, guess[:1], "compression",
                                        max_iter=12)
        if kind == "compression" and len(s) == 1:
            roots = _scan_roots(sup, model, theta_L, np.pi)
            if not roots or abs(roots[0] - s[0]) < 2 * _SCAN_STEP:
                return sup, s, roots[1:]
    except ConvergenceError:
        pass
    sup, s = _three_region_bracketed(model, family)
    lo = s[0] + _SCAN_STEP if s else theta_L
    return sup, s, _scan_roots(sup, model, lo, np.pi)


def _three_region_bracketed(model: _Model, family: ContactFamily
                            ) -> tuple[SupportSolution, list[float]]:
    theta_L = family.theta_L

    def F(x: float) -> float:
        sup = solve_support(family, model.props, [x], "compression")
        return float(sup.Y[sup.boundary_nodes[1], 0])

    grid = theta_L + (np.pi - theta_L) * np.linspace(0.0, 1.0, 33)[1:-1] ** 2
    lo, flo = theta_L + 1e-9, F(theta_L + 1e-9)
    if flo > 0.0:
        tension = solve_support(family, model.props, [], "tension")
        if not _scan_roots(tension, model, theta_L, np.pi):
            return tension, []              # no compression region: θ_S = θ_L
    for x in grid:
        fx = F(x)
        if flo < 0.0 < fx:
            root = brentq(F, lo, x, xtol=1e-14, rtol=4 * np.finfo(float).eps)
            sup = solve_support(family, model.props, [root], "compression")
            return sup, [root]
        lo, flo = x, fx
    compression = solve_support(family, model.props, [], "compression")
    if not _scan_roots(compression, model, theta_L, np.pi):
        return compression, []              # compression everywhere: no θ_S
    raise ConvergenceError(
        f"bifurcation angle not found at θ_L = {math.degrees(theta_L):.4g}°: "
        "u_r − u_r0 has no consistent first sign change")


# ---------------------------------------------------------------- outputs


@dataclass(frozen=True)
class _Scalars:
    theta_L: float
    deflection: float
    delta: float
    load: float
    load_structural: float
    p_star: float
    counter: float
    contact_length: float
    N_edge: float
    u_r0: float
    sigma: float
    p_struct: float


def _scalars(model: _Model, family: ContactFamily, sup: SupportSolution,
             corrected: bool) -> _Scalars:
    p = model.params
    coef = model.coef
    R_i, b, EA, F_p = model.R_i, p.b, p.EA, p.F_p
    c = sup.c
    D_unit = (family.deflection_particular + family.deflection_basis @ c) * R_i
    load_unit = 2.0 * coef.F0 * (family.load_particular + family.load_basis @ c)
    edge = sup.Y[0]
    n1 = edge[3] * coef.F0                           # N_s(θ_L) of the unit solution [N]
    # Notes §6: the unit solution is for ρ = R_i; the structural solution at pressure P_s
    # is σ times it with σ = (R_i + u_r0(R_i, P_s))/R_i; N(θ_L) is affine in P_s.
    q_star = -n1 / (R_i + R_i * n1 / EA)             # P* b − F_p from N(θ_L) = 0
    p_star = (F_p + q_star) / b
    p_struct = p_star if corrected else p.P
    u_r0 = inflation_displacement(R_i, p_struct, b, F_p, EA)
    sigma = (R_i + u_r0) / R_i
    D = sigma * D_unit
    F_s = sigma * load_unit
    w_L, u_L = sigma * edge[0] * R_i, sigma * edge[1] * R_i
    theta_L = family.theta_L
    half = (R_i + w_L + u_r0) * math.sin(theta_L) + u_L * math.cos(theta_L)
    area = 2.0 * b * half
    load = F_s + (p.P - p_struct) * area             # (3.5.6)
    N_edge = sigma * n1 + R_i * (p.P * b - F_p)      # corrected: N + R b (P − P*)
    counter = sigma * sup.Y[-1, 0] * R_i
    return _Scalars(theta_L=theta_L, deflection=D, delta=D - u_r0, load=load,
                    load_structural=F_s, p_star=p_star, counter=counter,
                    contact_length=2.0 * half, N_edge=N_edge, u_r0=u_r0, sigma=sigma,
                    p_struct=p_struct)


def _grid(theta_L: float, boundaries: np.ndarray, n_theta: int) -> np.ndarray:
    half = np.linspace(0.0, np.pi, max(3, (n_theta + 1) // 2))
    patch = np.linspace(0.0, theta_L, 41)
    t = np.unique(np.concatenate([half, patch, boundaries]))
    return np.concatenate([-t[:0:-1], t])


def _fields(model: _Model, family: ContactFamily, sup: SupportSolution, sc: _Scalars,
            theta: np.ndarray) -> Fields:
    p = model.params
    coef = model.coef
    R_i = model.R_i
    theta = np.asarray(theta, dtype=float)
    t = np.abs(theta)
    in_contact = t <= sc.theta_L
    y = np.empty((6, t.size))
    pr = np.zeros(t.size)
    yc, pc = family.states(t[in_contact], sup.c)
    y[:, in_contact] = yc
    pr[in_contact] = pc
    y[:, ~in_contact] = sup.evaluate(t[~in_contact], model.props)
    # derivatives from the equations themselves (for the curvature (3.5.3))
    k_r = np.where(in_contact, coef.k_rC, 0.0)
    region = np.full(t.size, REGION_CODES["contact"])
    for k, kind in enumerate(sup.kinds):
        sel = (~in_contact) & (t >= sup.boundaries[k]) & (t <= sup.boundaries[k + 1])
        k_r = np.where(sel, coef.k_r(kind), k_r)
        region = np.where(sel, REGION_CODES[kind], region)
    sign = np.where(theta < 0.0, -1.0, 1.0)           # u, φ, V are odd in θ
    w, u, phi, N, V, M = y
    s, c = np.sin(t), np.cos(t)
    dw = u - phi + coef.s * V
    du = coef.a * N - w
    dN = -V + coef.k_theta * u - pr * s
    dV = N + k_r * w + pr * c
    ddw = du - coef.e * M + coef.s * dV
    ddu = coef.a * dN - dw
    scale = coef.state_scale() * sc.sigma
    u_r = w * scale[0] + sc.u_r0
    u_th = u * scale[1] * sign
    rad = R_i + u_r
    x = rad * np.sin(theta) + u_th * np.cos(theta)
    yy = -rad * np.cos(theta) + u_th * np.sin(theta)
    # curvature of (x(θ), y(θ)) in the reference frame: derivatives with θ ≥ 0 then mirrored
    r1, r2 = dw * scale[0], ddw * scale[0]
    v1, v2 = du * scale[1], ddu * scale[1]
    X1 = r1 * s + rad * c + v1 * c - u * scale[1] * s
    Y1 = -r1 * c + rad * s + v1 * s + u * scale[1] * c
    X2 = r2 * s + 2 * r1 * c - rad * s + v2 * c - 2 * v1 * s - u * scale[1] * c
    Y2 = -r2 * c + 2 * r1 * s + rad * c + v2 * s + 2 * v1 * c - u * scale[1] * s
    kappa = (X1 * Y2 - Y1 * X2) / (X1 * X1 + Y1 * Y1) ** 1.5
    pressure = np.where(in_contact, pr * coef.pressure_scale(p.b) * sc.sigma
                        + (p.P - sc.p_struct), 0.0)
    N_tot = N * scale[3] + R_i * (p.P * p.b - p.F_p)
    arrays = dict(theta=theta, u_r=u_r, u_theta=u_th, phi=phi * scale[2] * sign, N=N_tot,
                  V=V * scale[4] * sign, M=M * scale[5], pressure=pressure, x=x, y=yy,
                  curvature=kappa, region=region)
    for a in arrays.values():
        a.flags.writeable = False
    return Fields(**arrays)


def _pressure_range(model: _Model, family: ContactFamily, sup: SupportSolution,
                    sc: _Scalars) -> tuple[float, float]:
    """Smallest and largest contact pressure on the patch [Pa] (corrected if sc is)."""
    dense = np.linspace(0.0, sc.theta_L, 81)
    _, pd = family.states(dense, sup.c)
    scale = model.coef.pressure_scale(model.params.b) * sc.sigma
    shift = model.params.P - sc.p_struct
    return float(np.min(pd)) * scale + shift, float(np.max(pd)) * scale + shift


def _warnings(sol: Solution, p_min: float) -> tuple[str, ...]:
    out = []
    if p_min < 0.0:
        out.append(
            f"the contact pressure is negative on part of the patch (down to "
            f"{p_min * 1e-5:.3g} bar): the belt would lift off there, so the prescribed "
            f"θ_L = {sol.theta_L_deg:.3g}° is too large for these stiffnesses")
    if sol.load <= 0.0:
        out.append(
            f"the corrected load is not positive (F = {sol.load:.4g} N): the P* correction "
            "of thesis section 2.6 is outside its range here; compare the linear solution")
    return tuple(out)


# ---------------------------------------------------------------- public API


def _check_options(m: int | None, sidewall_law: str) -> None:
    if sidewall_law not in SIDEWALL_LAWS:
        raise ValueError(f"sidewall_law = {sidewall_law!r}; choose one of {SIDEWALL_LAWS}")
    if m is not None and (isinstance(m, bool) or not isinstance(m, (int, np.integer))
                          or m not in M_CHOICES):
        raise ValueError(f"m = {m!r} is out of range; allowed: None (converged) or an integer "
                         f"{M_CHOICES[0]}…{M_CHOICES[-1]}")


def _validate_params(params: TireParams) -> None:
    if not isinstance(params, TireParams):
        raise ValueError(f"params must be a TireParams, got {type(params).__name__}")


def solve(params: TireParams, theta_L_deg: float = 10.0, *, m: int | None = None,
          corrected: bool = True, sidewall_law: str = "bilinear",
          n_theta: int = 361) -> Solution:
    """Solve the loaded tire for a prescribed contact half-angle.

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    theta_L_deg : float
        Contact half-angle θ_L [deg], 0 < θ_L ≤ 30.
    m : int or None
        None (default): the converged m → ∞ solution. An integer: the thesis's finite
        series with m + 1 cosine pressure terms matched by Taylor series at θ = 0
        (2.5.7)–(2.5.8); see :data:`M_CHOICES`.
    corrected : bool
        Apply the P* correction of section 2.6 (default True).
    sidewall_law : str
        ``"bilinear"`` (default; true bilinear law, notes §5) or ``"three-region"``.
    n_theta : int
        Number of points of the uniform θ grid over [−π, π] for the fields (the contact
        patch and region boundaries are added).

    Returns
    -------
    Solution

    Raises
    ------
    ValueError
        Invalid input (the message names the parameter and the allowed range).
    ConvergenceError
        The solve did not converge (the message says where).
    """
    _validate_params(params)
    theta_L = validate_theta_L_deg(theta_L_deg)
    _check_options(m, sidewall_law)
    if not isinstance(n_theta, (int, np.integer)) or not 3 <= n_theta <= 100_001:
        raise ValueError(f"n_theta = {n_theta!r} is out of range; allowed 3…100001")
    return _solve_cached(params, theta_L, None if m is None else int(m), bool(corrected),
                         sidewall_law, int(n_theta))


def _check_regions(model: _Model, sup: SupportSolution, switches: list[float],
                   law: str) -> None:
    """Refuse a solution whose switches are not roots of u_r − u_r0, or (bilinear law)
    whose regions disagree with its sign."""
    w_nodes = np.abs(sup.Y[:, 0]).max()
    bad = [x for x in switches
           if abs(sup.evaluate_w(np.array([x]), model.props)[0]) > 1e-8 * w_nodes]
    if bad or (law == "bilinear" and _violation(sup, model) > 1e-7):
        raise ConvergenceError(
            f"sidewall regions are not consistent at θ_L = "
            f"{math.degrees(sup.boundaries[0]):.4g}° (u_r − u_r0 changes sign where the "
            "sidewall law does not): no self-consistent set of regions was found for "
            "these inputs")


def _refine_roots(model: _Model, sup: SupportSolution, s: list[float]) -> list[float]:
    """Newton on w(θ) of the final solution, so that each reported switch is a root of the
    reported solution (it already is to O(step²) in the solution; this polishes θ_S)."""
    out = []
    for i, x in enumerate(s):
        lo = sup.boundaries[0] if i == 0 else s[i - 1]
        hi = np.pi if i == len(s) - 1 else s[i + 1]
        t = x
        for _ in range(6):
            y = sup.evaluate(np.array([t]), model.props)[:, 0]
            w, wp = y[0], y[1] - y[2] + model.coef.s * y[4]
            if wp == 0.0:
                break
            nxt = t - w / wp
            if not lo < nxt < hi or abs(nxt - x) > 1e-3:
                t = x
                break
            done = abs(nxt - t) < 1e-15
            t = nxt
            if done:
                break
        out.append(float(t))
    return out


@lru_cache(maxsize=512)
def _internal(params: TireParams, theta_L: float, m: int | None, corrected: bool, law: str
              ) -> tuple[_Model, ContactFamily, SupportSolution, list[float], _Scalars]:
    model = _model(params)
    family = _family(model, theta_L, m)
    sup, switches, verified = _regions(model, family, law, None)
    switches = _refine_roots(model, sup, switches)
    # report the polished switches as the region boundaries (they moved by O(1e-9) rad)
    sup = dataclasses.replace(sup, boundaries=np.array([theta_L, *switches, np.pi]))
    _check_regions(model, sup, switches, law if not verified else "three-region")
    sc = _scalars(model, family, sup, corrected)
    return model, family, sup, switches, sc


def fields_at(solution: Solution, theta: np.ndarray | Sequence[float]) -> Fields:
    """The fields of a solution at any angles θ ∈ [−π, π] [rad] (exact, not interpolated).

    Parameters
    ----------
    solution : Solution
        A result of :func:`solve`.
    theta : array_like
        Angles from the centre of contact [rad].
    """
    theta = np.asarray(theta, dtype=float).ravel()
    if not np.all(np.isfinite(theta)) or np.any(np.abs(theta) > np.pi):
        raise ValueError("theta must be finite angles in [−π, π] rad")
    model, family, sup, _, sc = _internal(solution.params, solution.theta_L, solution.m,
                                          solution.corrected, solution.sidewall_law)
    return _fields(model, family, sup, sc, theta)


@lru_cache(maxsize=512)
def _solve_cached(params: TireParams, theta_L: float, m: int | None, corrected: bool,
                  law: str, n_theta: int) -> Solution:
    model, family, sup, switches, sc = _internal(params, theta_L, m, corrected, law)
    fields = _fields(model, family, sup, sc, _grid(theta_L, sup.boundaries, n_theta))
    p_min, peak = _pressure_range(model, family, sup, sc)
    regions = [Region("contact", 0.0, theta_L)]
    regions += [Region(k, float(sup.boundaries[i]), float(sup.boundaries[i + 1]))
                for i, k in enumerate(sup.kinds)]
    theta_s = switches[0] if switches and sup.kinds[0] == "compression" else (
        theta_L if sup.kinds[0] == "tension" else float("nan"))
    mean = sc.load_structural / (2.0 * model.R_i * params.b * theta_L) + (
        params.P - sc.p_struct)
    sol = Solution(
        params=params, theta_L=theta_L, corrected=corrected, sidewall_law=law, m=m,
        deflection=sc.deflection, delta=sc.delta, load=sc.load,
        load_structural=sc.load_structural, p_star=sc.p_star, theta_s=float(theta_s),
        switch_angles=tuple(float(x) for x in switches),
        counter_deflection=sc.counter, contact_length=sc.contact_length,
        contact_area=sc.contact_length * params.b, mean_pressure=mean, peak_pressure=peak,
        N_edge=sc.N_edge, u_r0=sc.u_r0, R_i=model.R_i, regions=tuple(regions),
        fields=fields,
    )
    _check_finite(sol)
    return dataclasses.replace(sol, warnings=_warnings(sol, p_min))


def _check_finite(sol: Solution) -> None:
    values = [sol.deflection, sol.load, sol.load_structural, sol.p_star,
              sol.counter_deflection, sol.contact_length]
    if not all(math.isfinite(v) for v in values):
        raise ConvergenceError(
            f"the solve produced non-finite results at θ_L = {sol.theta_L_deg:.4g}°")


def load_curve(params: TireParams, theta_L_deg: Sequence[float] | None = None, *,
               m: int | None = None, corrected: bool = True,
               sidewall_law: str = "bilinear") -> LoadCurve:
    """Load vs deflection and counter-deflection over a sweep of θ_L.

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    theta_L_deg : sequence of float or None
        Contact half-angles [deg] (each in (0, 30]); None: 40 angles from 0.5° to 20°.
    m, corrected, sidewall_law
        As in :func:`solve`.

    Returns
    -------
    LoadCurve
    """
    _validate_params(params)
    angles = DEFAULT_CURVE_DEG if theta_L_deg is None else tuple(float(a) for a in theta_L_deg)
    if not angles:
        raise ValueError("theta_L_deg is empty; give at least one angle in (0, 30] deg")
    theta = tuple(validate_theta_L_deg(a) for a in angles)
    _check_options(m, sidewall_law)
    return _curve_cached(params, theta, None if m is None else int(m), bool(corrected),
                         sidewall_law)


@lru_cache(maxsize=128)
def _curve_cached(params: TireParams, theta: tuple[float, ...], m: int | None,
                  corrected: bool, law: str) -> LoadCurve:
    model = _model(params)
    out = np.empty((7, len(theta)))
    guess: list[float] | None = None
    previous: tuple[float, list[float]] | None = None
    families = exact_contact_families(model.coef, theta) if m is None else None
    for i in np.argsort(theta):
        family = families[i] if families is not None else _family(model, theta[i], m)
        sup, switches, verified = _regions(model, family, law, guess)
        if not verified:
            _check_regions(model, sup, _refine_roots(model, sup, switches), law)
        if switches and sup.kinds[0] == "compression":
            guess = list(switches)
            if previous is not None and len(previous[1]) == len(switches):
                # linear extrapolation of the switch angles to the next θ_L
                nxt = [k for k in np.argsort(theta) if theta[k] > theta[i]][:1]
                if nxt:
                    f = (theta[nxt[0]] - theta[i]) / (theta[i] - previous[0])
                    cand = [x + f * (x - x0) for x, x0 in zip(switches, previous[1], strict=True)]
                    order = [theta[nxt[0]], *cand, np.pi]
                    if all(a < b for a, b in zip(order[:-1], order[1:], strict=True)):
                        guess = cand
            previous = (theta[i], list(switches))
        else:
            guess, previous = None, None
        sc = _scalars(model, family, sup, corrected)
        ts = switches[0] if switches and sup.kinds[0] == "compression" else (
            theta[i] if sup.kinds[0] == "tension" else math.nan)
        out[:, i] = (sc.deflection, sc.load, sc.load_structural, sc.counter, sc.p_star, ts,
                     sc.contact_length)
        if not np.all(np.isfinite(out[[0, 1, 2, 3, 4, 6], i])):
            raise ConvergenceError(
                f"the solve produced non-finite results at θ_L = {math.degrees(theta[i]):.4g}°")
    arrays = [np.asarray(theta), *out]
    for a in arrays:
        a.flags.writeable = False
    return LoadCurve(params=params, theta_L=arrays[0], deflection=arrays[1], load=arrays[2],
                     load_structural=arrays[3], counter_deflection=arrays[4],
                     p_star=arrays[5], theta_s=arrays[6], contact_length=arrays[7],
                     corrected=corrected)
