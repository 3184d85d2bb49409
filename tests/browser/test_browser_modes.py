"""The Modes tab in headless Chromium: opening it draws the core's free modes, the loaded
modes arrive from the worker, a mode chosen from the list is drawn, and the animation
advances in the browser with no message to the server while it plays.
Screenshot: /tmp/shots/modes_tab.png."""

from __future__ import annotations

import math
import time

import pytest

from tire2d_core import preset
from tire2d_core.dynamics import free_modes, mass_preset

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

FRAMES_JS = "() => window.__tire2d_mode_frames || 0"


def open_modes(app, query: str = "") -> None:
    app.open(query)
    app.page.get_by_text("Modes", exact=True).click()
    app.page.locator(".modes-tab").wait_for()
    app.page.wait_for_function(
        "() => Bokeh.documents[0].get_model_by_name('modes_free_flexural').data.f.length > 0"
    )


def choose_mode(app, words: str) -> str:
    select = app.page.locator(".modes-mode select")
    labels = select.locator("option").all_inner_texts()
    label = next(t for t in labels if words in t)
    select.select_option(label=label)
    return label


def test_free_and_loaded_modes_and_the_animation_runs_in_the_browser(app):
    sent: list[float] = []
    app.page.on("websocket", lambda ws: ws.on("framesent", lambda _: sent.append(time.monotonic())))
    open_modes(app)
    m = mass_preset("thesis-2bar")
    ref = free_modes(preset("thesis-2bar"), m.rho_A, m.rho_I, n_max=10)
    f = app.source("modes_free_flexural", "f")
    assert len(f) == 11
    assert all(
        math.isclose(a, b, rel_tol=1e-12)
        for a, b in zip(f, ref.branch_f_Hz("flexural"), strict=True)
    )
    # the loaded tire's modes come from the worker
    app.page.wait_for_function(
        """() => { const d = Bokeh.documents[0];
          return d.get_model_by_name('modes_loaded_symmetric').data.f.length > 0
            && d.get_model_by_name('modes_loaded_antisymmetric').data.f.length > 0; }""",
        timeout=120_000,
    )
    assert "loaded 1:" in " ".join(app.page.locator(".modes-mode select option").all_inner_texts())
    # the animation started by itself; choose another mode: it is drawn and animated
    app.page.wait_for_function(f"() => ({FRAMES_JS})() > 0")
    assert "Pause" in app.page.locator(".modes-play button").inner_text()
    choose_mode(app, "n = 3, flexural")
    app.page.wait_for_function(
        """() => Bokeh.documents[0].get_model_by_name('fig_modes_shape').title.text
          .includes('n = 3, flexural')"""
    )
    app.page.wait_for_timeout(500)  # the selection's own messages have gone
    n_sent, frames0 = len(sent), app.page.evaluate(FRAMES_JS)
    x_a = app.source("modes_shape_source", "x")
    app.page.wait_for_timeout(1000)
    x_b = app.source("modes_shape_source", "x")
    frames1 = app.page.evaluate(FRAMES_JS)
    assert frames1 - frames0 >= 10, (frames0, frames1)  # ≥ 10 frames/s, even on a busy machine
    assert any(abs(a - b) > 1e-6 for a, b in zip(x_a, x_b, strict=True))
    assert len(sent) == n_sent, "the animation sent messages to the server"
    # the shape drawn is the core's: radial amplitude a·W cos 3θ at rest + s·d
    x0 = app.source("modes_shape_source", "x0")
    assert math.isclose(max(x0), ref.foundation.radius * 1e3, rel_tol=1e-4)
    # pause: no more frames
    app.page.locator(".modes-play button").click()
    app.page.wait_for_timeout(300)
    paused = app.page.evaluate(FRAMES_JS)
    app.page.wait_for_timeout(500)
    assert app.page.evaluate(FRAMES_JS) == paused
    assert "Animate" in app.page.locator(".modes-play button").inner_text()
    # paused, the mode is drawn at its full amplitude, and the amplitude follows the slider
    d = {c: app.source("modes_shape_source", c) for c in ("x", "x0", "dx")}
    assert all(
        math.isclose(x, a + 0.08 * b, abs_tol=1e-9) for x, a, b in zip(*d.values(), strict=True)
    )
    app.page.evaluate(
        """() => { const doc = Bokeh.documents[0];
          const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
          models.find(m => m.css_classes && m.css_classes.includes('modes-mag')).value = 20; }"""
    )
    d = {c: app.source("modes_shape_source", c) for c in ("x", "x0", "dx")}
    assert all(
        math.isclose(x, a + 0.2 * b, abs_tol=1e-9) for x, a, b in zip(*d.values(), strict=True)
    )
    app.page.screenshot(path="/tmp/shots/modes_tab.png", full_page=True)
    assert app.errors == []


def test_a_typed_mass_redraws_and_a_bad_one_is_a_message(app):
    open_modes(app, "rho_A=4.2")
    assert float(app.page.locator(".input-rho_A input").input_value()) == 4.2
    ref = free_modes(preset("thesis-2bar"), 4.2, 5.6e-5, n_max=10)
    f = app.source("modes_free_flexural", "f")
    assert all(
        math.isclose(a, b, rel_tol=1e-12)
        for a, b in zip(f, ref.branch_f_Hz("flexural"), strict=True)
    )
    box = app.page.locator(".input-rho_A input")
    box.fill("3.9")
    box.press("Enter")
    app.page.wait_for_function("() => window.location.search.includes('rho_A=3.9')")
    box.fill("0")
    box.press("Enter")
    app.page.locator(".modes-status").filter(has_text="a belt has mass").wait_for()
    assert "0.05 … 100 kg/m" in app.text()
    assert "rho_A=3.9" in app.page.evaluate("() => window.location.search")  # the last valid
    assert app.errors == []
