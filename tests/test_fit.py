"""Fitting stiffnesses to load–deflection data: synthetic round trips, the model evaluation
against exact solves, identifiability warnings, bad options, the CLI.

Synthetic data come from exact solves at each deflection (tire2d_core.studies.sensitivity's Brent
solve), so a round trip also checks the fit's splined model evaluation. Tolerances: noise-free
data must be recovered to 1e-4 (the spline's 5e-5 load error allows that); with 1 % load noise
(and counter-deflection noise of 1 % of its RMS) each value must lie within 3 standard errors
of the truth, and within a relative bound a little above 3 standard errors of that design
(stated per test).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import threading

import numpy as np
import pytest
from scipy.optimize import brentq

from tire2d_core import ConvergenceError, preset, solve
from tire2d_core.errors import Cancelled, FitError
from tire2d_core.studies.fit import fit, synthetic_measurements
from tire2d_core.studies.fit_problem import PressureModel
from tire2d_core.studies.measurements import Measurements, read_measurements
from tire2d_core.studies.sensitivity import solve_at_deflection

TRUE = preset("thesis-2bar").replace(EI=9.0, GA=1100.0, K_rT=1.4e5)
PRESSURES = (1e5, 2e5, 3e5)
DEFLECTIONS = np.linspace(4e-3, 40e-3, 10)


@pytest.fixture(scope="module")
def noisy():
    return synthetic_measurements(
        TRUE, PRESSURES, DEFLECTIONS, noise=0.01, counter_deflection=True, seed=1
    )


def _concat(parts: list[Measurements]) -> Measurements:
    def cat(a):
        return np.concatenate([getattr(p, a) for p in parts])

    return Measurements.from_arrays(
        cat("pressure"), cat("deflection"), cat("load"), cat("counter_deflection")
    )


@pytest.mark.parametrize(
    "name, P",
    [("thesis-2bar", 1e5), ("thesis-2bar", 3e5), ("thesis-0bar", 0.0), ("non-pneumatic", 0.0)],
)
def test_splined_model_matches_exact_solves(name, P):
    """Load at a measured deflection and counter-deflection at a measured load, from the
    16-angle spline, against Brent solves of the model at that deflection / load."""
    p = preset(name).replace(P=P)
    D_max = 0.045 if name != "non-pneumatic" else 0.02
    D = np.linspace(0.05, 1.0, 9) * D_max
    exact = [solve_at_deflection(p, d) for d in D]
    F = np.array([s.load for s in exact])
    m = Measurements.from_arrays(np.full(D.size, P), D, F, [s.counter_deflection for s in exact])
    pm = PressureModel(m, P, {})
    F_model, c_model = pm.evaluate(p)
    np.testing.assert_allclose(F_model, F, rtol=5e-5)
    # counter-deflection at the measured load: exact θ_L from the load
    c_exact = []
    for f in F:
        th = brentq(lambda t, f=f: solve(p, t, n_theta=3).load - f, 0.01, 30.0, xtol=1e-12)
        c_exact.append(solve(p, th, n_theta=3).counter_deflection)
    c_exact = np.array(c_exact)
    np.testing.assert_allclose(c_model, c_exact, rtol=2e-4, atol=2e-4 * np.abs(c_exact).max())


def test_noise_free_round_trip_recovers_the_parameters():
    data = synthetic_measurements(TRUE, PRESSURES, DEFLECTIONS, counter_deflection=True)
    r = fit(data, ["EI", "GA", "K_rT"], start=preset("thesis-2bar"))
    assert r.success and not r.warnings
    for name in ("EI", "GA", "K_rT"):
        assert r.values[name] == pytest.approx(getattr(TRUE, name), rel=1e-4)
    assert r.rms_load_N < 0.01  # N, against loads of 0.3–9 kN
    assert r.params == TRUE.replace(
        P=1e5, EI=r.values["EI"], GA=r.values["GA"], K_rT=r.values["K_rT"]
    )


def test_lines_with_only_a_deflection_or_only_a_counter_deflection():
    """Separate load–deflection and load–counter-deflection points (as in thesis Fig. 3.18)."""
    full = synthetic_measurements(TRUE, PRESSURES, DEFLECTIONS, counter_deflection=True)
    odd = np.arange(len(full)) % 2 == 1
    D = np.where(odd, np.nan, full.deflection)
    c = np.where(odd, full.counter_deflection, np.nan)
    data = Measurements.from_arrays(full.pressure, D, full.load, c)
    r = fit(data, ["EI", "GA", "K_rT"], start=preset("thesis-2bar"))
    # measured: EI 1.3e-7, GA 7.6e-8, K_rT 2.0e-6; tolerances twice that, rounded up
    for name, tol in (("EI", 3e-7), ("GA", 2e-7), ("K_rT", 5e-6)):
        assert r.values[name] == pytest.approx(getattr(TRUE, name), rel=tol)
    assert np.isnan(r.residual_load[odd]).all() and np.isfinite(r.residual_load[~odd]).all()
    assert np.isnan(r.residual_counter_deflection[~odd]).all()


def test_noisy_round_trip_three_pressures(noisy):
    """1 % noise, 30 points: relative standard errors are about 4.5 % (EI), 0.8 % (GA) and
    1.2 % (K_rT); each fit is within 3 of them of the truth, and within 15 %, 3 %, 4 %."""
    r = fit(noisy, ["EI", "GA", "K_rT"], start=preset("thesis-2bar"))
    assert r.success and not r.warnings
    for name, rel in (("EI", 0.15), ("GA", 0.03), ("K_rT", 0.04)):
        true, got, se = getattr(TRUE, name), r.values[name], r.stderr[name]
        assert abs(got - true) < 3 * se, (name, got, se)
        assert abs(got / true - 1) < rel
        lo, hi = r.ci95[name]
        assert lo < got < hi and lo < true < hi
    # the residuals are the noise: RMS about 1 % of the RMS load, times sqrt((n - k)/n)
    rms_noise = 0.01 * math.sqrt(np.mean(noisy.load**2))
    assert 0.6 < r.rms_load_N / rms_noise < 1.4
    assert r.correlation.shape == (3, 3)
    np.testing.assert_allclose(np.diag(r.correlation), 1.0)
    assert np.all(np.abs(r.correlation) <= 1.0 + 1e-12)
    assert [P for P, _ in r.params_by_pressure] == list(PRESSURES)
    assert all(p.P == P and p.EI == r.values["EI"] for P, p in r.params_by_pressure)
    assert r.residual_load.shape == (30,) and np.all(np.isfinite(r.residual_load))


def test_k_theta_linear_in_pressure_round_trip():
    """K_θ = C·P + D (2.1.20) with C = 0.15, D = 30 kPa (half structural, half membrane at
    2 bar, thesis 2.1.2), 1 % noise: C, D, K_rT within 3 standard errors and 6 %."""
    C, D = 0.15, 3e4
    data = _concat(
        [
            synthetic_measurements(
                TRUE.replace(K_theta=C * P + D),
                [P],
                DEFLECTIONS,
                noise=0.01,
                counter_deflection=True,
                seed=i,
            )
            for i, P in enumerate(PRESSURES)
        ]
    )
    r = fit(data, ["K_rT"], k_theta_linear_in_pressure=True, start=TRUE.replace(K_rT=1e5))
    assert r.success and r.free == ("K_rT", "K_theta_C", "K_theta_D")
    for label, true in (("K_theta_C", C), ("K_theta_D", D), ("K_rT", 1.4e5)):
        assert abs(r.values[label] - true) < 3 * r.stderr[label]
        assert r.values[label] == pytest.approx(true, rel=0.06)
    for P, p in r.params_by_pressure:
        assert p.K_theta == pytest.approx(r.values["K_theta_C"] * P + r.values["K_theta_D"])


def test_per_pressure_pre_tension_round_trip():
    """F_p = 0.3·P·b at each pressure (with K_r^C = 20 kPa so F_p shows, thesis 5.3), fitted
    per pressure with K_rT shared: within 3 standard errors and 4 %."""
    t = TRUE.replace(K_rC=2e4)
    data = _concat(
        [
            synthetic_measurements(
                t.replace(F_p=0.3 * P * t.b),
                [P],
                DEFLECTIONS,
                noise=0.01,
                counter_deflection=True,
                seed=10 + i,
            )
            for i, P in enumerate(PRESSURES)
        ]
    )
    r = fit(
        data,
        ["F_p", "K_rT"],
        per_pressure=["F_p"],
        start=t.replace(K_rT=1e5),
        bounds={"F_p": (0.0, 1e6)},
    )  # cut to [0, P·b] at each pressure
    assert r.success
    assert r.free == ("F_p@1 bar", "F_p@2 bar", "F_p@3 bar", "K_rT")
    for P in PRESSURES:
        label = f"F_p@{P * 1e-5:g} bar"
        true = 0.3 * P * t.b
        assert abs(r.values[label] - true) < 3 * r.stderr[label]
        assert r.values[label] == pytest.approx(true, rel=0.04)
        assert dict(r.params_by_pressure)[P].F_p == r.values[label]


def test_a_parameter_the_data_cannot_see_is_flagged():
    """Thesis 4.2.1: EA barely changes the load–deflection curve at 2 bar."""
    data = synthetic_measurements(TRUE, [2e5], DEFLECTIONS, noise=0.01)
    r = fit(data, ["EA", "GA"], start=TRUE)
    assert any(w.startswith("EA is not identifiable") for w in r.warnings), r.warnings
    assert not any(w.startswith("GA") for w in r.warnings), r.warnings
    assert r.values["GA"] == pytest.approx(1100.0, rel=0.05)


def test_three_stiffnesses_from_one_curve_are_flagged():
    """One load–deflection curve at one pressure cannot separate EI, GA and K_rT."""
    data = synthetic_measurements(TRUE, [2e5], DEFLECTIONS, noise=0.01)
    r = fit(data, ["EI", "GA", "K_rT"], start=TRUE)
    assert any("strongly correlated" in w for w in r.warnings)
    assert any("poorly determined" in w or "not identifiable" in w for w in r.warnings)


def test_progress_and_cancel(noisy):
    calls = []
    r = fit(noisy, ["GA"], start=TRUE, progress=lambda n, rms: calls.append((n, rms)))
    assert calls and [c[0] for c in calls] == sorted(c[0] for c in calls)
    assert calls[-1][0] == r.nfev
    stop = threading.Event()
    stop.set()
    with pytest.raises(Cancelled):
        fit(noisy, ["GA"], start=TRUE, cancel=stop)


def test_failed_trial_points_are_rejected_not_fatal(noisy, monkeypatch):
    """The model fails at the first Jacobian column (forward step: the backward one is used)
    and at the first trial step (rejected, the trust region shrinks): the fit still converges
    to the same values and says how many points failed."""
    clean = fit(noisy, ["GA"], start=TRUE.replace(GA=700.0))
    calls = {"n": 0}
    evaluate = PressureModel.evaluate

    def flaky(self, p):
        calls["n"] += 1
        if calls["n"] in (4, 8):  # 3 pressures: start 1–3, forward 4, backward 5–7, step 8–
            raise ConvergenceError("test: no convergence here")
        return evaluate(self, p)

    monkeypatch.setattr(PressureModel, "evaluate", flaky)
    r = fit(noisy, ["GA"], start=TRUE.replace(GA=700.0))
    assert r.success
    assert r.values["GA"] == pytest.approx(clean.values["GA"], rel=1e-6)
    assert any(
        n.startswith(
            "2 trial point(s) could not be solved and were rejected (first: "
            "test: no convergence here)"
        )
        for n in r.notes
    ), r.notes


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(free=["XX"]), "cannot fit XX"),
        (dict(free=[]), "no free parameters"),
        (dict(free=["EI"], per_pressure=["GA"]), "per-pressure parameter(s) GA must also be free"),
        (dict(free=["EI"], bounds={"EI": (10.0, 1.0)}), "need lower < upper"),
        (dict(free=["EI"], bounds={"EI": (0.01, 10.0)}), "leave its allowed range"),
        (dict(free=["EI"], bounds={"GA": (10.0, 100.0)}), "bounds given for GA"),
        (
            dict(free=["K_theta"], per_pressure=["K_theta"], k_theta_linear_in_pressure=True),
            "cannot be both per-pressure and C·P + D",
        ),
    ],
)
def test_bad_options(noisy, kwargs, message):
    with pytest.raises(FitError) as e:
        fit(noisy, **kwargs)
    assert message in str(e.value)


def test_bad_options_for_the_data():
    one = synthetic_measurements(TRUE, [2e5], DEFLECTIONS[:3])
    with pytest.raises(FitError, match="needs data at two or more pressures"):
        fit(one, ["EI"], k_theta_linear_in_pressure=True)
    with pytest.raises(FitError, match="3 measured value.* cannot determine 3 unknown"):
        fit(one, ["EI", "GA", "K_rT"])
    zero = Measurements.from_arrays(
        [0.0, 0.0, 2e5, 2e5], [0.01, 0.02, 0.01, 0.02], [1000.0, 2000.0, 1800.0, 3600.0]
    )
    with pytest.raises(FitError, match="F_p cannot be shared across pressures"):
        fit(zero, ["F_p"])
    far = Measurements.from_arrays([2e5, 2e5], [0.02, 0.12], [3600.0, 20000.0])
    with pytest.raises(
        FitError,
        match=r"start design cannot be solved .* at 2 bar the "
        r"deflection 120 mm is beyond",
    ):
        fit(far, ["GA"])


def test_per_pressure_f_p_stays_zero_at_zero_pressure():
    data = _concat(
        [
            synthetic_measurements(TRUE.replace(P=0.0, F_p=0.0), [0.0], DEFLECTIONS[:5]),
            synthetic_measurements(TRUE, [2e5], DEFLECTIONS[:5]),
        ]
    )
    r = fit(data, ["F_p", "GA"], per_pressure=["F_p"], start=TRUE)
    assert r.free == ("F_p@2 bar", "GA")
    assert any("F_p@0 bar stays 0" in n for n in r.notes)
    assert dict(r.params_by_pressure)[0.0].F_p == 0.0


def _write_csv(path, m: Measurements) -> None:
    path.write_text(m.to_csv())


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "tire2d_core", "fit", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_cli_json(tmp_path, noisy):
    f = tmp_path / "data.csv"
    _write_csv(f, noisy)
    out = _cli(str(f), "--free", "EI", "GA", "K_rT", "--start", "thesis-2bar", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {"params", "stderr", "rms_load_N", "params_by_pressure", "ci95", "warnings"} <= set(data)
    assert set(data["stderr"]) == {"EI", "GA", "K_rT"}
    assert data["params"]["P"] == 1e5 and data["params"]["EA"] == 1e7
    # The CLI is the API on the data of the file: measured identical (JSON keeps every bit of a
    # float); 1e-12 leaves room for round-off only. (Against the in-memory data, which the CSV
    # rounds to 10 digits, the fits differ by up to 7e-8: least squares stops on ftol 1e-8.)
    api = fit(read_measurements(f), ["EI", "GA", "K_rT"], start=preset("thesis-2bar"))
    for name in ("EI", "GA", "K_rT"):
        assert data["params"][name] == pytest.approx(api.values[name], rel=1e-12)
        assert data["stderr"][name] == pytest.approx(api.stderr[name], rel=1e-12)
        assert data["ci95"][name] == pytest.approx(api.ci95[name], rel=1e-12)
    assert data["rms_load_N"] == pytest.approx(api.rms_load_N, rel=1e-12)


def test_cli_table_and_params_file(tmp_path, noisy):
    f = tmp_path / "data.csv"
    _write_csv(f, noisy)
    p = tmp_path / "start.json"
    p.write_text(json.dumps({"EI": 9.0, "K_rT": 1.4e5}))
    out = _cli(str(f), "--free", "GA", "--params", str(p), "--bound", "GA=100:5000")
    assert out.returncode == 0, out.stderr
    assert "GA" in out.stdout and "kN" in out.stdout and "95 % CI" in out.stdout
    assert "RMS load residual" in out.stdout


def test_cli_bad_input_is_one_line_with_exit_code_2(tmp_path):
    f = tmp_path / "bad.csv"
    f.write_text("pressure_bar,deflection_mm,load_kN\n2,10,1.8\n2,20,-3.6\n")
    out = _cli(str(f), "--free", "GA")
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0
    assert "bad.csv line 3: load_kN = -3.6 must be positive" in out.stderr
    out = _cli(str(f), "--free", "GA", "--bound", "GA=1")
    assert out.returncode == 2 and "expected NAME=LO:HI" in out.stderr
