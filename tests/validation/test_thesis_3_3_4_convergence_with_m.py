"""Thesis section 3.3.4 (Figs. 3.8–3.13) and model notes §4: the finite series converges.

* Every offered m agrees with the thesis's own method (cosine series, Taylor matching in
  θ at θ = 0) evaluated independently in 50-digit arithmetic (tests/reference).
* The relative error of D follows the rates quoted in notes §4.
* The contact-condition error (Fig. 3.9), the curvature of the patch (Fig. 3.11) and the
  load error (Fig. 3.13) decrease with m, to the converged (m → ∞) solution.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from tire2d_core import M_CHOICES, fields_at, preset, solve

_REF = Path(__file__).resolve().parents[1] / "reference" / "thesis_taylor_mp.py"
_spec = importlib.util.spec_from_file_location("thesis_taylor_mp", _REF)
ref = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ref)


def _one_digit(x: float) -> float:
    """x rounded to one significant digit (the precision of the notes' rates)."""
    e = math.floor(math.log10(abs(x)))
    return round(x / 10**e) * 10**e


@pytest.mark.parametrize("m", M_CHOICES)
def test_every_offered_m_matches_the_thesis_method_at_50_digits(m):
    p = preset("thesis-2bar")
    hp = ref.solve_taylor_mp(p, 10.0, m, dps=30, theta_S_bracket_deg=(30.0, 33.0))
    sol = solve(p, 10.0, m=m, corrected=False, sidewall_law="three-region")
    assert sol.deflection == pytest.approx(float(hp["D"]), rel=1e-11)
    assert sol.load_structural == pytest.approx(float(hp["F_s"]), rel=1e-11)
    assert sol.theta_s == pytest.approx(float(hp["theta_S"]), abs=1e-11)
    assert sol.counter_deflection == pytest.approx(float(hp["counter"]), rel=1e-9)
    assert sol.N_edge == pytest.approx(float(hp["N_total_L"]), rel=1e-11)
    t = np.linspace(0.0, sol.theta_L, 7)
    got = fields_at(sol, t).pressure
    want = np.array([float(hp["pressure"](x)) for x in t])
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-10 * np.abs(want).max())


@pytest.mark.parametrize(
    "case,theta_L,m,bracket",
    [
        ("non-pneumatic", 10.0, 3, (45.0, 48.0)),  # K_θ = 0: resonant for (2.4.25)
        ("non-pneumatic", 20.0, 9, (46.0, 50.0)),
        ("thesis-0bar", 10.0, 6, (21.0, 23.0)),
        ("thesis-2bar", 20.0, 12, (33.0, 35.0)),
    ],
)
def test_other_cases_match_the_thesis_method_at_50_digits(case, theta_L, m, bracket):
    p = preset(case)
    hp = ref.solve_taylor_mp(p, theta_L, m, dps=30, theta_S_bracket_deg=bracket)
    sol = solve(p, theta_L, m=m, corrected=False, sidewall_law="three-region")
    assert sol.deflection == pytest.approx(float(hp["D"]), rel=1e-11)
    assert sol.load_structural == pytest.approx(float(hp["F_s"]), rel=1e-11)
    assert sol.theta_s == pytest.approx(float(hp["theta_S"]), abs=1e-10)


def _rel_D(case, theta_L, m):
    exact = solve(preset(case), theta_L, corrected=False, sidewall_law="three-region")
    fin = solve(preset(case), theta_L, m=m, corrected=False, sidewall_law="three-region")
    return abs(fin.deflection / exact.deflection - 1)


@pytest.mark.parametrize("theta_L,m,rate", [(10.0, 0, 6e-2), (10.0, 4, 2e-8), (10.0, 6, 4e-12)])
def test_notes_4_convergence_rate_of_D(theta_L, m, rate):
    assert _one_digit(_rel_D("thesis-2bar", theta_L, m)) == pytest.approx(rate, rel=1e-9)


def test_notes_4_convergence_rate_of_D_at_20_deg_m8():
    assert round(_rel_D("thesis-2bar", 20.0, 8), 11) == pytest.approx(1.6e-10, abs=1e-12)


def _contact_error(sol):
    t = np.linspace(0.0, sol.theta_L, 201)
    f = fields_at(sol, t)
    v = f.u_theta * np.sin(t) - f.u_r * np.cos(t)  # (3.5.1)
    return np.abs(v - (sol.delta - sol.R_i * (1 - np.cos(t)))).max() / sol.deflection


def _curvature(sol):
    t = np.linspace(0.0, sol.theta_L, 201)
    return np.abs(fields_at(sol, t).curvature).max() * sol.R_i  # relative to 1/R


@pytest.mark.parametrize("case", ["thesis-2bar", "non-pneumatic"])
def test_fig_3_9_3_11_contact_error_and_curvature_decrease_with_m(case):
    errs, curv = [], []
    for m in range(0, 8):
        sol = solve(preset(case), 10.0, m=m, corrected=False)
        errs.append(_contact_error(sol))
        curv.append(_curvature(sol))
    assert all(b < 0.2 * a for a, b in zip(errs[:-1], errs[1:], strict=True)), errs
    assert all(b < 0.5 * a for a, b in zip(curv[:-1], curv[1:], strict=True)), curv
    exact = solve(preset(case), 10.0, corrected=False)
    assert _contact_error(exact) < 1e-13
    assert _curvature(exact) < 1e-8


def test_fig_3_8_contact_error_largest_at_the_edge():
    sol = solve(preset("thesis-2bar"), 10.0, m=3, corrected=False)
    t = np.linspace(0.0, sol.theta_L, 101)
    f = fields_at(sol, t)
    err = np.abs(
        f.u_theta * np.sin(t) - f.u_r * np.cos(t) - (sol.delta - sol.R_i * (1 - np.cos(t)))
    )
    assert np.argmax(err) == len(t) - 1


def test_fig_3_12_3_13_pressure_and_load_converge():
    """Fig. 3.12: the pressure profile has converged from about m = 7; Fig. 3.13: the
    load error decreases with m; m = 12 is the converged solution to round-off."""
    p = preset("thesis-2bar")
    exact = solve(p, 10.0)
    t = np.linspace(0.0, exact.theta_L, 101)
    p_exact = fields_at(exact, t).pressure
    load_err = []
    for m in M_CHOICES:
        sol = solve(p, 10.0, m=m)
        load_err.append(abs(sol.load / exact.load - 1))
        if m >= 7:
            assert np.abs(fields_at(sol, t).pressure - p_exact).max() < 1e-6 * p.P
    floor = 1e-14  # round-off level of the float64 solution
    above = [e for e in load_err if e > floor]
    assert len(above) >= 6
    assert all(b < 0.1 * a for a, b in zip(above[:-1], above[1:], strict=True)), load_err
    assert all(e < floor for e in load_err[len(above) :]), load_err


def test_series_with_m_reports_m_and_none_for_converged():
    assert solve(preset("thesis-2bar"), 10.0, m=5).m == 5
    assert solve(preset("thesis-2bar"), 10.0).m is None
