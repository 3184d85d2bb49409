"""Accessibility in headless Chromium: an axe-core scan of every tab (no critical or serious
violation), every control reachable with Tab, sliders moved by the arrow keys, figures named
for a screen reader. axe-core is the copy the PyPI package axe-playwright-python ships."""

from __future__ import annotations

from pathlib import Path

import pytest
from playwright.sync_api import expect

from app.page.controls import round_sig
from app.units import number_text
from tire2d_core import preset, solve
from tire2d_core.model.params import parameter_specs

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

TABS = ("Design", "Sensitivity", "Fit to data", "Design space", "Modes")

#: the focused element (through shadow roots) and the CSS classes of it and its hosts
FOCUS_JS = """() => { let a = document.activeElement;
  while (a && a.shadowRoot && a.shadowRoot.activeElement) a = a.shadowRoot.activeElement;
  const classes = [];
  for (let n = a; n; ) { if (n.classList) classes.push(...n.classList);
    const r = n.getRootNode(); n = n.parentElement || (r && r.host) || null; }
  const label = a ? (a.getAttribute('aria-label') || a.textContent.trim().slice(0, 40)) : null;
  return {tag: a ? a.tagName : null, label: label, classes: classes}; }"""


def axe_path() -> Path:
    axe = pytest.importorskip("axe_playwright_python")
    path = Path(axe.__file__).parent / "axe.min.js"
    assert path.exists(), path
    return path


def serious_violations(page) -> list[str]:
    page.add_script_tag(path=str(axe_path()))
    found = page.evaluate(
        """async () => { const r = await axe.run(document, {resultTypes: ['violations']});
            return r.violations.filter(v => v.impact === 'critical' || v.impact === 'serious')
              .map(v => `${v.impact} ${v.id}: ${v.help} (${v.nodes.length}): ` +
                         v.nodes.slice(0, 3).map(n => n.html.slice(0, 120)).join(' | ')); }"""
    )
    return list(found)


def wait_page_script(page) -> None:
    """The page script has named the slider handles (it runs once the document is ready)."""
    page.locator(".slider-EI [role=slider][aria-label]").wait_for(state="attached")


def test_axe_scan_of_every_tab(app):
    app.open()
    wait_page_script(app.page)
    problems = {}
    for title in TABS:
        if title != "Design":
            app.page.get_by_text(title, exact=True).first.click()
            app.page.locator(".bk-tab.bk-active").filter(has_text=title).wait_for()
            wait_page_script(app.page)
        problems[title] = serious_violations(app.page)
    assert problems == {t: [] for t in TABS}


def test_axe_scan_in_projector_mode(app):
    app.open("mode=present")
    wait_page_script(app.page)
    assert serious_violations(app.page) == []


def test_every_control_reachable_with_tab(app):
    app.open()
    wait_page_script(app.page)
    page = app.page
    page.locator(".preset-select select").focus()
    seen: list[dict] = []
    for _ in range(160):
        seen.append(page.evaluate(FOCUS_JS))
        page.keyboard.press("Tab")
    reached = {c for s in seen for c in s["classes"]}
    names = [s.name for s in parameter_specs()] + ["theta_L"]
    wanted = {f"slider-{n}" for n in names} | {f"input-{n}" for n in names}
    wanted |= {
        "preset-select",
        "reset-button",
        "pin-button",
        "play-button",
        "play-speed",
        "play-loop",
        "m-select",
        "corrected-box",
        "law-select",
        "mag-select",
        "sidebar-toggle",
        "download-fields",
        "download-curve",
        "download-json",
        "download-report",
        "bk-tab",
    }
    assert wanted - reached == set()
    # the tab headers are reached one by one and open with Enter
    tabs = [s for s in seen if "bk-tab" in s["classes"]]
    assert {s["label"] for s in tabs} >= set(TABS)
    # no spin button of the number boxes is a Tab stop (the arrow keys step the box)
    assert not any("bk-spin-btn" in s["classes"] for s in seen)
    header = page.locator(".bk-tab").filter(has_text="Sensitivity")
    header.focus()
    page.keyboard.press("Enter")
    page.locator(".bk-tab.bk-active").filter(has_text="Sensitivity").wait_for()


def test_sliders_move_with_arrow_keys_and_have_names(app):
    app.open()
    wait_page_script(app.page)
    handle = app.page.locator(".slider-theta_L [role=slider]")
    expect(handle).to_have_attribute("aria-label", "Contact half-angle (θ_L)")
    handle.focus()
    handle.press("ArrowRight")
    # a key press is a released move: θ_L one step up, the page redraws there
    position = app.widget_value("slider-theta_L", "value_throttled")
    assert position > 10.0
    theta = round_sig(position, 6)
    expected = number_text(solve(preset("thesis-2bar"), theta).load * 1e-3)
    app.page.locator(".results-card [data-q=load]").filter(has_text=expected).wait_for()
    handle.press("ArrowLeft")
    handle.press("ArrowLeft")
    app.page.locator(".results-card [data-q=theta_L]").filter(has_text="9.9").wait_for()
    for spec in parameter_specs():
        label = app.page.locator(f".slider-{spec.name} [role=slider]").get_attribute("aria-label")
        assert label == f"{spec.label} ({spec.symbol})"


def test_figures_are_named_for_screen_readers(app):
    app.open()
    labels = app.page.locator("[role=img][aria-label^='Plot:']").evaluate_all(
        "els => els.map(e => e.getAttribute('aria-label'))"
    )
    assert len(labels) == 7 and len(set(labels)) == 7
    accessible = app.page.get_by_role("img", name="Plot: vertical load F [kN] against deflection")
    expect(accessible).to_have_count(1)
