"""The "Check with nonlinear FE" action in headless Chromium: click, progress, overlay,
responsiveness while it runs, clearing on a design change, cancel; the sidewall law
(membrane by default at 2 bar, the legend says which), the 1.5× explanation with the
springs, bad sidewall input (one line, the last curve stays).

A server of its own with ``TIRE2D_FE_ELEMENTS=2880`` (a run then takes several seconds,
long enough to watch the progress bar, move a control and cancel); the overlay's numbers
are checked against the library at that mesh.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.support.browser import free_port, server_command, start_server, stop_server
from tire2d_core import preset
from tire2d_core.fe import fe_load_curve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(1200)]

ELEMENTS = 2880


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """Overrides the suite's server for this module: the FE check made slow on purpose."""
    port = free_port()
    log = tmp_path_factory.mktemp("fe_server") / "server.log"
    proc = start_server(
        server_command(port), port, log_path=log, env={"TIRE2D_FE_ELEMENTS": str(ELEMENTS)}
    )
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        stop_server(proc)
        text = log.read_text(errors="replace") if log.exists() else ""
        assert "Traceback" not in text, text[-4000:]


def _progress(app) -> int:
    return app.widget_value("fe-progress") or 0


def _fe_curve_in_page(app) -> bool:
    """The FE curve's source is in the page once a check has shown a result (app.plots.design)."""
    return app.page.evaluate(
        "() => Bokeh.documents[0].get_model_by_name('fe_curve_source') !== null"
    )


def test_fe_check_progress_overlay_responsive(app, tmp_path):
    app.open()
    page = app.page
    assert not _fe_curve_in_page(app)  # nothing of the check is drawn before its first result
    page.locator(".fe-check-button button").click()
    page.locator(".fe-message").filter(has_text="Computing").wait_for()
    # the progress bar moves
    page.wait_for_function(
        """() => { const d = Bokeh.documents[0];
                   const ms = d.all_models ? [...d.all_models] : [...d._all_models.values()];
                   const m = ms.find(m => m.css_classes && m.css_classes.includes('fe-progress'));
                   return m && m.visible && m.value >= 1; }""",
        timeout=60_000,
    )
    page.mouse.move(5, 5)  # no tooltip over the progress bar
    page.screenshot(path=str(tmp_path / "fe_running.png"), full_page=True)
    # the page stays responsive: a θ_L change redraws the card while the FE runs
    old = app.card("load")
    app.type_value("theta_L", "12")
    app.wait_card_change("load", old, timeout=15_000)
    assert 1 <= _progress(app) < 20  # still running
    # the overlay appears when it finishes: the membrane sidewall, the default at 2 bar
    page.locator(".fe-message").filter(has_text="on the half ring").wait_for(timeout=240_000)
    F = app.source("fe_curve_source", "F")
    ref = fe_load_curve(
        preset("thesis-2bar"), n_points=20, n_elements=ELEMENTS, sidewall="membrane"
    )
    assert np.allclose(F, ref.load * 1e-3, rtol=1e-9)
    assert np.allclose(app.source("fe_curve_source", "c"), ref.counter_deflection * 1e3, rtol=1e-9)
    shown = [label for label, visible in app.legend("legend_curve_D") if visible]
    assert "nonlinear FE, membrane sidewall (2×, L = 90 mm, W = 20 mm)" in shown
    assert app.widget_value("fe-why", "visible") is False  # within 1.5× of the analytical
    page.locator(".fe-check").scroll_into_view_if_needed()
    page.screenshot(path=str(tmp_path / "fe_done.png"), full_page=True)
    # a parameter change clears it
    app.type_value("GA", "1.6")
    page.locator(".fe-message").filter(has_text="cleared").wait_for()
    assert app.source("fe_curve_source", "F") == []
    assert app.errors == []


def test_fe_check_springs_explained_and_bad_sidewall_input(app, tmp_path):
    """The springs as entered at 2 bar carry about a third of the corrected load: the page
    says why; then a bad bulge W gives one line and the curve stays."""
    app.open("GA=1000")  # a design of its own (no result cached from the test above)
    page = app.page
    page.locator(".fe-sidewall-law select").select_option(label="sidewall springs as entered")
    page.locator(".fe-check-button button").click()
    page.locator(".fe-message").filter(has_text="on the half ring").wait_for(timeout=240_000)
    why = page.locator(".fe-why")
    why.filter(has_text="carry no membrane load").wait_for()
    shown = [label for label, visible in app.legend("legend_curve_D") if visible]
    assert "nonlinear FE, sidewall springs as entered" in shown
    page.locator(".fe-check").scroll_into_view_if_needed()
    page.mouse.move(5, 5)
    page.screenshot(path=str(tmp_path / "fe_springs_why.png"), full_page=True)
    F = app.source("fe_curve_source", "F")
    assert len(F) == 20
    # bad sidewall input: the membrane with W = 0
    page.locator(".fe-sidewall-law select").select_option(label="membrane sidewall (thesis 2.1)")
    box = page.locator(".fe-sidewall-W input")
    box.fill("0")
    box.press("Enter")
    page.locator(".fe-check-button button").click()
    msg = page.locator(".fe-message").filter(has_text="Cannot run the FE")
    msg.wait_for()
    text = msg.first.evaluate("e => (e.shadowRoot || e).textContent")  # Panel's shadow root
    assert "W = 0 mm is out of range; allowed range (0, 45) mm" in text
    assert "still show the last good FE curve" in text
    assert app.source("fe_curve_source", "F") == F
    assert app.errors == []


def test_fe_check_cancel(app):
    app.open("preset=non-pneumatic")
    page = app.page
    page.locator(".fe-check-button button").click()
    page.locator(".fe-message").filter(has_text="Computing").wait_for()
    page.locator(".fe-cancel-button button").click()
    page.locator(".fe-message").filter(has_text="cancelled").wait_for(timeout=30_000)
    assert not _fe_curve_in_page(app)  # a cancelled first check draws nothing
    assert app.widget_value("fe-progress", "visible") is False
    assert app.widget_value("fe-check-button", "disabled") is False
    assert app.errors == []
