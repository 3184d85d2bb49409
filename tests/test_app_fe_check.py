"""The dashboard's "Check with nonlinear FE" without a browser: the worker's result reaches
the overlay source, a design change clears it, cancel stops it, bad input is reported."""

from __future__ import annotations

import numpy as np

from app.dashboard import Dashboard
from app.fe_check import FE_POINTS
from tire2d_core import preset
from tire2d_core.fe import fe_load_curve


def _wait(check) -> None:
    if check.job.thread is not None:
        check.job.thread.join(timeout=120)
    assert not check.running


def test_fe_overlay_appears_and_matches_the_library(monkeypatch):
    monkeypatch.setenv("TIRE2D_FE_ELEMENTS", "120")
    dash = Dashboard(query={"preset": "non-pneumatic"})
    check = dash.fe_check
    check.start()
    _wait(check)
    data = dash.plots.fe_curve.data
    ref = fe_load_curve(preset("non-pneumatic"), n_points=FE_POINTS, n_elements=120)
    assert len(data["F"]) == FE_POINTS
    assert np.allclose(data["F"], ref.load * 1e-3, rtol=1e-12)
    assert np.allclose(data["c"], ref.counter_deflection * 1e3, rtol=1e-12)
    assert all(item.visible for item in dash.plots.fe_items)
    assert "Nonlinear FE (120 elements" in check.message.object
    # θ_L does not change the FE: the overlay stays
    dash.state.theta_L_deg = 12.0
    dash.refresh()
    assert len(dash.plots.fe_curve.data["F"]) == FE_POINTS
    # a parameter does: cleared and said so
    dash.apply_params(preset("non-pneumatic").replace(GA=5000.0))
    assert len(dash.plots.fe_curve.data["F"]) == 0
    assert not any(item.visible for item in dash.plots.fe_items)
    assert "cleared" in check.message.object


def test_cancel_stops_the_worker(monkeypatch):
    monkeypatch.setenv("TIRE2D_FE_ELEMENTS", "2000")
    dash = Dashboard(query={})
    check = dash.fe_check
    check.start()
    assert check.running and not check.cancel_button.disabled and check.button.disabled
    check.cancel()
    _wait(check)
    assert "cancelled" in check.message.object
    assert len(dash.plots.fe_curve.data["F"]) == 0
    assert not check.button.disabled and not check.progress.visible


def test_invalid_design_is_reported_not_run():
    dash = Dashboard(query={})
    dash.state.GA = -5.0
    dash.fe_check.start()
    assert "Cannot run the FE" in dash.fe_check.message.object
    assert not dash.fe_check.running
