"""Bokeh figures of the dashboard, built once and updated in place (``source.data = ...``).

Every figure reads from named ColumnDataSources (``name=`` is how the browser tests and the
benchmark find them).  Engineering units on every axis, in the system chosen with
:meth:`Plots.set_units` (:mod:`app.units`): mm, kN, bar, N·m, deg or in, lbf, psi, lbf·in, deg.
Axis labels and hover texts are templates filled with the units' names.
"""

from __future__ import annotations

import math

import numpy as np
from bokeh.layouts import column
from bokeh.models import (
    ColumnDataSource,
    DataRange1d,
    GlyphRenderer,
    HoverTool,
    Legend,
    LegendItem,
    Line,
    Quad,
    Range1d,
    Scatter,
    Segment,
    Text,
    VStrip,
)
from bokeh.plotting import figure

from tire2d_core.model.results import REGION_CODES

from ..units import unit
from .tools import TOOLS, share_stateless

__all__ = [
    "REGION_STYLE",
    "REGION_DASH",
    "REGION_HATCH",
    "PIN_COLORS",
    "MAX_PINS",
    "MAGNIFICATIONS",
    "Plots",
]

#: colour and legend label of each region kind (same colours in every plot): Okabe–Ito
#: vermillion, blue and bluish green, distinct under red–green colour blindness
REGION_STYLE = {
    "contact": ("#D55E00", "contact patch (on the ground)"),
    "compression": ("#0072B2", "compression support (u_r < u_r0, K_r^C)"),
    "tension": ("#009E73", "tension support (u_r > u_r0, K_r^T)"),
}
#: line dash and band hatch of each region kind (told apart without colour too)
REGION_DASH = {"contact": "solid", "compression": "dashed", "tension": "dotdash"}
REGION_HATCH = {"contact": " ", "compression": "/", "tension": "\\"}
#: display magnifications offered for the deformed shape
MAGNIFICATIONS = (1, 2, 5, 10, 20, 50, 100)
PIN_COLORS = ("#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf")
MAX_PINS = len(PIN_COLORS)


def _empty(*cols: str) -> dict[str, list]:
    return {c: [] for c in cols}


def _glyph(
    fig, glyph, source: ColumnDataSource, legend_label: str | None = None
) -> tuple[GlyphRenderer, LegendItem | None]:
    """Add ``glyph`` drawn from ``source`` to ``fig``, with its legend entry if labelled.

    Unlike ``figure.line`` & co., the renderer holds only its glyph: no copies for selected,
    non-selected and muted points (nothing on these plots is ever selected or muted; the
    browser makes default ones if asked). Three Bokeh models fewer per renderer, which is
    most of a session's build time spent in the plots."""
    r = GlyphRenderer(data_source=source, glyph=glyph)
    fig.renderers.append(r)
    item = None
    if legend_label is not None:
        if not fig.legend:
            fig.add_layout(Legend())
        item = LegendItem(label=legend_label, renderers=[r])
        fig.legend[0].items.append(item)
    return r, item


def _region_runs(mask: np.ndarray) -> np.ndarray:
    """Mask extended by one point after each run so coloured pieces join without gaps."""
    ext = mask.copy()
    ext[1:] |= mask[:-1]
    return ext


#: the quantities the figures show, by their SI unit (the template keys of the labels)
_QUANTITIES = {"length": "m", "force": "N", "pressure": "Pa", "moment": "N·m"}


class Plots:
    """All figures and their sources; :meth:`update` redraws them from one solution."""

    def __init__(self, units: str = "si") -> None:
        self._labels: list[tuple[object, str, str]] = []  # (model, attribute, template)
        self._set_scales(units)
        self._build_shape()
        self._build_pressure()
        self._build_fields()
        self._build_curves()
        self._autohide()
        share_stateless(self.figures().values())
        self.set_units(units)

    # ------------------------------------------------------------------------------ units
    def _set_scales(self, units: str) -> None:
        self.units = units
        self.u = {q: unit(si, units) for q, si in _QUANTITIES.items()}

    def _templated(self, model: object, attr: str, template: str) -> None:
        """Fill ``model.attr`` from ``template`` ({length}, {force}, ...) at every units change."""
        self._labels.append((model, attr, template))

    def set_units(self, units: str) -> None:
        """Show every axis label and hover text in ``units`` ("si" or "us"); the data follow
        with the next :meth:`update_solution` / :meth:`update_curves`."""
        self._set_scales(units)
        names = {q: u.label for q, u in self.u.items()}
        for model, attr, template in self._labels:
            if isinstance(template, str):
                setattr(model, attr, template.format(**names))
            else:  # hover tooltips: a list of (name, template)
                setattr(model, attr, [(k, t.format(**names)) for k, t in template])
        if getattr(self, "_fe", None) is not None:
            self.set_fe_curve(self._fe)

    # ------------------------------------------------------------------------------ building
    def _build_shape(self) -> None:
        f = figure(
            title="Deformed belt",
            width=560,
            height=560,
            match_aspect=True,
            tools=TOOLS,
            name="fig_shape",
        )
        self._templated(
            f.xaxis[0], "axis_label", "horizontal position from the wheel centre x [{length}]"
        )
        self._templated(f.yaxis[0], "axis_label", "height above the wheel centre y [{length}]")
        self.ground = ColumnDataSource(_empty("left", "right", "top", "bottom"), name="ground")
        _glyph(
            f,
            Quad(
                left="left",
                right="right",
                top="top",
                bottom="bottom",
                fill_color="#d9c7a7",
                fill_alpha=0.6,
                line_color="#7a6a4f",
            ),
            self.ground,
            "ground (rigid, flat)",
        )
        self.circle = ColumnDataSource(_empty("x", "y"), name="circle")
        _glyph(
            f,
            Line(x="x", y="y", line_dash="dashed", line_color="#888888", line_width=1.5),
            self.circle,
            "unloaded inflated belt",
        )
        self.shape = ColumnDataSource(_empty("x", *REGION_CODES), name="shape_source")
        for kind, (color, label) in REGION_STYLE.items():
            _glyph(
                f,
                Line(x="x", y=kind, line_color=color, line_width=3.5, line_dash=REGION_DASH[kind]),
                self.shape,
                label,
            )
        self.marks = ColumnDataSource(_empty("x0", "y0", "x1", "y1"), name="marks")
        _glyph(
            f,
            Segment(
                x0="x0",
                y0="y0",
                x1="x1",
                y1="y1",
                line_color="#444444",
                line_dash="dotted",
                line_width=1.2,
            ),
            self.marks,
        )
        self.mark_labels = ColumnDataSource(_empty("x", "y", "text", "align"), name="mark_labels")
        _glyph(
            f,
            Text(
                x="x",
                y="y",
                text="text",
                text_font_size="11px",
                text_align="align",
                text_baseline="middle",
                text_color="#222222",
            ),
            self.mark_labels,
        )
        _glyph(
            f,
            Scatter(x="x", y="y", marker="cross", size=12, line_color="black"),
            ColumnDataSource({"x": [0], "y": [0]}),
            "wheel centre",
        )
        legend = f.legend[0]
        f.center = [r for r in f.center if r is not legend]
        legend.update(
            ncols=2,
            label_text_font_size="10px",
            spacing=0,
            padding=2,
            margin=2,
            border_line_alpha=0,
            location="center",
        )
        f.add_layout(legend, "below")
        self.fig_shape = f

    def _build_pressure(self) -> None:
        f = figure(
            title="Contact pressure along the patch",
            width=520,
            height=300,
            tools=TOOLS,
            name="fig_pressure",
        )
        self._templated(
            f.xaxis[0], "axis_label", "position along the ground from the patch centre x [{length}]"
        )
        self._templated(f.yaxis[0], "axis_label", "contact pressure [{pressure}]")
        self.pressure = ColumnDataSource(_empty("x", "p"), name="pressure_source")
        r, _ = _glyph(
            f,
            Line(x="x", y="p", line_color=REGION_STYLE["contact"][0], line_width=3),
            self.pressure,
            "ground contact pressure",
        )
        self.p_ref = ColumnDataSource(_empty("x", "p"), name="p_ref")
        _glyph(
            f,
            Line(x="x", y="p", line_color="black", line_dash="dashed", line_width=1.5),
            self.p_ref,
            "inflation pressure P",
        )
        self.p_mean = ColumnDataSource(_empty("x", "p"), name="p_mean")
        _glyph(
            f,
            Line(x="x", y="p", line_color="#555555", line_dash="dotted", line_width=1.5),
            self.p_mean,
            "mean contact pressure",
        )
        hover = HoverTool(renderers=[r])
        f.add_tools(hover)
        self._templated(
            hover,
            "tooltips",
            [("x", "@x{{0.0}} {length}"), ("pressure", "@p{{0.000}} {pressure}")],
        )
        f.y_range.start = 0
        f.legend.location = "bottom_center"
        f.legend.label_text_font_size = "10px"
        f.legend.background_fill_alpha = 0.7
        self.fig_pressure = f

    def _build_fields(self) -> None:
        self.fields = ColumnDataSource(_empty("theta", "N", "V", "M"), name="fields_source")
        self.bands = {
            k: ColumnDataSource(_empty("x0", "x1"), name=f"band_{k}") for k in REGION_CODES
        }
        x_range = Range1d(-180, 180, bounds=(-180, 180))
        figs = []
        specs = [
            ("N", "normal force N [{force}]", "#000000"),
            ("V", "shear force V [{force}]", "#000000"),
            ("M", "moment M [{moment}]", "#000000"),
        ]
        for i, (col, ylabel, color) in enumerate(specs):
            f = figure(
                width=520,
                height=170 if i < 2 else 200,
                x_range=x_range,
                tools=TOOLS,
                name=f"fig_{col}",
                title=(
                    "Belt forces around the tire (θ = 0 at the contact centre)" if i == 0 else None
                ),
            )
            for kind, (bcolor, label) in REGION_STYLE.items():
                _glyph(
                    f,
                    VStrip(
                        x0="x0",
                        x1="x1",
                        fill_color=bcolor,
                        fill_alpha=0.12,
                        hatch_pattern=REGION_HATCH[kind],
                        hatch_color=bcolor,
                        hatch_alpha=0.25,
                        hatch_weight=0.8,
                        line_color=None,
                    ),
                    self.bands[kind],
                    label.split(" (")[0] if i == 0 else None,
                )
            self._templated(f.yaxis[0], "axis_label", ylabel)
            r, _ = _glyph(f, Line(x="theta", y=col, line_color=color, line_width=2), self.fields)
            f.y_range = DataRange1d(renderers=[r], range_padding=0.08)
            f.add_tools(
                HoverTool(
                    renderers=[r], tooltips=[("θ", "@theta{0.0}°"), (col, f"@{col}{{0.000}}")]
                )
            )
            if i == 2:
                f.xaxis.axis_label = "angle from the contact centre θ [deg]"
            f.xaxis.ticker = list(range(-180, 181, 30))
            f.yaxis.axis_label_text_font_size = "11px"
            figs.append(f)
        # the bands' legend above the frame, under the title: inside it covered N's curve,
        # which is highest at the top of the plot
        legend = figs[0].legend[0]
        legend.update(
            orientation="horizontal",
            label_text_font_size="9px",
            padding=2,
            margin=2,
            border_line_color=None,
            location="center",
        )
        figs[0].center = [r for r in figs[0].center if r is not legend]
        figs[0].add_layout(legend, "above")
        figs[0].height += 24  # the legend's row: the plot frame keeps its height
        self.fig_N, self.fig_V, self.fig_M = figs
        self.fields_column = column(*figs)

    def _build_curves(self) -> None:
        self.curve = ColumnDataSource(_empty("D", "c", "F", "t"), name="curve_source")
        self.point = ColumnDataSource(_empty("D", "c", "F", "t"), name="point_source")
        #: the pinned designs' sources and legend items (one list per load-curve figure),
        #: made when a design is first pinned (:meth:`_add_pin`): most sessions pin nothing
        self.pins: list[ColumnDataSource] = []
        self.pin_items: list[list] = [[], []]
        self.fe_curve = ColumnDataSource(_empty("D", "c", "F"), name="fe_curve_source")
        self.fe_items: list = []
        figs = []
        for xcol, xlabel, title in (
            ("D", "deflection D (from the inflated tire) [{length}]", "Load vs deflection"),
            (
                "c",
                "counter-deflection at the top, u_r(π) − u_r0 [{length}]",
                "Load vs counter-deflection",
            ),
        ):
            f = figure(
                title=title + " (θ_L from 0.5° to 20°)",
                width=520,
                height=340,
                tools=TOOLS,
                name=f"fig_curve_{xcol}",
            )
            self._templated(f.xaxis[0], "axis_label", xlabel)
            self._templated(f.yaxis[0], "axis_label", "vertical load F [{force}]")
            legend = Legend(
                location="top_left",
                label_text_font_size="10px",
                background_fill_alpha=0.75,
                spacing=0,
                padding=4,
                click_policy="hide",
            )
            f.add_layout(legend)
            r, _ = _glyph(
                f,
                Line(x=xcol, y="F", line_color="#000000", line_width=2.5),
                self.curve,
                "current design",
            )
            hover = HoverTool(renderers=[r])
            f.add_tools(hover)
            self._templated(
                hover,
                "tooltips",
                [
                    ("θ_L", "@t{{0.0}}°"),
                    ("D", "@D{{0.000}} {length}"),
                    ("counter", "@c{{0.0000}} {length}"),
                    ("F", "@F{{0.000}} {force}"),
                ],
            )
            c = REGION_STYLE["contact"][0]
            _glyph(
                f,
                Scatter(x=xcol, y="F", size=11, fill_color=c, line_color=c),
                self.point,
                "current θ_L",
            )
            legend.name = f"legend_curve_{xcol}"  # after legend_label has found it
            figs.append(f)
        self.fig_curve_D, self.fig_curve_c = figs

    def _add_fe_curve(self) -> None:
        """The FE check's markers and line on both load-curve figures, made with its first
        result; until then its source is in no renderer, so not in the page."""
        for fig, xcol in ((self.fig_curve_D, "D"), (self.fig_curve_c, "c")):
            _, item = _glyph(
                fig,
                Scatter(
                    x=xcol,
                    y="F",
                    marker="square",
                    size=7,
                    fill_color="#e6550d",
                    line_color="#e6550d",
                ),
                self.fe_curve,
                "nonlinear FE (check)",
            )
            _glyph(fig, Line(x=xcol, y="F", line_color="#e6550d", line_width=1.2), self.fe_curve)
            self.fe_items.append(item)

    def _add_pin(self) -> None:
        """The next pin's source and its dashed line on both load-curve figures, drawn and
        listed after the current design's marker (before the FE check's curve)."""
        k = len(self.pins)
        src = ColumnDataSource(_empty("D", "c", "F", "t"), name=f"pin{k}_source")
        for items, fig, xcol in zip(
            self.pin_items, (self.fig_curve_D, self.fig_curve_c), ("D", "c"), strict=True
        ):
            r = GlyphRenderer(
                data_source=src,
                glyph=Line(
                    x=xcol, y="F", line_color=PIN_COLORS[k], line_width=2, line_dash="dashed"
                ),
            )
            at = 2 + k  # after the current design's line and θ_L marker, before the FE check
            fig.renderers = [*fig.renderers[:at], r, *fig.renderers[at:]]
            item = LegendItem(label=f"pin {k + 1}", renderers=[r])
            legend = fig.legend[0]
            legend.items = [*legend.items[:at], item, *legend.items[at:]]
            items.append(item)
        self.pins.append(src)

    # ------------------------------------------------------------------------------ updating
    def update_solution(self, sol, mag: float) -> None:
        """Shape, pressure and fields of one :class:`tire2d_core.Solution` (call in hold())."""
        fl = sol.fields
        R_i = sol.R_i
        th = fl.theta
        L, P_u = self.u["length"].scale, self.u["pressure"].scale
        F_u, M_u = self.u["force"].scale, self.u["moment"].scale
        xr, yr = R_i * np.sin(th), -R_i * np.cos(th)
        # a magnification that would push the belt past the wheel centre is reduced to the
        # largest one that keeps every displacement below a quarter of the radius
        requested = mag
        biggest = float(np.max(np.hypot(fl.x - xr, fl.y - yr)))
        if biggest > 0 and mag * biggest > 0.25 * R_i:
            allowed = [m for m in MAGNIFICATIONS if m * biggest <= 0.25 * R_i]
            mag = max(allowed) if allowed else 1
        x = (xr + mag * (fl.x - xr)) * L
        y = (yr + mag * (fl.y - yr)) * L
        data = {"x": x}
        for kind, code in REGION_CODES.items():
            m = _region_runs(fl.region == code)
            data[kind] = np.where(m, y, np.nan)
        self.shape.data = data
        circ = np.linspace(-math.pi, math.pi, 241)
        if getattr(self, "_circle_key", None) != (R_i, L):  # unchanged while only θ_L moves
            self._circle_key = (R_i, L)
            self.circle.data = {"x": R_i * np.sin(circ) * L, "y": -R_i * np.cos(circ) * L}
        yg = (-R_i + mag * (sol.ground_y + R_i)) * L
        half = 1.15 * R_i * L
        self.ground.data = {
            "left": [-half],
            "right": [half],
            "top": [yg],
            "bottom": [yg - 0.06 * R_i * L],
        }
        # rays from the wheel centre to the belt at ±θ_L and ±θ_S
        x0, y0, x1, y1, lx, ly, lt, la = [], [], [], [], [], [], [], []
        marks = [("θ_L", sol.theta_L)]
        if math.isfinite(sol.theta_s):
            marks.append(("θ_S", sol.theta_s))
        for name, ang in marks:
            i = int(np.argmin(np.abs(th - ang)))
            j = int(np.argmin(np.abs(th + ang)))
            for k in (i, j):
                x0.append(0.0)
                y0.append(0.0)
                x1.append(x[k])
                y1.append(y[k])
            lx.append(x[i] * 1.08 + 0.004 * L)
            ly.append(y[i] * 1.08)
            lt.append(f"{name} = {math.degrees(ang):.2f}°")
            la.append("left")
        self.marks.data = {"x0": x0, "y0": y0, "x1": x1, "y1": y1}
        self.mark_labels.data = {"x": lx, "y": ly, "text": lt, "align": la}
        mag_text = "true scale (×1)" if mag == 1 else f"displacements ×{mag:g}"
        if mag != requested:
            mag_text += f" (×{requested:g} requested: reduced so the displacements stay below R/4)"
        self.fig_shape.title.text = f"Deformed belt, θ_L = {sol.theta_L_deg:.2f}°, {mag_text}"

        # contact pressure along the patch (true scale)
        c = np.abs(th) <= sol.theta_L + 1e-12
        xs = fl.x[c] * L
        ps = fl.pressure[c] * P_u
        self.pressure.data = {"x": xs, "p": ps}
        half_patch = 0.5 * sol.contact_length * L
        ext = [-1.15 * half_patch, 1.15 * half_patch]
        P = sol.params.P * P_u
        self.p_ref.data = {"x": ext, "p": [P, P]}
        self.p_mean.data = {"x": [-half_patch, half_patch], "p": [sol.mean_pressure * P_u] * 2}
        self.fig_pressure.title.text = (
            f"Contact pressure along the patch (length {sol.contact_length * L:.4g} "
            f"{self.u['length'].label})"
        )

        self.fields.data = {
            "theta": np.degrees(th),
            "N": fl.N * F_u,
            "V": fl.V * F_u,
            "M": fl.M * M_u,
        }
        strips = {k: ([], []) for k in REGION_CODES}
        for r in sol.regions:
            a, b = math.degrees(r.start), math.degrees(r.end)
            x0s, x1s = strips.setdefault(r.kind, ([], []))
            if r.kind == "contact" and a <= 0:
                x0s.append(-b)
                x1s.append(b)
            else:
                x0s += [a, -b]
                x1s += [b, -a]
        for kind, src in self.bands.items():
            src.data = {"x0": strips[kind][0], "x1": strips[kind][1]}

    def update_curves(self, curve, sol, pins: list[tuple[object, str]]) -> None:
        """Current load curve, the θ_L marker, and the pinned designs' curves. Curves already
        shown (the same cached curve objects: only θ_L moved, e.g. playing θ_L) are not sent
        again."""
        L, F = self.u["length"].scale, self.u["force"].scale
        self.point.data = {
            "D": [sol.deflection * L],
            "c": [sol.counter_deflection * L],
            "F": [sol.load * F],
            "t": [sol.theta_L_deg],
        }
        shown = (curve, tuple(pins), L, F)  # other units: sent again
        if shown == getattr(self, "_curves_shown", None):
            return
        self._curves_shown = shown
        self.curve.data = {
            "D": curve.deflection * L,
            "c": curve.counter_deflection * L,
            "F": curve.load * F,
            "t": curve.theta_L_deg,
        }
        while len(self.pins) < len(pins):
            self._add_pin()
        for k, src in enumerate(self.pins):
            if k < len(pins):
                pc, label = pins[k]
                src.data = {
                    "D": pc.deflection * L,
                    "c": pc.counter_deflection * L,
                    "F": pc.load * F,
                    "t": pc.theta_L_deg,
                }
            else:
                src.data = _empty("D", "c", "F", "t")
            for items in self.pin_items:
                items[k].visible = k < len(pins)
                if k < len(pins):
                    items[k].label = {"value": pins[k][1]}

    def set_fe_curve(self, curve) -> None:
        """Overlay a :class:`tire2d_core.fe.FECurve` on the load curves (None clears it)."""
        self._fe = curve  # kept to redraw it in other units
        L, F = self.u["length"].scale, self.u["force"].scale
        if curve is None:
            self.fe_curve.data = _empty("D", "c", "F")
        else:
            if not self.fe_items:
                self._add_fe_curve()
            self.fe_curve.data = {
                "D": curve.deflection * L,
                "c": curve.counter_deflection * L,
                "F": curve.load * F,
            }
        for item in self.fe_items:
            item.visible = curve is not None

    def _autohide(self) -> None:
        for f in (
            self.fig_shape,
            self.fig_pressure,
            self.fig_N,
            self.fig_V,
            self.fig_M,
            self.fig_curve_D,
            self.fig_curve_c,
        ):
            f.toolbar.autohide = True

    def figures(self) -> dict[str, object]:
        return {
            "shape": self.fig_shape,
            "pressure": self.fig_pressure,
            "fields": self.fields_column,
            "curve_D": self.fig_curve_D,
            "curve_c": self.fig_curve_c,
        }
