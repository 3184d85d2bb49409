"""A prescribed load or deflection instead of θ_L: ``solve(p, load=F)``, ``solve(p,
deflection=D)`` and ``tire2d solve --load-kN F | --deflection-mm D`` (issue 16).

Round trips: solving at the F (or D) that a θ_L gives must return that θ_L, and the solution
must carry the prescribed value, both to the 1e-9 relative consistency of a θ_L solve; values
out of reach name the reachable range; the root find's messages for curves that are not
monotone (no known design has one, so those use made-up curves) say so.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_solver_ranges import tire_params

from tire2d_core import TireParams, preset, solve
from tire2d_core.cli import main
from tire2d_core.errors import ConvergenceError, InputError
from tire2d_core.model.inverse import find_theta_L
from tire2d_core.model.solver import theta_L_for

CASES = [
    ("thesis-2bar", {}),
    ("thesis-0bar", {}),
    ("non-pneumatic", {}),
    ("thesis-2bar", {"corrected": False}),
    ("thesis-2bar", {"m": 4, "sidewall_law": "three-region"}),
]


@pytest.mark.parametrize("name, options", CASES)
@pytest.mark.parametrize("theta_deg", [10.0, 0.73, 13.37, 27.9])
@pytest.mark.parametrize("quantity", ["load", "deflection"])
def test_round_trip_returns_the_angle(name, options, theta_deg, quantity):
    p = preset(name)
    at_angle = solve(p, theta_deg, **options)
    target = getattr(at_angle, quantity)
    sol = solve(p, **{quantity: target}, **options)
    assert sol.theta_L_deg == pytest.approx(theta_deg, rel=1e-9, abs=0)
    assert getattr(sol, quantity) == pytest.approx(target, rel=1e-9, abs=0)
    assert theta_L_for(p, **{quantity: target}, **options) == sol.theta_L_deg


@pytest.mark.slow
@settings(
    max_examples=10,
    deadline=None,
    derandomize=True,  # CI runs the same examples; the cases it found are tests above
    suppress_health_check=[HealthCheck.too_slow],
)
@given(params=tire_params(), theta_deg=st.floats(0.5, 30.0), corrected=st.booleans())
def test_property_round_trip_over_the_parameter_ranges(params, theta_deg, corrected):
    """Any design: back from its load and deflection at θ_L to that θ_L, or a clear refusal
    (a curve that is not monotone reaches the value twice; a solve that fails says where)."""
    try:
        at_angle = solve(params, theta_deg, corrected=corrected, n_theta=73)
    except ConvergenceError:
        return
    for quantity in ("load", "deflection"):
        target = float(getattr(at_angle, quantity))
        if target <= 0.0:  # the corrected load can be negative: refused as a prescribed load
            continue
        try:
            sol = solve(params, **{quantity: target}, corrected=corrected, n_theta=73)
        except InputError as e:
            assert "more than one θ_L" in str(e) and "not monotone" in str(e)
            continue
        except ConvergenceError as e:
            assert "θ_L" in str(e)
            continue
        assert getattr(sol, quantity) == pytest.approx(target, rel=1e-9, abs=0)
        assert sol.theta_L_deg == pytest.approx(theta_deg, rel=1e-8, abs=0)


#: The box's soft corner (every stiffness at its minimum, K_rT at 1e5 Pa, no inflation):
#: its corrected load rises from 0.17 N at 0.5° to 3.4 N and falls below zero by 30°.
SOFT_CORNER = TireParams(
    EA=1e5, EI=1.0, GA=10.0, K_theta=0.0, K_rT=1e5, K_rC=0.0, F_p=0.0, P=0.0, R=1.0, b=1.0
)


def test_a_load_from_just_above_half_a_degree_comes_back_there():
    """The property test's case: the uncorrected load at θ_L = 0.5° + 1 ulp is below the
    load at 0.5° by round-off, and was refused as out of reach (the range named in the
    message printed the same two numbers)."""
    theta = 0.5000000000000001
    target = solve(SOFT_CORNER, theta, corrected=False, n_theta=73).load
    sol = solve(SOFT_CORNER, load=target, corrected=False, n_theta=73)
    assert sol.theta_L_deg == pytest.approx(theta, rel=1e-8, abs=0)
    assert sol.load == pytest.approx(target, rel=1e-9, abs=0)


def test_a_load_reached_at_half_a_degree_and_again_is_refused_as_not_monotone():
    """The property test's case: the corrected load at 0.5° is reached again near 18.8°;
    the target equal to the sweep's first value only to round-off was not counted there,
    and the other angle was returned as if unique."""
    target = solve(SOFT_CORNER, 0.5, n_theta=73).load
    with pytest.raises(InputError, match="more than one θ_L") as e:
        solve(SOFT_CORNER, load=target, n_theta=73)
    assert "0.5°" in str(e.value) and "not monotone" in str(e.value)


def test_thesis_load_gives_thesis_angle():
    """Model notes §7 at 2 bar: θ_L = 10° gives F = 4383.56 N and D = 24.1462 mm; back from
    those (6 digits: ±0.005 N and ±0.05 µm are ≈ 1e-5° of θ_L at 0.9 kN/° and 2.4 mm/°)."""
    p = preset("thesis-2bar")
    assert solve(p, load=4383.56).theta_L_deg == pytest.approx(10.0, abs=5e-5)
    assert solve(p, deflection=0.0241462).theta_L_deg == pytest.approx(10.0, abs=5e-5)


def test_prescribed_solution_is_the_theta_solution():
    """Same cached computation: every result equals the θ_L solve at the angle found."""
    p = preset("thesis-0bar")
    sol = solve(p, load=1000.0)
    again = solve(p, sol.theta_L_deg)
    assert sol.load == pytest.approx(1000.0, rel=1e-9)
    for key, value in sol.scalars().items():
        if isinstance(value, float) and math.isfinite(value):
            assert again.scalars()[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key


@pytest.mark.parametrize(
    "kwargs, needles",
    [
        ({"load": 1e6}, ["load = 1e+06 N (1000 kN) is out of reach", "0.5° to 30°", "13.58 kN"]),
        ({"load": 10.0}, ["out of reach", "222.152 N (0.2222 kN)"]),
        ({"deflection": 0.5}, ["deflection = 0.5 m (500 mm)", "1.483 mm", "84.05 mm"]),
        ({"load": -1.0}, ["load = -1 N is out of range", "positive"]),
        ({"deflection": 0.0}, ["deflection = 0 m is out of range"]),
        ({"load": float("nan")}, ["load = nan N"]),
        ({"load": "heavy"}, ["load must be a number in N"]),
        ({"theta_L_deg": 5.0, "load": 4000.0}, ["give one of", "theta_L_deg and load"]),
        ({"load": 4000.0, "deflection": 0.02}, ["load and deflection"]),
    ],
)
def test_bad_or_unreachable_values_are_clear_errors(kwargs, needles):
    with pytest.raises(InputError) as e:
        solve(preset("thesis-2bar"), **kwargs)
    for needle in needles:
        assert needle in str(e.value)


def test_reachable_range_is_the_range_of_theta():
    """The range named is F(0.5°) … F(30°): the ends themselves are accepted."""
    p = preset("non-pneumatic")
    for end in (0.5, 30.0):
        F = solve(p, end).load
        assert solve(p, load=F).theta_L_deg == pytest.approx(end, rel=1e-9)
    with pytest.raises(InputError, match="out of reach"):
        solve(p, load=solve(p, 30.0).load * (1 + 1e-6))


def _made_up(values):
    """A fake curve on a 0.5°…30° grid, with an exact interpolating evaluate()."""
    th = np.linspace(0.5, 30.0, len(values))
    g = np.asarray(values, dtype=float)
    return th, g, lambda t: float(np.interp(math.degrees(t), th, g))


def test_non_monotone_curve_reached_twice_is_refused_naming_the_angles():
    th, g, ev = _made_up([1.0, 3.0, 5.0, 4.0, 2.0])  # peaks at 15.25°
    with pytest.raises(InputError) as e:
        find_theta_L("load", 3.5, th, g, ev)
    msg = str(e.value)
    assert "more than one θ_L" in msg and "not monotone" in msg and "peaks at 5 N" in msg
    assert "prescribe θ_L instead" in msg


def test_non_monotone_curve_reached_once_is_solved():
    th, g, ev = _made_up([1.0, 3.0, 5.0, 4.0, 4.5])
    root = find_theta_L("load", 2.0, th, g, ev)
    assert ev(root) == pytest.approx(2.0, rel=1e-9)


def test_non_positive_load_is_named_in_the_out_of_reach_message():
    th, g, ev = _made_up([-2.0, -1.0, 0.5, 1.0, 1.5])
    with pytest.raises(InputError) as e:
        find_theta_L("load", 10.0, th, g, ev)
    msg = str(e.value)
    assert "not positive up to θ_L ≈ 7.88°" in msg and "P*-corrected load" in msg


# --------------------------------------------------------------------------- command line


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_load_round_trip(capsys):
    p = preset("thesis-2bar")
    F = solve(p, 13.37).load
    code, out, _ = _run(["solve", "--load-kN", repr(float(F) * 1e-3), "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["theta_L_deg"] == pytest.approx(13.37, rel=1e-9)
    assert data["load_N"] == pytest.approx(F, rel=1e-9)


def test_cli_deflection_table(capsys):
    code, out, _ = _run(
        ["solve", "--preset", "thesis-0bar", "--deflection-mm", "20", "--linear"], capsys
    )
    assert code == 0
    assert "20.0000 mm" in out
    theta = float(next(line for line in out.splitlines() if line.startswith("θ_L")).split()[1])
    sol = solve(preset("thesis-0bar"), theta, corrected=False)
    assert sol.deflection == pytest.approx(0.020, rel=1e-5)  # θ_L printed to 4 decimals


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--load-kN", "500"], "out of reach"),
        (["--deflection-mm", "-3"], "positive"),
        (["--load-kN", "4", "--theta-L-deg", "5"], "not allowed with"),
        ([], "one of the arguments --theta-L-deg --load-kN --deflection-mm is required"),
    ],
)
def test_cli_bad_prescribed_input_exits_2(args, needle, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(["solve", *args])
        raise SystemExit(code)
    assert e.value.code == 2
    assert needle in capsys.readouterr().err
