"""The dashboard in headless Chromium: loading, live updates, presets, pins, URL state,
downloads, error handling, liveness.  Numbers in the page are checked against the core."""

from __future__ import annotations

import csv
import html
import io
import json
import math
import urllib.parse
import urllib.request

import pytest
from playwright.sync_api import expect

from app.page.controls import round_sig
from app.units import number_text
from tire2d_core import preset
from tire2d_core.model.params import PRESET_TITLES
from tire2d_core.model.solver import solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(180)]


def expected_load_kN(params, theta_L_deg=10.0) -> str:
    return number_text(solve(params, theta_L_deg).load * 1e-3)


def test_page_loads_without_console_errors(app):
    app.open()
    page = app.page
    assert page.title().startswith("tire2d")
    # the numbers card shows the core's result for the default design
    assert app.card("load") == expected_load_kN(preset("thesis-2bar"))
    assert app.card("deflection") == number_text(
        solve(preset("thesis-2bar"), 10.0).deflection * 1e3
    )
    # every plot has data; the region bands exist
    assert len(app.source("shape_source", "x")) > 100
    assert len(app.source("pressure_source", "p")) > 3
    assert len(app.source("fields_source", "N")) > 100
    assert len(app.source("curve_source", "F")) == 40
    assert len(app.source("band_contact", "x0")) >= 1
    # units and labels are on the page
    body = app.text()
    for text in ("Deflection D", "mm", "kN", "bar", "deg", "Contact length"):
        assert text in body
    assert "Traceback" not in body
    assert app.errors == []


def test_the_page_does_not_ask_the_browser_about_itself(app):
    """No Panel BrowserInfo in the document: nothing reads it, and the browser answered its
    seven fields (dark mode, pixel ratio, language, ...) in seven messages that the server
    applied, for every page of a class (issue 24)."""
    app.open()
    asked = app.page.evaluate(
        """() => [...Bokeh.documents[0].all_models].filter(
                m => 'timezone_offset' in m && 'device_pixel_ratio' in m).length"""
    )
    assert asked == 0


def test_slider_move_changes_plots_and_numbers(app):
    app.open()
    load0 = app.card("load")
    shape0 = app.source("shape_source", "x")
    curve0 = app.source("curve_source", "F")
    # keyboard on the EI slider handle: a released slider move (value_throttled)
    handle = app.page.locator(".slider-EI .noUi-handle")
    handle.focus()
    for _ in range(10):
        handle.press("ArrowRight")
    # 10 steps of 0.01 decade up from 6 N·m²; fast presses may merge into fewer solves
    position = app.widget_value("slider-EI", "value_throttled")
    ei = round_sig(10**position, 3)
    assert 6.5 < ei < 10
    expect(app.page.locator(".input-EI input")).to_have_value(f"{ei:g}", timeout=30_000)
    # the page's numbers are the core's numbers for the new value
    load1 = expected_load_kN(preset("thesis-2bar").replace(EI=ei))
    app.page.locator(".results-card [data-q=load]").filter(has_text=load1).wait_for()
    assert load1 != load0
    assert app.source("shape_source", "x") != shape0
    assert app.source("curve_source", "F") != curve0
    assert f"EI={ei:g}" in urllib.parse.unquote(app.page.url)

    # a mouse drag on the pressure slider: one update on release
    load1 = app.card("load")
    handle = app.page.locator(".slider-P .noUi-handle")
    box = handle.bounding_box()
    app.page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    app.page.mouse.down()
    app.page.mouse.move(box["x"] + 60, box["y"] + box["height"] / 2, steps=8)
    app.page.mouse.up()
    app.wait_card_change("load", load1)
    assert float(app.input_value("P")) > 2.0
    assert app.errors == []


def test_theta_L_typed_value_moves_marker(app):
    app.open()
    app.type_value("theta_L", "15")
    app.page.locator(".results-card [data-q=theta_L]").filter(has_text="15.00").wait_for()
    sol = solve(preset("thesis-2bar"), 15.0)
    assert app.card("load") == number_text(sol.load * 1e-3)
    app.page.wait_for_function(
        "(t) => Math.abs(Bokeh.documents[0].get_model_by_name('point_source').data.t[0] - t)"
        " < 1e-9",
        arg=15.0,
    )
    # display magnification is stated in the shape plot's title
    app.page.locator(".mag-select select").select_option(label="×10")
    app.page.wait_for_function(
        "() => Bokeh.documents[0].get_model_by_name('fig_shape').title.text.includes('×10')"
    )


def test_preset_switch(app):
    app.open()
    app.page.locator(".preset-select select").select_option(label=PRESET_TITLES["non-pneumatic"])
    app.page.locator(".results-card [data-q=load]").filter(
        has_text=expected_load_kN(preset("non-pneumatic"))
    ).wait_for()
    assert float(app.input_value("R")) == pytest.approx(200.0)
    assert float(app.input_value("K_theta")) == 0.0
    assert float(app.input_value("P")) == 0.0
    # change a value, then reset goes back to the selected preset
    app.type_value("GA", "7.2")
    app.wait_card_change("load", expected_load_kN(preset("non-pneumatic")))
    app.page.locator(".reset-button button").click()
    app.page.locator(".results-card [data-q=load]").filter(
        has_text=expected_load_kN(preset("non-pneumatic"))
    ).wait_for()
    assert float(app.input_value("GA")) == pytest.approx(3.6)
    assert app.errors == []


def test_pin_and_overlay(app):
    app.open()
    pin = app.page.locator(".pin-button button")
    pin.click()
    app.page.locator(".pin-label-1").wait_for()
    app.type_value("P", "1")
    app.page.locator(".pin-label-1").filter(has_text="now 1").wait_for()
    pin.click()
    app.page.locator(".pin-label-2").wait_for()
    app.type_value("GA", "1.6")
    app.page.locator(".pin-label-2").filter(has_text="GA").wait_for()
    pin.click()
    app.page.locator(".pin-label-3").wait_for()
    app.type_value("EI", "12")
    app.page.locator(".pin-label-3").filter(has_text="EI").wait_for()

    for k in range(3):
        assert len(app.source(f"pin{k}_source", "F")) == 40
    items = dict(app.legend("legend_curve_D"))
    shown = [label for label, visible in app.legend("legend_curve_D") if visible]
    assert "current design" in items
    pins = [s for s in shown if s.startswith("pin ")]
    assert len(pins) == 3
    # the legend says what differs from the current design
    assert "P = 2.00 (now 1.00) bar" in pins[0]
    assert "EI = 6.00 (now 12.0)" in pins[0]
    assert "GA = 0.800 (now 1.60) kN" in pins[1]
    assert "EI = 6.00 (now 12.0)" in pins[2]
    # a fourth pin's line is made only when a fourth design is pinned
    assert app.page.evaluate("() => Bokeh.documents[0].get_model_by_name('pin3_source')") is None

    # remove pin 2: two pins left, renumbered
    app.page.locator(".unpin-2 button").click()
    app.page.locator(".pin-label-3").wait_for(state="detached")
    shown = [label for label, visible in app.legend("legend_curve_c") if visible]
    assert len([s for s in shown if s.startswith("pin ")]) == 2
    assert len(app.source("pin2_source", "F")) == 0
    assert app.errors == []


def test_url_round_trip(app, browser):
    q = "EA=20000000&P=150000&theta_L_deg=12.5&m=converged&mag=5"
    app.open(q)
    assert app.input_value("EA") == "20000"
    assert float(app.input_value("P")) == pytest.approx(1.5)
    assert float(app.input_value("theta_L")) == pytest.approx(12.5)
    expected = expected_load_kN(preset("thesis-2bar").replace(EA=2e7, P=1.5e5), 12.5)
    assert app.card("load") == expected
    assert app.status() == ""
    # change the design in the page, then open its URL in a new session
    app.type_value("K_rT", "250")
    load = app.wait_card_change("load", expected)
    app.page.wait_for_function("() => window.location.search.includes('K_rT=250000')")
    url = app.page.url
    ctx = browser.new_context(viewport={"width": 1420, "height": 1000})
    try:
        page2 = ctx.new_page()
        page2.goto(url)
        page2.locator(".results-card [data-q=load]").filter(has_text=load).wait_for()
        assert page2.locator(".input-K_rT input").input_value() == "250"
        assert page2.locator(".input-EA input").input_value() == "20000"
        page2.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('fig_shape').title.text.includes('×5')"
        )
    finally:
        ctx.close()


def test_bad_url_values_are_reported_and_replaced(app):
    app.open("EA=abc&P=5e9&theta_L_deg=99&m=42&foo=1&K_rT=2e5")
    text = app.wait_status("EA")
    for part in ("EA='abc'", "P='5e9'", "theta_L_deg='99'", "m='42'", "'foo'"):
        assert part in text
    # replaced by defaults; the good value is kept
    assert app.input_value("EA") == "10000"
    assert float(app.input_value("P")) == pytest.approx(2.0)
    assert float(app.input_value("theta_L")) == pytest.approx(10.0)
    assert app.input_value("K_rT") == "200"
    assert app.card("load") == expected_load_kN(preset("thesis-2bar").replace(K_rT=2e5))
    assert "Traceback" not in app.text()
    assert app.errors == []


def test_downloads(app, tmp_path):
    app.open()
    page = app.page
    with page.expect_download() as d:
        page.locator(".download-fields button, .download-fields a").first.click()
    rows = list(csv.DictReader(io.StringIO(open(d.value.path()).read())))
    assert len(rows) == len(solve(preset("thesis-2bar"), 10.0).fields.theta) >= 361
    assert {
        "theta_deg",
        "u_r_m",
        "N_N",
        "V_N",
        "M_Nm",
        "pressure_Pa",
        "x_m",
        "y_m",
        "region",
    } <= set(rows[0])
    assert {r["region"] for r in rows} >= {"contact", "compression", "tension"}

    with page.expect_download() as d:
        page.locator(".download-curve button, .download-curve a").first.click()
    rows = list(csv.DictReader(io.StringIO(open(d.value.path()).read())))
    assert len(rows) == 40
    assert float(rows[0]["theta_L_deg"]) == pytest.approx(0.5)
    assert float(rows[-1]["theta_L_deg"]) == pytest.approx(20.0)

    with page.expect_download() as d:
        page.locator(".download-json button, .download-json a").first.click()
    data = json.loads(open(d.value.path()).read())
    assert data["params"] == preset("thesis-2bar").to_dict()
    assert data["theta_L_deg"] == 10.0
    sol = solve(preset("thesis-2bar"), 10.0)
    assert math.isclose(data["results"]["load_N"], sol.load, rel_tol=1e-12)
    assert math.isclose(data["results"]["deflection_m"], sol.deflection, rel_tol=1e-12)
    assert app.errors == []


def test_error_message_for_bad_combination_keeps_last_plots(app):
    app.open()
    load0 = app.card("load")
    shape0 = app.source("shape_source", "x")
    # F_p > P·b: the sidewall cannot pull harder than the air pushes
    app.type_value("F_p", "100000")
    text = app.wait_status("F_p")
    assert "out of range" in text and "last valid design" in text
    app.page.locator(".results-card [data-q=stale]").wait_for()
    assert app.card("load") == load0
    assert app.source("shape_source", "x") == shape0
    body = app.text()
    assert "Traceback" not in body
    # an out-of-range typed value is reported too
    app.type_value("EA", "1e12")
    app.wait_status("EA")
    # back to valid values: message gone, numbers live again
    app.type_value("EA", "10000")
    app.type_value("F_p", "0")
    app.page.locator(".results-card [data-q=stale]").wait_for(state="detached")
    assert app.status() == ""
    assert app.card("load") == load0
    assert app.errors == []


def test_liveness_endpoint(server):
    with urllib.request.urlopen(server + "/liveness", timeout=10) as r:
        assert r.status == 200
        body = json.loads(r.read())
    assert all(body.values())


#: Run in the page before its scripts: every frame its websockets receive, in order, in
#: ``window.__tire2dFrames`` (text as is, binary as null). A Bokeh message is a header frame
#: (its ``msgtype``), a metadata frame, a content frame (its events) and one frame per buffer.
RECORD_FRAMES = """(() => {
  const Native = window.WebSocket;
  window.__tire2dFrames = [];
  window.WebSocket = class extends Native {
    constructor(...args) {
      super(...args);
      this.addEventListener("message", (e) =>
        window.__tire2dFrames.push(typeof e.data === "string" ? e.data : null));
    }
  };
})();"""


def _patches_since(app, start: int) -> list[list[dict]]:
    """The events of each PATCH-DOC the page received from its frame ``start`` on."""
    frames = app.page.evaluate("(start) => window.__tire2dFrames.slice(start)", start)
    return [
        json.loads(frames[k + 2])["events"]
        for k, frame in enumerate(frames)
        if frame is not None and json.loads(frame).get("msgtype") == "PATCH-DOC"
    ]


def _wait_update(app, n: int) -> None:
    app.page.locator(".results-card [data-q=update]").filter(has_text=str(n)).wait_for(
        state="attached"
    )


def _card_update(events: list[dict]) -> list[str]:
    """The update numbers the card's text was set to in ``events`` (Panel sends it escaped)."""
    mark = "data-q='update' style='display:none'>"
    texts = [html.unescape(e["new"]) for e in events if e.get("attr") == "text"]
    return [t.split(mark)[1].split("<")[0] for t in texts if mark in t]


def test_one_message_per_update(app):
    """A change's redraw (plots, card, sibling widget, URL) arrives as one PATCH-DOC.

    No wait on the clock: the page counts the messages itself (:data:`RECORD_FRAMES`), and a
    second change is the marker that the first is done. Its redraw is queued on the server
    behind whatever the first change still has to send (one event loop, messages in order),
    so every message between the first change and the marker's redraw is the first's, except
    the "computing…" notice: a solve still running after ``COMPUTING_DELAY_S`` (on a busy
    machine, either change's) says so at once, in messages that touch the status alert only."""
    app.page.add_init_script(RECORD_FRAMES)
    app.open()
    n0 = int(app.page.locator(".results-card [data-q=update]").text_content())
    # whatever the loading sends arrives before the redraw of a change made after it
    app.type_value("GA", "1.2")
    _wait_update(app, n0 + 1)
    start = app.page.evaluate("window.__tire2dFrames.length")
    app.type_value("GA", "1.3")
    _wait_update(app, n0 + 2)
    app.type_value("GA", "1.4")  # the marker
    _wait_update(app, n0 + 3)
    status_id = app.page.evaluate(
        """() => [...Bokeh.documents[0].all_models].find(
                m => m.css_classes && m.css_classes.includes("status")).id"""
    )
    patches = [
        events
        for events in _patches_since(app, start)
        if any(e.get("model", {}).get("id") != status_id for e in events)
    ]
    assert [_card_update(events) for events in patches] == [[str(n0 + 2)], [str(n0 + 3)]]
    # the slider followed the typed value in that same message, and so did the address
    slider_id = app.page.evaluate(
        """() => [...Bokeh.documents[0].all_models].find(
                m => m.css_classes && m.css_classes.includes("slider-GA")).id"""
    )
    redraw = patches[0]
    (value,) = [e["new"] for e in redraw if e.get("model", {}).get("id") == slider_id]
    assert value == pytest.approx(math.log10(1.3), abs=1e-9)
    (search,) = [e["new"] for e in redraw if e.get("attr") == "search"]
    assert "GA=1300&" in search  # SI: N
    plots = app.page.evaluate(
        """(names) => names.map(n => Bokeh.documents[0].get_model_by_name(n).id)""",
        ["shape_source", "pressure_source", "fields_source", "curve_source"],
    )
    assert set(plots) <= {e["model"]["id"] for e in redraw if e["kind"] == "ColumnDataChanged"}
