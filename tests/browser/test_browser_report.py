"""Figures for reports in headless Chromium: Bokeh's save tool and an aria-label on every
figure, and the "Report" download: one HTML file that opens offline (every network request
blocked) with its plots drawn and the design's numbers."""

from __future__ import annotations

import datetime as dt

import pytest

from app.page.accessibility import FIGURE_LABELS
from app.units import number_text
from tire2d_core import preset, solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]

#: canvases of the page's figures (shadow roots included) at least this wide [px]
CANVASES_JS = """() => { const out = [];
  const walk = (n) => { if (n.shadowRoot) walk(n.shadowRoot);
    for (const c of n.children || []) {
      if (c.tagName === 'CANVAS' && c.width >= 100) out.push(c);
      walk(c); } };
  walk(document.body); return out.length; }"""


def test_every_figure_has_the_save_tool_and_a_label(app):
    app.open()
    tools = app.page.evaluate(
        """(names) => names.map(n => {
            const f = Bokeh.documents[0].get_model_by_name(n);
            return [n, f.toolbar.tools.map(t => t.constructor.__name__)]; })""",
        list(FIGURE_LABELS),
    )
    for name, kinds in tools:
        assert "SaveTool" in kinds, name
    for label in FIGURE_LABELS.values():
        fig = app.page.locator(f'[role=img][aria-label="{label}"]')
        assert fig.count() == 1 and fig.is_visible()


def test_report_opens_offline_with_plots_and_numbers(app, browser, tmp_path):
    app.open()
    old = app.card("load")
    app.type_value("EI", "9")
    app.wait_card_change("load", old)
    page = app.page
    with page.expect_download() as d:
        page.locator(".download-report button, .download-report a").first.click()
    download = d.value
    today = dt.date.today().isoformat()
    assert download.suggested_filename == f"tire2d_report_{today}.html"
    path = tmp_path / download.suggested_filename
    download.save_as(path)

    context = browser.new_context(viewport={"width": 1300, "height": 1000}, offline=True)
    try:
        requests: list[str] = []

        def block(route):
            if route.request.url.startswith("file:"):
                route.continue_()
            else:
                requests.append(route.request.url)
                route.abort()

        context.route("**/*", block)
        offline = context.new_page()
        errors: list[str] = []
        offline.on("pageerror", lambda e: errors.append(str(e)))
        offline.on("console", lambda m: m.type == "error" and errors.append(m.text))
        offline.goto(path.as_uri())
        # BokehJS (inline) draws the five plot groups: 7 figures, each with its canvas
        offline.wait_for_function(f"() => ({CANVASES_JS})() >= 7", timeout=60_000)
        assert offline.evaluate("() => Bokeh.documents.length") == 1
        sol = solve(preset("thesis-2bar").replace(EI=9.0), 10.0)
        title = offline.title()
        assert title == f"tire2d report {today}: thesis-2bar with EI = 9.000 N·m² (preset 6.000)"
        text = offline.locator("body").inner_text()
        assert number_text(sol.load * 1e-3) in text and number_text(sol.deflection * 1e3) in text
        for words in ("Parameters", "Model options", "Belt bending stiffness (EI)", "converged"):
            assert words in text
        for label in FIGURE_LABELS.values():
            assert offline.locator(f'[role=img][aria-label="{label}"]').count() == 1
        assert requests == [] and errors == []
    finally:
        context.close()
