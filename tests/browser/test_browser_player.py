"""Play θ_L in headless Chromium: the player advances θ_L (card, plots, the θ_L box follow) and
stops when another control is touched."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from app.units import number_text
from tire2d_core import preset, solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]


def wait_theta_past_11_5(app, timeout: float = 60_000) -> float:
    """Wait until the card shows θ_L ≥ 11.5° (three frames on from 10°); return it."""
    app.page.locator(".results-card [data-q=theta_L]").filter(
        has_text=re.compile(r"^(11\.50|1[2-9]\.\d0|20\.00)$")
    ).wait_for(timeout=timeout)
    return float(app.card("theta_L"))


def test_player_advances_theta_and_stops_on_a_touch(app):
    app.open()
    assert app.card("theta_L") == "10.00"
    shape0 = app.source("shape_source", "x")
    app.page.locator(".play-button button").click()
    expect(app.page.locator(".play-button button")).to_have_text("⏸ Pause")
    theta = wait_theta_past_11_5(app)
    # every plot and number follows the frame shown: the marker, the shape, the load
    assert app.source("shape_source", "x") != shape0
    assert app.source("point_source", "t")[0] >= 11.5
    load = float(app.card("load").replace(" ", ""))
    assert load > float(number_text(solve(preset("thesis-2bar"), 11.0).load * 1e-3))

    # touching another control (the EI box) stops it where it is
    app.type_value("EI", "9")
    expect(app.page.locator(".play-button button")).to_have_text("▶ Play θ_L", timeout=30_000)
    app.page.locator(".results-card [data-q=load]").filter(
        has_text=number_text(
            solve(preset("thesis-2bar").replace(EI=9.0), float(app.card("theta_L"))).load * 1e-3
        )
    ).wait_for()
    stopped = float(app.card("theta_L"))
    assert stopped >= theta
    # another change and its redraw later, θ_L has not moved: no frame after the stop
    update = app.card("update")
    app.type_value("EI", "10")
    app.page.locator(".results-card [data-q=update]").filter(has_not_text=update).wait_for(
        state="attached"
    )
    assert float(app.card("theta_L")) == stopped
    assert float(app.input_value("theta_L")) == pytest.approx(stopped)
    expected = number_text(solve(preset("thesis-2bar").replace(EI=10.0), stopped).load * 1e-3)
    app.page.locator(".results-card [data-q=load]").filter(has_text=expected).wait_for()
    assert app.errors == []
