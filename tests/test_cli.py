"""The ``tire2d`` command line (solve, curve; serve is tested with the dashboard)."""

from __future__ import annotations

import csv
import io
import json
import subprocess
import sys

import pytest

from tire2d_core import preset, solve
from tire2d_core.cli import main

REQUIRED = {
    "theta_s_deg",
    "deflection_m",
    "load_N",
    "load_structural_N",
    "counter_deflection_m",
    "p_star_Pa",
    "contact_length_m",
}


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_solve_json_has_the_documented_keys_and_matches_the_api(capsys):
    code, out, _ = _run(
        ["solve", "--preset", "thesis-2bar", "--theta-L-deg", "10", "--json"], capsys
    )
    assert code == 0
    data = json.loads(out)
    assert REQUIRED <= set(data)
    sol = solve(preset("thesis-2bar"), 10.0)
    assert data["load_N"] == pytest.approx(sol.load, rel=1e-12)
    assert data["deflection_m"] == pytest.approx(0.02414616, abs=5e-9)
    assert data["params"]["EA"] == 1e7


def test_solve_table_is_labelled_in_engineering_units(capsys):
    code, out, _ = _run(["solve", "--theta-L-deg", "10"], capsys)
    assert code == 0
    assert "24.1462 mm" in out and "4.38356 kN" in out and "deg" in out and "bar" in out


def test_params_file_and_set_overrides(tmp_path, capsys):
    f = tmp_path / "p.json"
    f.write_text(json.dumps({"GA": 1600.0, "P": 1e5}))
    code, out, _ = _run(
        ["solve", "--params", str(f), "--set", "EI=12", "--theta-L-deg", "5", "--json"], capsys
    )
    assert code == 0
    data = json.loads(out)
    p = preset("thesis-2bar").replace(GA=1600.0, P=1e5, EI=12.0)
    assert data["load_N"] == pytest.approx(solve(p, 5.0).load, rel=1e-12)


def test_model_options(capsys):
    _, out, _ = _run(["solve", "--linear", "--theta-L-deg", "10", "--json"], capsys)
    assert json.loads(out)["deflection_m"] == pytest.approx(0.02417447, abs=5e-9)
    _, out, _ = _run(
        ["solve", "--preset", "thesis-0bar", "--three-region", "--theta-L-deg", "10", "--json"],
        capsys,
    )
    assert json.loads(out)["counter_deflection_m"] * 1e3 == pytest.approx(0.00907, abs=5e-6)
    _, out, _ = _run(["solve", "--m", "0", "--linear", "--theta-L-deg", "10", "--json"], capsys)
    assert json.loads(out)["m"] == 0


def test_curve_csv_default_40_angles(capsys):
    code, out, _ = _run(["curve", "--csv"], capsys)
    assert code == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert len(rows) == 40
    assert float(rows[0]["theta_L_deg"]) == 0.5 and float(rows[-1]["theta_L_deg"]) == 20.0
    assert {"deflection_m", "load_N", "counter_deflection_m"} <= set(rows[0])
    loads = [float(r["load_N"]) for r in rows]
    assert loads == sorted(loads)


def test_curve_given_angles_json(capsys):
    code, out, _ = _run(["curve", "--theta-L-deg", "5", "10", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["theta_L_deg"] == [5.0, 10.0]
    assert data["load_N"][1] == pytest.approx(solve(preset("thesis-2bar"), 10.0).load)


@pytest.mark.parametrize(
    "args,needle",
    [
        (["solve", "--theta-L-deg", "45"], "theta_L_deg = 45 deg is out of range"),
        (["solve", "--theta-L-deg", "10", "--set", "EA=5"], "EA = 5 N is out of range"),
        (["solve", "--theta-L-deg", "10", "--set", "EA=soft"], "must be a number"),
        (["solve", "--theta-L-deg", "10", "--set", "XX=1"], "unknown parameter 'XX'"),
        (["solve", "--theta-L-deg", "10", "--set", "EA"], "expected NAME=VALUE"),
        (["solve", "--theta-L-deg", "10", "--params", "/nonexistent.json"], "cannot read"),
        (["solve", "--theta-L-deg", "10", "--m", "99"], "m = 99 is out of range"),
        (["solve", "--theta-L-deg", "10", "--set", "K_theta=nan"], "not a finite number"),
    ],
)
def test_bad_input_exit_2_one_line_no_traceback(args, needle, capsys):
    code, out, err = _run(args, capsys)
    assert code == 2
    assert needle in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_bad_json_file(tmp_path, capsys):
    f = tmp_path / "bad.json"
    f.write_text("{not json")
    code, _, err = _run(["solve", "--theta-L-deg", "10", "--params", str(f)], capsys)
    assert code == 2 and "not valid JSON" in err
    f.write_text(json.dumps({"EA": "big"}))
    code, _, err = _run(["solve", "--theta-L-deg", "10", "--params", str(f)], capsys)
    assert code == 2 and "EA must be a number" in err


def test_python_m_and_console_script_entry():
    out = subprocess.run(
        [sys.executable, "-m", "tire2d_core", "solve", "--theta-L-deg", "10", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 0
    assert REQUIRED <= set(json.loads(out.stdout))
    bad = subprocess.run(
        [sys.executable, "-m", "tire2d_core", "solve", "--theta-L-deg", "0"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr


def test_serve_joins_the_parser_through_the_entry_point(capsys):
    """``serve`` is the app's command: it reaches the core's parser only through the
    ``tire2d.commands`` entry point (the core imports nothing of the app)."""
    from importlib.metadata import entry_points

    from tire2d_core.cli.commands import PLUGIN_GROUP

    (serve,) = [ep for ep in entry_points(group=PLUGIN_GROUP) if ep.name == "serve"]
    assert serve.value == "app.serve.server:register"
    with pytest.raises(SystemExit) as e:
        main(["serve", "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    for option in ("--port", "--address", "--allow-websocket-origin", "--show"):
        assert option in out


def test_serve_without_the_dashboard_installed_says_what_to_do(capsys, monkeypatch):
    from tire2d_core.cli import commands as cli_main

    monkeypatch.setattr(cli_main, "_plugins", lambda: [])
    code = main(["serve", "--port", "5006"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("tire2d serve: error: the dashboard is not installed")
    assert "pip install ." in err and len(err.strip().splitlines()) == 1
