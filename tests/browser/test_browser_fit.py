"""The "Fit to data" tab in headless Chromium: upload a synthetic CSV, run, see the result and
the fitted curves, apply to the sliders; the sidebar answers while a fit runs; Cancel; a bad
CSV gets a message naming its line. Numbers in the page are checked against the core."""

from __future__ import annotations

import math

import pytest

from app.tabs.fit import example_measurements
from tire2d_core import preset
from tire2d_core.studies.fit import fit
from tire2d_core.studies.measurements import read_measurements

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]


def open_tab(app):
    app.open()
    app.page.get_by_text("Fit to data", exact=True).click()
    app.page.locator(".fit-tab").wait_for()


def shadow_text(app, css: str) -> str:
    return app.page.locator(css).evaluate_all(
        "els => els.map(e => (e.shadowRoot || e).textContent).join(' ')"
    )


def upload(app, path) -> None:
    """Through the FileDropper's (FilePond's) file input."""
    app.page.locator(".fit-upload input[type=file]").set_input_files(str(path))


@pytest.fixture
def csv_file(tmp_path):
    f = tmp_path / "rig.csv"
    f.write_text(example_measurements().to_csv())
    return f


def test_upload_run_see_curves_and_apply(app, csv_file):
    open_tab(app)
    upload(app, csv_file)
    app.page.locator(".fit-data-summary").filter(has_text="30 points at 1, 2, 3 bar").wait_for()
    assert len(app.source("fit_points_D", "x")) == 30
    app.page.locator(".fit-run button").click()
    app.page.locator(".fit-result").filter(has_text="RMS residual").wait_for(timeout=60_000)
    assert "done:" in shadow_text(app, ".fit-progress-text")
    # the page shows the core's fit of the same file
    api = fit(read_measurements(csv_file), ["EI", "GA", "K_rT"], start=preset("thesis-2bar"))
    shown = float(app.page.locator(".fit-result [data-v=EI]").inner_text())
    assert math.isclose(shown, api.values["EI"], rel_tol=1e-3)
    # one fitted curve per pressure over the data
    xs = app.page.evaluate("""() => Bokeh.documents[0].get_model_by_name('fit_curves_D')
        .data.xs.map(a => Array.from(a))""")
    assert len(xs) == 3 and all(max(x) > 40.0 for x in xs)
    labels = app.page.evaluate("""() => Array.from(Bokeh.documents[0]
        .get_model_by_name('fit_curves_D').data.fit_label)""")
    assert labels == ["1 bar fit", "2 bar fit", "3 bar fit"]
    app.page.screenshot(path="/tmp/shots/fit_tab.png", full_page=True)
    # apply: the fitted set at the sidebar's pressure (2 bar) goes into the sliders
    app.page.locator(".fit-apply button").click()
    app.page.locator(".fit-apply-note").filter(
        has_text="Applied the fitted set at 2 bar"
    ).wait_for()
    app.page.wait_for_function("""() => { const doc = Bokeh.documents[0];
        const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
        const m = models.find(m => m.css_classes && m.css_classes.includes('input-EI'));
        return m && Math.abs(m.value - 6.0) > 1e-6; }""")
    app.page.get_by_text("Design", exact=True).click()
    ei = float(app.input_value("EI"))
    assert math.isclose(ei, api.values["EI"], rel_tol=1e-3)
    assert math.isclose(float(app.input_value("K_rT")), api.values["K_rT"] * 1e-3, rel_tol=1e-3)
    assert float(app.input_value("P")) == 2.0
    assert app.errors == []


def test_sidebar_stays_responsive_and_cancel(app, csv_file):
    open_tab(app)
    upload(app, csv_file)
    app.page.locator(".fit-data-summary").filter(has_text="30 points").wait_for()
    # a longer fit: 7 unknowns (K_θ = C·P + D, F_p per pressure), several seconds
    app.page.locator(".fit-k-linear input").check()
    app.page.locator(".fit-free-F-p input").check()
    app.page.locator(".fit-pp-F-p input").check()
    app.page.locator(".fit-run button").click()
    app.page.locator(".fit-progress-text").filter(has_text="model evaluations:").wait_for()
    old = app.card("load")
    app.type_value("GA", "1.2")
    app.wait_card_change("load", old, timeout=10_000)
    assert "done:" not in shadow_text(app, ".fit-progress-text")  # still fitting
    app.page.locator(".fit-cancel button").click()
    app.page.locator(".fit-status").filter(has_text="Fit cancelled").wait_for(timeout=30_000)
    assert app.errors == []


def test_data_without_counter_deflection_is_shown_with_its_warning(app, tmp_path):
    """A header and one row, no counter-deflection column: the counter-deflection figure is
    hidden and the warning shown; with the new points in the same message BokehJS threw
    (RangeError in the legend) and dropped the summary and the warning."""
    open_tab(app)
    two = tmp_path / "two.csv"
    two.write_text("pressure_bar,deflection_mm,load_kN\n2,10,2.5\n")
    upload(app, two)
    app.page.locator(".fit-data-summary").filter(has_text="1 point at 2 bar").wait_for()
    app.page.locator(".fit-data-status").filter(has_text="need at least 4").wait_for()
    assert "Too few points to fit" in shadow_text(app, ".fit-data-status")
    app.page.wait_for_function(  # the points come in the next message
        "() => Bokeh.documents[0].get_model_by_name('fit_points_D').data.x.length === 1"
    )
    assert app.source("fit_points_D", "x") == [10.0]
    assert app.errors == []


def test_bad_csv_names_the_line(app, tmp_path):
    open_tab(app)
    bad = tmp_path / "bad.csv"
    bad.write_text("pressure_bar,deflection_mm,load_kN\n2,10,1.8\n2,20,-3.6\n")
    upload(app, bad)
    msg = app.page.locator(".fit-data-status").filter(has_text="line 3")
    msg.wait_for()
    assert "bad.csv line 3: load_kN = -3.6 must be positive" in shadow_text(app, ".fit-data-status")
    assert app.page.locator(".fit-run button").is_disabled()
    # a huge upload is refused in the browser, before it is sent (the server checks too)
    big = tmp_path / "big.csv"
    big.write_text("pressure_bar,deflection_mm,load_kN\n" + "2,10,1.8\n" * 2_000_000)
    upload(app, big)
    app.page.locator(".fit-upload").filter(has_text="File is too large").wait_for()
    assert "Maximum file size is 1 MB" in app.text()
    assert app.page.locator(".fit-run button").is_disabled()
    assert "Traceback" not in app.text()
    assert app.errors == []
