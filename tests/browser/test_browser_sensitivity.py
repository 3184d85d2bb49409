"""The Sensitivity tab in headless Chromium: curve families and tornado for the sidebar's
design, recomputed when the sidebar changes, errors shown in the tab. Numbers in the page are
checked against the core."""

from __future__ import annotations

import math

import pytest

from tire2d_core import preset, solve
from tire2d_core.studies.sensitivity import normalized_sensitivities

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]


def open_tab(app):
    app.open()
    app.page.get_by_text("Sensitivity", exact=True).click()
    app.page.locator(".sensitivity-tab").wait_for()


def tornado(app) -> dict[str, tuple[float, float]]:
    data = app.page.evaluate("""() => {
        const s = Bokeh.documents[0].get_model_by_name('sens_tornado_source');
        return [Array.from(s.data.key), Array.from(s.data.at_D), Array.from(s.data.at_c)]; }""")
    return {n: (d, c) for n, d, c in zip(*data, strict=True)}


def sweep_labels(app) -> list[str]:
    return app.page.evaluate("""() => Array.from(
        Bokeh.documents[0].get_model_by_name('sens_sweep_source').data.label)""")


def wait_labels(app, prefix: str, n: int) -> list[str]:
    try:
        app.page.wait_for_function(
            """([p, n]) => { const s = Bokeh.documents[0]
            .get_model_by_name('sens_sweep_source'); const l = Array.from(s.data.label);
            return l.length === n && l.every(x => x.startsWith(p)); }""",
            arg=[prefix, n],
        )
    except Exception as e:  # say what the tab shows instead, so a failure can be explained
        status = app.page.locator(".sens-status").evaluate(
            "e => e.checkVisibility() ? (e.shadowRoot || e).textContent : '(hidden)'"
        )
        pytest.fail(
            f"no {n} curves '{prefix}…' in the tab ({type(e).__name__}); labels shown: "
            f"{sweep_labels(app)}; tab message: {status}"
        )
    return sweep_labels(app)


def test_tab_shows_curve_families_and_tornado_of_the_core(app):
    open_tab(app)
    labels = wait_labels(app, "GA ×", 5)
    assert labels[0].startswith("GA ×0.5") and labels[-1].startswith("GA ×2")
    app.page.wait_for_function("""() => Bokeh.documents[0]
        .get_model_by_name('sens_tornado_source').data.name.length === 10""")
    shown = tornado(app)
    p = preset("thesis-2bar")
    d = solve(p, 10.0).deflection
    expected = {s.name: s for s in normalized_sensitivities(p, d)}
    # the bars are the core's numbers (labels end with the symbol in brackets)
    assert set(shown) == set(expected)
    for name, (at_d, at_c) in shown.items():
        s = expected[name]
        assert math.isclose(at_d, s.load_at_deflection, rel_tol=1e-9, abs_tol=1e-12)
        assert math.isclose(at_c, s.load_at_counter_deflection, rel_tol=1e-9, abs_tol=1e-12)
    # largest bar on top (Bokeh's categorical axis lists bottom to top)
    mags = [max(abs(a), abs(b)) for a, b in shown.values()]
    assert mags == sorted(mags)
    app.page.screenshot(path="/tmp/shots/sensitivity_tab.png", full_page=True)
    assert app.errors == []


def test_varied_input_and_sidebar_change_recompute(app):
    open_tab(app)
    wait_labels(app, "GA ×", 5)
    before = tornado(app)
    app.page.locator(".sens-name select").select_option(label="Belt bending stiffness (EI) [N·m²]")
    wait_labels(app, "EI ×", 5)
    # a sidebar change while the tab is shown recomputes the study for the new design
    app.type_value("K_theta", "120")
    app.page.wait_for_function(
        """(old) => { const s = Bokeh.documents[0]
        .get_model_by_name('sens_tornado_source');
        return s.data.at_D.length === 10 && Math.abs(s.data.at_D[9] - old) > 1e-6; }""",
        arg=list(before.values())[-1][0],
    )
    assert app.errors == []


def test_bad_levels_give_a_message_in_the_tab(app):
    open_tab(app)
    wait_labels(app, "GA ×", 5)
    box = app.page.locator(".sens-hi input")
    box.fill("0.2")
    box.press("Enter")
    msg = app.page.locator(".sens-status").filter(has_text="must exceed")
    msg.wait_for()
    assert "Largest level (×0.2) must exceed the smallest (×0.5)" in msg.evaluate(
        "e => (e.shadowRoot || e).textContent"
    )
    assert "Traceback" not in app.text()
