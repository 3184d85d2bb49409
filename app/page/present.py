"""Projector mode (``?mode=present``), the collapsible sidebar and the narrow-screen layout.

- :func:`projector_style` enlarges the Design tab's figures' fonts and lines and sizes the four
  main plots (deformed belt, contact pressure, belt forces, load vs deflection) for a 2 × 2
  grid on one 1280 × 720 screen (:func:`projector_grid`).
- :func:`collapsible` gives the sidebar a "☰ Controls" button that hides and shows it in the
  browser (no server round trip). Below :data:`NARROW_PX` of window width (a tablet) the
  sidebar starts hidden; in projector mode it always does.
- :func:`fit_narrow_screens` lets every row of the page wrap and no element grow wider than
  its container, so nothing overflows the window at 768 px.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import panel as pn
from bokeh.models import BasicTicker, Button, CustomJS, GlyphRenderer, Legend

__all__ = [
    "PRESENT",
    "NARROW_PX",
    "mode_from_query",
    "projector_style",
    "projector_grid",
    "collapsible",
    "fit_narrow_screens",
]

#: value of the URL's ``mode`` for projector mode
PRESENT = "present"
#: window width [px] below which the sidebar starts hidden and rows wrap
NARROW_PX = 1000
#: projector sizes: figure width [px], main plots' height [px], font sizes [px]
GRID_W, GRID_H = 620, 300
TITLE_PX, AXIS_PX, TICK_PX, LEGEND_PX = 20, 17, 15, 14
LINE_SCALE = 1.7


def mode_from_query(query: dict[str, str]) -> tuple[str, list[str]]:
    """``("present" | "", notices)`` from the URL's ``mode`` (anything else is reported)."""
    text = query.get("mode")
    if text is None or text in ("", "normal"):
        return "", []
    if text == PRESENT:
        return PRESENT, []
    return "", [f"mode={text!r} is not 'present'; using the normal layout"]


def _enlarge(fig: Any, height: int | None) -> None:
    fig.width = GRID_W
    if height is not None:
        fig.height = height
    if fig.title is not None:
        fig.title.text_font_size = f"{TITLE_PX}px"
    for axis in (*fig.xaxis, *fig.yaxis):
        axis.axis_label_text_font_size = f"{AXIS_PX}px"
        axis.major_label_text_font_size = f"{TICK_PX}px"
        axis.axis_line_width = 2
        axis.major_tick_line_width = 2
    for legend in fig.select({"type": Legend}):
        legend.label_text_font_size = f"{LEGEND_PX}px"
        legend.glyph_width = 32
    for r in fig.select({"type": GlyphRenderer}):
        glyph = r.glyph
        if hasattr(glyph, "line_width") and isinstance(glyph.line_width, (int, float)):
            glyph.line_width = glyph.line_width * LINE_SCALE
        if hasattr(glyph, "size") and isinstance(glyph.size, (int, float)):
            glyph.size = glyph.size * 1.4


def projector_style(plots: Any) -> None:
    """Large fonts and lines; the four main plots sized for :func:`projector_grid`."""
    shape = plots.fig_shape
    _enlarge(shape, GRID_H)
    legend = shape.legend[0]
    shape.below = [r for r in shape.below if r is not legend]
    legend.update(ncols=1, location="top_left", label_text_font_size=f"{LEGEND_PX - 2}px")
    shape.add_layout(legend, "right")
    _enlarge(plots.fig_pressure, GRID_H)
    n_h = (GRID_H - 50) // 3
    short = ("N [{force}]", "V [{force}]", "M [{moment}]")  # in the page's units
    for k, f in enumerate((plots.fig_N, plots.fig_V, plots.fig_M)):
        _enlarge(f, n_h + (20 if k == 0 else 30 if k == 2 else 0))
        plots._templated(f.yaxis[0], "axis_label", short[k])  # after the long label
        f.min_border_left = 70
        if k < 2:  # one θ axis, under M
            f.xaxis.major_label_text_font_size = "0px"
            f.xaxis.major_tick_line_width = 1
        f.yaxis.axis_label_text_font_size = f"{TICK_PX - 3}px"
        f.yaxis.major_label_text_font_size = f"{TICK_PX - 3}px"
        f.yaxis.ticker = BasicTicker(desired_num_ticks=3)  # its own: the one shared stays
    plots.fig_N.title.text_font_size = f"{TITLE_PX - 3}px"
    plots.fig_N.legend.visible = False  # the bands' colours are the belt plot's legend
    plots.set_units(plots.units)
    _enlarge(plots.fig_curve_D, GRID_H)
    _enlarge(plots.fig_curve_c, GRID_H)


def projector_grid(figs: dict[str, Any]) -> pn.Column:
    """The four main plots in a 2 × 2 grid (about 1260 × 640 px)."""
    pane = lambda key: pn.pane.Bokeh(figs[key], margin=(2, 5))  # noqa: E731
    return pn.Column(
        pn.Row(pane("shape"), pane("pressure"), margin=0),
        pn.Row(pane("fields"), pane("curve_D"), margin=0),
        margin=0,
        css_classes=["projector-grid"],
    )


_SIDEBAR_CSS = f"""
:host(.sidebar-closed) {{ display: none !important; }}
@media (max-width: {NARROW_PX}px) {{
  :host(:not(.sidebar-open)) {{ display: none !important; }}
}}
"""

_TOGGLE_JS = f"""
const cls = sidebar.css_classes.filter(c => c !== 'sidebar-open' && c !== 'sidebar-closed');
const narrow = window.matchMedia('(max-width: {NARROW_PX}px)').matches;
const shown = sidebar.css_classes.includes('sidebar-open') ||
  (!sidebar.css_classes.includes('sidebar-closed') && !narrow);
sidebar.css_classes = [...cls, shown ? 'sidebar-closed' : 'sidebar-open'];
"""


#: the help text of the button :func:`collapsible` makes (:class:`app.page.help.PageHelp`)
TOGGLE_HELP = {"sidebar-toggle": ("Controls", "Show or hide the design controls.")}


def collapsible(sidebar: Any, closed: bool = False) -> Button:
    """A "☰ Controls" button that hides and shows ``sidebar`` (a Bokeh model) in the
    browser: a bare Bokeh button whose click runs a ``CustomJS``.

    Not a Panel button with ``js_on_click``: that registers Panel's link hook
    (``panel.links.Callback``), which then walks every Panel object and every Bokeh model
    of each page as it is sent (about a fifth of a page's Panel→Bokeh conversion, issue 24),
    and keeps the page's objects alive through ``Callback.registry`` after it closes.

    ``closed``: start hidden at any width (projector mode); otherwise it starts hidden only
    below :data:`NARROW_PX`."""
    sidebar.stylesheets = [*sidebar.stylesheets, _SIDEBAR_CSS]
    if closed:
        sidebar.css_classes = [*sidebar.css_classes, "sidebar-closed"]
    button = Button(
        label="☰ Controls",
        button_type="default",
        width=110,
        margin=(8, 10, 8, 10),
        css_classes=["sidebar-toggle"],
    )
    button.js_on_event("button_click", CustomJS(args={"sidebar": sidebar}, code=_TOGGLE_JS))
    return button


def _side_margins(obj: Any) -> int:
    """Left + right margin of a Panel object [px] (``margin`` is 1, 2 or 4 numbers)."""
    m = getattr(obj, "margin", 0) or 0
    if isinstance(m, (int, float)):
        return int(2 * m)
    m = tuple(m)
    return int(2 * m[1]) if len(m) == 2 else int(m[1] + m[3])


def _fit_css(obj: Any, extra: str = "") -> str:
    """Below :data:`NARROW_PX`: Panel writes a fixed width and min-width on an element (and
    on a pane's inner div); let it shrink to its container's width less its own margins."""
    return (
        f"@media (max-width: {NARROW_PX}px) {{ "
        f":host {{ max-width: calc(100% - {_side_margins(obj)}px) !important; "
        f"min-width: 0 !important; {extra} }} "
        ":host > div { max-width: 100%; min-width: 0 !important; } }"
    )


def _width(obj: Any) -> int:
    if isinstance(obj, pn.pane.Bokeh):
        return getattr(obj.object, "width", None) or 0
    return getattr(obj, "width", None) or 0


def fit_narrow_screens(
    layout: pn.viewable.Viewable, keep: Sequence[Any] = (), wide_px: int = 600
) -> None:
    """Below :data:`NARROW_PX` of window width, rows wrap and columns shrink to their
    container's width; wide text shrinks and wide figures scroll inside their box (a canvas
    cannot shrink), so the page never overflows the window. ``keep``: parts left as they are
    (the sidebar, narrow already)."""
    kept = {id(o) for part in keep for o in part.select()}
    for obj in layout.select(lambda o: isinstance(o, pn.layout.ListPanel)):
        if id(obj) in kept:
            continue
        wrap = "flex-wrap: wrap;" if isinstance(obj, pn.Row) else ""
        obj.stylesheets = [*obj.stylesheets, _fit_css(obj, wrap)]
    for obj in layout.select(lambda o: _width(o) > wide_px):
        if id(obj) in kept:
            continue
        if isinstance(obj, pn.pane.Bokeh):
            obj.stylesheets = [*obj.stylesheets, _fit_css(obj, "overflow-x: auto;")]
        elif isinstance(obj, (pn.pane.HTML, pn.pane.Markdown, pn.Card, pn.Tabs)):
            obj.stylesheets = [*obj.stylesheets, _fit_css(obj)]
