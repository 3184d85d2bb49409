"""The dashboard in headless Chromium: US units from the URL and the selector (the sidebar,
the Sensitivity and Sidewall tabs), and a prescribed load (issue 16). Numbers in the page
are checked against the core."""

from __future__ import annotations

import os
import urllib.parse

import pytest
from playwright.sync_api import expect

from app.page.controls import round_sig
from app.units import INCH, LBF, PSI, number_text
from tire2d_core import preset, solve
from tire2d_core.sidewall import sidewall_summary

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]

#: screenshots of these tests, to look at (kept after the run)
SHOTS = os.environ.get("TIRE2D_SCREENSHOTS", "/tmp/tire2d-screenshots")


def _shot(app, name: str) -> None:
    os.makedirs(SHOTS, exist_ok=True)
    app.page.screenshot(path=os.path.join(SHOTS, name), full_page=True)


def test_us_units_show_psi_and_lbf_with_identical_solved_values(app):
    app.open()
    exact_si = app.card("exact_si")
    # SI -> US with the selector: the state (the URL's SI values) and the numbers stay
    app.page.locator(".units-select button", has_text="US (in, lbf, psi)").click()
    app.page.locator(".results-card [data-q=load_unit]").filter(has_text="lbf").wait_for()
    app.page.wait_for_function("() => window.location.search.includes('units=us')")
    assert app.card("exact_si") == exact_si
    url = urllib.parse.unquote(app.page.url)
    assert "R=0.3263" in url and "P=200000" in url and "EA=10000000" in url
    assert float(app.input_value("R")) == 12.846  # 0.3263 m = 12.8465 in, to 5 digits
    # the shared link opens in US units
    app.open("units=us")
    sol = solve(preset("thesis-2bar"), 10.0)
    assert app.card("exact_si") == exact_si  # the same design, solved identically
    assert app.card("load_unit") == "lbf" and app.card("load") == number_text(sol.load / LBF)
    assert app.card("deflection_unit") == "in"
    assert app.card("deflection") == number_text(sol.deflection / INCH)
    assert app.card("peak_pressure_unit") == "psi"
    # the box shows 5 significant digits: 2 bar = 29.0075 psi
    assert float(app.input_value("P")) == 29.008 and abs(29.008 - 2e5 / PSI) < 5e-4
    body = app.text()
    for text in ("P [psi]", "EA [lbf]", "EI [lbf·in²]", "K_θ [psi]", "F_p [lbf/in]", "R [in]"):
        assert text in body, text
    labels = app.page.evaluate(
        "() => ['fig_curve_D', 'fig_pressure', 'fig_M'].map(n => "
        "Bokeh.documents[0].get_model_by_name(n).left[0].axis_label)"
    )
    assert labels == ["vertical load F [lbf]", "contact pressure [psi]", "moment M [lbf·in]"]
    F = app.source("point_source", "F")[0]
    assert F == pytest.approx(sol.load / LBF, rel=1e-12)
    _shot(app, "units-us.png")

    # back to SI with the selector: the same solved numbers, kN again, kept in the URL
    app.page.locator(".units-select button", has_text="SI (mm, kN, bar)").click()
    app.page.locator(".results-card [data-q=load_unit]").filter(has_text="kN").wait_for()
    assert app.card("exact_si") == exact_si
    assert app.card("load") == number_text(sol.load * 1e-3)
    expect(app.page.locator(".input-P input")).to_have_value("2", timeout=30_000)
    app.page.wait_for_function("() => window.location.search.includes('units=si')")
    assert app.errors == []


def test_prescribed_load_slider_changes_theta_L(app):
    app.open("prescribe=load&load=4000")
    p = preset("thesis-2bar")
    theta0 = app.card("theta_L")
    assert theta0 == f"{solve(p, load=4000.0).theta_L_deg:.2f}"  # 9.12
    assert app.card("load") == "4.000"
    expect(app.page.locator(".input-load input")).to_have_value("4", timeout=30_000)
    # the load slider (log, 0.01 decade a step) moved with the keyboard
    handle = app.page.locator(".slider-load .noUi-handle")
    handle.focus()
    for _ in range(5):
        handle.press("ArrowRight")
    theta1 = app.wait_card_change("theta_L", theta0)
    position = app.widget_value("slider-load", "value_throttled")
    F = round_sig(10**position, 3) * 1e3
    assert F > 4000.0
    app.page.locator(".results-card [data-q=theta_L]").filter(
        has_text=f"{solve(p, load=F).theta_L_deg:.2f}"
    ).wait_for()
    assert float(app.card("theta_L")) > float(theta0) and theta1 != theta0
    assert app.card("load") == number_text(F * 1e-3)
    assert "Reachable for this design" in app.text()
    _shot(app, "prescribed-load.png")
    # a load no θ_L reaches: the message names the reachable range
    app.type_value("load", "50")
    msg = app.wait_status("out of reach")
    assert "13.58 kN" in msg and "0.2222 kN" in msg
    url = urllib.parse.unquote(app.page.url)
    assert "prescribe=load" in url
    assert app.errors == []


def test_us_units_on_the_sensitivity_and_sidewall_tabs(app):
    app.open("units=us")
    exact_si = app.card("exact_si")
    app.page.get_by_text("Sensitivity", exact=True).click()
    app.page.locator(".sensitivity-tab").wait_for()
    app.page.wait_for_function(
        """() => Array.from(Bokeh.documents[0].get_model_by_name('sens_sweep_source')
        .data.label).length === 5"""
    )
    labels = app.page.evaluate(
        """() => ['fig_sens_D', 'fig_sens_c'].map(n => {
            const f = Bokeh.documents[0].get_model_by_name(n);
            return [f.below[0].axis_label, f.left[0].axis_label]; })"""
    )
    assert labels[0] == ["deflection D (from the inflated tire) [in]", "vertical load F [lbf]"]
    assert labels[1][0].endswith("[in]") and labels[1][1] == "vertical load F [lbf]"
    sol = solve(preset("thesis-2bar"), 10.0)
    F = app.page.evaluate(  # the base level's (the sidebar's) load at θ_L = 10°
        "() => Bokeh.documents[0].get_model_by_name('sens_sweep_source').data.F[2][19]"
    )
    assert F == pytest.approx(sol.load / LBF, rel=1e-9)
    tornado_at = f"tornado at D = {sol.deflection / INCH:.4g} in"  # 0.9506 in
    app.page.locator(".sens-caption").filter(has_text=tornado_at).wait_for()
    assert "Deflection D for the tornado [in]" in app.text()
    _shot(app, "units-us-sensitivity.png")

    app.page.get_by_text("Sidewall", exact=True).click()
    app.page.locator(".sidewall-tab").wait_for()
    app.page.wait_for_function(
        """() => Bokeh.documents[0].get_model_by_name('sidewall_curve_source').data.F.length
        > 0"""
    )
    ref = sidewall_summary(2e5)
    K = float(app.page.locator(".sw-numbers [data-q=K_rT]").inner_text())
    assert K == pytest.approx(ref.K_rT / PSI, rel=1e-4)
    assert app.page.locator(".sw-numbers [data-q=K_rT_unit]").inner_text() == "psi"
    assert app.page.locator(".sw-numbers [data-q=F_p_unit]").inner_text() == "lbf/in"
    Fs = app.source("sidewall_curve_source", "F")
    assert Fs[0] == pytest.approx(ref.characterization.load[0] * INCH / LBF, rel=1e-9)
    assert float(app.page.locator(".sw-P input").input_value()) == 29.008
    body = app.text()
    for text in ("Chord L [in]", "Pressure P [psi]", "Structural K_θ part D [psi]"):
        assert text in body, text
    _shot(app, "units-us-sidewall.png")
    # back to SI in the page: the tab follows, the design is the same
    app.page.locator(".units-select button", has_text="SI (mm, kN, bar)").click()
    app.page.locator(".sw-numbers [data-q=K_rT_unit]").filter(has_text="kPa").wait_for()
    assert float(app.page.locator(".sw-numbers [data-q=K_rT]").inner_text()) == pytest.approx(
        ref.K_rT * 1e-3, rel=1e-4
    )
    assert app.card("exact_si") == exact_si
    assert app.errors == []
