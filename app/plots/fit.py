"""Bokeh figures of the fit tab: measured points and fitted curves at each pressure, and the
inflation and torsion tests with their fitted model.

Built once and updated in place (``source.data = ...``); sources carry ``name=`` so the
browser tests can find them. Engineering units on every axis, in the page's units (mm, kN,
bar, N·m or in, lbf, psi, lbf·in: ``set_units``, :mod:`app.units`).
"""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, HoverTool
from bokeh.palettes import Category10_10
from bokeh.plotting import figure

from tire2d_core.studies.fit import FitResult
from tire2d_core.studies.measurements import (
    InflationMeasurements,
    Measurements,
    TorsionMeasurements,
)

from ..units import Labels, unit
from .tools import TOOLS

__all__ = ["FitFigures", "InflationTorsionFigures", "pressure_colors"]


def pressure_colors(n: int) -> list[str]:
    """One colour per pressure (data and fitted curve share it)."""
    return [Category10_10[i % 10] for i in range(n)]


class FitFigures:
    """Load vs deflection and load vs counter-deflection: data (dots) and fit (lines)."""

    def __init__(self, units: str = "si") -> None:
        self.units = units
        self.labels = Labels()
        self._shown: Measurements | FitResult | None = None
        self.figs = []
        self.points: dict[str, ColumnDataSource] = {}
        self.curves: dict[str, ColumnDataSource] = {}
        for key, xlabel, title in (
            ("D", "deflection D (from the inflated tire) [{m}]", "Load vs deflection"),
            (
                "c",
                "counter-deflection at the top, u_r(π) − u_r0 [{m}]",
                "Load vs counter-deflection",
            ),
        ):
            f = figure(title=title, width=520, height=380, tools=TOOLS, name=f"fit_fig_{key}")
            self.labels.add(f.xaxis[0], "axis_label", xlabel)
            self.labels.add(f.yaxis[0], "axis_label", "vertical load F [{N}]")
            pts = ColumnDataSource(
                {"x": [], "F": [], "color": [], "label": [], "line": []}, name=f"fit_points_{key}"
            )
            cur = ColumnDataSource(
                {"xs": [], "ys": [], "color": [], "fit_label": []}, name=f"fit_curves_{key}"
            )
            r = f.scatter("x", "F", source=pts, color="color", size=7, legend_field="label")
            f.multi_line(
                "xs", "ys", source=cur, line_color="color", line_width=2, legend_field="fit_label"
            )
            hover = HoverTool(renderers=[r])
            self.labels.add(
                hover,
                "tooltips",
                [("line", "@line"), ("x", "@x{{0.000}}"), ("F [{N}]", "@F{{0.000}}")],
            )
            f.add_tools(hover)
            f.legend.location = "top_left"
            f.legend.label_text_font_size = "10px"
            self.figs.append(f)
            self.points[key] = pts
            self.curves[key] = cur
        self.labels.apply(units)

    def set_units(self, units: str) -> None:
        """Labels, data and fit shown in ``units`` (call inside ``pn.io.hold()``)."""
        self.units = units
        self.labels.apply(units)
        if isinstance(self._shown, FitResult):
            self.show_fit(self._shown)
        elif self._shown is not None:
            self.show_data(self._shown)

    def show_counter_figure(self, shown: bool) -> None:
        """Show or hide the load vs counter-deflection figure (set apart from the data: see
        :meth:`app.tabs.fit.FitTab.set_data`)."""
        self.figs[1].visible = shown

    def show_data(self, m: Measurements) -> None:
        """Measured points, one colour per pressure; clears the fitted curves."""
        self._shown = m
        L, F, P = (unit(si, self.units) for si in ("m", "N", "Pa"))
        pressures = list(m.pressures)
        colors = pressure_colors(len(pressures))
        for key, x in (("D", m.deflection), ("c", m.counter_deflection)):
            ok = np.isfinite(x)
            idx = [pressures.index(P) for P in m.pressure[ok]]
            self.points[key].data = {
                "x": L.to_display(x[ok]),
                "F": F.to_display(m.load[ok]),
                "color": [colors[i] for i in idx],
                "label": [f"{P.text(pressures[i])} data" for i in idx],
                "line": m.line[ok].tolist(),
            }
            self.curves[key].data = {"xs": [], "ys": [], "color": [], "fit_label": []}

    def show_fit(self, result: FitResult) -> None:
        """Data and the fitted model at each pressure."""
        self.show_data(result.measurements)
        self._shown = result
        L, F, P = (unit(si, self.units) for si in ("m", "N", "Pa"))
        colors = pressure_colors(len(result.params_by_pressure))
        for key, attr in (("D", "deflection"), ("c", "counter_deflection")):
            self.curves[key].data = {
                "xs": [L.to_display(getattr(c, attr)) for c in result.curves],
                "ys": [F.to_display(c.load) for c in result.curves],
                "color": colors,
                "fit_label": [f"{P.text(p)} fit" for p, _ in result.params_by_pressure],
            }

    def clear(self) -> None:
        self._shown = None
        for key in ("D", "c"):
            self.points[key].data = {"x": [], "F": [], "color": [], "label": [], "line": []}
            self.curves[key].data = {"xs": [], "ys": [], "color": [], "fit_label": []}


class InflationTorsionFigures:
    """The other two tests: expansion vs pressure (inflation) and torque vs rotation
    (torsion), data (dots) and the fitted model (lines); each hidden without its data."""

    def __init__(self, units: str = "si") -> None:
        self.units = units
        self.labels = Labels()
        self._shown: tuple = (None, None)
        self._result: FitResult | None = None
        self.inflation_points = ColumnDataSource(
            {"P": [], "u": [], "line": []}, name="fit_inflation_points"
        )
        self.inflation_model = ColumnDataSource({"P": [], "u": []}, name="fit_inflation_model")
        f = figure(
            title="Inflation test: belt radius growth from zero pressure",
            width=520,
            height=340,
            tools=TOOLS,
            name="fit_fig_inflation",
            visible=False,
        )
        self.labels.add(f.xaxis[0], "axis_label", "inflation pressure P [{Pa}]")
        self.labels.add(f.yaxis[0], "axis_label", "expansion of the belt radius [{m}]")
        r = f.scatter("P", "u", source=self.inflation_points, size=7, legend_label="data")
        f.line(
            "P",
            "u",
            source=self.inflation_model,
            line_width=2,
            color="#d62728",
            legend_label="fit: u_r0 = R²(P·b − F_p)/EA (2.4.3)",
        )
        hover = HoverTool(renderers=[r])
        self.labels.add(hover, "tooltips", [("line", "@line"), ("{m}", "@u{{0.0000}}")])
        f.add_tools(hover)
        f.legend.location = "top_left"
        f.legend.label_text_font_size = "10px"
        self.inflation_fig = f

        self.torsion_points = ColumnDataSource(
            {"rot": [], "T": [], "color": [], "label": [], "line": []}, name="fit_torsion_points"
        )
        self.torsion_model = ColumnDataSource(
            {"xs": [], "ys": [], "color": [], "fit_label": []}, name="fit_torsion_model"
        )
        g = figure(
            title="Torsion test: torque vs rotation",
            width=520,
            height=340,
            tools=TOOLS,
            x_axis_label="rotation of the belt relative to the rim [deg]",
            name="fit_fig_torsion",
            visible=False,
        )
        self.labels.add(g.yaxis[0], "axis_label", "torque T [{N·m}]")
        r = g.scatter(
            "rot", "T", source=self.torsion_points, color="color", size=7, legend_field="label"
        )
        g.multi_line(
            "xs",
            "ys",
            source=self.torsion_model,
            line_color="color",
            line_width=2,
            legend_field="fit_label",
        )
        hover = HoverTool(renderers=[r])
        self.labels.add(hover, "tooltips", [("line", "@line"), ("{N·m}", "@T{{0.000}}")])
        g.add_tools(hover)
        g.legend.location = "top_left"
        g.legend.label_text_font_size = "10px"
        self.torsion_fig = g
        self.figs = (self.inflation_fig, self.torsion_fig)
        self.labels.apply(units)

    def set_units(self, units: str) -> None:
        """Labels, data and model shown in ``units`` (call inside ``pn.io.hold()``)."""
        self.units = units
        self.labels.apply(units)
        if self._result is not None:
            self.show_fit(self._result)
        else:
            self.show_data(*self._shown)

    def show_data(
        self, inflation: InflationMeasurements | None, torsion: TorsionMeasurements | None
    ) -> None:
        """The measured points (and no model lines)."""
        self._shown, self._result = (inflation, torsion), None
        L, P, T = (unit(si, self.units) for si in ("m", "Pa", "N·m"))
        self.inflation_fig.visible = inflation is not None
        self.torsion_fig.visible = torsion is not None
        self.inflation_model.data = {"P": [], "u": []}
        self.torsion_model.data = {"xs": [], "ys": [], "color": [], "fit_label": []}
        if inflation is not None:
            self.inflation_points.data = {
                "P": P.to_display(inflation.pressure),
                "u": L.to_display(inflation.expansion),
                "line": inflation.line.tolist(),
            }
        if torsion is not None:
            pressures = list(torsion.pressures)
            colors = pressure_colors(len(pressures))
            idx = [pressures.index(P) for P in torsion.pressure]
            self.torsion_points.data = {
                "rot": np.degrees(torsion.rotation),
                "T": T.to_display(torsion.torque),
                "color": [colors[i] for i in idx],
                "label": [f"{P.text(pressures[i])} data" for i in idx],
                "line": torsion.line.tolist(),
            }

    def show_fit(self, result: FitResult) -> None:
        """Data and the fitted model of the tests the fit used."""
        self.show_data(result.inflation, result.torsion)
        self._result = result
        L, P, T = (unit(si, self.units) for si in ("m", "Pa", "N·m"))
        if result.inflation is not None:
            m = result.inflation
            ok = np.isfinite(result.model_expansion)
            order = np.argsort(m.pressure[ok])
            self.inflation_model.data = {
                "P": np.r_[0.0, P.to_display(m.pressure[ok][order])],
                "u": np.r_[0.0, L.to_display(result.model_expansion[ok][order])],
            }
        if result.torsion is not None:
            t = result.torsion
            pressures = list(t.pressures)
            colors = pressure_colors(len(pressures))
            xs, ys = [], []
            for p in pressures:
                sel = np.flatnonzero(t.pressure == p)
                order = sel[np.argsort(t.rotation[sel])]
                xs.append(np.r_[0.0, np.degrees(t.rotation[order])])
                ys.append(np.r_[0.0, T.to_display(result.model_torque[order])])
            self.torsion_model.data = {
                "xs": xs,
                "ys": ys,
                "color": colors,
                "fit_label": [f"{P.text(p)} fit (2.1.22)" for p in pressures],
            }
