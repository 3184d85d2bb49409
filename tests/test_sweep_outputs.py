"""What a sweep reports per design, against exact solves at the same deflection or load.

The sweep reads its outputs off a 20-point curve by spline interpolation in θ_L; here each is
compared with the solver run exactly where the output is defined: the load at a deflection
from ``solve_at_deflection`` (Brent's method on D(θ_L)), the values at the reference load
from a root of F(θ_L) = F_ref, and the stiffness from a central difference of exact solves
(step 1e-3°, so its own error is ~1e-7). Tolerances are twice the measured errors
(docs/sweep.md states both).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from tire2d_core import ConvergenceError, TireParams, preset, solve
from tire2d_core.studies.sensitivity import solve_at_deflection
from tire2d_core.studies.sweep import PARAM_NAMES, DesignTable
from tire2d_core.studies.sweep_outputs import SweepSettings, evaluate_design, evaluate_rows

SETTINGS = SweepSettings(deflections_m=(0.004, 0.01, 0.02), load_N=2000.0)

# the three presets and designs spread over wide ranges of the stiffnesses and pressure
WIDE = DesignTable.from_spec(
    {
        "method": "lhs",
        "n": 6,
        "seed": 5,
        "ranges": {
            "EA": {"min": 1e6, "max": 1e8},
            "EI": {"min": 1, "max": 100},
            "GA": {"min": 200, "max": 1e4},
            "K_theta": {"min": 1e4, "max": 1e6},
            "K_rT": {"min": 1e4, "max": 1e6},
            "P": {"min": 5e4, "max": 4e5},
        },
    }
)
DESIGNS = [
    preset("thesis-2bar"),
    preset("thesis-0bar"),
    preset("non-pneumatic"),
    *(WIDE.params(i) for i in range(len(WIDE))),
]


def _theta_at_load(p: TireParams, load: float) -> float:
    return brentq(lambda t: solve(p, t, n_theta=3).load - load, 0.05, 25.0, xtol=1e-13)


@pytest.mark.parametrize("p", DESIGNS, ids=range(len(DESIGNS)))
def test_interpolated_outputs_match_exact_solves(p):
    out, notes = evaluate_design(p, SETTINGS)
    checked = 0
    for d, name in zip(SETTINGS.deflections_m, SETTINGS.load_columns(), strict=True):
        if math.isnan(out[name]):
            assert any(f"D = {d:g} m is outside" in n for n in notes)
            continue
        first = any(f"D = {d:g} m falls in the first interval" in n for n in notes)
        exact = solve_at_deflection(p, d)
        assert first == (exact.theta_L_deg < SETTINGS.curve_deg[1])
        # measured over these designs: 5.1e-3 in the first interval, 4.8e-5 elsewhere;
        # tolerances about twice that
        assert out[name] == pytest.approx(exact.load, rel=1e-2 if first else 1e-4)
        checked += 1
    f = SETTINGS.load_N
    if math.isnan(out["stiffness_N_per_m_at_F_2000N"]):
        assert any(f"F = {f:g} N is outside" in n for n in notes)
    else:
        t = _theta_at_load(p, f)
        assert t > SETTINGS.curve_deg[1]
        s = solve(p, t, n_theta=3)
        h = 1e-3
        lo, hi = solve(p, t - h, n_theta=3), solve(p, t + h, n_theta=3)
        stiffness = (hi.load - lo.load) / (hi.deflection - lo.deflection)
        # measured over these designs: stiffness 1.4e-4, θ_L and contact length 2.3e-6,
        # deflection, counter-deflection and P* 3.4e-5; each tolerance twice that, rounded up
        assert out["stiffness_N_per_m_at_F_2000N"] == pytest.approx(stiffness, rel=3e-4)
        assert out["theta_L_deg_at_F_2000N"] == pytest.approx(t, rel=5e-6)
        assert out["deflection_m_at_F_2000N"] == pytest.approx(s.deflection, rel=7e-5)
        assert out["counter_deflection_m_at_F_2000N"] == pytest.approx(
            s.counter_deflection, rel=7e-5
        )
        assert out["contact_length_m_at_F_2000N"] == pytest.approx(s.contact_length, rel=5e-6)
        assert out["p_star_Pa_at_F_2000N"] == pytest.approx(s.p_star, rel=7e-5)
        checked += 1
    assert checked >= 2
    top = solve(p, SETTINGS.curve_deg[-1], n_theta=3)
    assert out["max_deflection_m"] == pytest.approx(top.deflection, rel=1e-12)
    assert out["max_load_N"] == pytest.approx(top.load, rel=1e-12)


def test_thesis_design_reference_values():
    """The thesis 2 bar tire at F = 4.38356 kN, the load at θ_L = 10° (README): D = 24.146 mm."""
    s10 = solve(preset("thesis-2bar"), 10.0)
    out, notes = evaluate_design(
        preset("thesis-2bar"), SweepSettings(deflections_m=(s10.deflection,), load_N=s10.load)
    )
    assert notes == []
    f = f"{s10.load:g}"
    assert out[f"theta_L_deg_at_F_{f}N"] == pytest.approx(10.0, abs=1e-4)
    assert out[f"deflection_m_at_F_{f}N"] == pytest.approx(0.0241462, abs=1e-7)
    assert out[f"load_N_at_D_{s10.deflection:g}m"] == pytest.approx(4383.56, rel=1e-5)


def test_outside_the_curve_is_nan_with_a_warning_and_status_ok():
    settings = SweepSettings(deflections_m=(0.5,), load_N=1e6)
    rows = evaluate_rows(
        np.array([[getattr(preset("thesis-2bar"), n) for n in PARAM_NAMES]]), PARAM_NAMES, settings
    )
    assert rows["status"] == ["ok"] and rows["error"] == [""]
    assert math.isnan(rows["load_N_at_D_0.5m"][0])
    assert math.isnan(rows["stiffness_N_per_m_at_F_1e+06N"][0])
    assert "D = 0.5 m is outside this design's curve" in rows["warnings"][0]
    assert "F = 1e+06 N is outside this design's curve" in rows["warnings"][0]
    assert rows["max_load_N"][0] > 0


def test_failing_designs_are_recorded_not_raised(monkeypatch):
    good = [getattr(preset("thesis-2bar"), n) for n in PARAM_NAMES]
    bad_fp = dict(zip(PARAM_NAMES, good, strict=True)) | {"F_p": 1e5}  # F_p > P·b
    nan_ei = dict(zip(PARAM_NAMES, good, strict=True)) | {"EI": math.nan}
    slow = dict(zip(PARAM_NAMES, good, strict=True)) | {"GA": 1234.0}
    block = np.array(
        [
            good,
            [bad_fp[n] for n in PARAM_NAMES],
            [nan_ei[n] for n in PARAM_NAMES],
            [slow[n] for n in PARAM_NAMES],
        ]
    )

    import tire2d_core.studies.sweep_outputs as so

    real = so.load_curve

    def flaky(params, *a, **kw):
        if params.GA == 1234.0:
            raise ConvergenceError("root of u_r = u_r0 not found (test)")
        return real(params, *a, **kw)

    monkeypatch.setattr(so, "load_curve", flaky)
    rows = evaluate_rows(block, PARAM_NAMES, SETTINGS)
    assert rows["status"] == ["ok", "error", "error", "error"]
    assert rows["error"][0] == ""
    assert rows["error"][1].startswith("invalid design: F_p = 100000 N/m is out of range")
    assert rows["error"][2].startswith("invalid design: EI = nan is not a finite number")
    assert rows["error"][3] == "did not converge: root of u_r = u_r0 not found (test)"
    for name in SETTINGS.load_columns():
        assert not math.isnan(rows[name][0])
        assert all(math.isnan(v) for v in rows[name][1:])


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"deflections_m": ()}, "deflections must be positive"),
        ({"deflections_m": (0.01, -0.01)}, "deflections must be positive"),
        ({"deflections_m": (0.01, 0.01)}, "deflections must be distinct"),
        ({"load_N": 0.0}, "reference load must be a positive number"),
        ({"curve_deg": (1.0, 2.0, 3.0)}, "at least 4 angles"),
        ({"curve_deg": (1.0, 3.0, 2.0, 4.0)}, "strictly increasing"),
        ({"curve_deg": (1.0, 2.0, 3.0, 40.0)}, "in (0, 30] deg"),
        ({"sidewall_law": "linear"}, "sidewall_law = 'linear'"),
        ({"m": 99}, "m = 99 is out of range"),
        ({"m": 4.0}, "m = 4.0 is out of range"),
    ],
)
def test_bad_settings(kw, needle):
    with pytest.raises(ValueError) as e:
        SweepSettings(**kw)
    assert needle in str(e.value)


def test_settings_round_trip_and_column_names():
    s = SweepSettings(
        deflections_m=(0.015,), load_N=3500.0, m=4, corrected=False, sidewall_law="three-region"
    )
    assert SweepSettings.from_dict(s.to_dict()) == s
    assert s.load_columns() == ["load_N_at_D_0.015m"]
    assert s.reference_columns()[0] == "stiffness_N_per_m_at_F_3500N"
