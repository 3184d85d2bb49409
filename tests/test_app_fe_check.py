"""The dashboard's "Check with nonlinear FE" without a browser: the worker's result reaches
the overlay source, a design change clears it, cancel stops it, bad input is reported; the
sidewall law (membrane by default when P > 0), the legend, the 1.5× explanation."""

from __future__ import annotations

import re
from html import escape, unescape

import numpy as np

from app.dashboard import Dashboard
from app.tabs.fe_check import FE_POINTS, SidewallChoice, explanation
from tire2d_core import load_curve, preset
from tire2d_core.fe import fe_load_curve


def _wait(check) -> None:
    if check.job.thread is not None:
        check.job.thread.join(timeout=300)
    assert not check.running


def _legend(dash) -> list[str]:
    return [item.label["value"] for item in dash.plots.fe_items]


def test_fe_overlay_appears_and_matches_the_library(monkeypatch):
    monkeypatch.setenv("TIRE2D_FE_ELEMENTS", "120")
    dash = Dashboard(query={"preset": "non-pneumatic"})
    check = dash.fe_check
    assert check.law.value == "springs"  # P = 0: the springs by default
    check.start()
    _wait(check)
    data = dash.plots.fe_curve.data
    ref = fe_load_curve(preset("non-pneumatic"), n_points=FE_POINTS, n_elements=120)
    assert len(data["F"]) == FE_POINTS
    assert np.allclose(data["F"], ref.load * 1e-3, rtol=1e-12)
    assert np.allclose(data["c"], ref.counter_deflection * 1e3, rtol=1e-12)
    assert all(item.visible for item in dash.plots.fe_items)
    assert _legend(dash) == ["nonlinear FE, sidewall springs as entered"] * 2
    assert "Nonlinear FE with the sidewall springs as entered (120 elements" in check.message.object
    assert not check.why.visible  # within 1.5× of the corrected load (−12 % at 20°)
    # θ_L does not change the FE: the overlay stays
    dash.state.theta_L_deg = 12.0
    dash.design.refresh()
    assert len(dash.plots.fe_curve.data["F"]) == FE_POINTS
    # a parameter does: cleared and said so
    dash.state.apply_params(preset("non-pneumatic").replace(GA=5000.0))
    assert len(dash.plots.fe_curve.data["F"]) == 0
    assert not any(item.visible for item in dash.plots.fe_items)
    assert "cleared" in check.message.object


def test_membrane_by_default_when_inflated_its_legend_and_the_explanation(monkeypatch):
    """thesis-2bar: the membrane sidewall by default; its curve is the library's and within
    1.5× of the corrected load (no explanation); the springs as entered carry about a third,
    and the page says why in two sentences."""
    monkeypatch.setenv("TIRE2D_FE_ELEMENTS", "90")
    dash = Dashboard(query={})
    check = dash.fe_check
    assert check.law.value == "membrane" and check.L_mm.visible
    check.start()
    _wait(check)
    p = preset("thesis-2bar")
    ref = fe_load_curve(p, n_points=FE_POINTS, n_elements=90, sidewall="membrane")
    assert np.allclose(dash.plots.fe_curve.data["F"], ref.load * 1e-3, rtol=1e-12)
    assert _legend(dash)[0] == "nonlinear FE, membrane sidewall (2×, L = 90 mm, W = 20 mm)"
    ana = load_curve(p)
    F_an = np.interp(ref.deflection[-1], ana.deflection, ana.load)
    assert f"analytical load {F_an * 1e-3:.3f} kN" in check.message.object
    assert 1.0 < ref.load[-1] / F_an < 1.5 and not check.why.visible
    # the user picks the springs: kept, and explained
    check.law.value = "springs"
    assert not check.L_mm.visible
    check.start()
    _wait(check)
    assert _legend(dash)[0] == "nonlinear FE, sidewall springs as entered"
    assert check.why.visible
    ratio = dash.plots.fe_curve.data["F"][-1] * 1e3 / F_an  # same D as the membrane run
    assert 0.25 < ratio < 0.45
    why = explanation(check.choice(), p, ratio)
    assert (
        "carry no membrane load" in why and "The membrane sidewall of thesis 2.1 does carry" in why
    )
    assert len(re.findall(r"[.!?](?:\s|$)", why)) == 2  # two sentences
    assert escape(why) in check.why.object
    # a design change keeps the user's choice of law
    dash.state.apply_params(p.replace(GA=1600.0))
    assert check.law.value == "springs"


def test_bad_sidewall_input_gives_one_line_and_keeps_the_last_curve(monkeypatch):
    monkeypatch.setenv("TIRE2D_FE_ELEMENTS", "90")
    dash = Dashboard(query={})
    check = dash.fe_check
    check.start()
    _wait(check)
    good = list(dash.plots.fe_curve.data["F"])
    for field, value, text in [
        ("W_mm", 0.0, "W = 0 mm is out of range; allowed range (0, 45) mm"),
        ("W_mm", 50.0, "W = 50 mm is out of range; allowed range (0, 45) mm (0 < W < L/2"),
        ("L_mm", -3.0, "L = -3 mm is out of range; allowed range (0, 326.3) mm"),
    ]:
        getattr(check, field).value = value
        check.start()
        assert not check.running
        assert f"Cannot run the FE: {text}" in unescape(check.message.object)
        assert "still show the last good FE curve" in check.message.object
        assert list(dash.plots.fe_curve.data["F"]) == good
        check.L_mm.value, check.W_mm.value = 90.0, 20.0
    # a deflection the membrane cannot take: found while running, said in one line
    check.L_mm.value, check.W_mm.value = 30.0, 5.0
    check.start()
    _wait(check)
    assert "The FE did not finish: deflection = " in unescape(check.message.object)
    assert "beyond what the membrane sidewall" in check.message.object
    assert "collapses" in check.message.object
    assert list(dash.plots.fe_curve.data["F"]) == good


def test_membrane_at_zero_pressure_is_refused():
    dash = Dashboard(query={"preset": "thesis-0bar"})
    check = dash.fe_check
    assert check.law.value == "springs"
    check.law.value = "membrane"
    check.start()
    assert not check.running
    assert "Cannot run the FE: P = 0 Pa: the membrane sidewall needs" in unescape(
        check.message.object
    )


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


def test_every_explanation_is_two_sentences_and_none_within_the_ratio():
    p = preset("thesis-2bar")
    for law in ("springs", "membrane"):
        assert explanation(SidewallChoice(law=law), p, 1.49) == ""
        assert explanation(SidewallChoice(law=law), p, 1 / 1.49) == ""
        for ratio in (0.3, 2.0):
            text = explanation(SidewallChoice(law=law), p, ratio)
            assert len(re.findall(r"[.!?](?:\s|$)", text)) == 2, text
    assert "no membrane load" in explanation(SidewallChoice(law="springs"), p, 0.3)
    assert "membrane" not in explanation(SidewallChoice(), preset("non-pneumatic"), 2.0)
