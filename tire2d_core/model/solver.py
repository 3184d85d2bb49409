"""Loaded tire: contact family, regions, P* correction and results (thesis 2.4–2.6).

Public entry points are :func:`solve` (one contact half-angle, or the one that gives a
prescribed load or deflection) and :func:`load_curve` (a sweep).  Both are cached:
:class:`TireParams` is hashable and results are immutable.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import ConvergenceError, InputError
from . import chebyshev as cheb
from .contact import ContactFamily, contact_states, exact_contact_families, exact_contact_family
from .grids import linspace
from .inverse import BRACKET_DEG, check_prescribed, find_theta_L
from .params import THETA_L_MAX_DEG, TireParams, validate_theta_L_deg
from .regions import check_regions, refine_roots, sidewall_regions
from .results import REGION_CODES, Fields, LoadCurve, Region, Solution
from .ring import LoadedRing, inflation_displacement, loaded_ring
from .support import SupportSolution
from .validity import Validity, validity_checks

__all__ = [
    "solve",
    "load_curve",
    "fields_at",
    "theta_L_for",
    "clear_caches",
    "DEFAULT_CURVE_DEG",
    "M_CHOICES",
    "SIDEWALL_LAWS",
]

#: Default sweep of :func:`load_curve`: 40 angles from 0.5° to 20°.
DEFAULT_CURVE_DEG: tuple[float, ...] = tuple(np.linspace(0.5, 20.0, 40).tolist())
#: Sidewall laws: the true bilinear law (default) and the thesis's three regions.
SIDEWALL_LAWS = ("bilinear", "three-region")
#: Finite-series term counts offered (m + 1 cosine terms); None is the converged solution.
M_CHOICES: tuple[int, ...] = tuple(range(0, 13))


def _family(model: LoadedRing, theta_L: float, m: int | None) -> ContactFamily:
    if m is None:
        return exact_contact_family(model.coef, theta_L)
    from .series import series_contact_family

    return series_contact_family(model.coef, theta_L, m)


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


def _scalars(
    model: LoadedRing, family: ContactFamily, sup: SupportSolution, corrected: bool
) -> _Scalars:
    p = model.params
    coef = model.coef
    R_i, b, EA, F_p = model.R_i, p.b, p.EA, p.F_p
    c = sup.c
    D_unit = (family.deflection_particular + family.deflection_basis @ c) * R_i
    load_unit = 2.0 * coef.F0 * (family.load_particular + family.load_basis @ c)
    edge = sup.Y[0]
    n1 = edge[3] * coef.F0  # N_s(θ_L) of the unit solution [N]
    # Notes §6: the unit solution is for ρ = R_i; the structural solution at pressure P_s
    # is σ times it with σ = (R_i + u_r0(R_i, P_s))/R_i; N(θ_L) is affine in P_s.
    q_star = -n1 / (R_i + R_i * n1 / EA)  # P* b − F_p from N(θ_L) = 0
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
    load = F_s + (p.P - p_struct) * area  # (3.5.6)
    N_edge = sigma * n1 + R_i * (p.P * b - F_p)  # corrected: N + R b (P − P*)
    counter = sigma * sup.Y[-1, 0] * R_i
    return _Scalars(
        theta_L=theta_L,
        deflection=D,
        delta=D - u_r0,
        load=load,
        load_structural=F_s,
        p_star=p_star,
        counter=counter,
        contact_length=2.0 * half,
        N_edge=N_edge,
        u_r0=u_r0,
        sigma=sigma,
        p_struct=p_struct,
    )


def _mean_pressure(model: LoadedRing, sc: _Scalars) -> float:
    """Mean contact pressure over the patch angle [Pa] (docs/solver.md's choice)."""
    p = model.params
    return float(sc.load_structural / (2.0 * model.R_i * p.b * sc.theta_L) + (p.P - sc.p_struct))


def _grid(theta_L: float, boundaries: np.ndarray, n_theta: int) -> tuple[np.ndarray, np.ndarray]:
    """The fields' angles θ on [−π, π] and the increasing |θ| on [0, π] they mirror."""
    t = _sorted_union(
        [
            _half_grid(max(3, (n_theta + 1) // 2)),
            linspace(0.0, theta_L, 41),
            boundaries,
        ]
    )
    return np.concatenate([-t[:0:-1], t]), t


@lru_cache(maxsize=8)
def _half_grid(n: int) -> np.ndarray:
    """n uniform angles on [0, π] (read-only: cached)."""
    t = linspace(0.0, np.pi, n)
    t.flags.writeable = False
    return t


def _sorted_union(parts: list[np.ndarray]) -> np.ndarray:
    """The distinct values of ``parts``, increasing (numpy.unique's, by one sort)."""
    t = np.concatenate(parts)
    t.sort()
    keep = np.empty(t.size, dtype=bool)
    keep[:1] = True
    np.not_equal(t[1:], t[:-1], out=keep[1:])
    return t[keep]


def _mirrored(n: int) -> np.ndarray:
    """Where each of the 2n − 1 angles −t[n−1] … −t[1], t[0] … t[n−1] has its |θ| in t."""
    return np.concatenate([np.arange(n - 1, 0, -1), np.arange(n)])


def _states(
    model: LoadedRing,
    family: ContactFamily,
    sup: SupportSolution,
    sc: _Scalars,
    t: np.ndarray,
    step: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dimensionless states (6, n) and contact pressure (n) at increasing t ∈ [0, π], and
    which of them are on the patch (t ≤ θ_L); ``step``: most t on the lattice k·step."""
    k = int(t.searchsorted(sc.theta_L, side="right"))  # t increasing: the patch is t[:k]
    y = np.empty((6, t.size))
    pr = np.zeros(t.size)
    y[:, :k], pr[:k] = family.states(t[:k], sup.c)
    y[:, k:] = sup.evaluate(t[k:], model.props, step)
    in_contact = np.zeros(t.size, dtype=bool)
    in_contact[:k] = True
    return y, pr, in_contact


def _fields(
    model: LoadedRing, family: ContactFamily, sup: SupportSolution, sc: _Scalars, theta: np.ndarray
) -> Fields:
    theta = np.asarray(theta, dtype=float)
    # the fields are even or odd in θ: compute them once for each |θ|
    t, back = np.unique(np.abs(theta), return_inverse=True)
    return _fields_from(model, sup, sc, theta, t, back, *_states(model, family, sup, sc, t))


def _fields_from(
    model: LoadedRing,
    sup: SupportSolution,
    sc: _Scalars,
    theta: np.ndarray,
    t: np.ndarray,
    back: np.ndarray,
    y: np.ndarray,
    pr: np.ndarray,
    in_contact: np.ndarray,
) -> Fields:
    """The :class:`Fields` at θ from the states y and pressure pr at t = |θ| (``t[back]``)."""
    p = model.params
    coef = model.coef
    R_i = model.R_i
    # derivatives from the equations themselves (for the curvature (3.5.3))
    # the region of each point: the contact patch (t ≤ θ_L), else the support region
    # holding it (a switch belongs to the region after it)
    where = sup.region_index(t)
    k_r = np.where(in_contact, coef.k_rC, np.array([coef.k_r(k) for k in sup.kinds])[where])
    codes = np.array([REGION_CODES[k] for k in sup.kinds])
    region = np.where(in_contact, REGION_CODES["contact"], codes[where])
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
    u_th = u * scale[1]
    rad = R_i + u_r
    x = rad * s + u_th * c
    yy = -rad * c + u_th * s
    # curvature of (x(θ), y(θ)), eq. (3.5.3), for θ ≥ 0 (even in θ): with x + i y =
    # q e^{iθ}, q = u_θ − i r, it is Im(conj(z′) z″)/|z′|³ for z′ = q′ + i q and
    # z″ = q″ + 2i q′ − q (the rotation e^{iθ} cancels)
    r1, r2 = dw * scale[0], ddw * scale[0]
    v1, v2 = du * scale[1], ddu * scale[1]
    a_re, a_im = v1 + rad, u_th - r1
    b_re, b_im = v2 + 2.0 * r1 - u_th, 2.0 * v1 - r2 + rad
    kappa = (a_re * b_im - a_im * b_re) / (a_re * a_re + a_im * a_im) ** 1.5
    pressure = np.where(
        in_contact, pr * coef.pressure_scale(p.b) * sc.sigma + (p.P - sc.p_struct), 0.0
    )
    N_tot = N * scale[3] + R_i * (p.P * p.b - p.F_p)
    # every field at θ from its value at |θ| in one gather; u_θ, φ, V and x are odd in θ
    names = ("u_r", "u_theta", "phi", "N", "V", "M", "pressure", "x", "y", "curvature")
    at_t = np.stack(
        [u_r, u_th, phi * scale[2], N_tot, V * scale[4], M * scale[5], pressure, x, yy, kappa]
    )
    at_theta = at_t.take(back, axis=1)
    at_theta[[1, 2, 4, 7]] *= np.where(theta < 0.0, -1.0, 1.0)
    at_theta.flags.writeable = False
    arrays = dict(zip(names, at_theta, strict=True))
    arrays["region"] = region[back]
    arrays["region"].flags.writeable = theta.flags.writeable = False
    return Fields(theta=theta, **arrays)


def _pressure_range(fields: Fields, theta_L: float) -> tuple[float, float]:
    """Smallest and largest contact pressure on the patch [Pa], from the fields (which hold
    41 points across each half of the patch)."""
    p = fields.pressure[np.abs(fields.theta) <= theta_L]
    return float(np.min(p)), float(np.max(p))


def _warnings(sc: _Scalars, p_min: float) -> tuple[str, ...]:
    out = []
    if p_min < 0.0:
        out.append(
            f"the contact pressure is negative on part of the patch (down to "
            f"{p_min * 1e-5:.3g} bar): the belt would lift off there, so the prescribed "
            f"θ_L = {math.degrees(sc.theta_L):.3g}° is too large for these stiffnesses"
        )
    if sc.load <= 0.0:
        out.append(
            f"the corrected load is not positive (F = {sc.load:.4g} N): the P* correction "
            "of thesis section 2.6 is outside its range here; compare the linear solution"
        )
    return tuple(out)


#: Uniform points on [0, π] the validity figures' maxima are taken over (0.25° apart; the
#: patch's 41 points and the region boundaries are added).
_VALIDITY_POINTS = 721
_VALIDITY_GRID = np.linspace(0.0, np.pi, _VALIDITY_POINTS)
_VALIDITY_STEP = np.pi / (_VALIDITY_POINTS - 1)
#: Figures whose warning the solver's own detailed warnings (:func:`_warnings`) already give.
_DETAILED = ("min_contact_pressure", "load")


def _extremes(
    values: np.ndarray, owner: np.ndarray, counts: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """The largest and smallest of each row of ``values`` (k, m) for each of n solutions,
    two (k, n) arrays (−inf and inf where one has none): the columns are segments of
    ``counts`` points, segment j of solution ``owner[j]`` (non-decreasing)."""
    if n == 1 and values.shape[1]:  # one solution (a solve)
        return values.max(axis=1, keepdims=True), values.min(axis=1, keepdims=True)
    hi = np.full((values.shape[0], n), -np.inf)
    lo = np.full((values.shape[0], n), np.inf)
    per = np.bincount(owner, weights=counts, minlength=n).astype(np.intp)  # points of each
    has = per > 0
    if has.any():
        starts = (np.cumsum(per) - per)[has]
        hi[:, has] = np.maximum.reduceat(values, starts, axis=1)
        lo[:, has] = np.minimum.reduceat(values, starts, axis=1)
    return hi, lo


def _validity_many(
    model: LoadedRing, items: Sequence[tuple[ContactFamily, SupportSolution, _Scalars, float]]
) -> list[Validity]:
    """The :class:`Validity` figures of solutions of one model, each (family, support
    solution, scalars, θ_S), from their exact fields on a fixed grid (independent of the
    caller's ``n_theta``).

    Only the states the figures need (φ, N, V and the pressure), and all solutions at once:
    the patches' points in one evaluation of the contact states (their interpolation
    matrices in one per Chebyshev degree) and each region kind's points in one of its modes
    (a load curve takes one set of figures per angle, and one by one they were a third of
    a preset's curve)."""
    p = model.params
    coef = model.coef
    # the patches: the validity grid's points on [0, θ_L] and the patch's 41 points
    theta_L = np.array([sc.theta_L for _, _, sc, _ in items])
    on_grid_patch = np.searchsorted(_VALIDITY_GRID, theta_L, side="right")
    lin = np.linspace(0.0, theta_L, 41, axis=1)
    n_patch = on_grid_patch + 41
    start = np.concatenate([[0], np.cumsum(n_patch)])
    t_all = np.concatenate(
        [t for i, c in enumerate(on_grid_patch.tolist()) for t in (_VALIDITY_GRID[:c], lin[i])]
    )
    y_patch = np.empty((6, t_all.size))
    pr = np.empty(t_all.size)
    by_degree: dict[int, list[int]] = {}
    for i, (family, sup, _, _) in enumerate(items):
        if isinstance(family, ContactFamily):
            by_degree.setdefault(family.degree, []).append(i)
        else:  # the thesis's finite series
            at = slice(start[i], start[i + 1])
            y_patch[:, at], pr[at] = family.states(t_all[at], sup.c)
    for n, members in by_degree.items():
        sel = np.concatenate([np.arange(start[i], start[i + 1]) for i in members])
        ends = np.repeat([items[i][0].theta_L for i in members], n_patch[members])
        interp = cheb.interp_matrix(n, 0.0, ends, t_all[sel])
        z, D = ContactFamily.reduced_many(
            [items[i][0] for i in members],
            [items[i][1].c for i in members],
            interp,
            n_patch[members],
        )
        y_patch[:, sel], pr[sel] = contact_states(coef, t_all[sel], z, D, 1.0)
    # the support regions: each kind's grid points at once (on the lattice), and its
    # regions' ends (a switch, π) at once, in solution order
    spans = [
        (i, k, kind, sup)
        for i, (_, sup, _, _) in enumerate(items)
        for k, kind in enumerate(sup.kinds)
    ]
    a_all = np.array([sup.boundaries[k] for _, k, _, sup in spans])
    b_all = np.array([sup.boundaries[k + 1] for _, k, _, sup in spans])
    # the grid points strictly between each region's boundaries: grid[first : first + count]
    first = np.searchsorted(_VALIDITY_GRID, a_all, side="right")
    count = np.maximum(np.searchsorted(_VALIDITY_GRID, b_all, side="left") - first, 0)
    on_grid: dict[str, list[tuple[int, int, float, float, np.ndarray]]] = {}
    ends: dict[str, list[tuple[np.ndarray, float, np.ndarray]]] = {}
    owner: dict[str, list[int]] = {}
    owner_ends: dict[str, list[int]] = {}
    for (i, k, kind, sup), j0, n, a, b in zip(spans, first, count, a_all, b_all, strict=True):
        lo, hi = sup.ends[k], sup.ends[k + 1]
        on_grid.setdefault(kind, []).append((int(j0), int(n), lo, hi, sup.x[k]))
        owner.setdefault(kind, []).append(i)
        t = ([a] if k else []) + ([b] if k == len(sup.kinds) - 1 else [])
        if t:
            ends.setdefault(kind, []).append((np.array(t) - lo, hi - lo, sup.x[k]))
            owner_ends.setdefault(kind, []).append(i)
    sigma = np.array([sc.sigma for _, _, sc, _ in items])
    # (φ, N, V) of each part, and its segments' solutions and lengths
    parts = [(y_patch[[2, 3, 4]], np.arange(len(items)), n_patch)]
    parts += [
        (
            model.props[kind].lattice_states(_VALIDITY_GRID, _VALIDITY_STEP, regs, [2, 3, 4]),
            np.array(owner[kind]),
            np.array([r[1] for r in regs]),
        )
        for kind, regs in on_grid.items()
    ]
    parts += [
        (
            model.props[kind].states_of_regions(regs, [2, 3, 4]),
            np.array(owner_ends[kind]),
            np.array([t.size for t, _, _ in regs]),
        )
        for kind, regs in ends.items()
    ]
    hi = np.full((3, len(items)), -np.inf)
    lo = np.full((3, len(items)), np.inf)
    for values, whose, counts in parts:
        h, l_ = _extremes(values, whose, counts, len(items))
        hi, lo = np.maximum(hi, h), np.minimum(lo, l_)
    p_struct = np.repeat([sc.p_struct for _, _, sc, _ in items], n_patch)
    pressure = pr * coef.pressure_scale(p.b) * np.repeat(sigma, n_patch) + (p.P - p_struct)
    p_mins = np.minimum.reduceat(pressure, start[:-1])
    figures = _figures(model, sigma, hi, lo)
    return [
        _validity_from(model, sc, theta_s, figures[:, i], float(p_mins[i]))
        for i, (_, _, sc, theta_s) in enumerate(items)
    ]


def _validity_points(theta_L: float, boundaries: np.ndarray) -> np.ndarray:
    """The points of one solution's validity figures (those :func:`_validity_many` takes):
    the validity grid, the patch's 41 points and the switches."""
    return np.concatenate([_VALIDITY_GRID, linspace(0.0, theta_L, 41), boundaries[1:-1]])


def _validity_at(
    model: LoadedRing,
    sc: _Scalars,
    theta_s: float,
    y: np.ndarray,
    pr: np.ndarray,
    in_contact: np.ndarray,
) -> Validity:
    """The :class:`Validity` figures of one solution from its states y (6, n) and contact
    pressure pr at :func:`_validity_points` (a solve evaluates them with its fields' points,
    in one evaluation: the same figures as :func:`_validity_many`'s to round-off)."""
    sigma = np.array([sc.sigma])
    figures = _figures(
        model, sigma, y[2:5].max(axis=1, keepdims=True), y[2:5].min(axis=1, keepdims=True)
    )
    p = model.params
    pressure = pr[in_contact] * model.coef.pressure_scale(p.b) * sc.sigma + (p.P - sc.p_struct)
    return _validity_from(model, sc, theta_s, figures[:, 0], float(pressure.min()))


def _figures(model: LoadedRing, sigma: np.ndarray, hi: np.ndarray, lo: np.ndarray) -> np.ndarray:
    """max |φ| [rad], max |N| [N] and max |V| [N] of each solution (3, n) from the largest
    and smallest dimensionless φ, N, V (3, n) and each solution's σ (n)."""
    p = model.params
    scale = model.coef.state_scale()
    inflated = model.R_i * (p.P * p.b - p.F_p)  # the inflation's hoop force in N [N]
    # scaled after the extremes (rounding is monotonic: the same as scaling every point);
    # N is affine in its dimensionless value, so |N| is largest at its largest or smallest
    c = np.abs(scale[2:5, None] * sigma)
    N_hi, N_lo = hi[1] * c[1] + inflated, lo[1] * c[1] + inflated
    return np.array(
        [
            np.maximum(np.abs(hi[0]), np.abs(lo[0])) * c[0],
            np.maximum(np.abs(N_hi), np.abs(N_lo)),
            np.maximum(np.abs(hi[2]), np.abs(lo[2])) * c[2],
        ]
    )


def _validity_from(
    model: LoadedRing, sc: _Scalars, theta_s: float, figures: np.ndarray, p_min: float
) -> Validity:
    """:class:`Validity` of one solution from its :func:`_figures` and least pressure [Pa]."""
    p = model.params
    load = sc.load
    p_mean = _mean_pressure(model, sc)
    return Validity(
        inflation_strain=inflation_displacement(p.R, p.P, p.b, p.F_p, p.EA) / p.R,  # (2.4.3)
        belt_strain=float(figures[1]) / p.EA,
        rotation=float(figures[0]),
        shear_angle=float(figures[2]) / p.GA,
        deflection_ratio=float(sc.deflection) / p.R,
        min_contact_pressure=p_min,
        contact_pressure_ratio=p_min / p_mean if p_mean > 0.0 else math.nan,
        load=float(load),
        membrane_share=float((load - sc.load_structural) / load) if load > 0.0 else math.nan,
        theta_s_found=bool(math.isfinite(theta_s)),
    )


# ---------------------------------------------------------------- public API


def _check_options(m: int | None, sidewall_law: str) -> None:
    if sidewall_law not in SIDEWALL_LAWS:
        raise InputError(f"sidewall_law = {sidewall_law!r}; choose one of {SIDEWALL_LAWS}")
    if m is not None and (
        isinstance(m, bool) or not isinstance(m, (int, np.integer)) or m not in M_CHOICES
    ):
        raise InputError(
            f"m = {m!r} is out of range; allowed: None (converged) or an integer "
            f"{M_CHOICES[0]}…{M_CHOICES[-1]}"
        )


def _validate_params(params: TireParams) -> None:
    if not isinstance(params, TireParams):
        raise InputError(f"params must be a TireParams, got {type(params).__name__}")


def solve(
    params: TireParams,
    theta_L_deg: float | None = None,
    *,
    load: float | None = None,
    deflection: float | None = None,
    m: int | None = None,
    corrected: bool = True,
    sidewall_law: str = "bilinear",
    n_theta: int = 361,
) -> Solution:
    """Solve the loaded tire for a prescribed contact half-angle, load or deflection.

    Give at most one of ``theta_L_deg``, ``load`` and ``deflection`` (none: θ_L = 10°).

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    theta_L_deg : float or None
        Contact half-angle θ_L [deg], 0 < θ_L ≤ 30.
    load : float or None
        Prescribed vertical load F [N]: the solution is at the θ_L ∈ [0.5°, 30°] that gives
        it, to a relative 1e-9 (:mod:`tire2d_core.model.inverse`).
    deflection : float or None
        Prescribed deflection D from the inflated tire [m], found in the same way.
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
        Invalid input (the message names the parameter and the allowed range); a load or
        deflection that no θ_L ∈ [0.5°, 30°] gives (the message names the reachable range).
    ConvergenceError
        The solve did not converge (the message says where).
    """
    _validate_params(params)
    given = {
        k: v
        for k, v in (("theta_L_deg", theta_L_deg), ("load", load), ("deflection", deflection))
        if v is not None
    }
    if len(given) > 1:
        raise InputError(f"give one of theta_L_deg, load and deflection, not {' and '.join(given)}")
    _check_options(m, sidewall_law)
    if not isinstance(n_theta, (int, np.integer)) or not 3 <= n_theta <= 100_001:
        raise InputError(f"n_theta = {n_theta!r} is out of range; allowed 3…100001")
    m = None if m is None else int(m)
    if load is not None or deflection is not None:
        quantity = "load" if load is not None else "deflection"
        target = check_prescribed(quantity, given[quantity])
        theta_L = _theta_for(params, quantity, target, m, bool(corrected), sidewall_law)
    else:
        theta_L = validate_theta_L_deg(10.0 if theta_L_deg is None else theta_L_deg)
    return _solve_cached(params, theta_L, m, bool(corrected), sidewall_law, int(n_theta))


def theta_L_for(
    params: TireParams,
    *,
    load: float | None = None,
    deflection: float | None = None,
    m: int | None = None,
    corrected: bool = True,
    sidewall_law: str = "bilinear",
) -> float:
    """The contact half-angle θ_L [deg] at which the tire carries ``load`` [N] or has
    deflected by ``deflection`` [m] (give one); errors as in :func:`solve`."""
    _validate_params(params)
    if (load is None) == (deflection is None):
        raise InputError("give one of load and deflection")
    _check_options(m, sidewall_law)
    quantity = "load" if load is not None else "deflection"
    target = check_prescribed(quantity, load if load is not None else deflection)
    m = None if m is None else int(m)
    return math.degrees(_theta_for(params, quantity, target, m, bool(corrected), sidewall_law))


@lru_cache(maxsize=512)
def _theta_for(
    params: TireParams, quantity: str, target: float, m: int | None, corrected: bool, law: str
) -> float:
    """θ_L [rad] giving ``target`` of ``quantity`` ("load" [N] or "deflection" [m])."""
    curves = [
        load_curve(params, a, m=m, corrected=corrected, sidewall_law=law) for a in BRACKET_DEG
    ]
    theta_deg = np.concatenate([c.theta_L_deg for c in curves])
    values = np.concatenate([getattr(c, quantity) for c in curves])
    # the iterates of the root find are not cached (_internal's cache keeps useful solves)
    compute = _internal.__wrapped__

    def evaluate(theta_L: float) -> float:
        return getattr(compute(params, theta_L, m, corrected, law)[4], quantity)

    return find_theta_L(quantity, target, theta_deg, values, evaluate)


@lru_cache(maxsize=512)
def _internal(
    params: TireParams, theta_L: float, m: int | None, corrected: bool, law: str
) -> tuple[LoadedRing, ContactFamily, SupportSolution, list[float], _Scalars]:
    model = loaded_ring(params)
    family = _family(model, theta_L, m)
    sup, switches, verified = sidewall_regions(model, family, law, None)
    switches = refine_roots(model, sup, switches)
    # report the polished switches as the region boundaries (they moved by O(1e-9) rad)
    sup = sup.with_boundaries(np.array([theta_L, *switches, np.pi]))
    check_regions(model, sup, switches, law if not verified else "three-region")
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
        raise InputError("theta must be finite angles in [−π, π] rad")
    model, family, sup, _, sc = _internal(
        solution.params, solution.theta_L, solution.m, solution.corrected, solution.sidewall_law
    )
    return _fields(model, family, sup, sc, theta)


@lru_cache(maxsize=512)
def _solve_cached(
    params: TireParams, theta_L: float, m: int | None, corrected: bool, law: str, n_theta: int
) -> Solution:
    model, family, sup, switches, sc = _internal(params, theta_L, m, corrected, law)
    _check_finite(sc)
    # the fields' points and the validity figures' in one evaluation of the states (the
    # fields' equations at the fields' points only; the gathers by take: a fancy index on
    # the second axis is Fortran-ordered, and the figures' maxima over it 15 times slower)
    grid, half = _grid(theta_L, sup.boundaries, n_theta)
    points = _validity_points(theta_L, sup.boundaries)
    t = _sorted_union([half, points])
    y, pr, in_contact = _states(model, family, sup, sc, t, _VALIDITY_STEP)
    g = t.searchsorted(half)
    fields = _fields_from(
        model, sup, sc, grid, half, _mirrored(half.size), y.take(g, axis=1), pr[g], in_contact[g]
    )
    p_min, peak = _pressure_range(fields, theta_L)
    regions = [Region("contact", 0.0, theta_L)]
    regions += [
        Region(k, float(sup.boundaries[i]), float(sup.boundaries[i + 1]))
        for i, k in enumerate(sup.kinds)
    ]
    theta_s = (
        switches[0]
        if switches and sup.kinds[0] == "compression"
        else (theta_L if sup.kinds[0] == "tension" else float("nan"))
    )
    mean = _mean_pressure(model, sc)
    at = t.searchsorted(points)
    validity = _validity_at(model, sc, float(theta_s), y.take(at, axis=1), pr[at], in_contact[at])
    extra = tuple(w for key, w in validity_checks(validity) if key not in _DETAILED)
    return Solution(
        params=params,
        theta_L=theta_L,
        corrected=corrected,
        sidewall_law=law,
        m=m,
        deflection=sc.deflection,
        delta=sc.delta,
        load=sc.load,
        load_structural=sc.load_structural,
        p_star=sc.p_star,
        theta_s=float(theta_s),
        switch_angles=tuple(float(x) for x in switches),
        counter_deflection=sc.counter,
        contact_length=sc.contact_length,
        contact_area=sc.contact_length * params.b,
        mean_pressure=mean,
        peak_pressure=peak,
        N_edge=sc.N_edge,
        u_r0=sc.u_r0,
        R_i=model.R_i,
        regions=tuple(regions),
        fields=fields,
        warnings=_warnings(sc, p_min) + extra,
        validity=validity,
    )


def _check_finite(sc: _Scalars) -> None:
    values = [sc.deflection, sc.load, sc.load_structural, sc.p_star, sc.counter, sc.contact_length]
    if not all(math.isfinite(v) for v in values):
        raise ConvergenceError(
            f"the solve produced non-finite results at θ_L = {math.degrees(sc.theta_L):.4g}°"
        )


def load_curve(
    params: TireParams,
    theta_L_deg: Sequence[float] | None = None,
    *,
    m: int | None = None,
    corrected: bool = True,
    sidewall_law: str = "bilinear",
) -> LoadCurve:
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
        raise InputError(
            f"theta_L_deg is empty; give at least one angle in (0, {THETA_L_MAX_DEG:g}] deg"
        )
    theta = tuple(validate_theta_L_deg(a) for a in angles)
    _check_options(m, sidewall_law)
    return _curve_cached(
        params, theta, None if m is None else int(m), bool(corrected), sidewall_law
    )


def _extrapolate(history: list[tuple[float, list[float]]], target: float) -> list[float] | None:
    """Switch angles at θ_L = target by Lagrange extrapolation of the last two or three
    angles (a warm start for the sweep's Newton iteration); None if it breaks their order."""
    xs = [h[0] for h in history]
    ys = np.array([h[1] for h in history])
    weights = []
    for j, xj in enumerate(xs):
        wj = 1.0
        for k, xk in enumerate(xs):
            if k != j:
                wj *= (target - xk) / (xj - xk)
        weights.append(wj)
    cand = (np.array(weights) @ ys).tolist()
    bounds = [target, *cand, np.pi]
    return cand if all(a < b for a, b in zip(bounds[:-1], bounds[1:], strict=True)) else None


@lru_cache(maxsize=128)
def _curve_cached(
    params: TireParams, theta: tuple[float, ...], m: int | None, corrected: bool, law: str
) -> LoadCurve:
    model = loaded_ring(params)
    out = np.empty((7, len(theta)))
    solved: list[tuple[ContactFamily, SupportSolution, _Scalars, float] | None] = [None] * len(
        theta
    )
    guess: list[float] | None = None
    history: list[tuple[float, list[float]]] = []  # (θ_L, switches) of the last angles
    order = list(np.argsort(theta))
    families = exact_contact_families(model.coef, theta) if m is None else None
    for pos, i in enumerate(order):
        family = families[i] if families is not None else _family(model, theta[i], m)
        sup, switches, verified = sidewall_regions(model, family, law, guess)
        if not verified:
            # report the polished switches, as solve does (a fixed-point answer's switches
            # are roots only to 1e-6 rad before)
            switches = refine_roots(model, sup, switches)
            check_regions(model, sup, switches, law)
        if switches and sup.kinds[0] == "compression":
            history = [h for h in history[-2:] if len(h[1]) == len(switches)]
            history.append((theta[i], list(switches)))
            guess = list(switches)
            if pos + 1 < len(order) and len(history) > 1:
                guess = _extrapolate(history, theta[order[pos + 1]]) or guess
        else:
            guess, history = None, []
        sc = _scalars(model, family, sup, corrected)
        ts = (
            switches[0]
            if switches and sup.kinds[0] == "compression"
            else (theta[i] if sup.kinds[0] == "tension" else math.nan)
        )
        solved[i] = (family, sup, sc, ts)
        out[:, i] = (
            sc.deflection,
            sc.load,
            sc.load_structural,
            sc.counter,
            sc.p_star,
            ts,
            sc.contact_length,
        )
        values = (
            sc.deflection,
            sc.load,
            sc.load_structural,
            sc.counter,
            sc.p_star,
            sc.contact_length,
        )
        if not all(math.isfinite(v) for v in values):
            raise ConvergenceError(
                f"the solve produced non-finite results at θ_L = {math.degrees(theta[i]):.4g}°"
            )
    validity = _validity_many(model, [x for x in solved if x is not None])
    arrays = [np.asarray(theta), *out]
    for a in arrays:
        a.flags.writeable = False
    return LoadCurve(
        params=params,
        theta_L=arrays[0],
        deflection=arrays[1],
        load=arrays[2],
        load_structural=arrays[3],
        counter_deflection=arrays[4],
        p_star=arrays[5],
        theta_s=arrays[6],
        contact_length=arrays[7],
        corrected=corrected,
        validity=tuple(validity),
    )


def clear_caches() -> None:
    """Empty the solver's memo caches (solutions, curves, loaded-ring models): for timing cold
    solves, or to free memory after a long parameter study."""
    from .ring import loaded_ring, propagator

    for cached in (_solve_cached, _internal, _curve_cached, _theta_for, loaded_ring, propagator):
        cached.cache_clear()
