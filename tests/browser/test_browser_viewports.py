"""Projector mode (1280 × 720, ``?mode=present``) and a tablet (768 × 1024) in headless
Chromium: the four main plots on one screen; the sidebar collapsible; nothing overflows."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from app.page.accessibility import FIGURE_LABELS
from tests.support.browser import wait_for_dashboard

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

MAIN = ("fig_shape", "fig_pressure", "fig_N", "fig_V", "fig_M", "fig_curve_D")
SCROLL_WIDTH_JS = "() => [document.documentElement.scrollWidth, window.innerWidth]"


def open_at(browser, server, width: int, height: int, query: str = ""):
    context = browser.new_context(viewport={"width": width, "height": height})
    page = context.new_page()
    page.set_default_timeout(30_000)
    page.goto(server + "/" + (f"?{query}" if query else ""))
    wait_for_dashboard(page)
    page.locator(".results-card [data-q=load]").wait_for()
    return context, page


def box(page, name: str) -> dict:
    return page.locator(f'[role=img][aria-label="{FIGURE_LABELS[name]}"]').bounding_box()


def test_projector_mode_four_plots_on_one_screen(browser, server, tmp_path):
    context, page = open_at(browser, server, 1280, 720, "mode=present")
    try:
        sidebar = page.locator(".sidebar").first
        expect(sidebar).to_be_hidden()
        for name in MAIN:
            b = box(page, name)
            assert b["x"] >= 0 and b["y"] >= 0, name
            assert b["x"] + b["width"] <= 1280 and b["y"] + b["height"] <= 720, (name, b)
        # large type: the figure titles are 20 px in projector mode
        size = page.evaluate(
            "() => Bokeh.documents[0].get_model_by_name('fig_shape').title.text_font_size"
        )
        assert size == "20px"
        assert page.evaluate(SCROLL_WIDTH_JS) == [1280, 1280]
        page.screenshot(path=tmp_path / "present.png")
        # the sidebar is collapsible: the button shows it and hides it again
        page.locator(".sidebar-toggle button").click()
        expect(sidebar).to_be_visible()
        page.locator(".sidebar-toggle button").click()
        expect(sidebar).to_be_hidden()
    finally:
        context.close()


def test_tablet_sidebar_collapses_and_nothing_overflows(browser, server, tmp_path):
    context, page = open_at(browser, server, 768, 1024)
    try:
        sidebar = page.locator(".sidebar").first
        expect(sidebar).to_be_hidden()
        for title in ("Design", "Sensitivity", "Fit to data", "Design space", "Modes"):
            page.get_by_text(title, exact=True).first.click()
            page.locator(".bk-tab.bk-active").filter(has_text=title).wait_for()
            if title == "Modes":  # built on opening: measured once it is drawn
                page.locator(".modes-tab .modes-table table").first.wait_for()
                page.wait_for_timeout(1000)
                page.screenshot(path="/tmp/shots/tablet_modes.png", full_page=True)
            width, inner = page.evaluate(SCROLL_WIDTH_JS)
            assert inner == 768 and width <= 768, title
        page.get_by_text("Design", exact=True).first.click()
        page.screenshot(path=tmp_path / "tablet.png", full_page=True)
        # every main plot is whole on the page (none cut off at the right)
        for name in (*MAIN, "fig_curve_c"):
            b = box(page, name)
            assert b["x"] >= 0 and b["x"] + b["width"] <= 768, (name, b)
        # the sidebar opens on a tap, still without overflow, and its sliders work
        page.locator(".sidebar-toggle button").click()
        expect(sidebar).to_be_visible()
        assert page.evaluate(SCROLL_WIDTH_JS)[0] <= 768
        old = page.locator(".results-card [data-q=load]").inner_text()
        box_ = page.locator(".input-EI input")
        box_.fill("9")
        box_.press("Enter")
        page.locator(".results-card [data-q=load]").filter(has_not_text=old).wait_for()
        page.screenshot(path=tmp_path / "tablet_sidebar.png", full_page=True)
    finally:
        context.close()
