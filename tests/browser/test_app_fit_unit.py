"""The "Fit to data" tab without a browser (fast): example data, a synchronous fit, the table
of values, applying to the sidebar, messages for bad input. Not marked ``browser``."""

from __future__ import annotations

import pytest

from app.dashboard import Dashboard
from app.tabs.fit import EXAMPLE_TRUE, example_measurements
from tire2d_core import preset
from tire2d_core.studies.fit import fit


@pytest.fixture
def tab():
    dash = Dashboard(query={})
    dash.__panel__()
    return dash.tab("Fit to data")


def test_example_fit_shows_the_core_result_and_applies(tab):
    tab.use_example()
    assert "30 points at 1, 2, 3 bar" in tab.data_summary.object
    tab.run()
    assert not tab.status.visible, tab.status.object
    api = fit(example_measurements(), ["EI", "GA", "K_rT"], start=preset("thesis-2bar"))
    assert tab.result.values == pytest.approx(api.values, rel=1e-9)
    assert f"data-v='EI'>{api.values['EI']:.4g}<" in tab.result_html.object
    assert len(tab.figs.curves["D"].data["xs"]) == 3
    assert tab.apply_select.value == 2e5  # nearest to the sidebar's 2 bar
    tab.apply()
    values = tab.source.si_values()
    assert values["EI"] == api.values["EI"] and values["P"] == 2e5
    # the fit found the example's true values within a few percent
    assert values["GA"] == pytest.approx(EXAMPLE_TRUE.GA, rel=0.03)


def test_bad_inputs_are_messages(tab):
    tab.run()
    assert tab.status.visible and "no data" in tab.status.object
    tab.set_data(None, "x.csv line 3: load_kN = -1 must be positive")
    assert tab.data_status.visible and tab.run_button.disabled
    tab.use_example()
    tab.rows["EI"].lo.value = 500.0
    tab.rows["EI"].hi.value = 100.0
    tab.run()
    assert "bounds of EI: lower (500 N·m²) must be below upper (100 N·m²)" in tab.status.object
    tab.rows["EI"].lo.value, tab.rows["EI"].hi.value = 0.1, 1000.0
    for n in ("EI", "GA", "K_rT"):
        tab.rows[n].free.value = False
    tab.run()
    assert "no free parameter" in tab.status.object


def test_too_few_points_say_how_many_are_needed(tab):
    """A header and one data row (or too few rows for the ticked unknowns): the upload says
    what is wrong, with the count the fit itself requires (more values than unknowns)."""
    tab.upload.value = {"two.csv": b"pressure_bar,deflection_mm,load_kN\n2,10,2.5\n"}
    assert "</b>: 1 point at 2 bar." in tab.data_summary.object
    assert list(tab.figs.points["D"].data["x"]) == [10.0]  # the points (next tick in a session)
    assert not tab.figs.figs[1].visible  # no counter-deflections
    assert tab.data_status.visible and tab.data_status.alert_type == "warning"
    msg = tab.data_status.object
    assert "gives 1 measured value(s)" in msg and "the 3 unknown(s) ticked now" in msg
    assert "need at least 4" in msg
    tab.run()  # the fit refuses the same data with the same count
    assert "1 measured value(s) cannot determine 3 unknown(s)" in tab.status.object
    # enough values for the ticked unknowns: no warning, and the fit runs
    tab.upload.value = {
        "four.csv": b"pressure_bar,deflection_mm,load_kN\n2,5,1.2\n2,10,2.5\n2,15,3.9\n2,20,5.4\n"
    }
    assert "4 points at 2 bar" in tab.data_summary.object
    assert not tab.data_status.visible, tab.data_status.object
    # one value per pressure for a per-pressure unknown: 2 pressures make EI two unknowns
    tab.rows["EI"].per_pressure.value = True
    tab.upload.value = {
        "2p.csv": b"pressure_bar,deflection_mm,load_kN\n1,10,1.5\n1,20,3.2\n2,10,2.5\n2,20,5.2\n"
    }
    assert "the 4 unknown(s) ticked now need at least 5" in tab.data_status.object
    tab.run()
    assert "4 measured value(s) cannot determine 4 unknown(s)" in tab.status.object
    # a bad file is still an error (red), not the warning
    tab.upload.value = {"bad.csv": b"pressure_bar,deflection_mm,load_kN\n2,10,-1\n"}
    assert tab.data_status.visible and tab.data_status.alert_type == "danger"
