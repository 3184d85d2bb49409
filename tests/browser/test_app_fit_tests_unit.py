"""The "Fit to data" tab with the inflation and torsion tests, without a browser (fast): the
example tests, a synchronous fit that uses them (the core's result), the tests' figures, a
bad test file named by its line, removing a file. Not marked ``browser``."""

from __future__ import annotations

import types

import numpy as np
import pytest

from app.dashboard import Dashboard
from app.tabs.fit import EXAMPLE_TRUE, example_inflation, example_measurements, example_torsion
from tire2d_core import preset
from tire2d_core.studies.fit import fit


@pytest.fixture
def tab():
    dash = Dashboard(query={})
    dash.__panel__()
    return dash.tab("Fit to data")


def test_example_tests_fit_is_the_cores_and_is_drawn(tab):
    tab.use_example()
    tab.use_example_tests()
    assert "6 inflation points" in tab.tests_summary.object
    assert "12 torsion points at 1, 2, 3 bar" in tab.tests_summary.object
    assert tab.test_figs.inflation_fig.visible and tab.test_figs.torsion_fig.visible
    tab.rows["EA"].free.value = True
    tab.rows["K_theta"].free.value = True
    tab.run()
    assert not tab.status.visible, tab.status.object
    api = fit(
        example_measurements(),
        ["EA", "EI", "GA", "K_theta", "K_rT"],
        start=preset("thesis-2bar"),
        inflation=example_inflation(),
        torsion=example_torsion(),
    )
    assert tab.result.values == pytest.approx(api.values, rel=1e-9)
    assert tab.result.values["EA"] == pytest.approx(EXAMPLE_TRUE.EA, rel=0.02)
    assert tab.result.values["K_theta"] == pytest.approx(EXAMPLE_TRUE.K_theta, rel=0.02)
    assert "expansion" in tab.result_html.object and "torque" in tab.result_html.object
    model = tab.test_figs.inflation_model.data
    assert model["P"][0] == 0.0 and len(model["P"]) == 7
    np.testing.assert_allclose(
        np.sort(model["u"][1:]), np.sort(api.model_expansion * 1e3), rtol=1e-9
    )
    assert len(tab.test_figs.torsion_model.data["xs"]) == 3


def test_k_theta_linear_shows_the_implied_pre_tension(tab):
    tab.use_example()
    tab.use_example_tests()
    tab.k_linear.value = True
    tab.run()
    assert not tab.status.visible, tab.status.object
    assert tab.result.implied_F_p and "F_p implied by C at 1 bar" in tab.result_html.object


def test_bad_test_file_is_a_message_and_a_removed_file_is_dropped(tab):
    tab.use_example_tests()
    bad = {"torsion.csv": b"pressure_bar,rotation_deg,torque_Nm\n2,1,220\n2,2,-440\n"}
    tab._on_test_upload("torsion", types.SimpleNamespace(new=bad))
    assert tab.data_status.visible
    assert "torsion.csv line 3: torque_Nm = -440 and rotation_deg = 2" in tab.data_status.object
    assert tab.torsion is None and tab.inflation is not None
    assert not tab.test_figs.torsion_fig.visible
    tab._on_test_upload("inflation", types.SimpleNamespace(new={}))
    assert tab.inflation is None and tab.tests_summary.object == ""
