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


@pytest.mark.parametrize(
    "args, text",
    [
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
