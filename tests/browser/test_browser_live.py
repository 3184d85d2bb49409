"""A held slider in headless Chromium: the numbers and plots follow the hand before the release,
and the release lands exactly (the page then shows the core's numbers and load curve for the
released value)."""

from __future__ import annotations

import pytest

from app.page.controls import round_sig
from app.units import number_text
from tire2d_core import load_curve, preset
from tire2d_core.model.solver import solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]


def test_held_slider_follows_the_hand_and_release_lands(app):
    app.open()
    page = app.page
    load0 = app.card("load")
    url0 = page.url
    handle = page.locator(".slider-P .noUi-handle")
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 30, y, steps=5)
    # still held: the numbers have followed (the old tree redrew only on release)
    held = app.wait_card_change("load", load0, timeout=60_000)
    assert float(app.input_value("P")) > 2.0  # the number box follows the hand too
    page.mouse.move(x + 70, y, steps=5)
    page.mouse.up()
    p_bar = round_sig(app.widget_value("slider-P", "value_throttled"), 6)  # as the page does
    released = preset("thesis-2bar").replace(P=round_sig(p_bar * 1e5, 12))  # as the page does
    expected = number_text(solve(released, 10.0).load * 1e-3)
    page.locator(".results-card [data-q=load]").filter(has_text=expected).wait_for(timeout=60_000)
    assert expected != held or p_bar > 2.0
    assert float(app.input_value("P")) == pytest.approx(p_bar, rel=1e-12)
    # the load curve is the released design's (within the page's float32-free JSON: exact)
    want = (load_curve(released).load * 1e-3).tolist()
    page.wait_for_function(
        """(want) => { const F = Bokeh.documents[0].get_model_by_name('curve_source').data.F;
            return F.length === want.length &&
              want.every((w, i) => Math.abs(F[i] - w) <= 1e-9 * Math.abs(w)); }""",
        arg=want,
        timeout=60_000,
    )
    # the address holds the released value
    page.wait_for_function(
        "(p) => decodeURIComponent(location.search).includes('P=' + p)",
        arg=f"{released.P:.12g}",
        timeout=30_000,
    )
    assert page.url != url0
    assert app.errors == []
