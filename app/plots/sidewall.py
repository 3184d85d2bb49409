"""Bokeh figures of the Sidewall tab: the inflated and deformed sidewall (thesis Fig. 2.1), the
de-radialized cord of a rotated belt (Fig. 2.3), and the membrane's radial load against the
displacement with its bilinear fit (Fig. 2.2).

Built once and updated in place (``source.data = ...``); sources carry ``name=`` so the browser
tests can find them. Engineering units on every axis, in the page's units (mm, kN/m or in,
lbf/in: :meth:`SidewallFigures.set_units`, :mod:`app.units`).
"""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, HoverTool, Span
from bokeh.plotting import figure

from tire2d_core.sidewall import SidewallSummary, deformed_sidewall

from ..units import Labels, unit
from .tools import TOOLS

__all__ = ["SidewallFigures", "arc_points"]

_N_ARC = 81
#: The deformed shapes drawn besides the inflated one: (name, colour, where in the fit range)
_SHAPES = (
    ("pulled out (tension)", "#d62728", "upper"),
    ("half circle: zero load", "#1f77b4", "zero"),
    ("pushed in (compression)", "#6baed6", "lower"),
)
#: Exaggerated rotation drawn in Fig. 2.3 (u_θ0 / SW): the true ones are a few percent.
_ROTATION_SHOWN = 0.35


def arc_points(L1: float, W1: float, n: int = _N_ARC) -> tuple[np.ndarray, np.ndarray]:
    """The meridian of a circular-arc sidewall [m]: bead at (0, 0), belt at (0, L1), bulging
    to +x by the sagitta W1 (radius and angle from (2.1.2))."""
    R1 = (L1**2 + 4.0 * W1**2) / (8.0 * W1)
    half = 2.0 * np.arctan(2.0 * W1 / L1)  # θ1 / 2
    phi = np.linspace(-half, half, n)
    return W1 - R1 + R1 * np.cos(phi), L1 / 2.0 + R1 * np.sin(phi)


def _legend_below(fig) -> None:
    fig.legend.label_text_font_size = "10px"
    fig.legend.spacing = 0
    fig.legend.padding = 4
    fig.add_layout(fig.legend[0], "below")
    fig.toolbar.autohide = True


class SidewallFigures:
    """The three figures of the tab, with :meth:`update` from a :class:`SidewallSummary`."""

    def __init__(self, units: str = "si") -> None:
        self.units = units
        self.labels = Labels()
        self._summary: SidewallSummary | None = None
        self.shapes = ColumnDataSource(
            {"xs": [], "ys": [], "color": [], "label": [], "dash": []},
            name="sidewall_shape_source",
        )
        self.shape = figure(
            title="Inflated and deformed sidewall (Fig. 2.1)",
            width=340,
            height=470,
            tools=TOOLS,
            match_aspect=True,
            name="fig_sidewall_shape",
        )
        self.labels.add(self.shape.xaxis[0], "axis_label", "axial bulge [{m}]")
        self.labels.add(self.shape.yaxis[0], "axis_label", "radial, from the bead [{m}]")
        self.shape.multi_line(
            "xs",
            "ys",
            source=self.shapes,
            line_color="color",
            line_dash="dash",
            line_width=2,
            legend_field="label",
        )
        _legend_below(self.shape)

        self.cords = ColumnDataSource(
            {"xs": [], "ys": [], "color": [], "label": []}, name="sidewall_cord_source"
        )
        self.cord = figure(
            title="Rotated belt: the cord tilts (Fig. 2.3)",
            width=300,
            height=470,
            tools=TOOLS,
            match_aspect=True,
            name="fig_sidewall_cord",
        )
        self.labels.add(self.cord.xaxis[0], "axis_label", "circumferential [{m}]")
        self.labels.add(self.cord.yaxis[0], "axis_label", "radial, from the rim [{m}]")
        self.cord.multi_line(
            "xs", "ys", source=self.cords, line_color="color", line_width=2, legend_field="label"
        )
        _legend_below(self.cord)

        self.curve = ColumnDataSource({"d": [], "F": [], "fit": []}, name="sidewall_curve_source")
        self.points = ColumnDataSource(
            {"d": [], "F": [], "label": []}, name="sidewall_points_source"
        )
        self.load = figure(
            title="Radial load on the belt vs displacement (Fig. 2.2)",
            width=520,
            height=470,
            tools=TOOLS,
            name="fig_sidewall_load",
        )
        self.labels.add(
            self.load.xaxis[0],
            "axis_label",
            "displacement from the inflated position, u_r − u_r0 [{m}]",
        )
        self.labels.add(
            self.load.yaxis[0], "axis_label", "sidewall load F = −q_r·b [{N/m|kN/m}] (tension +)"
        )
        self.load.add_layout(Span(location=0, dimension="height", line_color="#aaa"))
        self.load.add_layout(Span(location=0, dimension="width", line_color="#aaa"))
        membrane = self.load.line(
            "d",
            "F",
            source=self.curve,
            line_color="#000000",
            line_width=2.5,
            legend_label="inextensible membrane (2.1.1–2.1.7)",
        )
        self.load.line(
            "d",
            "fit",
            source=self.curve,
            line_color="#ff7f0e",
            line_width=2,
            line_dash="dashed",
            legend_label="bilinear fit: F_p + K_rT·Δ⁺ + K_rC·Δ⁻ (2.1.9)",
        )
        dots = self.load.scatter(
            "d", "F", source=self.points, size=8, color="#1f77b4", legend_label="F_p; zero load"
        )
        hover = HoverTool(renderers=[membrane])
        self.labels.add(
            hover,
            "tooltips",
            [("Δ", "@d{{0.000}} {m}"), ("membrane", "@F{{0.000}} {N/m|kN/m}"), ("fit", "@fit")],
        )
        self.load.add_tools(hover, HoverTool(renderers=[dots], tooltips=[("", "@label")]))
        self.load.legend.location = "top_left"
        self.load.legend.label_text_font_size = "10px"
        self.load.legend.background_fill_alpha = 0.75
        self.load.toolbar.autohide = True
        self.figs = (self.shape, self.cord, self.load)
        self.labels.apply(units)

    def set_units(self, units: str) -> None:
        """Labels and the summary shown in ``units`` (call inside ``pn.io.hold()``)."""
        self.units = units
        self.labels.apply(units)
        if self._summary is not None:
            self.update(self._summary)

    def update(self, s: SidewallSummary) -> None:
        """Redraw for a new summary (call inside ``pn.io.hold()``)."""
        self._summary = s
        L, Fu = unit("m", self.units), unit("N/m", self.units, "kN/m")
        mm = L.to_display
        ch = s.characterization
        lo, hi = s.fit_range
        where = {"upper": hi, "zero": s.zero_load_displacement, "lower": lo}
        shown = [(f"inflated: L = {mm(s.L):.4g}, W = {mm(s.W):.4g} {L.label}", "#000000", 0.0)]
        for label, color, key in _SHAPES:
            d = where[key]
            if lo <= d <= hi and d != 0.0:
                shown.append((f"{label}, Δ = {mm(d):+.3g} {L.label}", color, d))
        xs, ys, colors, labels, dashes = [], [], [], [], []
        for label, color, d in shown:
            L1, W1, _, _ = deformed_sidewall(d, s.L, s.W)
            x, y = arc_points(float(L1), float(W1))
            xs.append(mm(x))
            ys.append(mm(y))
            colors.append(color)
            labels.append(label)
            dashes.append("solid" if d == 0.0 else "dashed")
        self.shapes.data = {"xs": xs, "ys": ys, "color": colors, "label": labels, "dash": dashes}

        SW = mm(s.SW)
        u = _ROTATION_SHOWN * SW
        self.cords.data = {
            "xs": [[0.0, 0.0], [0.0, u], [0.0, u]],
            "ys": [[0.0, SW], [0.0, SW], [SW, SW]],
            "color": ["#000000", "#d62728", "#bbbbbb"],
            "label": [
                f"inflated: cord end to end SW = {SW:.4g} {L.label}",
                "belt rotated by u_θ0 (exaggerated): cord tilted",
                "u_θ0: the tilted tension pulls back F_p·u_θ0/SW",
            ],
        }

        self.curve.data = {
            "d": mm(ch.displacement),
            "F": Fu.to_display(ch.load),
            "fit": Fu.to_display(np.asarray(ch.fit.load(ch.displacement))),
        }
        self.points.data = {
            "d": [0.0, mm(s.zero_load_displacement)],
            "F": [Fu.to_display(s.F_p), 0.0],
            "label": [
                f"F_p = {Fu.to_display(s.F_p):.4g} {Fu.label} at the inflated position",
                f"half circle at Δ = {mm(s.zero_load_displacement):.4g} {L.label}: zero load",
            ],
        }
