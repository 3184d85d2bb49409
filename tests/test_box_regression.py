"""Issue 22's regression set: the solver's answers over the whole allowed box are unchanged.

tests/reference/box_regression.json holds 226 seeded random designs (each input uniform
over its ParamSpec range, in its logarithm where the spec is logarithmic; F_p a fraction of
P·b; θ_L in 0.5°–20°; plus designs with K_rC = 0 or K_θ = 0 and the two the issue names) and
the answers of the solver *before* its support regions were reformulated (the file's header
names the commit; tests/reference/make_box_regression.py made it).  Both formulations are
exact in each region and converged to round-off, so they must agree far below any physical
resolution.

Tolerance: 1e-9 relative, on a scale that is the largest of the quantities of the same kind
in that design (lengths, forces, pressures); fields at the recorded angles relative to the
largest of the solver's dimensionless states (w/R, u/R, φ, N_s/GA, V/GA, M/(GA R): the
variables both solvers solve for, whose round-off is relative to the largest of them); angles
to 1e-9 rad.  The old solver's own round-off: varying its shooting step (e⁵ → e^2.5 per step)
changes its answers by ~1e-15; the new agrees to 1.4e-10 at worst (2e-14 median); any wrong
change of formulation (a mis-scaled mode, a missed region, a switch off by 1e-7 rad) is far
above 1e-9.

Other differences are allowed, and checked instead: switches are compared at the angle a
root moves when u_r − u_r0 moves by RTOL (``_angle_tol``), and only where u_r − u_r0 is
resolved (TAIL_RESOLVED; an unresolved tail may differ on MAX_TAILS solves, the new regions
verified); where the old solver raised and the
new one answers, the answer must satisfy the sidewall law on its own (every switch a root
of u_r − u_r0 and the sign right in every region); switch angles may differ by up to 1e-4
rad on at most MAX_MOVED designs if the new switches are verified roots (box-63, below);
on the designs of OLD_ERROR, where the old answer is off by more than 1e-9 (its residual
of the ring equations shows it), the comparison is at the old answer's own error and the
new answer satisfies the equations 1000 times better (tests/test_stiff_contrast.py); the
curves of CURVE_UNPOLISHED give the solve's θ_S where the old curve's was not a root; and
the m = 6 solves of SERIES_REFUSED, which the old solver answered with a series it could
not sum, are refused.  box-44 has two self-consistent second switches (0.4214856 and
0.4214990 rad), and the old tree's default solve gives one or the other with 1 or 2 BLAS
threads; the file holds the one-thread answers, which the new solver gives with either.
Two m = 6 solves have two exact solutions each, and the solver's switch Newton step (exact
Jacobian since issue 22's speed work, differences before) reaches the other one: see
TWO_ROOTS.
"""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest

from tire2d_core import TireParams, fields_at, load_curve, solve
from tire2d_core.errors import ConvergenceError, InputError

DATA = json.loads((Path(__file__).parent / "reference" / "box_regression.json").read_text())
DESIGNS = DATA["designs"]
RTOL = 1e-9
ANGLE_TOL = 1e-9  # rad
#: Designs of the set whose switch angles may move (see the module docstring).
MAX_MOVED = 2
#: (box-63, below; box-176: its third switch is a shallow, nearly double root, 1.2e-6 rad
#: from the file's while every value agrees to 1e-13: w′ = 2.5e-3 of max|w| per rad there)
#: Designs whose old answer is itself off by more than RTOL, compared at that error instead
#: (the new one is verified on its own): box-63's old solution leaves a residual of 2.3e-7
#: of its forces in the ring equations (new: 2e-11; tests/test_stiff_contrast.py), its
#: fields differ from the new by 1.6e-6 of the largest state and its second switch by
#: 2.6e-5 rad.
OLD_ERROR = {"box-63": 1e-5}
#: Solves with two self-consistent sets of switch angles: in both the old answer and the
#: new one, u_r − u_r0 at every switch is below 6e-16 of its largest value and has the
#: region's sign everywhere (20001 points) — box-31 m6: second switch 0.75405293 (old) and
#: 0.75405427 rad (new), loads differing by 5.3e-9; box-44 m6: 0.4214856 (old, and the
#: other root of box-44's default solve) and 0.4214990 (new, the root of the default solve in
#: the file), 2.6e-9.  Compared at the difference of two exact solutions (1e-5 of the
#: largest quantity), the new switches verified roots, not counted in MAX_MOVED.
TWO_ROOTS = {"box-31 m6": 1e-5, "box-44 m6": 1e-5}
#: Where |u_r − u_r0| stays below this fraction of its largest value from a switch to π, the
#: switch is not determined by the equations: a sign change of a lobe that small moves the
#: answer by less than RTOL whichever kind the region takes.
TAIL_RESOLVED = 1e-6
#: At most this many solves may resolve their tail (the switches beyond the last resolved
#: one) differently from the file, each with every value agreeing to RTOL and its regions
#: satisfying the sidewall law.  The file's solver started from every sign change of the
#: thesis's three-region solution; the new one adds them one at a time
#: (tire2d_core/model/regions.py), and where the tail's lobes are 1e-7 … 1e-12 of the
#: largest |u_r − u_r0| (box-27 beyond 2 rad: 3.2e-8, the file has one more switch there;
#: box-56 beyond 2.2 rad: its last three switches 5e-3 … 1e-2 rad apart) either is an answer.
MAX_TAILS = 8
#: How far the resolved switches of a solve whose tail differs may be from the file's [rad].
TAIL_SHIFT = 1e-7
#: m = 6 solves the old solver answered although its finite series could not be summed in
#: float64: the sum of the moduli of its power-series terms exceeds the value at θ_L by the
#: factor given (up to 1.8e15; the solver refuses above 1e6 since the bound counts every
#: term, before it counted only the products already summed over the unknowns), and the old
#: answer's fields jump at θ_L, between the contact series and the support region, by
#: 1.9 (box-87), 4.1e-4 (box-30), 2.0e-4 (box-68), 6.1e-9 (box-157) and 4.1e-8
#: (box-47) of the field's largest value.  The new
#: solver refuses them (ConvergenceError), and test_series_fields_continuous_at_theta_L
#: checks that every m = 6 answer it gives is continuous there.
#: Load curves whose θ_S at 0.5° the old solver reported unpolished (the bilinear
#: fixed-point fallback's switch, not yet a root of u_r − u_r0 of its own solution: box-79
#: 0.1630911 rad, 9.8e-6 from the root 0.1631010 that the old and new solve give at that
#: angle; box-103 1.2e-6 rad): the new curve reports the polished root, as solve does.
CURVE_UNPOLISHED = {"box-79", "box-103"}
SERIES_REFUSED = {
    "box-87": 1.8e15,
    "box-30": 1.2e11,
    "box-68": 5.7e9,
    "box-157": 7.2e6,
    "box-47": 3.4e6,
}
#: The m = 6 answers are compared at RTOL or at ROUND_OFF_MARGIN times their own round-off
#: spread, if larger: the spread of their values when every input is changed by one or two
#: units in the last place (``_round_off_spread``).  The finite series' Taylor-matching
#: system (tire2d_core/model/series.py) is conditioned ~1e2 on most designs but 1.5e6 on
#: zero-13 (K_θ = 0), whose m = 6 deflection then moves by 1.4e-6 relative under 1-ulp
#: changes of the inputs: the file's value (made with one BLAS, numpy 2.4.6) and one from
#: another CPU's kernels (AMD EPYC, AVX-512: 8.5e-7 off, the old solver there too) differ
#: by that much, whichever solver.  A real change of formulation moves answers by far more
#: than ten times their round-off.
ROUND_OFF_MARGIN = 10.0
GROUPS = (
    ("deflection", "counter_deflection", "contact_length", "u_r0", "R_i"),
    ("load", "load_structural"),
    ("p_star", "mean_pressure", "peak_pressure"),
    ("N_edge",),
)
ERRORS = {"ConvergenceError": ConvergenceError, "InputError": InputError}


def _ids(d: dict) -> str:
    return f"{d['label']}-{d['theta_L_deg']:.2f}deg"


def _round_off_spread(p: TireParams, theta: float, options: dict) -> float:
    """Largest change of the compared quantities (relative to their group's scale, as in
    ``_check_solution``) when every input is multiplied by 1 ± 1 or 2 ulp, in four
    patterns: the answer's own round-off, whatever BLAS computes it."""
    base = solve(p, theta, **options)
    names = ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p", "P", "R", "b")
    rng = np.random.default_rng(6)
    spread = 0.0
    for _ in range(4):
        steps = rng.choice([-2, -1, 1, 2], size=len(names)) * np.finfo(float).eps
        q = dataclasses.replace(
            p, **{n: getattr(p, n) * (1.0 + e) for n, e in zip(names, steps, strict=True)}
        )
        other = solve(q, theta, **options)
        for group in GROUPS:
            values = [(getattr(base, k), getattr(other, k)) for k in group]
            scale = max(abs(a) for a, _ in values if math.isfinite(a))
            for a, b in values:
                if math.isfinite(a):
                    spread = max(spread, abs(b - a) / scale)
    return spread


def _attempt(fn):
    try:
        return fn(), None
    except (ValueError, RuntimeError) as exc:
        return None, exc


def _check_error(expected: dict, got: Exception | None, what: str) -> None:
    if got is not None:
        assert isinstance(got, ERRORS[expected["error"]]), f"{what}: {got!r}"


def _check_regions_hold(sol, what: str) -> None:
    """Where the old solver gave up, a result of the new one must satisfy the sidewall law
    on its own: every switch a root of u_r − u_r0, and its sign that of each region."""
    theta = np.linspace(sol.theta_L, np.pi, 4001)
    w = fields_at(sol, theta).u_r - sol.u_r0
    scale = np.abs(w).max()
    at = fields_at(sol, list(sol.switch_angles)).u_r - sol.u_r0
    assert np.all(np.abs(at) <= 1e-8 * scale), f"{what}: a switch is not a root"
    for r in sol.regions[1:]:
        inside = (theta > r.start) & (theta < r.end)
        sign = 1.0 if r.kind == "tension" else -1.0
        assert np.all(sign * w[inside] >= -1e-7 * scale), f"{what}: {r.kind} region sign"


def _state(sol, get) -> np.ndarray:
    """The solver's dimensionless state (w/R, u/R, φ, N_s/GA, V/GA, M/(GA R)) from fields."""
    p, R = sol.params, sol.R_i
    n_inflation = R * (p.P * p.b - p.F_p)
    return np.array(
        [
            (np.asarray(get("u_r")) - sol.u_r0) / R,
            np.asarray(get("u_theta")) / R,
            np.asarray(get("phi")),
            (np.asarray(get("N")) - n_inflation) / p.GA,
            np.asarray(get("V")) / p.GA,
            np.asarray(get("M")) / (p.GA * R),
        ]
    )


def _resolved(sol, switches) -> int:
    """How many of the leading switches lie where u_r − u_r0 is resolved: the largest
    |u_r − u_r0| from the switch to π is at least TAIL_RESOLVED of its largest value."""
    theta = np.linspace(sol.theta_L, np.pi, 4001)
    w = np.abs(fields_at(sol, theta).u_r - sol.u_r0)
    tail = np.maximum.accumulate(w[::-1])[::-1]  # max of |w| from each point to π
    k = 0
    for x in switches:
        if tail[min(np.searchsorted(theta, x), theta.size - 1)] < TAIL_RESOLVED * w.max():
            break
        k += 1
    return k


def _angle_tol(sol, switches: np.ndarray, rtol: float = RTOL) -> np.ndarray:
    """ANGLE_TOL, or the angle a root moves when u_r − u_r0 moves by rtol of its largest
    value (the fields' own tolerance), if larger: rtol max|w| / |w′| at a shallow root
    (box-133's second switch: w′ = 0.18 max|w| per rad, 1.3e-9 rad from the file's)."""
    theta = np.linspace(sol.theta_L, np.pi, 4001)
    scale = np.abs(fields_at(sol, theta).u_r - sol.u_r0).max()
    h = 1e-6
    slope = (fields_at(sol, switches + h).u_r - fields_at(sol, switches - h).u_r) / (2 * h)
    return np.maximum(ANGLE_TOL, rtol * scale / np.maximum(np.abs(slope), 1e-300))


def _switches_agree(sol, ref: dict, what: str, rtol: float = RTOL) -> bool:
    """True if the switch angles agree to ANGLE_TOL; False if they differ by at most 1e-4 rad
    with the new ones verified roots (see the module docstring); fails otherwise.  Only the
    switches where u_r − u_r0 is resolved (TAIL_RESOLVED) are compared; where the tail
    differs, the new solution must satisfy the sidewall law on its own."""
    new, old = np.asarray(sol.switch_angles), np.asarray(ref["switch_angles"])
    k = _resolved(sol, new)
    assert k == _resolved(sol, old), f"{what}: resolved switches {new} vs {old}"
    kinds = [r.kind for r in sol.regions]
    assert kinds[: k + 2] == ref["region_kinds"][: k + 2], f"{what}: regions"
    same_tail = (
        kinds == ref["region_kinds"]
        and new.shape == old.shape
        and np.all(np.abs(new[k:] - old[k:]) <= ANGLE_TOL)
    )
    if not same_tail:
        _check_regions_hold(sol, what)
        if what not in _TAILS:
            _TAILS.append(what)
        # the tail's lobes (≤ TAIL_RESOLVED of the largest |u_r − u_r0|) shift the resolved
        # roots by their size over the slope there: box-117 by 9e-9 rad, box-133 by 1.3e-9
        shift = np.abs(new[:k] - old[:k])
        assert np.all(shift <= TAIL_SHIFT), f"{what}: switches {new} vs {old}"
        return True
    new, old = new[:k], old[:k]
    assert new.shape == old.shape, f"{what}: switches {new} vs {old}"
    if np.all(np.abs(new - old) <= _angle_tol(sol, new, rtol)):
        return True
    assert np.all(np.abs(new - old) <= 1e-4), f"{what}: switches {new} vs {old}"
    _check_regions_hold(sol, what)
    return False


def _check_solution(sol, ref: dict, what: str, rtol: float = RTOL, round_off: float = RTOL) -> bool:
    """Compare with the file at rtol (values, fields) and round_off (the rtol the switch
    angles are compared at: RTOL, or ROUND_OFF_MARGIN times the answer's round-off spread)."""
    rtol = max(rtol, round_off)
    for group in GROUPS:
        scale = max(abs(ref[k]) for k in group if ref[k] is not None)
        for k in group:
            new = float(getattr(sol, k))
            if ref[k] is None:
                assert not math.isfinite(new), f"{what}: {k}"
                continue
            assert abs(new - ref[k]) <= rtol * scale, f"{what}: {k} {new!r} vs {ref[k]!r}"
    agree = _switches_agree(sol, ref, what, round_off)
    if ref["theta_s"] is None:
        assert math.isnan(sol.theta_s), what
    elif agree:
        tol = (
            ANGLE_TOL if round_off == RTOL else _angle_tol(sol, np.array([sol.theta_s]), round_off)
        )
        assert abs(sol.theta_s - ref["theta_s"]) <= tol, f"{what}: θ_S"
    if "fields" in ref:
        fields = fields_at(sol, ref["field_angles"])
        old = _state(sol, lambda n: ref["fields"][n])
        new = _state(sol, lambda n: getattr(fields, n))
        err = np.abs(new - old).max() / np.abs(old).max()
        assert err <= rtol, f"{what}: fields differ by {err:.2e} of the largest state"
        p_old = np.asarray(ref["fields"]["pressure"])
        scale = max(np.abs(p_old).max(), 1e-12 * sol.params.P)
        np.testing.assert_allclose(fields.pressure, p_old, rtol=0, atol=rtol * scale)
    return agree


_MOVED: list[str] = []  # designs whose switches moved (within 1e-4 rad, new ones verified)
_TAILS: list[str] = []  # solves whose unresolved tail differs (new regions verified)


@pytest.mark.parametrize("design", DESIGNS, ids=_ids)
def test_box_design_answers_unchanged(design):
    p = TireParams(**design["params"])
    theta = design["theta_L_deg"]
    cases = [("solve", {})]
    if "three_region" in design:
        cases += [("three_region", {"sidewall_law": "three-region"}), ("m6", {"m": 6})]
    for key, options in cases:
        what = f"{design['label']} {key}"
        sol, err = _attempt(lambda options=options: solve(p, theta, **options))
        if key == "m6" and design["label"] in SERIES_REFUSED:
            assert isinstance(err, ConvergenceError), f"{what}: {err!r}"
        elif "error" in design[key]:
            _check_error(design[key], err, what)
            if sol is not None and options.get("m") is None:
                _check_regions_hold(sol, what)
        else:
            assert err is None, f"{what}: {err!r}"
            rtol = OLD_ERROR.get(design["label"], TWO_ROOTS.get(what, RTOL))
            round_off = RTOL
            if key == "m6":
                round_off = max(RTOL, ROUND_OFF_MARGIN * _round_off_spread(p, theta, options))
            agree = _check_solution(sol, design[key], what, rtol, round_off)
            if what in TWO_ROOTS:
                assert not agree, f"{what}: the same root as the file's: drop it from TWO_ROOTS"
            elif not agree and design["label"] not in _MOVED:
                _MOVED.append(design["label"])
    assert len(_MOVED) <= MAX_MOVED, f"switches moved in {_MOVED}"
    assert len(_TAILS) <= MAX_TAILS, f"tails differ in {_TAILS}"


@pytest.mark.parametrize("design", [d for d in DESIGNS if "curve" in d], ids=_ids)
def test_box_design_load_curve_unchanged(design):
    p = TireParams(**design["params"])
    ref = design["curve"]
    curve, err = _attempt(lambda: load_curve(p))
    if "error" in ref:
        _check_error(ref, err, design["label"])
        return
    assert err is None, f"{design['label']}: {err!r}"
    keep = slice(0, None, 4)
    np.testing.assert_allclose(curve.theta_L_deg[keep], ref["theta_L_deg"], rtol=0, atol=1e-12)
    for k in ("deflection", "load"):
        values = np.asarray(ref[k], dtype=float)
        np.testing.assert_allclose(
            getattr(curve, k)[keep],
            values,
            rtol=0,
            atol=RTOL * np.abs(values).max(),
            err_msg=f"{design['label']}: {k}",
        )
    ts = np.asarray([np.nan if x is None else x for x in ref["theta_s"]])
    new = curve.theta_s[keep]
    moved = np.flatnonzero(np.abs(new - ts) > ANGLE_TOL)
    if design["label"] in CURVE_UNPOLISHED:
        # θ_S moved onto the root: it must be the solve's θ_S at that angle, verified
        assert 0 < moved.size <= 2, f"{design['label']}: θ_S moved at {moved}"
        for i in moved:
            assert abs(new[i] - ts[i]) <= 1e-4, f"{design['label']}: θ_S {new[i]} vs {ts[i]}"
            sol = solve(p, float(curve.theta_L_deg[keep][i]))
            assert abs(new[i] - sol.theta_s) <= ANGLE_TOL, design["label"]
            _check_regions_hold(sol, design["label"])
        ts[moved] = new[moved]
    np.testing.assert_allclose(new, ts, rtol=0, atol=ANGLE_TOL, equal_nan=True)


FIELD_NAMES = ("u_r", "u_theta", "phi", "N", "V", "M")


def _jumps(sol) -> np.ndarray:
    """Each field's jump at θ_L: the contact series at θ_L minus the support region's
    solution one ulp beyond."""
    at = fields_at(sol, [sol.theta_L, np.nextafter(sol.theta_L, np.pi)])
    return np.array([np.diff(getattr(at, name))[0] for name in FIELD_NAMES])


def _jump_spread(p: TireParams, theta: float, base: np.ndarray) -> np.ndarray:
    """How far each field's jump at θ_L moves when every input is multiplied by 1 ± 1 or
    2 ulp (as ``_round_off_spread``): the round-off of the finite series summed at θ_L.
    A jump the formulation makes moves with the inputs, not by this."""
    names = ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p", "P", "R", "b")
    rng = np.random.default_rng(6)
    spread = np.zeros(len(FIELD_NAMES))
    for _ in range(4):
        steps = rng.choice([-2, -1, 1, 2], size=len(names)) * np.finfo(float).eps
        q = dataclasses.replace(
            p, **{n: getattr(p, n) * (1.0 + e) for n, e in zip(names, steps, strict=True)}
        )
        spread = np.maximum(spread, np.abs(_jumps(solve(q, theta, m=6)) - base))
    return spread


@pytest.mark.parametrize("design", [d for d in DESIGNS if "m6" in d], ids=_ids)
def test_series_fields_continuous_at_theta_L(design):
    """Every m = 6 answer is continuous at θ_L: the contact series summed at θ_L and the
    support region's solution just beyond agree to RTOL of each field's largest value (the
    old solver's answers on SERIES_REFUSED jumped by 6e-9 to 1.9 there), or to
    ROUND_OFF_MARGIN times the jump's own round-off where that is larger: on zero-13 at
    18.47° (the Taylor system conditioned 1.5e6) the series' V at θ_L moves by 3.6e-9 of
    itself under 1–3 ulp changes of its three coordinates, so a jump of 1e-9 of max |V|
    is below what float64 resolves there (3.3e-9 and 1.2e-8 of it with the support
    regions' exponentials by scaling and squaring and by Chebyshev interpolation)."""
    p = TireParams(**design["params"])
    sol, err = _attempt(lambda: solve(p, design["theta_L_deg"], m=6))
    if err is not None:
        assert isinstance(err, ConvergenceError), f"{design['label']}: {err!r}"
        return
    jumps = _jumps(sol)
    every = fields_at(sol, np.linspace(0.0, np.pi, 721))
    scale = np.array([np.abs(getattr(every, name)).max() for name in FIELD_NAMES])
    allowed = RTOL * scale
    if np.any(np.abs(jumps) > allowed):
        allowed = np.maximum(
            allowed, ROUND_OFF_MARGIN * _jump_spread(p, design["theta_L_deg"], jumps)
        )
    for name, jump, limit in zip(FIELD_NAMES, jumps, allowed, strict=True):
        assert abs(jump) <= limit, f"{design['label']}: {name} jumps at θ_L by {jump:.3g}"
