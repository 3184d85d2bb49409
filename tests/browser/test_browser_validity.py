"""In Chromium: the results card says "Outside the model's assumptions:" with the solution's
phrases for a warned design, visibly, and nothing for a design inside them (issue 22)."""

from __future__ import annotations

import pytest

from tire2d_core import preset, solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]

TITLE = "Outside the model's assumptions:"


def test_the_card_shows_the_assumptions_left(app, tmp_path):
    app.open("EA=100000")
    box = app.page.locator(".results-card [data-q=assumptions]")
    box.wait_for()
    assert box.is_visible()
    text = box.inner_text()
    assert text.startswith(TITLE)
    sol = solve(preset("thesis-2bar").replace(EA=1e5), 10.0)
    items = [t.strip() for t in box.locator("li").all_inner_texts()]
    assert items == list(sol.assumption_warnings)
    card = app.page.locator(".results-card")
    card.screenshot(path=str(tmp_path / "card-warned.png"))
    # inside the assumptions (no P* correction, the default belt): no box
    app.open("corrected=0")
    app.page.locator(".results-card [data-q=load]").wait_for()
    assert app.page.locator(".results-card [data-q=assumptions]").count() == 0
    assert "assumptions" not in app.page.locator(".results-card").inner_text()
    assert app.errors == []
