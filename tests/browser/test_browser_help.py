"""The controls' help texts in headless Chromium (app/page/help.py): one "?" button per control
named in them, opened with the keyboard, one popover showing the server's text as plain text,
closed by Escape (focus back on the button) or by a click elsewhere, and the allowed range
following the units."""

from __future__ import annotations

import pytest
from playwright.sync_api import expect

from app.dashboard import Dashboard

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]

#: every help button of the page (through shadow roots): the CSS classes of its host
BUTTONS_JS = """() => { const out = [];
  const walk = (r) => { for (const el of r.querySelectorAll('*')) {
      if (el.classList.contains('tire2d-help'))
        out.push([...el.getRootNode().host.classList].join(' '));
      if (el.shadowRoot) walk(el.shadowRoot); } };
  walk(document); return out; }"""

#: the CSS class of the focused element (through shadow roots)
FOCUSED_JS = """() => { let a = document.activeElement;
  while (a && a.shadowRoot && a.shadowRoot.activeElement) a = a.shadowRoot.activeElement;
  return a ? a.className : null; }"""


#: per help button: its host's CSS classes and the controls of the host (buttons, inputs,
#: selects) whose box it overlaps
OVERLAPS_JS = """() => { const out = [];
  const walk = (r) => { for (const el of r.querySelectorAll('*')) {
      if (el.classList.contains('tire2d-help')) {
        const b = el.getBoundingClientRect();
        const hit = [...el.getRootNode().querySelectorAll('button, input, select, textarea')]
          .filter(c => { const q = c.getBoundingClientRect();
            return q.width > 0 && b.left < q.right && q.left < b.right
              && b.top < q.bottom && q.top < b.bottom; })
          .map(c => c.tagName.toLowerCase());
        out.push([[...el.getRootNode().host.classList].join(' '), hit]); }
      if (el.shadowRoot) walk(el.shadowRoot); } };
  walk(document); return out; }"""


@pytest.fixture(scope="module")
def texts() -> dict[str, str]:
    """The help texts the server sends for a default page: name and text by CSS class."""
    return Dashboard(query={}).help.model.tags[0]


def test_one_help_button_per_control(app, texts):
    app.open()
    app.page.locator(".input-EI .tire2d-help").wait_for()
    hosts = app.page.evaluate(BUTTONS_JS)
    found = {key: sum(key in h.split() for h in hosts) for key in texts}
    assert found == {key: 1 for key in texts}
    assert len(hosts) == len(texts)
    for key, entry in texts.items():
        button = app.page.locator(f".{key} .tire2d-help")
        expect(button).to_have_attribute("aria-label", f"Help: {entry['name']}")


def test_help_buttons_cover_no_control(app, texts):
    """A "?" never lies over its control's buttons or boxes: on a button (Reset, Pin,
    Controls, the Report download, the FE check) or a group of them (units, prescribed
    input) it sat over the top-right corner, hiding part of the label."""
    app.open()
    app.page.locator(".fe-check-button .tire2d-help").wait_for()
    found = app.page.evaluate(OVERLAPS_JS)
    assert len(found) == len(texts)
    assert [(host, hit) for host, hit in found if hit] == []


def test_help_opens_with_the_keyboard_as_text(app, texts):
    app.open()
    page = app.page
    button = page.locator(".input-EI .tire2d-help")
    button.focus()
    page.keyboard.press("Enter")
    popover = page.locator(".tire2d-help-popover")
    expect(popover).to_be_visible()
    expect(button).to_have_attribute("aria-expanded", "true")
    assert popover.inner_text() == texts["input-EI"]["text"]
    assert "Allowed: 0.1 to 1000 N·m²." in popover.inner_text()
    assert popover.evaluate("e => e.children.length") == 0  # text only, no markup
    page.keyboard.press("Escape")
    expect(popover).to_be_hidden()
    expect(button).to_have_attribute("aria-expanded", "false")
    assert page.evaluate(FOCUSED_JS) == "tire2d-help"  # focus back on the button
    page.locator(".reset-button .tire2d-help").click()
    expect(popover).to_have_text(texts["reset-button"]["text"])
    page.locator(".results-card").click()
    expect(popover).to_be_hidden()
    assert app.errors == []


def test_help_text_follows_the_units(app):
    app.open()
    page = app.page
    page.locator(".units-select").get_by_text("US (in, lbf, psi)").click()
    page.locator(".input-P").filter(has_text="psi").wait_for()
    page.locator(".input-P .tire2d-help").click()
    expect(page.locator(".tire2d-help-popover")).to_contain_text("Allowed: 0 to 145 psi.")
