"""Issue 22 on the command line: warnings on stderr, strict JSON, validity figures per row."""

from __future__ import annotations

import csv
import io
import json
import math

import pytest

from tire2d_core import TireParams, load_curve, preset, solve
from tire2d_core.cli import main
from tire2d_core.studies.sweep_outputs import DEFAULT_SWEEP_CURVE_DEG

#: The issue's design (a 10 s solve at 16.9° on the issue's machine), SI.
ISSUE = dict(
    EA=204000, EI=22.4, GA=10.5, K_theta=1440000, K_rT=7740000, K_rC=443000,
    F_p=456, P=99300, R=1.33, b=0.196,
)  # fmt: skip
#: The issue's profiled design (EA = 1e5 at 22°: D < 0, θ_S = NaN, negative contact length).
PROFILED = dict(
    EA=1e5, EI=1, GA=10, K_theta=0, K_rT=1e5, K_rC=1.98e6, F_p=0, P=984000, R=1.108, b=0.569
)  # fmt: skip


def _sets(values: dict) -> list[str]:
    return [a for k, v in values.items() for a in ("--set", f"{k}={v}")]


def _run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def _warning_lines(err: str) -> list[str]:
    return [
        line.removeprefix("warning: ") for line in err.splitlines() if line.startswith("warning: ")
    ]


def test_issue_design_at_5_deg_is_warned_in_table_and_json(capsys):
    args = ["solve", *_sets(ISSUE), "--theta-L-deg", "5"]
    sol = solve(TireParams(**ISSUE), 5.0, n_theta=73)
    code, out, err = _run(args, capsys)
    assert code == 0
    lines = _warning_lines(err)
    assert lines == list(sol.warnings) and lines
    assert any(w.startswith("inflation stretches the belt by 12.4 % of R (> 5 %)") for w in lines)
    assert "inflation strain u_r0/R" in out and "12.39" in out
    code, out, err = _run([*args, "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["warnings"] == lines and _warning_lines(err) == lines
    assert data["validity"]["inflation_strain"] == pytest.approx(
        1.33 * (99300 * 0.196 - 456) / 204000
    )
    assert data["assumption_warnings"] == list(sol.assumption_warnings)


def test_profiled_design_at_22_deg_gives_strict_json_with_nulls_and_exit_0(capsys):
    """Issue 22: D = −983 mm, θ_S = NaN, contact length −2319 mm made ``--json`` exit 2
    ("Out of range float values are not JSON compliant"). It is a result, far outside the
    model's assumptions: exit 0, JSON with null for θ_S, and the warnings."""
    code, out, err = _run(["solve", *_sets(PROFILED), "--theta-L-deg", "22", "--json"], capsys)
    assert code == 0, err
    data = json.loads(out)  # strict: json.loads would accept NaN, so check the text too
    assert "NaN" not in out and "Infinity" not in out
    assert data["theta_s_deg"] is None
    assert data["validity"]["theta_s_found"] is False
    assert data["deflection_m"] < 0
    lines = _warning_lines(err)
    assert lines == data["warnings"]
    assert any("θ_S" in w for w in lines)
    assert any("inflation stretches the belt" in w for w in lines)


def test_a_design_inside_the_assumptions_prints_no_warning(capsys):
    code, out, err = _run(["solve", "--preset", "non-pneumatic", "--theta-L-deg", "10"], capsys)
    assert code == 0 and err == ""
    assert "0 warning(s)" in out


def test_curve_csv_and_json_carry_the_figures_per_row(capsys):
    code, out, _ = _run(
        ["curve", "--preset", "non-pneumatic", "--theta-L-deg", "5", "10", "25", "--csv"], capsys
    )
    assert code == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    curve = load_curve(preset("non-pneumatic"), [5.0, 10.0, 25.0])
    for row, v, w in zip(rows, curve.validity, curve.assumption_warnings, strict=True):
        assert float(row["deflection_ratio"]) == pytest.approx(v.deflection_ratio, rel=1e-9)
        assert float(row["rotation_rad"]) == pytest.approx(v.rotation, rel=1e-9)
        assert row["warnings"] == "; ".join(w)
    assert rows[0]["warnings"] == "" and "deflection is" in rows[2]["warnings"]
    code, out, _ = _run(
        ["curve", "--preset", "non-pneumatic", "--theta-L-deg", "5", "25", "--json"], capsys
    )
    data = json.loads(out)
    assert data["warnings"][0] == "" and data["warnings"][1]
    assert data["inflation_strain"] == [0.0, 0.0]


def test_curve_json_has_null_for_a_missing_theta_s(capsys):
    code, out, _ = _run(["curve", *_sets(PROFILED), "--theta-L-deg", "22", "--json"], capsys)
    assert code == 0
    assert "NaN" not in out
    data = json.loads(out)
    assert data["theta_s_deg"] == [None]
    assert any("θ_S" in w for w in data["warnings"][0].split("; "))


def test_sweep_rows_carry_the_figures_and_assumption_warnings(tmp_path, capsys):
    import pyarrow.parquet as pq

    designs = tmp_path / "d.csv"
    designs.write_text("EA,P\n1e7,2e5\n1e8,0\n")
    out = tmp_path / "o.parquet"
    args = ["sweep", "--designs", str(designs), "--base", "non-pneumatic", "--out", str(out)]
    code, text, err = _run([*args, "--no-progress", "--jobs", "1"], capsys)
    assert code == 0, err
    t = pq.read_table(out).to_pydict()
    n_warned = 0
    for i, (ea, P) in enumerate(((1e7, 2e5), (1e8, 0.0))):
        curve = load_curve(preset("non-pneumatic").replace(EA=ea, P=P), DEFAULT_SWEEP_CURVE_DEG)
        assert t["inflation_strain"][i] == pytest.approx(curve.validity[0].inflation_strain)
        assert t["deflection_ratio_max"][i] == pytest.approx(
            max(v.deflection_ratio for v in curve.validity)
        )
        assert t["min_contact_pressure_Pa"][i] == pytest.approx(
            min(v.min_contact_pressure for v in curve.validity)
        )
        warned = [a for a, w in zip(curve.theta_L_deg, curve.assumption_warnings, strict=True) if w]
        n_warned += bool(warned)
        assert bool(t["assumption_warnings"][i]) == bool(warned)
        first = t["first_warned_theta_L_deg"][i]
        assert first == pytest.approx(warned[0]) if warned else math.isnan(first)
    assert "membrane term" in t["assumption_warnings"][0]  # 2 bar on springs
    assert f"{n_warned} outside the model's assumptions" in text
