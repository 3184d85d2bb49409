"""In-process tests of the dashboard's player, report, projector mode and figure accessibility
(no browser): the Dashboard object driven through its state."""

from __future__ import annotations

import datetime as dt
import html
import itertools
import re

import numpy as np
import pytest
from bokeh.events import ButtonClick
from bokeh.models import SaveTool

from app.dashboard import Dashboard
from app.design import Design, cached_curve, cached_solve
from app.page.accessibility import FIGURE_LABELS, figures_of
from app.page.player import FRAMES_DEG
from app.page.present import GRID_W
from app.page.report import preset_differences, report_html
from app.plots.design import REGION_DASH, REGION_STYLE
from app.text import TextAlert
from tire2d_core import preset, solve

pytestmark = pytest.mark.timeout(300)


@pytest.fixture
def dash():
    d = Dashboard(query={})
    d.__panel__()
    return d


# ---------------------------------------------------------------------------------- player
def test_frames_span_the_load_curve_range():
    assert FRAMES_DEG[0] == 0.5 and FRAMES_DEG[-1] == 20.0
    assert np.allclose(np.diff(FRAMES_DEG), 0.5)


def test_player_steps_theta_and_every_plot_follows(dash):
    player = dash.player
    player.play()
    seen = []
    for _ in range(3):
        player.step()
        seen.append(dash.state.theta_L_deg)
        design, sol, _ = dash.design.last_result
        # the shown solution is the core's at this frame's θ_L
        assert design.theta_L_deg == seen[-1]
        assert sol.load == pytest.approx(solve(preset("thesis-2bar"), seen[-1]).load, rel=1e-12)
        assert f"{seen[-1]:.2f}" in dash.plots.fig_shape.title.text
        assert dash.plots.point.data["t"][0] == pytest.approx(seen[-1])
    assert seen == [10.5, 11.0, 11.5]  # from the frame nearest θ_L = 10°, upwards
    assert dash.sidebar.theta_control.input.value == pytest.approx(11.5)


@pytest.mark.parametrize(
    ("loop", "expected"),
    [
        ("reflect", [19.5, 20.0, 19.5, 19.0]),
        ("loop", [19.5, 20.0, 0.5, 1.0]),
    ],
)
def test_player_ends(dash, loop, expected):
    dash.state.theta_L_deg = 19.0
    dash.player.loop = loop
    dash.player.play()
    got = []
    for _ in range(4):
        dash.player.step()
        got.append(dash.state.theta_L_deg)
    assert got == expected and dash.player.playing


def test_player_once_goes_there_and_back_then_stops(dash):
    dash.state.theta_L_deg = 19.0
    dash.player.loop = "once"
    dash.player.play()
    for _ in range(200):
        if not dash.player.playing:
            break
        dash.player.step()
    assert not dash.player.playing
    assert dash.state.theta_L_deg == 0.5
    assert dash.player.frames_played == 2 + (len(FRAMES_DEG) - 1)  # up to 20°, down to 0.5°


@pytest.mark.parametrize(
    "touch",
    [
        lambda d: setattr(d.state, "EI", 9.0),
        lambda d: setattr(d.state, "theta_L_deg", 3.0),  # the θ_L slider itself
        lambda d: setattr(d.state, "corrected", False),
        lambda d: setattr(d.state, "preset", "thesis-0bar"),
        lambda d: d.state.reset(),
        lambda d: d.sidebar.pin_button._trigger_event(ButtonClick(d.sidebar.pin_button)),
        lambda d: setattr(d.tabs, "active", 1),
    ],
    ids=["slider", "theta", "checkbox", "preset", "reset", "pin", "tab"],
)
def test_player_stops_when_another_control_is_touched(dash, touch):
    dash.player.play()
    dash.player.step()
    touch(dash)
    assert not dash.player.playing
    theta = dash.state.theta_L_deg
    count = dash.design.update_count
    dash.player.step()  # a step arriving after the stop does nothing
    assert dash.state.theta_L_deg == theta and dash.design.update_count == count
    assert dash.player.button.label.startswith("▶")


# ---------------------------------------------------------------------------------- figures
def test_every_figure_has_a_save_tool_and_an_aria_label(dash):
    figs = figures_of(dash.plots)
    assert len(figs) == 7
    for f in figs:
        assert any(isinstance(t, SaveTool) for t in f.tools), f.name
        assert f.html_attributes["role"] == "img"
        assert f.html_attributes["aria-label"] == FIGURE_LABELS[f.name]


def _srgb_to_lab(hex_colour: str, sim: np.ndarray) -> np.ndarray:
    c = np.array([int(hex_colour[i : i + 2], 16) for i in (1, 3, 5)]) / 255
    lin = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    rgb = np.clip(sim @ lin, 0, 1)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
    x = xyz @ rgb / np.array([0.9505, 1.0, 1.089])
    f = np.where(x > 0.008856, np.cbrt(x), 7.787 * x + 16 / 116)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def test_region_colours_distinct_for_red_green_colour_blindness():
    """CIELAB distance ≥ 20 between every pair of region colours in normal vision and as seen
    with deuteranopia and protanopia (Machado et al. 2009, severity 1); the regions also differ
    by dash."""
    deuteranopia = np.array(
        [
            [0.367322, 0.860646, -0.227968],
            [0.280085, 0.672501, 0.047413],
            [-0.01182, 0.04294, 0.968881],
        ]
    )
    protanopia = np.array(
        [
            [0.152286, 1.052583, -0.204868],
            [0.114503, 0.786281, 0.099216],
            [-0.003882, -0.048116, 1.051998],
        ]
    )
    colours = [c for c, _ in REGION_STYLE.values()]
    for sim in (np.eye(3), deuteranopia, protanopia):
        for a, b in itertools.combinations(colours, 2):
            assert np.linalg.norm(_srgb_to_lab(a, sim) - _srgb_to_lab(b, sim)) >= 20, (a, b)
    # the old red/green pair fails the same check (the test can fail)
    old = np.linalg.norm(
        _srgb_to_lab("#d62728", deuteranopia) - _srgb_to_lab("#2ca02c", deuteranopia)
    )
    assert old < 20
    assert len(set(REGION_DASH.values())) == 3


# ---------------------------------------------------------------------------------- report
def _report(design: Design, **kw) -> str:
    sol = cached_solve(
        design.params, design.theta_L_deg, design.m, design.corrected, design.sidewall_law
    )
    curve = cached_curve(design.params, design.m, design.corrected, design.sidewall_law)
    return report_html(design, sol, curve, "thesis-2bar", **kw)


def test_preset_differences():
    p = preset("thesis-2bar")
    assert preset_differences(Design(p, 10.0, None, True, "bilinear"), "thesis-2bar") == []
    diffs = preset_differences(
        Design(p.replace(GA=1600.0), 12.0, 4, False, "three-region"), "thesis-2bar"
    )
    assert diffs == [
        "GA = 1.600 kN (preset 0.8000)",
        "θ_L = 12.00°",
        "series m = 4",
        "P* correction off",
        "three-region sidewall law",
    ]


def test_report_holds_title_numbers_parameters_and_options():
    p = preset("thesis-2bar").replace(GA=1600.0)
    design = Design(p, 12.0, None, True, "bilinear")
    text = _report(design, day=dt.date(2026, 3, 4))
    title = re.search(r"<title>(.*?)</title>", text).group(1)
    assert (
        html.unescape(title)
        == "tire2d report 2026-03-04: thesis-2bar with GA = 1.600 kN (preset 0.8000), θ_L = 12.00°"
    )
    sol = solve(p, 12.0)
    assert f"{sol.load * 1e-3:.3f}" in text  # 4 significant digits, kN
    assert f"{sol.deflection * 1e3:.2f}" in text  # mm
    for name in ("Belt shear stiffness (GA)", "Sidewall law", "P* correction", "converged"):
        assert html.escape(name) in text
    # the figures by name, BokehJS inline: nothing is loaded from elsewhere
    for name in FIGURE_LABELS:
        assert f'"name":"{name}"' in text.replace(" ", "")
    assert not re.search(r"<script[^>]+src=", text)
    assert not re.search(r"<link[^>]+href=", text)


def test_report_escapes_text():
    design = Design(preset("thesis-2bar"), 10.0, None, True, "bilinear")
    text = _report(design, notes=["<img src=x onerror=alert(1)>"], pins=())
    assert "<img src=x" not in text
    assert "&lt;img src=x onerror=alert(1)&gt;" in text


def test_report_download_of_the_dashboard(dash):
    dash.state.EI = 9.0
    text = dash.downloads.report().read()
    assert "EI = 9.000 N·m² (preset 6.000)" in html.unescape(text)
    assert (
        dash.downloads.download_report.filename
        == f"tire2d_report_{dt.date.today().isoformat()}.html"
    )


def test_the_report_draws_the_pins_curves_as_drawn_without_computing_them(monkeypatch):
    """The report runs on the event loop: it takes each pin's curve as the Design tab drew
    it, not from the memo, which a class's later designs may have emptied (then it would
    compute every pin's curve there)."""
    import app.tabs.design as design_tab

    d = Dashboard(query={})
    d.design.pin()
    d.state.GA = 1600.0
    d.design.pin()
    d.state.P = 1e5  # the redraw draws both pins' curves
    drawn = [
        c
        for c, _ in design_tab.compute(
            d.state.design_request(), tuple(d.design.pins), True, d.state.units
        ).pin_curves
    ]
    cached_curve.cache_clear()

    def no_compute(*args):
        raise AssertionError("the report computed a pin's curve")

    monkeypatch.setattr(cached_curve, "__wrapped__", no_compute)  # the memo computes: fails
    text = html.unescape(d.downloads.report().read())
    assert "pin 1: " in text and "pin 2: " in text
    pinned = d.design.pinned_curves()
    assert [p for p, _ in pinned] == d.design.pins
    for (_, c), again in zip(pinned, drawn, strict=True):
        np.testing.assert_array_equal(c.load, again.load)


# ---------------------------------------------------------------------------------- present
def test_projector_mode_four_plots_on_1280_by_720():
    d = Dashboard(query={"mode": "present"})
    layout = d.__panel__()
    assert d.mode == "present" and not d.design.status.visible
    grid = layout.select(lambda o: "projector-grid" in (getattr(o, "css_classes", None) or []))[0]
    rows = grid.objects
    widths = [sum(GRID_W + 10 for _ in row.objects) for row in rows]
    assert max(widths) <= 1280
    p = d.plots
    column_h = p.fig_N.height + p.fig_V.height + p.fig_M.height
    heights = [max(p.fig_shape.height, p.fig_pressure.height), max(column_h, p.fig_curve_D.height)]
    assert sum(heights) + 4 * 2 + 80 <= 720  # + the margins, the tab bar and the header
    assert p.fig_shape.title.text_font_size == "20px"
    assert all(
        r.glyph.line_width >= 3.5 * 1.7 - 1e-9
        for r in p.fig_shape.renderers
        if getattr(r.glyph, "line_color", None) == REGION_STYLE["contact"][0]
    )
    # the sidebar starts hidden in projector mode (the "☰ Controls" button shows it)
    sidebar = d.sidebar.column  # the sidebar's Bokeh column (app.page.sidebar)
    assert "sidebar" in sidebar.css_classes and "sidebar-closed" in sidebar.css_classes


def test_bad_mode_reported_as_text():
    d = Dashboard(query={"mode": "<b>big</b>"})
    assert d.mode == ""
    # the status box holds plain text and shows it as text (app.text.TextAlert)
    assert "mode='<b>big</b>' is not 'present'" in d.design.status.object
    assert isinstance(d.design.status, TextAlert)
