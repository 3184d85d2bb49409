"""``tire2d modes``: JSON, CSV and table output against the Python API; bad input."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys

import pytest

from tire2d_core import preset
from tire2d_core.cli import main
from tire2d_core.dynamics import campbell, free_modes, loaded_modes, mass_preset


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_json_free_matches_the_api(capsys):
    code, out, _ = _run(
        ["modes", "--rho-A", "4", "--rho-I", "1e-4", "--n-max", "6", "--json"], capsys
    )
    assert code == 0
    data = json.loads(out)
    fm = free_modes(preset("thesis-2bar"), 4.0, 1e-4, n_max=6)
    assert [r["n"] for r in data["free"]] == list(range(7))
    for row, k in zip(data["free"], range(7), strict=True):
        assert row["f_Hz"] == pytest.approx(list(fm.f_Hz[k]), rel=1e-12)
        assert row["f_Hz"] == sorted(row["f_Hz"])
        assert row["branch"] == list(fm.branch[k])
    assert "loaded" not in data and data["rho_A"] == 4.0


def test_json_loaded_and_rolling(capsys):
    m = mass_preset("non-pneumatic")
    code, out, _ = _run(
        [
            "modes",
            "--preset",
            "non-pneumatic",
            "--deflection-mm",
            "10",
            "--elements",
            "90",
            "--modes",
            "6",
            "--speed-kmh",
            "120",
            "--json",
        ],
        capsys,
    )
    assert code == 0
    data = json.loads(out)
    lm = loaded_modes(
        preset("non-pneumatic"), m.rho_A, m.rho_I, deflection=0.01, n_elements=90, n_modes=6
    )
    assert [r["f_Hz"] for r in data["loaded"]] == pytest.approx(list(lm.f_Hz), rel=1e-9)
    assert [r["symmetry"] for r in data["loaded"]] == list(lm.symmetry)
    assert data["loaded_state"]["deflection_m"] == pytest.approx(0.01)
    c = campbell(preset("non-pneumatic"), m.rho_A, m.rho_I, speeds_kmh=[120.0])
    row = data["rolling"]["modes"][3]
    assert row["forward_Hz"] == pytest.approx(list(c.forward[0, 3]), rel=1e-12)
    assert row["backward_Hz"] == pytest.approx(list(c.backward[0, 3]), rel=1e-12)
    assert data["rolling"]["speed_m_per_s"] == pytest.approx(120 / 3.6)


def test_csv_and_table(capsys):
    code, out, _ = _run(["modes", "--n-max", "3", "--csv"], capsys)
    assert code == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 12 and {r["case"] for r in rows} == {"free"}
    m = mass_preset("thesis-2bar")
    fm = free_modes(preset("thesis-2bar"), m.rho_A, m.rho_I, n_max=3)
    assert float(rows[3 * 2]["f_Hz"]) == pytest.approx(fm.f_Hz[2, 0], rel=1e-9)
    code, out, _ = _run(["modes", "--n-max", "2", "--sidewall-tangent", "membrane"], capsys)
    assert code == 0 and "membrane sidewall tangent" in out and "flexural" in out


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--rho-A", "0"], "--rho-A: rho_A = 0 kg/m must be positive"),
        (["--rho-I", "nan"], "--rho-I: rho_I = nan is not a finite number"),
        (["--rho-A", "1e4"], "--rho-A: rho_A = 10000 kg/m is out of range"),
        (["--n-max", "-1"], "--n-max = -1 is out of range"),
        (["--deflection-mm", "900"], "--deflection-mm = 900 is out of range"),
        (["--load-kN", "-2"], "--load-kN = -2 is out of range"),
        (["--theta-L-deg", "45"], "--theta-L-deg = 45 is out of range"),
        (["--speed-kmh", "5000"], "--speed-kmh = 5000 is out of range"),
        (["--speed-kmh", "100", "--hoop-share", "2"], "--hoop-share = 2 is out of range"),
        (["--preset", "thesis-0bar", "--sidewall-tangent", "membrane"], "needs an inflation"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(args, message, capsys):
    code, out, err = _run(["modes", *args], capsys)
    assert code == 2 and out == ""
    assert message in err and err.count("\n") == 1


def test_the_console_script_runs():
    run = subprocess.run(
        [sys.executable, "-m", "tire2d_core", "modes", "--n-max", "1", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["free"][1]["n"] == 1


def test_free_modes_command_loads_no_scipy():
    """Free modes are numpy only: the command answers without the FE's scipy."""
    code = (
        "import sys, io, contextlib\n"
        "from tire2d_core.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert main(['modes', '--json']) == 0\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "[]"
