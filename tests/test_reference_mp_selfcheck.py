"""Self-checks of the independent mpmath reference ``tests/reference/thesis_taylor_mp.py``.

The reference re-implements the thesis's finite-series (Taylor-matching) method at high
precision; these tests show that it reproduces the reference values of
``docs/model-notes.md`` §7 and the convergence rates of §4, that its solution satisfies
the governing equations in every region, is continuous at θ_L and θ_S, and closes the
vertical equilibrium of the contact region.  Inputs are typed in from the notes' table
(so these tests do not depend on ``tire2d_core`` at all; one test compares them with the
project's presets when it is importable).
"""

from __future__ import annotations

import ast
import importlib.util
import sys
from functools import cache
from pathlib import Path

import mpmath
import pytest
from mpmath import mp

_REF_PATH = Path(__file__).resolve().parent / "reference" / "thesis_taylor_mp.py"


def _load_reference():
    name = "thesis_taylor_mp"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, _REF_PATH)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


ref = _load_reference()

# Notes §1 (thesis Tables 3.1 and 3.2), SI units.
PARAMS = {
    "thesis-2bar": dict(
        EA=1e7,
        EI=6.0,
        GA=800.0,
        K_theta=6e4,
        K_rT=1e5,
        K_rC=0.0,
        F_p=0.0,
        P=2e5,
        R=0.3263,
        b=0.1829,
    ),
    "thesis-0bar": dict(
        EA=8e5,
        EI=15.0,
        GA=923.45,
        K_theta=6.82e5,
        K_rT=1e5,
        K_rC=0.0,
        F_p=0.0,
        P=0.0,
        R=0.3263,
        b=0.1829,
    ),
    "non-pneumatic": dict(
        EA=9e6,
        EI=168.75,
        GA=3600.0,
        K_theta=0.0,
        K_rT=1e6,
        K_rC=0.0,
        F_p=0.0,
        P=0.0,
        R=0.200,
        b=0.060,
    ),
}

# Notes §7 (converged, with the P* correction, three-region law):
# θ_S [deg], D [mm], F [N], F_s [N], counter-deflection [mm], P* [Pa]
REFERENCE = {
    ("thesis-2bar", 1.0): ("30.95035", "2.90738", "443.607", "27.2296", "0.154876", "377.962"),
    ("thesis-2bar", 10.0): ("31.67615", "24.14616", "4383.563", "271.1005", "1.522508", "3831.565"),
    ("thesis-2bar", 20.0): ("34.10341", "49.07667", "8841.733", "721.8531", "3.903861", "9340.700"),
    ("thesis-0bar", 10.0): ("22.09454", "14.63636", "281.591", "452.4576", "0.00907", "8160.345"),
    ("non-pneumatic", 10.0): (
        "46.65608",
        "22.62306",
        "1192.597",
        "1420.7304",
        "4.124545",
        "54185.274",
    ),
    ("non-pneumatic", 20.0): (
        "47.96221",
        "47.62891",
        "2234.503",
        "3496.2180",
        "10.008813",
        "147510.059",
    ),
}


@cache
def _linear(name: str, theta_L: float, m: int, dps: int = 50):
    return ref.solve_taylor_mp(PARAMS[name], theta_L, m, dps=dps)


@cache
def _corrected(name: str, theta_L: float, m: int):
    return ref.p_star_mp(PARAMS[name], theta_L, m)


def _agrees(value, text: str, scale: float = 1.0) -> bool:
    """``value`` (mpf) rounds to the decimal ``text`` at the digits given."""
    digits = len(text.split(".")[1]) if "." in text else 0
    half = mpmath.mpf(5) * mpmath.mpf(10) ** (-(digits + 1))
    return abs(value * scale - mpmath.mpf(text)) <= half * (1 + mpmath.mpf(10) ** -6)


def _check_reference(name: str, theta_L: float, m: int = 12) -> None:
    th_S, D, F, F_s, counter, P_star = REFERENCE[(name, theta_L)]
    s = _corrected(name, theta_L, m)
    got = {
        "theta_S": s["theta_S_deg"],
        "D": s["D"] * 1000,
        "F": s["F"],
        "F_s": s["F_s"],
        "counter": s["counter"] * 1000,
        "P_star": s["P_star"],
    }
    want = {"theta_S": th_S, "D": D, "F": F, "F_s": F_s, "counter": counter, "P_star": P_star}
    bad = {k: (mpmath.nstr(got[k], 12), want[k]) for k in want if not _agrees(got[k], want[k])}
    assert not bad, f"{name} at {theta_L} deg differs from notes §7: {bad}"
    # the P* solution has N_total(θ_L) = 0 (to the working precision)
    assert abs(s["N_total_L_star"]) < mpmath.mpf(10) ** -40


# ---------------------------------------------------------------------------------------
# reference values (notes §7)
# ---------------------------------------------------------------------------------------


def test_thesis_2bar_10deg_corrected():
    _check_reference("thesis-2bar", 10.0)


def test_thesis_2bar_10deg_linear():
    lin = _corrected("thesis-2bar", 10.0, 12)["linear"]
    assert _agrees(lin["D"], "24.17447", 1000)
    assert _agrees(lin["F_s"], "271.4182")
    assert _agrees(lin["N_total_L"], "11721.09")
    # θ_S does not depend on the pressure of the structural solution (notes §6)
    star = _corrected("thesis-2bar", 10.0, 12)["star"]
    assert abs(lin["theta_S"] - star["theta_S"]) < mpmath.mpf(10) ** -45


def test_non_pneumatic_10deg_K_theta_zero():
    assert PARAMS["non-pneumatic"]["K_theta"] == 0.0
    _check_reference("non-pneumatic", 10.0)


def test_thesis_0bar_10deg_three_region():
    _check_reference("thesis-0bar", 10.0)


@pytest.mark.parametrize(
    "case", [("thesis-2bar", 1.0), ("thesis-2bar", 20.0), ("non-pneumatic", 20.0)]
)
def test_other_reference_rows(case):
    _check_reference(*case)


def test_m10_agrees_with_reference_to_1e9():
    """At θ_L = 10° the series with m = 10 is converged far below 1e-9 (relative)."""
    a = _linear("thesis-2bar", 10.0, 10)
    b = _corrected("thesis-2bar", 10.0, 12)["linear"]
    for key in ("D", "F_s", "theta_S", "counter", "N_total_L"):
        assert abs(a[key] / b[key] - 1) < 1e-12, key


# ---------------------------------------------------------------------------------------
# convergence with m (notes §4)
# ---------------------------------------------------------------------------------------


def _rel_err_D(name: str, theta_L: float, m: int, m_ref: int) -> float:
    a = _linear(name, theta_L, m)["D"]
    b = (
        _linear(name, theta_L, m_ref)["D"]
        if m_ref != 12 or theta_L != 10.0
        else _corrected(name, theta_L, 12)["linear"]["D"]
    )
    return float(abs(a / b - 1))


def test_D_convergence_10deg():
    # notes §4: 6e-2 (m = 0), 2e-8 (m = 4), 4e-12 (m = 6), relative to m → ∞ (m = 12 here,
    # whose own error is ~6e-23)
    assert f"{_rel_err_D('thesis-2bar', 10.0, 0, 12):.0e}" == "6e-02"
    assert f"{_rel_err_D('thesis-2bar', 10.0, 4, 12):.0e}" == "2e-08"
    assert f"{_rel_err_D('thesis-2bar', 10.0, 6, 12):.0e}" == "4e-12"


def test_D_convergence_20deg():
    # notes §4: 1.6e-10 at m = 8 (reference m = 14, whose own error is ~1e-17)
    assert f"{_rel_err_D('thesis-2bar', 20.0, 8, 14):.1e}" == "1.6e-10"


def test_precision_is_as_claimed():
    """dps = 50 and dps = 70 agree to ~50 digits even at m = 12 (condition ~1e28)."""
    a = _corrected("thesis-2bar", 10.0, 12)["linear"]
    b = _linear("thesis-2bar", 10.0, 12, dps=70)
    for key in ("D", "F_s", "theta_S", "counter", "N_total_L"):
        assert abs(a[key] / b[key] - 1) < mpmath.mpf(10) ** -47, key
    assert a["series_tail"] < mpmath.mpf(10) ** -a["work_dps"]
    assert a["system_residual"] < mpmath.mpf(10) ** -(a["work_dps"] - 5)
    assert a["n_unknowns"] == 14 + 12


# ---------------------------------------------------------------------------------------
# governing equations, continuity, symmetry, equilibrium
# ---------------------------------------------------------------------------------------


def _rhs_terms(c, Kr, y, p, th):
    """Terms of each right-hand side of notes §2 (typed in again, independently)."""
    R, EA, EI, GA, Kt, b = c["R_i"], c["EA"], c["EI"], c["GA"], c["K_theta"], c["b"]
    w, u, ph, N, V, M = y
    return [
        [u, -R * ph, R * V / GA],
        [R * N / EA, -w],
        [R * M / EI],
        [-V, R * Kt * u, -R * b * p * mp.sin(th)],
        [N, R * Kr * w, R * b * p * mp.cos(th)],
        [R * V],
    ]


def _derivative(f, th, h):
    """Fourth-order central difference of a vector function."""
    fp1, fm1 = f(th + h), f(th - h)
    fp2, fm2 = f(th + 2 * h), f(th - 2 * h)
    return [(-fp2[i] + 8 * fp1[i] - 8 * fm1[i] + fm2[i]) / (12 * h) for i in range(6)]


@pytest.mark.parametrize("name", ["thesis-2bar", "non-pneumatic"])
def test_governing_equations_hold_in_every_region(name):
    sol = _corrected(name, 10.0, 12)["linear"]
    c = sol["constants"]
    with mp.workdps(sol["work_dps"]):
        h = mpmath.mpf(10) ** -15
        worst = mpmath.mpf(0)
        for i, (a, b, _label, Kr) in enumerate(sol["regions"]):
            for frac in ("0.1", "0.5", "0.9"):
                th = a + (b - a) * mpmath.mpf(frac)
                y = sol["states_in"](i, th)
                dy = _derivative(lambda t, i=i: sol["states_in"](i, t), th, h)
                p = sol["pressure"](th) if i == 0 else mpmath.mpf(0)
                for k, terms in enumerate(_rhs_terms(c, Kr, y, p, th)):
                    scale = max([abs(t) for t in terms] + [abs(dy[k])])
                    worst = max(worst, abs(dy[k] - mpmath.fsum(terms)) / scale)
                # the module's own right-hand side agrees with the typed-in one
                rhs = ref.ode_rhs_mp(c, Kr, y, p, th)
                for k, terms in enumerate(_rhs_terms(c, Kr, y, p, th)):
                    assert abs(rhs[k] - mpmath.fsum(terms)) <= mpmath.mpf(10) ** -60 * max(
                        abs(t) for t in terms
                    )
        # finite-difference truncation ~h^4, round-off ~10^-work / h
        assert worst < mpmath.mpf(10) ** -40, mpmath.nstr(worst, 5)


@pytest.mark.parametrize("name", ["thesis-2bar", "non-pneumatic"])
def test_states_continuous_and_symmetric(name):
    sol = _corrected(name, 10.0, 12)["linear"]
    regions = sol["regions"]
    assert [r[2] for r in regions] == ["contact", "compression", "tension"]
    with mp.workdps(sol["work_dps"]):
        # magnitude of each state over the ring
        grid = [mpmath.mpf(j) * mp.pi / 36 for j in range(37)]
        ys = [sol["states"](t) for t in grid]
        scale = [max(abs(y[k]) for y in ys) for k in range(6)]
        assert all(s > 0 for s in scale)
        tol = mpmath.mpf(10) ** -45
        for i in range(len(regions) - 1):
            edge = regions[i][1]
            left = sol["states_in"](i, edge)
            right = sol["states_in"](i + 1, edge)
            for k in range(6):
                assert abs(left[k] - right[k]) <= tol * scale[k], (i, ref.STATE_NAMES[k])
        # bifurcation: w(θ_S) = 0, w < 0 on (θ_L, θ_S), w > 0 on (θ_S, π]
        th_S = sol["theta_S"]
        assert abs(sol["states"](th_S)[0]) <= tol * scale[0]
        th_L = sol["theta_L"]
        for f in ("0.05", "0.5", "0.95"):
            assert sol["states"](th_L + (th_S - th_L) * mpmath.mpf(f))[0] < 0
            assert sol["states"](th_S + (mp.pi - th_S) * mpmath.mpf(f))[0] > 0
        assert sol["counter"] > 0
        assert sol["extra_sign_changes_deg"] == []
        # symmetry: u = φ = V = 0 at 0 and π; evenness of w about 0
        for t in (mpmath.mpf(0), +mp.pi):
            y = sol["states"](t)
            for k in (1, 2, 4):
                assert abs(y[k]) <= tol * scale[k]
        t = th_L / 3
        assert sol["states"](-t)[0] == sol["states"](t)[0]


def test_contact_condition_and_vertical_equilibrium():
    sol = _corrected("thesis-2bar", 10.0, 12)["linear"]
    c = sol["constants"]
    with mp.workdps(sol["work_dps"]):
        th_L = sol["theta_L"]
        s = c["R_i"] + c["u_r0"]

        def gap(t):
            w, u = sol["states"](t)[:2]
            return u * mp.sin(t) - w * mp.cos(t) - (sol["D"] - s * (1 - mp.cos(t)))

        # Taylor matching to θ^{2(m+1)}: the gap is O(θ^{2m+4}); tiny for θ_L = 10°
        assert abs(gap(th_L / 10)) < mpmath.mpf(10) ** -45
        assert abs(gap(th_L)) < 1e-17 * sol["D"]
        # F_s by quadrature of the pressure equals the closed-form integral
        F_quad = 2 * c["R_i"] * c["b"] * mp.quad(sol["pressure"], [0, th_L])
        assert abs(F_quad / sol["F_s"] - 1) < mpmath.mpf(10) ** -40
        # vertical equilibrium of the contact region (structural part):
        # F_s + 2R ∫₀^θL (K_rC w cosθ − K_θ u sinθ) dθ + 2 (N_s sinθ_L − V cosθ_L) = 0
        side = (
            2
            * c["R_i"]
            * mp.quad(
                lambda t: (
                    c["K_rC"] * sol["states"](t)[0] * mp.cos(t)
                    - c["K_theta"] * sol["states"](t)[1] * mp.sin(t)
                ),
                [0, th_L],
            )
        )
        y = sol["states"](th_L)
        ends = 2 * (y[3] * mp.sin(th_L) - y[4] * mp.cos(th_L))
        assert abs(sol["F_s"] + side + ends) < mpmath.mpf(10) ** -40 * sol["F_s"]


def test_corrected_load_formula():
    s = _corrected("thesis-2bar", 10.0, 12)
    star = s["star"]
    c = star["constants"]
    with mp.workdps(star["work_dps"]):
        th_L = star["theta_L"]
        w, u = star["states"](th_L)[:2]
        A = 2 * c["b"] * ((c["R_i"] + w + c["u_r0"]) * mp.sin(th_L) + u * mp.cos(th_L))
        assert abs(A / s["A"] - 1) < mpmath.mpf(10) ** -40
        assert abs(s["F"] - (s["F_s"] + (c["P"] - s["P_star"]) * A)) < mpmath.mpf(10) ** -30
        # the explicit P* and the P* of the re-solved solution agree
        assert abs(s["P_star"] / s["P_star_explicit"] - 1) < mpmath.mpf(10) ** -45
        # corrected contact pressure = p + (P − P*) on the contact, 0 outside
        t = th_L / 2
        dP = c["P"] - s["P_star"]
        assert abs(s["pressure"](t) - star["pressure"](t) - dP) < mpmath.mpf(10) ** -30
        assert s["pressure"](2 * th_L) == 0
        # corrected N(θ_L) is the membrane part R_i b (P − P*) only
        assert abs(s["N_total"](th_L) - c["R_i"] * c["b"] * dP) < mpmath.mpf(10) ** -30


def test_reference_is_independent_of_the_solver():
    """The reference may import from tire2d_core only the parameter set."""
    tree = ast.parse(_REF_PATH.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            mods = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            mods = [node.module or ""]
        else:
            continue
        for mod in mods:
            if mod.startswith("tire2d_core"):
                assert mod == "tire2d_core.model.params", mod


def test_inputs_match_project_presets():
    params = pytest.importorskip("tire2d_core.model.params")
    for name, values in PARAMS.items():
        assert params.preset(name).to_dict() == values, name


@pytest.mark.slow
def test_thesis_0bar_true_bilinear_law():
    """Notes §5: for the P = 0 set w changes sign again near 135° and 152°; following the
    true bilinear law moves the counter-deflection 0.00907 → 0.00929 mm and D, F by ~1e-7."""
    tri = _corrected("thesis-0bar", 10.0, 12)
    # the three-region solution itself reports the two extra zeros of w
    extra = [float(t) for t in tri["star"]["extra_sign_changes_deg"]]
    assert len(extra) == 2 and abs(extra[0] - 135) < 3 and abs(extra[1] - 152) < 3
    bil = ref.p_star_mp(PARAMS["thesis-0bar"], 10.0, 12, law="bilinear")
    bounds = [float(b) for b in bil["star"]["bounds_deg"]]
    assert len(bounds) == 3
    assert abs(bounds[1] - 135) < 3 and abs(bounds[2] - 152) < 3
    assert _agrees(bil["counter"], "0.00929", 1000)
    assert _agrees(tri["counter"], "0.00907", 1000)
    for key in ("D", "F"):
        rel = float(abs(bil[key] / tri[key] - 1))
        assert 1e-8 < rel < 3e-7, (key, rel)
    # every region obeys the law: w < 0 where K_r^C is used, w > 0 where K_r^T is
    st = bil["star"]
    assert [r[2] for r in st["regions"]] == [
        "contact",
        "compression",
        "tension",
        "compression",
        "tension",
    ]
    for i, (a, b, label, _Kr) in enumerate(st["regions"][1:], start=1):
        w_mid = st["states_in"](i, (a + b) / 2)[0]
        assert (w_mid < 0) if label == "compression" else (w_mid > 0)


def test_theta_S_just_above_theta_L_is_found():
    """thesis-0bar at θ_L = 30°: the first root of w(θ_S) lies within the first scan cell
    (θ_S ≈ 31.18°; a later root of the three-region residual exists near 103°)."""
    sol = _linear("thesis-0bar", 30.0, 10)
    assert 31.0 < float(sol["theta_S_deg"]) < 31.4
    assert sol["extra_sign_changes_deg"] == []
