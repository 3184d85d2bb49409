"""The dashboard object without a browser or server (fast): URL state, errors, downloads,
pins.  Not marked ``browser``."""

from __future__ import annotations

import csv
import io
import json

import pytest

from app.dashboard import Dashboard
from app.design import Design, diff_text
from app.serve.server import websocket_origins
from tire2d_core import preset
from tire2d_core.errors import ConvergenceError
from tire2d_core.model.params import parameter_specs
from tire2d_core.model.solver import solve


@pytest.fixture(scope="module")
def dash():
    return Dashboard(query={})


def test_controls_come_from_metadata(dash):
    for spec in parameter_specs():
        ctl = dash.sidebar.controls[spec.name]
        assert ctl.input.title.startswith(spec.symbol)
        assert spec.display_unit in ctl.input.title
        assert ctl.log == spec.log
        assert ctl.slider.title.startswith(spec.label)  # the slider's title is the label
        assert ctl.slider.title.endswith(" · log scale") == spec.log
        assert ctl.si_value == pytest.approx(getattr(preset("thesis-2bar"), spec.name))


def test_query_round_trip():
    d = Dashboard(
        query={
            "EA": "2e7",
            "P": "150000",
            "theta_L_deg": "12.5",
            "m": "converged",
            "corrected": "false",
            "law": "three-region",
            "mag": "5",
        }
    )
    assert d.design.status.visible is False
    q = d.query()
    d2 = Dashboard(query=q)
    assert d2.state.current_design() == d.state.current_design()
    assert d2.state.current_design() == Design(
        preset("thesis-2bar").replace(EA=2e7, P=1.5e5), 12.5, None, False, "three-region"
    )


def test_bad_query_reported_and_defaults_used():
    d = Dashboard(
        query={"EA": "nan", "K_rT": "-1", "theta_L_deg": "0.1", "bogus": "3", "F_p": "1e5"}
    )
    text = d.design.status.object
    assert d.design.status.visible and d.design.status.alert_type == "warning"
    for part in ("EA='nan'", "K_rT='-1'", "theta_L_deg='0.1'", "'bogus'", "F_p"):
        assert part in text
    assert d.state.current_design().params == preset("thesis-2bar")


def test_bokeh_embedding_arguments_are_ignored_silently():
    """server_document() (autoload.js) adds its own bokeh-* arguments and resources=none: no
    notice for them, and the page's own keys beside them still apply; an unknown key is
    still reported."""
    bokeh_args = {
        "bokeh-autoload-element": "p1002",
        "bokeh-app-path": "/app",
        "bokeh-absolute-url": "https://example.org/app",
        "resources": "none",
    }
    d = Dashboard(query={**bokeh_args, "EI": "12"})
    assert not d.design.status.visible, d.design.status.object
    assert d.state.current_design().params == preset("thesis-2bar").replace(EI=12.0)
    d = Dashboard(query={**bokeh_args, "bokehx": "1"})
    assert d.design.status.visible and d.design.status.object.count("unknown URL parameter") == 1
    assert "'bokehx'" in d.design.status.object


def test_invalid_input_keeps_last_good(dash):
    good = dash.design.last_result
    dash.state.F_p = 1e6
    assert dash.design.status.alert_type == "danger"
    assert "F_p" in dash.design.status.object and "Traceback" not in dash.design.status.object
    assert dash.design.last_result is good
    assert "Last valid design" in dash.design.card.object
    dash.state.F_p = 0.0
    dash.state.theta_L_deg = 0.2
    assert "θ_L" in dash.design.status.object and dash.design.status.alert_type == "danger"
    dash.state.theta_L_deg = 10.0
    assert dash.design.status.visible is False
    assert "Last valid design" not in dash.design.card.object


def test_convergence_error_is_shown_not_raised(monkeypatch):
    import app.tabs.design as design_tab

    d = Dashboard(query={})
    good = d.design.last_result

    def failing(*args, **kw):
        raise ConvergenceError("root of u_r = u_r0 not found beyond θ_L (test)")

    monkeypatch.setattr(design_tab, "cached_solve", failing)
    d.state.GA = 1234.0
    assert d.design.status.alert_type == "danger"
    assert "did not converge" in d.design.status.object and "root of u_r" in d.design.status.object
    assert d.design.last_result is good

    def broken(*args, **kw):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(design_tab, "cached_solve", broken)
    d.state.GA = 1235.0
    assert d.design.status.alert_type == "danger" and "Unexpected error" in d.design.status.object
    assert "Traceback" not in d.design.status.object and d.design.last_result is good


def test_downloads_match_the_core(dash):
    sol = solve(preset("thesis-2bar"), 10.0)
    fields = list(csv.DictReader(dash.downloads.fields_csv()))
    assert len(fields) == len(sol.fields.theta)
    assert float(fields[0]["u_r_m"]) == pytest.approx(sol.fields.u_r[0], rel=1e-9)
    curve = list(csv.DictReader(dash.downloads.curve_csv()))
    assert len(curve) == 40
    data = json.load(io.StringIO(dash.downloads.design_json().getvalue()))
    assert data["params"] == preset("thesis-2bar").to_dict()
    assert data["results"]["load_N"] == pytest.approx(sol.load, rel=1e-12)


def test_pins_and_diff_text():
    d = Dashboard(query={})
    d.design.pin()
    d.state.GA = 1600.0
    d.design.pin()
    d.state.P = 1e5
    assert len(d.design.pins) == 2
    labels = [item.label.value for item in d.plots.pin_items[0] if item.visible]
    assert labels[0].startswith("pin 1: ") and "GA = 0.800 (now 1.60) kN" in labels[0]
    assert "P = 2.00 (now 1.00) bar" in labels[1]
    a = Design(preset("thesis-2bar"), 10.0, None, True, "bilinear")
    assert diff_text(a, a) == "same as current"
    d.design.remove_pin(0)
    assert len(d.design.pins) == 1
    assert sum(item.visible for item in d.plots.pin_items[1]) == 1


def test_websocket_origins(monkeypatch):
    monkeypatch.delenv("TIRE2D_ALLOW_WEBSOCKET_ORIGIN", raising=False)
    assert websocket_origins(5006) == ["localhost:5006", "127.0.0.1:5006"]
    monkeypatch.setenv("TIRE2D_ALLOW_WEBSOCKET_ORIGIN", "a.example:80, b.example")
    assert websocket_origins(5006) == ["a.example:80", "b.example"]
    assert websocket_origins(5006, ["c:1"]) == ["c:1"]


def test_cdn_stylesheets_are_pointed_to_the_server():
    from bokeh.document import Document
    from bokeh.models import ImportedStyleSheet
    from panel.io.resources import CDN_DIST, LOCAL_DIST
    from panel.io.state import set_curdoc

    from app.page.stylesheets import local_stylesheets

    d = Dashboard(query={})
    doc = Document()
    root = d.__panel__().get_root(doc)
    doc.add_root(root)
    doc._template_variables["dist_url"] = LOCAL_DIST
    sheets = list(root.select({"type": ImportedStyleSheet}))
    assert sheets
    sheets[0].url = CDN_DIST + "css/loading.css"
    with set_curdoc(doc):
        local_stylesheets()
    after = root.select({"type": ImportedStyleSheet})
    assert not any(str(s.url).startswith(CDN_DIST) for s in after)
    assert sheets[0].url == LOCAL_DIST + "css/loading.css"


def test_the_figures_share_their_stateless_helpers():
    """One filter, one selection policy and one label policy for all the Design tab's
    figures (app.plots.tools.share_stateless), and every view, source and axis has one."""
    from bokeh.models import AllIndices, AllLabels, Axis, CDSView, ColumnDataSource

    from app.plots.design import Plots

    models = {m for fig in Plots().figures().values() for m in fig.references()}
    for owner, attr, kind in (
        (CDSView, "filter", AllIndices),
        (ColumnDataSource, "selection_policy", None),
        (Axis, "major_label_policy", AllLabels),
    ):
        used = {getattr(m, attr).id for m in models if isinstance(m, owner)}
        assert len(used) == 1, (owner.__name__, len(used))
        if kind is not None:
            assert isinstance(getattr(next(m for m in models if isinstance(m, owner)), attr), kind)


def test_the_figures_share_scales_tickers_and_formatters_and_projector_mode_its_own():
    """One linear scale for every figure's x and y, one basic ticker and one tick formatter
    for the axes that have the defaults (app.plots.tools.share_stateless); projector mode
    gives the three belt-force plots' y axes a ticker of their own (3 ticks) instead of
    changing the one every other axis shares."""
    from bokeh.models import Axis, BasicTicker, BasicTickFormatter, LinearScale, Plot

    from app.page.present import projector_style
    from app.plots.design import Plots

    plots = Plots()
    figs = list(plots.figures().values())
    models = {m for fig in figs for m in fig.references()}
    kinds = {LinearScale: 0, BasicTicker: 0, BasicTickFormatter: 0}
    for kind in kinds:
        kinds[kind] = sum(type(m) is kind for m in models)
    assert kinds == {LinearScale: 1, BasicTicker: 1, BasicTickFormatter: 1}, kinds
    assert all(type(f.x_scale) is LinearScale for f in models if isinstance(f, Plot))
    axes = [m for m in models if isinstance(m, Axis)]
    assert sum(type(a.ticker) is BasicTicker for a in axes) >= 8
    projector_style(plots)
    force_axes = {id(a) for f in (plots.fig_N, plots.fig_V, plots.fig_M) for a in f.yaxis}
    for fig in {m for f in figs for m in f.references() if isinstance(m, Plot)}:
        for axis in (*fig.xaxis, *fig.yaxis):
            if type(axis.ticker) is BasicTicker:
                assert (axis.ticker.desired_num_ticks == 3) == (id(axis) in force_axes)
