"""The Sidewall tab in headless Chromium: the reference sidewall's curve and numbers (the
core's), a typed geometry redraws, the sidebar's pressure is followed, Apply sets the sliders,
a bad box is a message. Screenshot: /tmp/shots/sidewall_tab.png."""

from __future__ import annotations

import math

import pytest

from tire2d_core.sidewall import sidewall_summary

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]


def open_tab(app):
    app.open()
    app.page.get_by_text("Sidewall", exact=True).click()
    app.page.locator(".sidewall-tab").wait_for()
    app.page.wait_for_function(
        """() => Bokeh.documents[0].get_model_by_name('sidewall_curve_source').data.F.length
        > 0"""
    )


def number(app, key: str) -> float:
    return float(app.page.locator(f".sw-numbers [data-q={key}]").inner_text())


def type_box(app, css: str, value: str) -> None:
    box = app.page.locator(f".{css} input")
    box.fill(value)
    box.press("Enter")


def test_reference_sidewall_curve_and_numbers_are_the_cores(app):
    open_tab(app)
    ref = sidewall_summary(2e5)
    F = app.source("sidewall_curve_source", "F")
    assert len(F) == ref.characterization.load.size
    assert all(
        math.isclose(a, b * 1e-3, rel_tol=1e-9, abs_tol=1e-9)
        for a, b in zip(F, ref.characterization.load, strict=True)
    )
    assert math.isclose(number(app, "K_rT"), ref.K_rT * 1e-3, rel_tol=1e-4)
    assert math.isclose(number(app, "F_p"), 8.125, rel_tol=1e-4)  # kN/m, P(L²−4W²)/(8W)
    labels = app.page.evaluate("""() => Array.from(Bokeh.documents[0]
        .get_model_by_name('sidewall_shape_source').data.label)""")
    assert labels[0].startswith("inflated: L = 90, W = 20 mm") and len(labels) == 4
    app.page.screenshot(path="/tmp/shots/sidewall_tab.png", full_page=True)
    assert app.errors == []


def test_geometry_redraws_and_sidebar_pressure_is_followed(app):
    open_tab(app)
    type_box(app, "sw-W", "25")
    ref = sidewall_summary(2e5, 0.09, 0.025)
    app.page.locator(".sw-numbers [data-q=F_p]").filter(has_text=f"{ref.F_p * 1e-3:.5g}").wait_for()
    # the sidebar's P (bar box) → the tab's pressure and its numbers
    app.type_value("P", "3")
    app.page.locator(".sw-numbers [data-q=F_p]").filter(
        has_text=f"{1.5 * ref.F_p * 1e-3:.5g}"
    ).wait_for()
    assert app.page.locator(".sw-P input").input_value() == "3"
    assert app.errors == []


def test_apply_to_the_sliders_and_a_bad_box(app):
    open_tab(app)
    load = app.card("load")
    app.page.locator(".sw-apply button").click()
    app.page.locator(".sw-apply-note").filter(has_text="Applied").wait_for()
    ref = sidewall_summary(2e5)
    # the sidebar redraws the design with the applied sidewall; its K_r^T box (kPa) shows it
    app.wait_card_change("load", load)
    assert math.isclose(float(app.input_value("K_rT")), ref.K_rT * 1e-3, rel_tol=1e-3)
    type_box(app, "sw-L", "-3")
    msg = app.page.locator(".sw-status").filter(has_text="Chord L")
    msg.wait_for()
    assert "allowed: > 0 mm" in msg.evaluate("e => (e.shadowRoot || e).textContent")
    assert "Traceback" not in app.text()
    assert app.errors == []
