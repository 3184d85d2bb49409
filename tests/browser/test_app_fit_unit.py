"""The "Fit to data" tab without a browser (fast): example data, a synchronous fit, the table
of values, applying to the sidebar, messages for bad input. Not marked ``browser``."""

from __future__ import annotations

import pytest

from app.dashboard import Dashboard
from app.fit_tab import EXAMPLE_TRUE, example_measurements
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
