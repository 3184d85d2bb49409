"""``tire2d sidewall``: the membrane sidewall's bilinear fit, K_θ = C·P + D and their ranges,
against the closed forms of thesis 2.1 and the library; bad input is one line, exit 2."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from tire2d_core.cli.commands import main
from tire2d_core.sidewall import characterize_sidewall, sidewall_summary


def _run(capsys, *args) -> str:
    assert main(["sidewall", *args]) == 0
    return capsys.readouterr().out


def test_json_is_si_under_the_tireparams_names(capsys):
    d = json.loads(_run(capsys, "--pressure-bar", "2", "--json"))
    L, W, P = 0.090, 0.020, 2e5
    F_p = P * (L**2 - 4 * W**2) / (8 * W)  # membrane load at Δ = 0, (2.1.7): 8125 N/m
    assert d["F_p"] == pytest.approx(F_p, rel=1e-14) and F_p == pytest.approx(8125.0)
    ref = characterize_sidewall(P, L, W).fit
    assert d["K_rT"] == pytest.approx(ref.K_rT, rel=1e-12)
    assert d["K_rC"] == pytest.approx(ref.K_rC, rel=1e-12)
    # (2.1.20)-(2.1.21) with SW = L and D = 0: K_θ = F_p / SW
    assert d["K_theta"] == pytest.approx(F_p / L, rel=1e-14)
    assert d["K_theta_C"] == pytest.approx(F_p / (P * L), rel=1e-14)
    assert d["P"] == P
    g = d["geometry"]
    assert (g["L"], g["W"], g["SW"]) == (L, W, L)
    assert g["R0"] == pytest.approx((L**2 + 4 * W**2) / (8 * W), rel=1e-15)
    assert g["arc_length"] == pytest.approx(g["R0"] * g["theta0_rad"], rel=1e-14)
    v = d["validity"]
    assert v["shape_displacement_range_m"][0] == -L
    assert v["zero_load_displacement_m"] == pytest.approx(2 * g["arc_length"] / math.pi - L)
    assert v["fit_displacement_range_m"][0] < v["zero_load_displacement_m"] < 0
    assert d["warnings"] == []


def test_structural_part_and_cord_length(capsys):
    d = json.loads(
        _run(capsys, "--pressure-bar", "1.5", "--D-kPa", "30", "--SW-mm", "120", "--json")
    )
    F_p = 1.5e5 * (0.09**2 - 4 * 0.02**2) / (8 * 0.02)
    assert d["K_theta"] == pytest.approx(F_p / 0.120 + 3e4, rel=1e-14)  # C·P + D
    assert d["K_theta_D"] == 3e4 and d["geometry"]["SW"] == pytest.approx(0.120)


def test_the_fit_scales_with_pressure(capsys):
    """The membrane load is P × a function of the geometry (2.1.6): so is its fit."""
    a = json.loads(_run(capsys, "--pressure-bar", "1", "--json"))
    b = json.loads(_run(capsys, "--pressure-bar", "3", "--json"))
    for k in ("K_rT", "K_rC", "F_p", "K_theta"):
        assert b[k] == pytest.approx(3 * a[k], rel=1e-12), k
    assert b["fit_error"]["relative_rms"] == pytest.approx(a["fit_error"]["relative_rms"])


def test_csv_is_the_membrane_curve_and_the_fit_the_json_reports(capsys):
    rows = list(csv.DictReader(io.StringIO(_run(capsys, "--W-mm", "25", "--csv"))))
    d = json.loads(_run(capsys, "--W-mm", "25", "--json"))
    assert set(rows[0]) == {
        "displacement_mm",
        "membrane_load_N_per_m",
        "bilinear_load_N_per_m",
        "normalized_load_mm",
    }
    x = np.array([float(r["displacement_mm"]) for r in rows]) * 1e-3
    F = np.array([float(r["membrane_load_N_per_m"]) for r in rows])
    B = np.array([float(r["bilinear_load_N_per_m"]) for r in rows])
    np.testing.assert_allclose(
        B,
        d["F_p"] + d["K_rT"] * np.maximum(x, 0) + d["K_rC"] * np.minimum(x, 0),
        rtol=0,
        atol=1e-8 * np.abs(B).max(),  # 10 digits of the CSV, 10 of each x
    )
    np.testing.assert_allclose(
        np.array([float(r["normalized_load_mm"]) for r in rows]) * 1e-3 * 2e5,
        F,
        rtol=0,
        atol=1e-8 * np.abs(F).max(),
    )
    assert d["fit_error"]["rms_N_per_m"] == pytest.approx(np.sqrt(np.mean((B - F) ** 2)), rel=1e-6)
    assert x[0] == pytest.approx(d["validity"]["fit_displacement_range_m"][0], rel=1e-9)


def test_table_and_zero_pressure(capsys):
    out = _run(capsys)
    assert "K_rT" in out and "kPa" in out and "fit error" in out and "valid:" in out
    assert "model notes §9" in out
    d = json.loads(_run(capsys, "--pressure-bar", "0", "--json"))
    assert d["K_rT"] == 0.0 and d["F_p"] == 0.0 and d["fit_error"]["relative_rms"] is None
    assert d["K_theta_C"] == pytest.approx(8125.0 / 2e5 / 0.09)  # C from F_p/P, 0 bar too


def test_a_sidewall_past_a_half_circle_is_flagged():
    s = sidewall_summary(2e5, 0.04, 0.03)
    assert s.F_p < 0 and any("past a half circle" in w for w in s.warnings)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--pressure-bar", "12"], "--pressure-bar 12 is out of range; allowed range: 0 to 10 bar"),
        (["--W-mm", "0"], "--W-mm 0 is out of range; allowed range: > 0 mm"),
        (["--L-mm", "nan"], "--L-mm nan is out of range"),
        (["--D-kPa", "-1"], "--D-kPa -1 is out of range; allowed range: >= 0 kPa"),
        (["--SW-mm", "-5"], "--SW-mm -5 is out of range"),
    ],
)
def test_bad_input_is_one_line_with_exit_code_2(args, message):
    out = subprocess.run(
        [sys.executable, "-m", "tire2d_core", "sidewall", *args],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0 and message in out.stderr, out.stderr
