"""Fitting from the thesis's four tests: load–deflection with inflation (pressure vs expansion)
and torsion (torque vs rotation) data — round trips for each new data kind, the model's own
inflation formula, the implied F_p, identifiability and bad combinations.

Synthetic tests come from known parameters: the expansion from the kernel's inflated ring
(R_i − R of ``loaded_ring``; checked against (2.4.3) written out here and the FE's inflated
ring), the torque from (2.1.22) written out here. Tolerances: noise-free data are recovered
to 1e-4 (the load spline's 5e-5 allows it); with 1 % noise each value lies within 3 standard
errors of the truth and within a relative bound stated per test (a little above 3 standard
errors of that design).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tire2d_core import preset
from tire2d_core.errors import FitError
from tire2d_core.fe import solve as fes
from tire2d_core.model.ring import loaded_ring
from tire2d_core.studies.fit import fit, synthetic_measurements
from tire2d_core.studies.fit_inflation_torsion import synthetic_inflation, synthetic_torsion
from tire2d_core.studies.measurements import (
    InflationMeasurements,
    Measurements,
    TorsionMeasurements,
)

C_TRUE, D_TRUE = 0.15, 3e4  # K_θ = C·P + D: 60 kPa at 2 bar, half of it structural (2.1.2)
TRUE = preset("thesis-2bar").replace(EA=1.4e7, GA=1100.0, K_rT=1.4e5)
LOAD_PRESSURES = (1e5, 2e5)
DEFLECTIONS = np.linspace(5e-3, 35e-3, 6)
INFLATION_PRESSURES = np.linspace(0.5e5, 3e5, 6)
ROTATIONS = np.radians([0.5, 1.0, 1.5, 2.0])


def k_theta(P: float) -> float:
    return C_TRUE * P + D_TRUE


def load_data(noise: float = 0.0) -> Measurements:
    parts = [
        synthetic_measurements(
            TRUE.replace(K_theta=k_theta(P)),
            [P],
            DEFLECTIONS,
            noise=noise,
            counter_deflection=True,
            seed=i,
        )
        for i, P in enumerate(LOAD_PRESSURES)
    ]

    def cat(a):
        return np.concatenate([getattr(p, a) for p in parts])

    return Measurements.from_arrays(
        cat("pressure"), cat("deflection"), cat("load"), cat("counter_deflection")
    )


def torque(P: float, psi: float) -> float:
    """(2.1.22) written out: T = 2π R² K_θ u_θ0 with u_θ0 = R ψ."""
    return 2.0 * math.pi * TRUE.R**2 * k_theta(P) * TRUE.R * psi


def test_the_inflation_model_is_2_4_3_and_the_kernels_inflated_ring():
    """The expansion the fit compares: (2.4.3) written out here (the hoop force R(P b − F_p)
    stretches the belt by N/EA), equal to R_i − R of the ring the loaded problem is solved on
    (model notes §6), and checked independently against the geometrically exact FE's
    inflated ring (its equilibrium, not this formula), which differs by the geometric terms
    O(u_r0/R): measured 0.75–0.87 u_r0/R at 1–3 bar; allowed 2 u_r0/R."""
    t = TRUE.replace(F_p=3000.0)
    data = synthetic_inflation(t, INFLATION_PRESSURES)
    for P, u in zip(data.pressure, data.expansion, strict=True):
        hoop = t.R * (P * t.b - t.F_p)  # N, membrane equilibrium of the ring
        assert u == pytest.approx(t.R * hoop / t.EA, rel=1e-12)
        tp = t.replace(P=float(P))
        assert u == pytest.approx(loaded_ring(tp).R_i - t.R, rel=1e-12)
        fe_u = fes._build(tp, False, 90).r_inf - t.R
        assert abs(fe_u / u - 1) < 2 * u / t.R, (P, fe_u / u - 1)


def test_synthetic_torsion_is_2_1_22():
    data = synthetic_torsion(TRUE, [1e5], ROTATIONS, k_theta={1e5: k_theta(1e5)})
    np.testing.assert_allclose(data.torque, [torque(1e5, psi) for psi in ROTATIONS], rtol=1e-12)


def test_inflation_round_trip_determines_ea():
    """EA is not identifiable from load–deflection at 2 bar (thesis 4.2.1); with an
    inflation test it is: noise-free to 1e-4, and the EA warning is gone."""
    load = load_data()
    t = TRUE.replace(K_theta=k_theta(2e5))
    only_load = fit(load, ["EA", "GA"], start=t.replace(EA=1e7), k_theta_linear_in_pressure=False)
    assert any(w.startswith("EA is") and "inflation test" in w for w in only_load.warnings)
    inf = synthetic_inflation(TRUE, INFLATION_PRESSURES)
    r = fit(
        load,
        ["EA", "GA", "K_rT"],
        start=TRUE.replace(EA=1e7, GA=800.0, K_rT=1e5),
        k_theta_linear_in_pressure=True,
        inflation=inf,
        torsion=synthetic_torsion(
            TRUE, LOAD_PRESSURES, ROTATIONS, k_theta={P: k_theta(P) for P in LOAD_PRESSURES}
        ),
    )
    assert r.success and not r.warnings, r.warnings
    for label, true in (("EA", 1.4e7), ("GA", 1100.0), ("K_rT", 1.4e5)):
        assert r.values[label] == pytest.approx(true, rel=1e-4)
    assert r.rms_expansion_m < 1e-4 * float(np.max(inf.expansion))
    assert r.residual_expansion.shape == (6,)


def test_inflation_with_per_pressure_pre_tension_at_the_load_pressures():
    """F_p per pressure (K_r^C = 20 kPa so it shows in the load curves, thesis 5.3) and EA:
    the inflation data at the load pressures separate them, noise-free to 1e-4."""
    t = TRUE.replace(K_rC=2e4, K_theta=6e4)
    F_p = {P: 0.3 * P * t.b for P in LOAD_PRESSURES}

    def cat(parts, a):
        return np.concatenate([getattr(p, a) for p in parts])

    parts = [
        synthetic_measurements(t.replace(F_p=F_p[P]), [P], DEFLECTIONS, counter_deflection=True)
        for P in LOAD_PRESSURES
    ]
    load = Measurements.from_arrays(*(cat(parts, a) for a in ("pressure", "deflection", "load")))
    inf = synthetic_inflation(t, [0.0, *LOAD_PRESSURES], F_p_of=F_p)
    r = fit(
        load,
        ["EA", "F_p", "K_rT"],
        per_pressure=["F_p"],
        start=t.replace(EA=1e7, K_rT=1e5),
        inflation=inf,
    )
    assert r.success
    assert r.values["EA"] == pytest.approx(1.4e7, rel=1e-4)
    for P in LOAD_PRESSURES:
        assert r.values[f"F_p@{P * 1e-5:g} bar"] == pytest.approx(F_p[P], rel=1e-4)
    assert math.isnan(r.residual_expansion[0])  # 0 bar holds by definition


def test_torsion_round_trip_k_theta_linear_and_the_implied_pre_tension():
    """Torsion at three pressures, 1 % torque noise, load data at two: C and D within
    3 standard errors and 4 %; F_p = C·P·SW (2.1.21) with C's interval."""
    load = load_data(noise=0.01)
    tor = synthetic_torsion(
        TRUE,
        [0.0, 1e5, 2e5],
        ROTATIONS,
        k_theta={P: k_theta(P) for P in (0.0, 1e5, 2e5)},
        noise=0.01,
        seed=3,
    )
    r = fit(load, ["GA"], start=TRUE, k_theta_linear_in_pressure=True, torsion=tor, SW=0.1)
    assert r.success and r.free == ("GA", "K_theta_C", "K_theta_D")
    for label, true in (("K_theta_C", C_TRUE), ("K_theta_D", D_TRUE), ("GA", 1100.0)):
        assert abs(r.values[label] - true) < 3 * r.stderr[label], label
        assert r.values[label] == pytest.approx(true, rel=0.04)
    assert [P for P, _, _ in r.implied_F_p] == [1e5, 2e5, 0.0]
    for P, F_p, (lo, hi) in r.implied_F_p:
        assert F_p == pytest.approx(r.values["K_theta_C"] * P * 0.1, rel=1e-12)
        assert lo <= F_p <= hi
    # torques at the noise level: RMS about 1 % of the RMS torque
    rms_noise = 0.01 * math.sqrt(np.mean(tor.torque**2))
    assert 0.4 < r.rms_torque_Nm / rms_noise < 1.6
    d = r.to_dict()
    assert d["implied_F_p"][1]["F_p"] == pytest.approx(r.implied_F_p[1][1])
    assert d["SW_m"] == 0.1 and len(d["residual_torque_Nm"]) == len(tor)


def test_torsion_at_one_pressure_determines_a_shared_k_theta():
    """Load data at 2 bar only (K_θ barely shows there) and a torsion test: K_θ to 1e-4."""
    t = TRUE.replace(K_theta=7e4)
    load = synthetic_measurements(t, [2e5], DEFLECTIONS)
    only_load = fit(load, ["GA", "K_theta"], start=t.replace(K_theta=4e4))
    assert any("K_theta" in w for w in only_load.warnings), only_load.warnings
    tor = synthetic_torsion(t, [2e5], ROTATIONS)
    r = fit(load, ["GA", "K_theta"], start=t.replace(K_theta=4e4), torsion=tor)
    assert r.values["K_theta"] == pytest.approx(7e4, rel=1e-4)
    assert not any(w.startswith("K_theta") for w in r.warnings), r.warnings


def test_four_tests_noisy_round_trip():
    """The worked example of docs/fit.md: 2 pressures × 6 load points, 6 inflation, 8
    torsion points, 1 % noise; EA, GA, K_rT, C, D within 3 standard errors and 2 %, 3 %,
    5 %, 10 %, 8 % of the truth."""
    load = load_data(noise=0.01)
    inf = synthetic_inflation(TRUE, INFLATION_PRESSURES, noise=0.01, seed=5)
    tor = synthetic_torsion(
        TRUE,
        LOAD_PRESSURES,
        ROTATIONS,
        k_theta={P: k_theta(P) for P in LOAD_PRESSURES},
        noise=0.01,
        seed=6,
    )
    r = fit(
        load,
        ["EA", "GA", "K_rT"],
        start=preset("thesis-2bar"),
        k_theta_linear_in_pressure=True,
        inflation=inf,
        torsion=tor,
    )
    assert r.success and not r.warnings, r.warnings
    for label, true, rel in (
        ("EA", 1.4e7, 0.02),
        ("GA", 1100.0, 0.03),
        ("K_rT", 1.4e5, 0.05),
        ("K_theta_C", C_TRUE, 0.10),
        ("K_theta_D", D_TRUE, 0.08),
    ):
        assert abs(r.values[label] - true) < 3 * r.stderr[label], label
        assert r.values[label] == pytest.approx(true, rel=rel), label
        lo, hi = r.ci95[label]
        assert lo < true < hi, label


def test_bad_combinations_of_tests_and_options():
    load = load_data()
    inf = synthetic_inflation(TRUE, INFLATION_PRESSURES)
    with pytest.raises(FitError, match=r"F_p is fitted per pressure.* inflation data at 0.5 bar"):
        fit(load, ["F_p", "GA"], per_pressure=["F_p"], inflation=inf, start=TRUE)
    tor = synthetic_torsion(TRUE, [3e5], ROTATIONS)
    with pytest.raises(FitError, match=r"K_theta is fitted per pressure.* or fit K_θ = C·P \+ D"):
        fit(load, ["K_theta"], per_pressure=["K_theta"], torsion=tor, start=TRUE)
    with pytest.raises(FitError, match="start F_p = 9500 N/m exceeds P·b = 9145 N/m at the infl"):
        fit(load, ["GA"], inflation=inf, start=TRUE.replace(F_p=9500.0))
    with pytest.raises(FitError, match="inflation must be an InflationMeasurements"):
        fit(load, ["GA"], inflation=tor)
    with pytest.raises(FitError, match="SW = 0 m is out of range"):
        fit(load, ["GA"], SW=0)
    one = synthetic_measurements(TRUE, [2e5], DEFLECTIONS[:4])
    two = synthetic_torsion(TRUE, [1e5, 2e5], ROTATIONS)
    # torsion at a second pressure makes C·P + D possible with load data at one
    r = fit(one, ["GA"], k_theta_linear_in_pressure=True, torsion=two, start=TRUE)
    assert r.free == ("GA", "K_theta_C", "K_theta_D")


def test_from_arrays_checks_the_new_kinds_like_the_readers():
    with pytest.raises(ValueError, match="point 2: expansion_mm = -0.1 must be >= 0"):
        InflationMeasurements.from_arrays([1e5, 2e5], [1e-4, -1e-4])
    with pytest.raises(ValueError, match="point 1: torque_Nm = -5 and rotation_deg = 1"):
        TorsionMeasurements.from_arrays([1e5], [math.radians(1.0)], [-5.0])


EXAMPLE = Path(__file__).resolve().parents[1] / "docs" / "examples" / "four_tests"


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "tire2d_core", "fit", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_cli_on_the_committed_worked_example():
    """docs/examples/four_tests/*.csv (made by docs/examples/four_tests.py with the data of
    test_four_tests_noisy_round_trip): the CLI recovers the truth within 3 standard errors,
    and its table is the committed fit.txt to the digits printed."""
    files = [str(EXAMPLE / "load.csv"), "--inflation", str(EXAMPLE / "inflation.csv")]
    files += ["--torsion", str(EXAMPLE / "torsion.csv")]
    opts = ["--free", "EA", "GA", "K_rT", "--k-theta-linear", "--start", "thesis-2bar"]
    out = _cli(*files, *opts, "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    for label, true in (
        ("EA", 1.4e7),
        ("GA", 1100.0),
        ("K_rT", 1.4e5),
        ("K_theta_C", C_TRUE),
        ("K_theta_D", D_TRUE),
    ):
        assert abs(d["values"][label] - true) < 3 * d["stderr"][label], label
    assert len(d["residual_expansion_m"]) == 6 and len(d["residual_torque_Nm"]) == 8
    assert d["inflation_lines"][0] == 4  # two comment lines and the header
    table = _cli(*files, *opts)
    assert table.returncode == 0, table.stderr
    committed = (EXAMPLE / "fit.txt").read_text().splitlines()
    assert table.stdout.splitlines()[1:6] == committed[1:6]  # the five values ± stderr, CI


def test_cli_bad_test_files_are_one_line_with_exit_code_2(tmp_path):
    load = tmp_path / "load.csv"
    load.write_text(load_data().to_csv())
    bad = tmp_path / "inflation.csv"
    bad.write_text("pressure_bar,expansion_mm\n1,0.2\n2,-0.4\n")
    out = _cli(str(load), "--free", "GA", "--inflation", str(bad))
    assert out.returncode == 2 and out.stderr.strip().count("\n") == 0
    assert "inflation.csv line 3: expansion_mm = -0.4 must be >= 0" in out.stderr
    tor = tmp_path / "torsion.csv"
    tor.write_text("pressure_bar,rotation_deg,torque_Nm\n2,0.01,2\n2,0.02,4\n")
    out = _cli(str(load), "--free", "GA", "--torsion", str(tor))
    assert out.returncode == 2 and "looks like radians" in out.stderr
    out = _cli(str(load), "--free", "GA", "--sw-mm", "-1")
    assert out.returncode == 2 and "--sw-mm" in out.stderr
