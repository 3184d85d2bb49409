"""The dashboard object without a browser (fast): the units selector (the sidebar and every
tab, the messages, the report) and the prescribed input (θ_L, deflection or load). Not marked
``browser``."""

from __future__ import annotations

import csv
import html as htmllib
import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from app.dashboard import Dashboard
from app.design import reachable_range
from app.units import INCH, LBF, PSI, error_text
from tire2d_core import preset, solve
from tire2d_core.errors import ConvergenceError, OutOfRangeError
from tire2d_core.model.params import parameter_specs
from tire2d_core.sidewall import sidewall_summary
from tire2d_core.studies.sensitivity import parameter_sweep


def _snapshot(d: Dashboard):
    """Everything that defines the design and what was solved, in SI."""
    st = d.state
    design, sol, curve = d.design.last_result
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
    c = d.sidebar.controls
    # the boxes show 5 significant digits in US units (2 bar = 29.0075 psi, 10 MN =
    # 2 248 089 lbf, 326.3 mm = 12.8465 in); the state keeps the SI values
    assert c["P"].input.title == "P [psi]" and c["P"].input.value == 29.008
    assert abs(29.008 - 2e5 / PSI) < 5e-4
    assert c["EA"].input.title == "EA [lbf]" and c["EA"].input.value == 2248100.0
    assert abs(2248100.0 - 1e7 / LBF) < 50
    assert c["EI"].input.title == "EI [lbf·in²]" and c["K_theta"].input.title == "K_θ [psi]"
    assert c["R"].input.value == 12.846 and abs(12.846 - 0.3263 / INCH) < 5e-4
    assert (d.state.P, d.state.EA, d.state.R) == (2e5, 1e7, 0.3263)
    assert c["R"].slider.start == pytest.approx(0.1 / INCH)  # the range converts too
    assert d.plots.fig_curve_D.yaxis[0].axis_label == "vertical load F [lbf]"
    assert d.plots.fig_curve_D.xaxis[0].axis_label.endswith("[in]")
    assert d.plots.fig_pressure.yaxis[0].axis_label == "contact pressure [psi]"
    assert d.plots.fig_M.yaxis[0].axis_label == "moment M [lbf·in]"
    sol = solve(preset("thesis-2bar"), 10.0)
    assert d.plots.point.data["F"][0] == pytest.approx(sol.load / LBF, rel=1e-12)
    assert "data-q='load_unit'>lbf<" in d.design.card.object and "psi" in d.design.card.object
    assert "985.5" in d.design.card.object  # 4383.56 N in lbf
    assert "| psi | 0 – 145" in d.design.teaching_text.object  # P's range 0–10 bar in psi
    fields = next(csv.reader(d.downloads.fields_csv()))
    assert {"u_r_in", "N_lbf", "M_lbf_in", "pressure_psi", "curvature_1_per_in"} <= set(fields)
    rows = list(csv.DictReader(d.downloads.curve_csv()))
    assert float(rows[19]["load_lbf"]) == pytest.approx(sol.load / LBF, rel=1e-9)  # 10°
    data = json.loads(d.downloads.design_json().getvalue())  # the JSON stays SI
    assert data["units"] == "SI" and data["results"]["load_N"] == pytest.approx(sol.load)
    assert d.query()["units"] == "us"


def test_si_downloads_keep_their_columns():
    d = Dashboard(query={})
    assert next(csv.reader(d.downloads.fields_csv()))[:6] == [
        "theta_rad",
        "theta_deg",
        "u_r_m",
        "u_theta_m",
        "phi_rad",
        "N_N",
    ]
    assert "M_Nm" in next(csv.reader(d.downloads.fields_csv()))
    assert next(csv.reader(d.downloads.curve_csv()))[1:3] == ["deflection_m", "load_N"]


def test_typing_in_us_units_sets_si():
    d = Dashboard(query={"units": "us"})
    d.sidebar.controls["P"].input.value = 30.0  # psi
    assert d.state.P == pytest.approx(30 * PSI, rel=1e-11)
    assert d.design.last_result[0].params.P == d.state.P


def test_prescribed_load_round_trip_and_switch_keeps_the_design():
    d = Dashboard(query={})
    sol10 = d.design.last_result[1]
    d.state.prescribe = "load"  # starts at the load shown: θ_L stays 10°
    assert d.state.load == sol10.load
    assert d.design.last_result[0].theta_L_deg == pytest.approx(10.0, rel=1e-9)
    assert d.sidebar.prescribed_controls["load"].panel.visible
    assert not d.sidebar.prescribed_controls["theta_L"].panel.visible
    d.sidebar.prescribed_controls["load"].input.value = 5.0  # kN
    design, sol, _ = d.design.last_result
    assert d.state.load == 5000.0 and sol.load == pytest.approx(5000.0, rel=1e-9)
    assert design.theta_L_deg == pytest.approx(solve(preset("thesis-2bar"), load=5e3).theta_L_deg)
    assert (
        "Reachable for this design" in d.sidebar.reach_note.text
        and "13.58" in d.sidebar.reach_note.text
    )
    q = d.query()
    assert q["prescribe"] == "load" and float(q["load"]) == 5000.0
    assert Dashboard(query=q).design.last_result[0] == design
    d.state.prescribe = "deflection"
    assert d.state.deflection == sol.deflection
    assert d.design.last_result[1].load == pytest.approx(5000.0, rel=1e-9)
    d.state.prescribe = "theta_L"
    assert d.state.theta_L_deg == pytest.approx(design.theta_L_deg, rel=1e-12)


def test_unreachable_load_is_reported_with_the_range():
    d = Dashboard(query={"prescribe": "load"})
    good = d.design.last_result
    d.state.load = 1e6
    assert d.design.status.alert_type == "danger"
    assert "out of reach" in d.design.status.object and "13.58 kN" in d.design.status.object
    assert d.design.last_result is good


def test_bad_prescribed_query_is_reported():
    d = Dashboard(query={"prescribe": "load", "load": "1e9"})
    assert (
        "out of reach" in d.design.status.object
        and "prescribing θ_L instead" in d.design.status.object
    )
    assert d.state.prescribe == "theta_L" and d.design.last_result is not None
    d = Dashboard(query={"prescribe": "force", "deflection": "-1", "units": "metric"})
    for part in ("prescribe='force'", "deflection='-1'", "units='metric'"):
        assert part in d.design.status.object


def test_pins_diff_in_us_units():
    d = Dashboard(query={"units": "us"})
    d.design.pin()
    d.state.GA = 1600.0
    label = next(item.label.value for item in d.plots.pin_items[0] if item.visible)
    assert "GA = 180 (now 360) lbf" in label
    assert {s.name for s in parameter_specs()} <= set(d.sidebar.controls)


# ------------------------------------------------------------------------- the other tabs
def _tab(d: Dashboard, title: str):
    d.__panel__()
    d.tabs.active = d.tab_index(title)
    return d.tab(title)


def test_sensitivity_tab_in_us_units_same_study():
    d = Dashboard(query={"units": "us"})
    tab = _tab(d, "Sensitivity")
    sweep = parameter_sweep(preset("thesis-2bar"), "GA")
    data = tab.sweep_figs.lines.data
    for k, curve in enumerate(sweep.curves):
        assert np.allclose(data["F"][k], curve.load / LBF, rtol=1e-12)
        assert np.allclose(data["D"][k], curve.deflection / INCH, rtol=1e-12)
    fig = tab.sweep_figs.figs[0]
    assert fig.xaxis[0].axis_label.endswith("[in]") and fig.yaxis[0].axis_label.endswith("[lbf]")
    assert "GA ×0.5 = 89.92 lbf" in data["label"]  # 400 N
    assert "Belt shear stiffness (GA) [lbf]" in tab.name_select.options
    assert tab.d_input.label == "Deflection D for the tornado [in]"
    sol = solve(preset("thesis-2bar"), 10.0)
    assert f"tornado at D = {sol.deflection / INCH:.4g} in" in tab.caption.object
    assert tab.tornado.fig.title.text.endswith(f"at D = {sol.deflection / INCH:.3g} in")
    n, key, bars = tab.compute_count, tab._shown_key, dict(tab.tornado.bars.data)
    d.state.units = "si"  # the same study, only shown in mm, kN: nothing recomputed
    assert tab.compute_count == n and tab._shown_key == key
    assert tab.tornado.bars.data == bars
    assert np.allclose(tab.sweep_figs.lines.data["F"][0], sweep.curves[0].load * 1e-3)
    assert tab.d_input.label == "Deflection D for the tornado [mm]"
    d.state.units = "us"
    tab.d_input.value = 1.0  # in
    assert tab._shown_key[3] == 0.0254  # exactly 25.4 mm, in SI
    tab.d_input.value = 30.0
    assert "= 30 in is beyond what this design reaches at θ_L = 30°" in tab.status.object
    assert " mm" not in tab.status.object
    d.state.units = "si"  # the message again, in mm
    assert "= 762 mm is beyond what this design reaches" in tab.status.object


def test_sidewall_tab_in_us_units_same_sidewall():
    d = Dashboard(query={"units": "us"})
    tab = _tab(d, "Sidewall")
    s = tab.summary
    ref = sidewall_summary(2e5)  # the reference sidewall, 90 mm and 20 mm, at 2 bar
    assert (s.P, s.L, s.W, s.K_rT, s.F_p) == (ref.P, ref.L, ref.W, ref.K_rT, ref.F_p)
    assert tab.L_input.label == "Chord L [in]" and tab.L_input.value == 3.5433  # 90 mm
    assert tab.P_input.label == "Pressure P [psi]" and tab.P_input.value == 29.008
    assert tab.D_input.label == "Structural K_θ part D [psi]"
    html = tab.numbers.object
    assert f"data-q='K_rT' style='text-align:right'><b>{s.K_rT / PSI:.5g}</b>" in html
    assert "data-q='K_rT_unit'>psi<" in html and "data-q='F_p_unit'>lbf/in<" in html
    F_p = float(html.split("data-q='F_p' style='text-align:right'><b>")[1].split("<")[0])
    assert F_p == pytest.approx(s.F_p * INCH / LBF, rel=1e-4)  # 8.125 kN/m in lbf/in
    figs = tab.figs
    assert figs.load.yaxis[0].axis_label == "sidewall load F = −q_r·b [lbf/in] (tension +)"
    assert figs.shape.xaxis[0].axis_label == "axial bulge [in]"
    assert np.allclose(figs.curve.data["F"], s.characterization.load * INCH / LBF, rtol=1e-12)
    n = tab.compute_count
    d.state.units = "si"
    assert tab.summary is s and tab.compute_count == n  # switching recomputes nothing
    assert tab.L_input.value == 90.0 and "data-q='K_rT_unit'>kPa<" in tab.numbers.object
    d.state.units = "us"
    tab.P_input.value = 30.0  # psi: the exact SI pressure
    assert tab.summary.P == pytest.approx(30 * PSI, rel=1e-11)
    tab.P_input.value = 200.0
    assert "Pressure P = 200.0 psi is out of range; allowed: 0 … 145 psi" in tab.status.object


def test_fit_tab_in_us_units_same_fit():
    d = Dashboard(query={"units": "us"})
    tab = _tab(d, "Fit to data")
    tab.use_example()
    assert "30 points at 14.5, 29.01, 43.51 psi" in tab.data_summary.object
    assert (
        "<th>load [lbf]</th>" in tab.table.object and "<th>pressure [psi]</th>" in tab.table.object
    )
    row = tab.rows["EI"]
    assert row.lo.label == "lower [lbf·in²]" and row.hi.value == 348450.0  # 1000 N·m²
    assert tab.rows["K_theta_D"].lo.label == "lower [psi]"
    tab.run()
    r = tab.result
    assert f"data-v='EI'>{r.values['EI'] / (LBF * INCH**2):.4g}<" in tab.result_html.object
    assert "data-u='GA'>lbf<" in tab.result_html.object
    assert f"<b data-q='rms'>{r.rms_load_N / LBF:.4g}</b> lbf" in tab.result_html.object
    assert list(tab.apply_select.options) == ["14.5 psi", "29.01 psi", "43.51 psi"]
    fig = tab.figs.figs[0]
    assert fig.yaxis[0].axis_label == "vertical load F [lbf]"
    pts = tab.figs.points["D"].data
    assert np.allclose(pts["F"], tab.data.load / LBF, rtol=1e-12)
    d.state.units = "si"
    assert tab.result is r and row.hi.value == 1000.0  # the bounds stay (held in SI)
    assert f"data-v='EI'>{r.values['EI']:.4g}<" in tab.result_html.object
    assert tab.apply_select.value == 2e5  # the choice stays
    assert row.bounds_si() == (0.1, 1000.0)


def test_design_space_in_us_units(small_sweep):
    path, _ = small_sweep
    d = Dashboard(query={"units": "us"})
    view = _tab(d, "Design space")
    assert view.load_path(path)
    view.x_select.value, view.logx.value = "P", False
    table = pq.read_table(path).to_pydict()
    assert np.allclose(view.points.data["x"], np.array(table["P"]) / PSI)
    ys = np.array(view.points.data["y"])
    assert np.allclose(ys, np.array(table["load_N_at_D_0.01m"]) / LBF, equal_nan=True)
    assert view.figure.xaxis[0].axis_label.text == "Inflation pressure P [psi]"
    assert view.figure.yaxis[0].axis_label.text == "Load at D = 0.3937 in [lbf]"  # 10 mm
    d.state.units = "si"
    assert view.x_select.value == "P"  # the axes chosen stay
    assert view.figure.yaxis[0].axis_label.text == "Load at D = 10 mm [kN]"
    assert np.allclose(view.points.data["x"], np.array(table["P"]) * 1e-5)


def test_fe_check_boxes_in_us_units():
    d = Dashboard(query={"units": "us"})
    check = d.fe_check
    assert check.L_mm.label == "sidewall chord L [in]" and check.L_mm.value == 3.5433
    before = check.choice()
    d.state.units = "si"
    assert check.choice() == before and check.L_mm.value == 90.0


def test_switching_with_every_tab_built_keeps_the_design():
    d = Dashboard(query={"preset": "thesis-0bar", "GA": "1234.5"})
    for title in ("Sensitivity", "Fit to data", "Design space", "Sidewall"):
        _tab(d, title)
    before = _snapshot(d)
    d.state.units = "us"
    d.state.units = "si"
    assert _snapshot(d) == before


# ------------------------------------------------------------------------- messages
def test_core_range_errors_in_us_units_si_text_unchanged():
    d = Dashboard(query={"units": "us"})
    d.state.GA = 1e9
    assert "GA = 2.2481e+08 lbf is out of range; allowed range 2.2481 lbf to 22481 lbf" in (
        d.design.status.object
    )
    d.state.units = "si"
    assert "GA = 1e+09 N is out of range; allowed range [10, 100000] N" in d.design.status.object
    d = Dashboard(query={"units": "us", "prescribe": "load"})
    d.state.load = 1e6
    lo, hi = reachable_range(preset("thesis-2bar"), "load", None, True, "bilinear")
    text = f"load = 2.2481e+05 lbf is out of reach; θ_L from 0.5° to 30° gives {lo / LBF:.5g}"
    assert (
        text in d.design.status.object
        and f"to {hi / LBF:.5g} lbf for this design" in d.design.status.object
    )
    with pytest.raises(OutOfRangeError) as info:  # the CLI's and the API's text: SI
        solve(preset("thesis-2bar"), load=1e6)
    assert "(1000 kN) is out of reach" in str(info.value)
    assert (info.value.low, info.value.high) == pytest.approx((lo, hi), rel=1e-9)
    e = info.value
    assert error_text(e, "si") == str(e)
    d.sidebar.prescribed_controls["load"].input.value = 0.0  # lbf
    assert "load = 0 lbf is out of range; allowed range > 0 lbf" in d.design.status.object


def test_report_in_us_units():
    d = Dashboard(query={"units": "us"})
    d.state.EI = 9.0
    text = htmllib.unescape(d.downloads.report().read())
    sol = d.design.last_result[1]
    assert "Units: in, lbf, psi, deg." in text
    assert f"EI = {9.0 / (LBF * INCH**2):.0f} lbf·in² (preset" in text  # 3136 lbf·in²
    assert f"{sol.load / LBF:.1f}" in text and "lbf" in text
    assert "vertical load F [lbf]" in text  # the figures' axes


def test_a_frame_that_cannot_be_drawn_ends_the_play(monkeypatch):
    import app.tabs.design as design_tab

    d = Dashboard(query={})
    real = design_tab.cached_solve

    def failing(params, theta_L_deg, *args):
        if theta_L_deg > 10.0:
            raise ConvergenceError(f"no solution at θ_L = {theta_L_deg}° (test)")
        return real(params, theta_L_deg, *args)

    monkeypatch.setattr(design_tab, "cached_solve", failing)
    d.player.play()
    assert d.player.button.label == "⏸ Pause"
    d.player.step()  # 10.5°: cannot be drawn
    assert "did not converge" in d.design.status.object
    assert not d.player.playing and d.player.button.label == "▶ Play θ_L"
