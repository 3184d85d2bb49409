"""Sidewall regions: where the belt is inside (K_r^C) or outside (K_r^T) its inflated radius.

The thesis has three regions — contact, compression support (θ_L, θ_S), tension support
(θ_S, π) — with θ_S the first root of u_r = u_r0 (2.5.11).  Model notes §5: that is not always
self-consistent, so by default tire2d follows the true bilinear law, with a region boundary at
every sign change of u_r − u_r0.  Each region's solution is exact (support.py); this module
finds the boundaries.

A switch angle s changes the solution only in proportion to w(s) = u_r(s) − u_r0, so at the
fixed point ∂w(s_i)/∂s_j = 0 (i ≠ j) and ∂w(s_i)/∂s_i = w′(s_i): the diagonal Newton step
−w(s_i)/w′(s_i) is the exact Newton step there and converges quadratically.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq

from ..errors import ConvergenceError
from .contact import ContactFamily
from .linalg import solve
from .ring import LoadedRing, RingCoefficients
from .support import SupportSolution, solve_support

__all__ = ["sidewall_regions", "refine_roots", "check_regions"]

_SCAN_STEP = math.radians(0.5)
#: Newton step [rad] below which a switch angle is accepted. The solution depends on a
#: switch only through ∫ w over the step, so its error is O(step²) ≈ 1e-16 relative.
_SWITCH_TOL = 1e-7
_MAX_ITER = 60
#: Iterations of the switch Newton iteration.  A spurious switch that a step would carry
#: past π (or a neighbour) is damped towards it, halving the gap each step until the region
#: drops (~20 steps each); with the exact Jacobian a step costs one solve, and box-44
#: (tests/test_box_regression.py) needs 100 to drop its four spurious back switches.
_NEWTON_ITER = 100


def _w_and_slope(sup: SupportSolution, coef: RingCoefficients, k: int) -> tuple[float, float]:
    y = sup.Y[k]  # state at boundary k
    return float(y[0]), float(y[1] - y[2] + coef.s * y[4])  # w, w′ = u − φ + V R/GA


def _scan_roots(
    sup: SupportSolution, model: LoadedRing, lo: float, hi: float, step: float = _SCAN_STEP
) -> list[float]:
    """Approximate sign changes of w on (lo, hi): scan every 0.5° of the exact solution
    (a sign change narrower than that is not resolved),
    then linear interpolation (the switch iteration refines them to round-off)."""
    if hi - lo <= 1e-9:
        return []
    n = max(2, int(math.ceil((hi - lo) / step)) + 1)
    t, w = sup.scan_w(lo, hi, n, model.props)
    # the ends are region boundaries where w = 0 up to round-off: ignore their sign (and
    # every point where |w| is that small)
    aw = np.abs(w)
    keep = aw > 1e-12 * max(float(aw.max()), 1e-300)
    t, w = t[keep], w[keep]
    change = np.flatnonzero(w[:-1] * w[1:] < 0.0).tolist()
    if not change:
        return []
    # the few sign changes' interpolation in Python floats (the same arithmetic)
    ti, tj = t[change].tolist(), t[[k + 1 for k in change]].tolist()
    wi, wj = w[change].tolist(), w[[k + 1 for k in change]].tolist()
    return [a - u * (b - a) / (v - u) for a, b, u, v in zip(ti, tj, wi, wj, strict=True)]


def _flip(kind: str) -> str:
    return "tension" if kind == "compression" else "compression"


def _drop_region(s: list[float], kind: str, i: int) -> tuple[list[float], str]:
    """Remove region i (between boundaries i and i+1 of θ_L, s…, π)."""
    if i == 0:  # first region vanishes at θ_L
        return s[1:], _flip(kind)
    if i == len(s):  # last region vanishes at π
        return s[:-1], kind
    return s[: i - 1] + s[i + 1 :], kind  # a region between two switches


def _coupled_step(
    sup: SupportSolution,
    coef: RingCoefficients,
    w: np.ndarray,
    wp: np.ndarray,
    fallback: np.ndarray,
) -> np.ndarray:
    """Newton step for the switch vector with the full Jacobian ∂w(s_i)/∂s_j.

    Moving switch s_j by ds lets the region before it reach ds further: over ds the
    radial spring is k_r of that region instead of the next one's, so V′ = N + k_r w
    (ring.py) differs by (k_before − k_after) w(s_j).  To first order that is a jump of
    (k_before − k_after) w(s_j) ds in V at a switch that stays where it is: one more
    right-hand side of the same system G (continuity rows at s_j), whose solution gives
    the state change at every switch.  Evaluating w at the moved s_i adds w′(s_i) on the
    diagonal.  Exact, and one solve with n right-hand sides instead of n re-assemblies.
    """
    G = sup.system
    n = len(w)
    rhs = np.zeros((G.shape[0], n))
    for j in range(1, n + 1):
        jump = coef.k_r(sup.kinds[j - 1]) - coef.k_r(sup.kinds[j])
        rhs[6 * j + 4, j - 1] = jump * w[j - 1]
    try:
        dx = solve(G, rhs)
    except np.linalg.LinAlgError:
        return fallback
    J = np.diag(wp)
    for i in range(1, n + 1):
        cols = slice(3 + 6 * i, 9 + 6 * i)
        J[i - 1] += G[6 * i, cols] @ dx[cols]  # w at the start of region i: row 0 of Y_a
    try:
        step = solve(J, -w)
    except np.linalg.LinAlgError:
        return fallback
    return step if np.isfinite(step).all() else fallback


def _gaps(theta_L: float, s: list[float]) -> list[float]:
    """Lengths of the regions between θ_L, the switches s and π [rad] (Python floats: the
    switch iteration's few switches cost more as numpy calls than as arithmetic)."""
    bounds = [theta_L, *s, math.pi]
    return [b - a for a, b in zip(bounds[:-1], bounds[1:], strict=True)]


def _newton_switches(
    model: LoadedRing,
    family: ContactFamily,
    switches: list[float],
    first_kind: str,
    max_iter: int = _NEWTON_ITER,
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
        gaps = _gaps(theta_L, s)
        if s and min(gaps) < 1e-7:  # a vanishing region (< 6e-6 deg): drop it
            s, kind = _drop_region(s, kind, gaps.index(min(gaps)))
            continue
        sup = solve_support(family, model.props, s, kind)
        if not s:
            return sup, s, kind
        # the iteration's few numbers as Python floats (numpy calls on them cost more)
        sig = [*sup.Y[0].tolist(), *sup.Y[-1].tolist()]
        if prev is not None and max(abs(a - b) for a, b in zip(sig, prev, strict=True)) <= (
            1e-14 * max(abs(a) for a in sig)
        ):
            # the solution no longer moves: fine if what is left is a negligible dip
            if _violation(sup, model) < _VIOLATION_TOL:
                return sup, s, kind
            break
        prev = sig
        slope = [_w_and_slope(sup, model.coef, k) for k in range(1, len(s) + 1)]
        step = [-w / wp if wp != 0.0 else 0.0 for w, wp in slope]
        if len(s) > 1 and it >= 4:
            # coupled switches far from the fixed point: full Newton
            w, wp = np.array(slope).T
            step = _coupled_step(sup, model.coef, w, wp, np.array(step)).tolist()
        alpha = 1.0
        while alpha > 1e-6:
            cand = [x + alpha * d for x, d in zip(s, step, strict=True)]
            if all(g > 0.0 for g in _gaps(theta_L, cand)):
                break
            alpha *= 0.5
        else:
            gaps = _gaps(theta_L, s)
            s, kind = _drop_region(s, kind, gaps.index(min(gaps)))
            prev = None
            continue
        if alpha == 1.0 and max(abs(d) for d in step) < _SWITCH_TOL:
            return sup, cand, kind
        s = cand
    raise ConvergenceError(
        f"sidewall regions did not converge at θ_L = {math.degrees(theta_L):.4g}° "
        f"(switch angles {[round(math.degrees(x), 4) for x in s]} deg): the bilinear "
        "sidewall law has no consistent set of regions found for these inputs"
    )


def sidewall_regions(
    model: LoadedRing, family: ContactFamily, law: str, guess: list[float] | None
) -> tuple[SupportSolution, list[float], bool]:
    """Self-consistent sidewall regions for the given law.

    Three-region law (thesis): compression on (θ_L, θ_S), tension on (θ_S, π), θ_S the
    first root of u_r = u_r0.  Bilinear law (notes §5): start from the three-region
    solution with its next sign change of u_r − u_r0 as a further region boundary, then
    add the sign changes of each solution until the regions and the signs agree.  (Not all
    of the three-region solution's sign changes at once: on stiff, soft-shear designs it
    oscillates through a dozen of them that the bilinear solution does not have, and Newton
    spent ~100 solves removing them.)  The flag says whether the returned regions were
    already verified against a full sign scan of the returned solution.
    """
    sup, s, further = _three_region(model, family, guess[:1] if guess else None)
    if law == "three-region":
        return sup, s, True
    kind = sup.kinds[0]
    w0 = float(sup.Y[0, 0])
    if not further and ((w0 <= 0.0) == (kind == "compression") or abs(w0) < 1e-13):
        return sup, s, True  # the three-region solution is self-consistent
    cand = s + further[:1]
    if guess and len(guess) > 1 and s:
        cand = [s[0], *guess[1:]]
    try:
        return (*_bilinear_newton(model, family, cand, kind), False)
    except ConvergenceError:
        return (*_bilinear_fixed_point(model, family, sup), False)


def _check_scan(sup: SupportSolution, model: LoadedRing) -> tuple[np.ndarray, np.ndarray]:
    """w = u_r − u_r0 every 0.5° from θ_L to π (the regions' checks), with the angles."""
    lo = sup.boundaries[0]
    return sup.scan_w(lo, np.pi, max(2, int(math.ceil((np.pi - lo) / _SCAN_STEP)) + 1), model.props)


def _violation(
    sup: SupportSolution, model: LoadedRing, scan: tuple[np.ndarray, np.ndarray] | None = None
) -> float:
    """Largest |w| where its sign contradicts the region's law, relative to max |w|
    (scanned every 0.5°, or on ``scan`` from :func:`_check_scan`): 0 for a self-consistent
    solution."""
    t, w = _check_scan(sup, model) if scan is None else scan
    scale = float(np.abs(w).max())
    if scale == 0.0:
        return 0.0
    region = sup.region_index(t)
    tension = np.array([k == "tension" for k in sup.kinds])[region]
    bad = np.where(tension, -w, w)
    return float(max(bad.max(), 0.0)) / scale


#: A solution whose sign violations of u_r − u_r0 stay below this (relative) is accepted:
#: a dip that shallow changes nothing measurable and may open and close as switches move.
_VIOLATION_TOL = 1e-9


def _consistent(
    model: LoadedRing, sup: SupportSolution, s: list[float], kind: str
) -> tuple[bool, list[float], bool]:
    roots = _scan_roots(sup, model, sup.boundaries[0], np.pi)
    w0 = float(sup.Y[0, 0])
    kind_ok = (w0 <= 0.0) == (kind == "compression") or abs(w0) < 1e-13
    same = len(roots) == len(s) and all(
        abs(r - x) <= 2 * _SCAN_STEP for r, x in zip(roots, s, strict=True)
    )  # np.allclose(roots, s, rtol=0, atol=2 steps) without its machinery (30 us)
    return kind_ok and same, roots, kind_ok


def _bilinear_newton(
    model: LoadedRing, family: ContactFamily, cand: list[float], kind: str
) -> tuple[SupportSolution, list[float]]:
    """Newton on the switches, then on the sign changes of that solution, until the regions
    and the signs agree.  A solution whose only disagreement is a negligible dip
    (:data:`_VIOLATION_TOL`) is kept, and returned if resolving the dip does not settle."""
    seen = set()
    negligible = None
    for _ in range(_MAX_ITER):
        # the iteration is deterministic: a start seen before would repeat the cycle that
        # did not settle, to the same error after _MAX_ITER rounds
        start = (kind, tuple(cand))
        if start in seen:
            break
        seen.add(start)
        try:
            sup, s, kind = _newton_switches(model, family, cand, kind)
        except ConvergenceError:
            if negligible is None:
                raise
            break
        ok, roots, kind_ok = _consistent(model, sup, s, kind)
        if ok:
            return sup, s
        if negligible is None and _violation(sup, model) < _VIOLATION_TOL:
            negligible = (sup, s)  # only a negligible (tangential) dip is unresolved
        if not kind_ok:
            kind = _flip(kind)
        cand = roots
    if negligible is not None:
        return negligible
    raise ConvergenceError(
        f"sidewall regions (bilinear law) did not settle at θ_L = "
        f"{math.degrees(family.theta_L):.4g}°"
    )


def _bilinear_fixed_point(
    model: LoadedRing, family: ContactFamily, sup: SupportSolution
) -> tuple[SupportSolution, list[float]]:
    """Fallback: switches ← roots of the current solution, until nothing changes (robust
    when a shallow dip of u_r − u_r0 opens or closes between two switches)."""
    theta_L = family.theta_L
    roots = refine_roots(model, sup, _scan_roots(sup, model, theta_L, np.pi))
    for _ in range(4 * _MAX_ITER):
        kind = "compression" if float(sup.Y[0, 0]) <= 0.0 else "tension"
        sup = solve_support(family, model.props, roots, kind)
        new = refine_roots(model, sup, _scan_roots(sup, model, theta_L, np.pi))
        settled = len(new) == len(roots) and (
            not roots or np.max(np.abs(np.subtract(new, roots))) < 1e-9
        )
        if settled:
            return sup, roots
        if _violation(sup, model) < _VIOLATION_TOL:
            # the regions agree with the sign but the switches are not yet roots (the
            # fixed point converges only linearly): finish with Newton from here
            return _polish(model, family, sup, roots, kind)
        roots = new
    raise ConvergenceError(
        f"sidewall regions (bilinear law) did not settle at θ_L = {math.degrees(theta_L):.4g}°"
    )


def _polish(
    model: LoadedRing, family: ContactFamily, sup: SupportSolution, s: list[float], kind: str
) -> tuple[SupportSolution, list[float]]:
    """Switches s whose regions agree with the sign of w, moved onto the roots of w by the
    diagonal Newton iteration (quadratic this close to the fixed point); s unchanged if
    that does not keep the same regions, or if refine_roots already makes them roots."""
    if _are_roots(model, sup, refine_roots(model, sup, s)):
        return sup, s
    try:
        new_sup, new, new_kind = _newton_switches(model, family, s, kind, max_iter=12)
    except ConvergenceError:
        return sup, s
    if new_kind != kind or len(new) != len(s) or _violation(new_sup, model) > _VIOLATION_TOL:
        return sup, s
    return new_sup, new


def _three_region(
    model: LoadedRing, family: ContactFamily, guess: list[float] | None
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
        roots = _scan_roots(sup0, model, theta_L, np.pi, 4 * _SCAN_STEP)  # a first guess
        guess = roots[:1] if roots else [theta_L + 0.5 * _SCAN_STEP]
    try:
        sup, s, kind = _newton_switches(model, family, guess[:1], "compression", max_iter=12)
        if kind == "compression" and len(s) == 1:
            roots = _scan_roots(sup, model, theta_L, np.pi)
            if not roots or abs(roots[0] - s[0]) < 2 * _SCAN_STEP:
                return sup, s, roots[1:]
    except ConvergenceError:
        pass
    sup, s = _three_region_bracketed(model, family)
    lo = s[0] + _SCAN_STEP if s else theta_L
    return sup, s, _scan_roots(sup, model, lo, np.pi)


def _three_region_bracketed(
    model: LoadedRing, family: ContactFamily
) -> tuple[SupportSolution, list[float]]:
    theta_L = family.theta_L

    def F(x: float) -> float:
        sup = solve_support(family, model.props, [x], "compression")
        return float(sup.Y[1, 0])

    grid = theta_L + (np.pi - theta_L) * np.linspace(0.0, 1.0, 33)[1:-1] ** 2
    lo, flo = theta_L + 1e-9, F(theta_L + 1e-9)
    if flo > 0.0:
        tension = solve_support(family, model.props, [], "tension")
        if not _scan_roots(tension, model, theta_L, np.pi):
            return tension, []  # no compression region: θ_S = θ_L
    for x in grid:
        fx = F(x)
        if flo < 0.0 < fx:
            root = brentq(F, lo, x, xtol=1e-14, rtol=4 * np.finfo(float).eps)
            sup = solve_support(family, model.props, [root], "compression")
            return sup, [root]
        lo, flo = x, fx
    compression = solve_support(family, model.props, [], "compression")
    if not _scan_roots(compression, model, theta_L, np.pi):
        return compression, []  # compression everywhere: no θ_S
    raise ConvergenceError(
        f"bifurcation angle not found at θ_L = {math.degrees(theta_L):.4g}°: "
        "u_r − u_r0 has no consistent first sign change"
    )


def check_regions(model: LoadedRing, sup: SupportSolution, switches: list[float], law: str) -> None:
    """Refuse a solution whose switches are not roots of u_r − u_r0, or (bilinear law)
    whose regions disagree with its sign."""
    scan = _check_scan(sup, model)  # one evaluation for both checks
    if not _are_roots(model, sup, switches, scan) or (
        law == "bilinear" and _violation(sup, model, scan) > 1e-7
    ):
        raise ConvergenceError(
            f"sidewall regions are not consistent at θ_L = "
            f"{math.degrees(sup.boundaries[0]):.4g}° (u_r − u_r0 changes sign where the "
            "sidewall law does not): no self-consistent set of regions was found for "
            "these inputs"
        )


def _are_roots(
    model: LoadedRing,
    sup: SupportSolution,
    switches: list[float],
    scan: tuple[np.ndarray, np.ndarray] | None = None,
) -> bool:
    """Whether w = u_r − u_r0 vanishes at every switch to 1e-8 of its largest value (over
    the boundaries and the 0.5° scan, or ``scan`` from :func:`_check_scan`)."""
    _, w = _check_scan(sup, model) if scan is None else scan
    scale = max(np.abs(sup.Y[:, 0]).max(), np.abs(w).max())
    w_switch = sup.evaluate_w(np.asarray(switches, dtype=float), model.props)
    return bool(np.all(np.abs(w_switch) <= 1e-8 * scale))


def refine_roots(model: LoadedRing, sup: SupportSolution, s: list[float]) -> list[float]:
    """Newton on w(θ) of the final solution, so that each reported switch is a root of the
    reported solution (it already is to O(step²) in the solution; this polishes θ_S).
    Each root keeps to its own bracket; all are iterated together."""
    if not s:
        return []
    # a few roots: Python floats (the same arithmetic as arrays, without their calls)
    x = [float(v) for v in s]
    lo = [float(sup.boundaries[0]), *x[:-1]]
    hi = [*x[1:], math.pi]
    t = list(x)
    active = [True] * len(x)
    for _ in range(6):
        idx = [i for i, a in enumerate(active) if a]
        if not idx:
            break
        y = sup.evaluate(np.array([t[i] for i in idx]), model.props)
        w, wp = y[0].tolist(), (y[1] - y[2] + model.coef.s * y[4]).tolist()
        for j, i in enumerate(idx):
            if wp[j] == 0.0:
                active[i] = False
                continue
            nxt = t[i] - w[j] / wp[j]
            if not lo[i] < nxt < hi[i] or abs(nxt - x[i]) > 1e-3:
                t[i], active[i] = x[i], False
                continue
            active[i] = not abs(nxt - t[i]) < 1e-15
            t[i] = nxt
    return t
