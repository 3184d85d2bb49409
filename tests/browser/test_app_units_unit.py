"""The dashboard object without a browser (fast): the units selector and the prescribed input
(θ_L, deflection or load). Not marked ``browser``."""

from __future__ import annotations

import csv
import json

import pytest

from app.dashboard import Dashboard
from app.units import INCH, LBF, PSI
from tire2d_core import preset, solve
from tire2d_core.model.params import parameter_specs


def _snapshot(d: Dashboard):
    """Everything that defines the design and what was solved, in SI."""
    st = d.state
    design, sol, curve = d.last_result
    return (
        st.si_values(),
        st.theta_L_deg,
        st.load,
        st.deflection,
        design,
        sol.scalars(),
        curve.load.tolist(),
    )


@pytest.mark.parametrize("prescribe", ["theta_L", "load", "deflection"])
def test_switching_units_never_changes_the_design(prescribe):
    d = Dashboard(query={"preset": "thesis-0bar", "GA": "1234.5", "prescribe": prescribe})
    before = _snapshot(d)
    d.state.units = "us"
    assert _snapshot(d) == before
    d.state.units = "si"
    assert _snapshot(d) == before


def test_us_units_in_widgets_plots_card_teaching_and_csv():
    d = Dashboard(query={"units": "us"})
    c = d.controls
    # the boxes show 5 significant digits in US units (2 bar = 29.0075 psi, 10 MN =
    # 2 248 089 lbf, 326.3 mm = 12.8465 in); the state keeps the SI values
    assert c["P"].input.label == "P [psi]" and c["P"].input.value == 29.008
    assert abs(29.008 - 2e5 / PSI) < 5e-4
    assert c["EA"].input.label == "EA [lbf]" and c["EA"].input.value == 2248100.0
    assert abs(2248100.0 - 1e7 / LBF) < 50
    assert c["EI"].input.label == "EI [lbf·in²]" and c["K_theta"].input.label == "K_θ [psi]"
    assert c["R"].input.value == 12.846 and abs(12.846 - 0.3263 / INCH) < 5e-4
    assert (d.state.P, d.state.EA, d.state.R) == (2e5, 1e7, 0.3263)
    assert c["R"].slider.start == pytest.approx(0.1 / INCH)  # the range converts too
    assert d.plots.fig_curve_D.yaxis[0].axis_label == "vertical load F [lbf]"
    assert d.plots.fig_curve_D.xaxis[0].axis_label.endswith("[in]")
    assert d.plots.fig_pressure.yaxis[0].axis_label == "contact pressure [psi]"
    assert d.plots.fig_M.yaxis[0].axis_label == "moment M [lbf·in]"
    sol = solve(preset("thesis-2bar"), 10.0)
    assert d.plots.point.data["F"][0] == pytest.approx(sol.load / LBF, rel=1e-12)
    assert "data-q='load_unit'>lbf<" in d.card.object and "psi" in d.card.object
    assert "985.5" in d.card.object  # 4383.56 N in lbf
    assert "| psi | 0 – 145" in d.teaching_text.object  # P's range 0–10 bar in psi
    fields = next(csv.reader(d.fields_csv()))
    assert {"u_r_in", "N_lbf", "M_lbf_in", "pressure_psi", "curvature_1_per_in"} <= set(fields)
    rows = list(csv.DictReader(d.curve_csv()))
    assert float(rows[19]["load_lbf"]) == pytest.approx(sol.load / LBF, rel=1e-9)  # 10°
    data = json.loads(d.design_json().getvalue())  # the JSON stays SI
    assert data["units"] == "SI" and data["results"]["load_N"] == pytest.approx(sol.load)
    assert d.query()["units"] == "us"


def test_si_downloads_keep_their_columns():
    d = Dashboard(query={})
    assert next(csv.reader(d.fields_csv()))[:6] == [
        "theta_rad",
        "theta_deg",
        "u_r_m",
        "u_theta_m",
        "phi_rad",
        "N_N",
    ]
    assert "M_Nm" in next(csv.reader(d.fields_csv()))
    assert next(csv.reader(d.curve_csv()))[1:3] == ["deflection_m", "load_N"]


def test_typing_in_us_units_sets_si():
    d = Dashboard(query={"units": "us"})
    d.controls["P"].input.value = 30.0  # psi
    assert d.state.P == pytest.approx(30 * PSI, rel=1e-11)
    assert d.last_result[0].params.P == d.state.P


def test_prescribed_load_round_trip_and_switch_keeps_the_design():
    d = Dashboard(query={})
    sol10 = d.last_result[1]
    d.state.prescribe = "load"  # starts at the load shown: θ_L stays 10°
    assert d.state.load == sol10.load
    assert d.last_result[0].theta_L_deg == pytest.approx(10.0, rel=1e-9)
    assert d.prescribed_controls["load"].panel.visible
    assert not d.prescribed_controls["theta_L"].panel.visible
    d.prescribed_controls["load"].input.value = 5.0  # kN
    design, sol, _ = d.last_result
    assert d.state.load == 5000.0 and sol.load == pytest.approx(5000.0, rel=1e-9)
    assert design.theta_L_deg == pytest.approx(solve(preset("thesis-2bar"), load=5e3).theta_L_deg)
    assert "Reachable for this design" in d.reach_note.object and "13.58" in d.reach_note.object
    q = d.query()
    assert q["prescribe"] == "load" and float(q["load"]) == 5000.0
    assert Dashboard(query=q).last_result[0] == design
    d.state.prescribe = "deflection"
    assert d.state.deflection == sol.deflection
    assert d.last_result[1].load == pytest.approx(5000.0, rel=1e-9)
    d.state.prescribe = "theta_L"
    assert d.state.theta_L_deg == pytest.approx(design.theta_L_deg, rel=1e-12)


def test_unreachable_load_is_reported_with_the_range():
    d = Dashboard(query={"prescribe": "load"})
    good = d.last_result
    d.state.load = 1e6
    assert d.status.alert_type == "danger"
    assert "out of reach" in d.status.object and "13.58 kN" in d.status.object
    assert d.last_result is good


def test_bad_prescribed_query_is_reported():
    d = Dashboard(query={"prescribe": "load", "load": "1e9"})
    assert "out of reach" in d.status.object and "prescribing θ_L instead" in d.status.object
    assert d.state.prescribe == "theta_L" and d.last_result is not None
    d = Dashboard(query={"prescribe": "force", "deflection": "-1", "units": "metric"})
    for part in ("prescribe='force'", "deflection='-1'", "units='metric'"):
        assert part in d.status.object


def test_pins_diff_in_us_units():
    d = Dashboard(query={"units": "us"})
    d.pin()
    d.state.GA = 1600.0
    label = next(item.label.value for item in d.plots.pin_items[0] if item.visible)
    assert "GA = 180 (now 360) lbf" in label
    assert {s.name for s in parameter_specs()} <= set(d.controls)
