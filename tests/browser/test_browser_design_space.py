"""The "Design space" tab in headless Chromium: upload a small sweep's output, change the
axes and see the plot follow, the current design marked, a bad file reported."""

from __future__ import annotations

import math

import pyarrow.parquet as pq
import pytest

from tire2d_core import preset
from tire2d_core.studies.sweep_outputs import evaluate_design

pytestmark = [pytest.mark.browser, pytest.mark.timeout(180)]


def _open_tab(app):
    app.open()
    app.page.get_by_text("Design space", exact=True).click()
    app.page.locator(".ds-upload input[type=file]").wait_for(state="attached")


def _axis_label(app, which: str) -> str:
    return app.page.evaluate(
        """(which) => { const f = Bokeh.documents[0].get_model_by_name('ds_figure');
                        const ax = which === 'x' ? f.below[0] : f.left[0];
                        return ax.axis_label.text; }""",
        which,
    )


def finite(values):
    return sorted(v for v in values if not math.isnan(v))


def test_upload_change_axes_current_design_marked(app, small_sweep, tmp_path):
    """Screenshots (design_space*.png) go to the test's tmp_path, to look at."""
    sweep_file, settings = small_sweep
    _open_tab(app)
    page = app.page
    page.locator(".ds-upload input[type=file]").set_input_files(str(sweep_file))
    page.wait_for_function("""() => { const s = Bokeh.documents[0]
        .get_model_by_name('ds_points'); return s && s.data.x && s.data.x.length === 12; }""")
    table = pq.read_table(sweep_file).to_pydict()
    # y: the load at 10 mm in kN, as in the file
    ys = app.source("ds_points", "y")
    assert finite(ys) == pytest.approx(finite(v * 1e-3 for v in table["load_N_at_D_0.01m"]))
    assert len(finite(ys)) == table["status"].count("ok") < 12
    assert _axis_label(app, "y") == "Load at D = 10 mm [kN]"
    # the current design (sidebar: the 2 bar preset) is marked with the sweep's settings
    expect, _ = evaluate_design(preset("thesis-2bar"), settings)
    # (computed off the event loop: it may follow the points)
    page.wait_for_function("""() => Bokeh.documents[0]
        .get_model_by_name('ds_current').data.y.length === 1""")
    assert app.source("ds_current", "y") == [pytest.approx(expect["load_N_at_D_0.01m"] * 1e-3)]
    body = app.text()
    assert "small_sweep.parquet" in body and "12 designs" in body
    page.screenshot(path=str(tmp_path / "design_space.png"), full_page=True)

    # another output on y, another input on x: the plot follows
    page.locator(".ds-y select").select_option(label="Vertical stiffness at F = 2 kN [kN/mm]")
    page.wait_for_function("""() => Bokeh.documents[0].get_model_by_name('ds_figure')
        .left[0].axis_label.text.startsWith('Vertical stiffness')""")
    ks = app.source("ds_points", "y")
    assert finite(ks) == pytest.approx(
        finite(v * 1e-6 for v in table["stiffness_N_per_m_at_F_2000N"])
    )
    page.locator(".ds-x select").select_option(label="Inflation pressure P [bar]")
    page.locator(".ds-logx input").uncheck()
    page.wait_for_function("""() => Bokeh.documents[0].get_model_by_name('ds_figure')
        .below[0].axis_label.text === 'Inflation pressure P [bar]'""")
    assert sorted(app.source("ds_points", "x")) == pytest.approx(
        sorted(v * 1e-5 for v in table["P"])
    )
    assert app.source("ds_current", "x") == [pytest.approx(2.0)]
    expect_k = expect["stiffness_N_per_m_at_F_2000N"] * 1e-6
    assert app.source("ds_current", "y") == [pytest.approx(expect_k)]

    # the marker follows the sidebar
    app.page.get_by_text("Design space", exact=True).wait_for()
    app.type_value("P", "2.5")
    page.wait_for_function("""() => { const s = Bokeh.documents[0]
        .get_model_by_name('ds_current'); return s.data.x.length === 1
        && Math.abs(s.data.x[0] - 2.5) < 1e-9; }""")
    page.screenshot(path=str(tmp_path / "design_space_axes.png"), full_page=True)
    assert app.errors == []


def test_bad_file_gives_a_message(app, tmp_path):
    _open_tab(app)
    bad = tmp_path / "notes.parquet"
    bad.write_text("this is not a parquet file")
    app.page.locator(".ds-upload input[type=file]").set_input_files(str(bad))
    app.page.locator(".ds-message").filter(
        has_text="notes.parquet is not a readable Parquet file"
    ).wait_for()
    assert "Traceback" not in app.text()
    assert app.errors == []


def test_too_large_a_file_is_refused_in_the_browser(app, tmp_path):
    """Over the limit (100 MB): a message in the drop area, nothing sent, the session lives."""
    _open_tab(app)
    big = tmp_path / "big.parquet"
    with open(big, "wb") as f:
        f.truncate(120 * 2**20)  # sparse: no disk space used
    sent: list[int] = []
    app.page.on("websocket", lambda ws: ws.on("framesent", lambda p: sent.append(len(p))))
    app.page.locator(".ds-upload input[type=file]").set_input_files(str(big))
    app.page.locator(".ds-upload").filter(has_text="File is too large").wait_for()
    assert "Maximum file size is 104.9 MB" in app.text()
    assert max(sent, default=0) < 2**20  # no chunk of the file went to the server
    # the session still answers
    app.page.get_by_text("Design", exact=True).click()
    load = app.card("load")
    app.type_value("P", "2.5")
    app.wait_card_change("load", load)
    assert "Traceback" not in app.text()
    assert app.errors == []


def test_warned_designs_hollow_and_hidden(app, small_sweep, tmp_path):
    """The sweep's designs outside the model's assumptions (all of the small sweep's ok
    ones: the P* membrane term carries most of their load) are drawn hollow under their
    own legend entry; the box hides them. Screenshot: design_space_warned.png."""
    from app.tabs.design_space import WARNED_LABEL

    sweep_file, _ = small_sweep
    _open_tab(app)
    page = app.page
    page.locator(".ds-upload input[type=file]").set_input_files(str(sweep_file))
    page.wait_for_function("""() => { const s = Bokeh.documents[0]
        .get_model_by_name('ds_points'); return s && s.data.x && s.data.x.length === 12; }""")
    table = pq.read_table(sweep_file).to_pydict()
    warned = [bool(w) for w in table["assumption_warnings"]]
    assert any(warned)
    got = page.evaluate(
        "() => Bokeh.documents[0].get_model_by_name('ds_warned').booleans.map(Boolean)"
    )
    assert got == warned
    visible = """() => Bokeh.documents[0].get_model_by_name('ds_warned_points').visible"""
    assert page.evaluate(visible) is True
    labels = page.evaluate("""() => Bokeh.documents[0].get_model_by_name('ds_figure')
        .center.find(m => m.items !== undefined).items.map(it => {
          const l = it.label; return String((l && typeof l === 'object') ? l.value : l); })""")
    assert WARNED_LABEL in labels
    n_ok = table["status"].count("ok")
    assert f"{n_ok} outside the model's assumptions (hollow)" in app.text()
    page.screenshot(path=str(tmp_path / "design_space_warned.png"), full_page=True)
    page.locator(".ds-hide-warned input").check()
    page.wait_for_function(f"() => !({visible})()")
    page.get_by_text("(hidden)").first.wait_for()
    assert "0 points on this plot" in app.text()
    page.locator(".ds-hide-warned input").uncheck()
    page.wait_for_function(visible)
    assert app.errors == []
