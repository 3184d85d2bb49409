"""``tire2d fe`` and ``tire2d fe-curve`` through the real command (subprocess)."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys

import pytest

from tire2d_core import preset
from tire2d_core.fe import fe_solve


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "tire2d_core", *args], capture_output=True, text=True, timeout=120
    )


def test_fe_json_has_the_issue_fields_and_matches_the_api():
    r = run(
        "fe", "--preset", "non-pneumatic", "--deflection-mm", "20", "--elements", "180", "--json"
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    ref = fe_solve(preset("non-pneumatic"), 0.02, n_elements=180)
    assert out["load_N"] == pytest.approx(ref.load, rel=1e-12)
    assert out["counter_deflection_m"] == pytest.approx(ref.counter_deflection, rel=1e-12)
    assert out["contact_length_m"] == pytest.approx(ref.contact_length, rel=1e-12)
    assert out["linear"] is False and out["params"]["K_theta"] == 0.0


def test_fe_linear_params_file_and_table(tmp_path):
    f = tmp_path / "design.json"
    f.write_text(json.dumps({"GA": 1600.0}))
    r = run("fe", "--params", str(f), "--deflection-mm", "10", "--linear", "--elements", "180")
    assert r.returncode == 0, r.stderr
    assert "FE, linear" in r.stdout and "load F" in r.stdout and "kN" in r.stdout
    ref = fe_solve(preset("thesis-2bar").replace(GA=1600.0), 0.01, linear=True, n_elements=180)
    line = next(ln for ln in r.stdout.splitlines() if ln.startswith("load F"))
    assert float(line.split()[2]) == pytest.approx(ref.load * 1e-3, abs=1e-5)


def test_fe_curve_csv():
    r = run(
        "fe-curve",
        "--preset",
        "thesis-0bar",
        "--deflection-mm",
        "4",
        "8",
        "--elements",
        "120",
        "--csv",
    )
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    assert [float(x["deflection_m"]) for x in rows] == pytest.approx([0.004, 0.008])
    assert float(rows[1]["load_N"]) > float(rows[0]["load_N"]) > 0.0
    assert {"load_N", "counter_deflection_m", "contact_length_m"} <= set(rows[0])


def test_fe_membrane_json_matches_the_api():
    r = run(
        "fe", "--deflection-mm", "15", "--elements", "90", "--sidewall", "membrane",
        "--sidewall-L-mm", "80", "--sidewall-W-mm", "18", "--sidewalls", "1", "--json",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    ref = fe_solve(
        preset("thesis-2bar"), 0.015, n_elements=90, sidewall="membrane",
        sidewall_L=0.08, sidewall_W=0.018, sidewalls=1,
    )  # fmt: skip
    assert out["load_N"] == pytest.approx(ref.load, rel=1e-12)
    assert out["sidewall"] == "membrane" and out["sidewalls"] == 1
    assert out["sidewall_L_m"] == pytest.approx(0.08) and out["sidewall_W_m"] == pytest.approx(
        0.018
    )
    assert out["sidewall_F_p_N_per_m"] == pytest.approx(2e5 * (0.08**2 - 4 * 0.018**2) / 0.144)


def test_fe_curve_membrane_table_and_csv():
    r = run("fe", "--deflection-mm", "10", "--elements", "90", "--sidewall", "membrane")
    assert r.returncode == 0, r.stderr
    assert "membrane sidewall (2 sidewalls, L = 90 mm, W = 20 mm)" in r.stdout
    assert "16250 N/m" in r.stdout
    r = run("fe-curve", "--deflection-mm", "5", "10", "--elements", "90", "--sidewall", "membrane")
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    two = fe_solve(preset("thesis-2bar"), 0.01, n_elements=90, sidewall="membrane")
    assert float(rows[1]["load_N"]) == pytest.approx(two.load, rel=1e-9)


@pytest.mark.parametrize(
    "args, text",
    [
        (
            ("fe", "--deflection-mm", "5", "--sidewall", "membrane", "--sidewall-W-mm", "0"),
            "--sidewall-W-mm = 0 mm is out of range; allowed range (0, 45) mm",
        ),
        (
            ("fe", "--deflection-mm", "5", "--sidewall", "membrane", "--sidewall-W-mm", "50"),
            "--sidewall-W-mm = 50 mm is out of range; allowed range (0, 45) mm (0 < W < L/2",
        ),
        (
            ("fe", "--deflection-mm", "5", "--sidewall", "membrane", "--sidewall-L-mm", "-4"),
            "--sidewall-L-mm = -4 mm is out of range; allowed range (0, 326.3) mm",
        ),
        (
            ("fe-curve", "--sidewall", "membrane", "--sidewalls", "3"),
            "--sidewalls = 3 is out of range; allowed 1 or 2",
        ),
        (
            ("fe", "--preset", "thesis-0bar", "--deflection-mm", "5", "--sidewall", "membrane"),
            "P = 0 Pa: the membrane sidewall needs an inflation pressure P > 0",
        ),
        (
            tuple(
                "fe --deflection-mm 50 --elements 90 --sidewall membrane "
                "--sidewall-L-mm 30 --sidewall-W-mm 5".split()
            ),
            "deflection = 0.05 m is beyond what the membrane sidewall",
        ),
        (
            ("fe", "--deflection-mm", "-1"),
            "--deflection-mm = -1 is out of range; allowed range (0, 81.575] mm",
        ),
        (("fe", "--deflection-mm", "200"), "--deflection-mm = 200 is out of range"),
        (
            ("fe-curve", "--preset", "non-pneumatic", "--deflection-mm", "5", "60"),
            "--deflection-mm = 60 is out of range; allowed range (0, 50] mm",
        ),
        (("fe", "--deflection-mm", "5", "--elements", "2"), "n_elements = 2 is out of range"),
        (("fe", "--deflection-mm", "5", "--set", "GA=-3"), "GA = -3 N is out of range"),
    ],
)
def test_bad_input_exits_2_with_one_line(args, text):
    r = run(*args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and text in lines[0], r.stderr
    assert "Traceback" not in r.stderr
