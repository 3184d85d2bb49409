"""Bokeh figures of the fit tab: measured points and fitted curves at each pressure, and the
inflation and torsion tests with their fitted model.

Built once and updated in place (``source.data = ...``); sources carry ``name=`` so the
browser tests can find them. Engineering units on every axis (mm, kN).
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

__all__ = ["FitFigures", "InflationTorsionFigures", "pressure_colors"]

TOOLS = "pan,wheel_zoom,box_zoom,reset,save"


def pressure_colors(n: int) -> list[str]:
    """One colour per pressure (data and fitted curve share it)."""
    return [Category10_10[i % 10] for i in range(n)]


class FitFigures:
    """Load vs deflection and load vs counter-deflection: data (dots) and fit (lines)."""

    def __init__(self) -> None:
        self.figs = []
        self.points: dict[str, ColumnDataSource] = {}
        self.curves: dict[str, ColumnDataSource] = {}
        for key, xlabel, title in (
            ("D", "deflection D (from the inflated tire) [mm]", "Load vs deflection"),
            (
                "c",
                "counter-deflection at the top, u_r(π) − u_r0 [mm]",
                "Load vs counter-deflection",
            ),
        ):
            f = figure(
                title=title,
                width=520,
                height=380,
                tools=TOOLS,
                x_axis_label=xlabel,
                y_axis_label="vertical load F [kN]",
                name=f"fit_fig_{key}",
            )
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
            f.add_tools(
                HoverTool(
                    renderers=[r],
                    tooltips=[("line", "@line"), ("x", "@x{0.000}"), ("F [kN]", "@F{0.000}")],
                )
            )
            f.legend.location = "top_left"
            f.legend.label_text_font_size = "10px"
            self.figs.append(f)
            self.points[key] = pts
            self.curves[key] = cur

    def show_counter_figure(self, shown: bool) -> None:
        """Show or hide the load vs counter-deflection figure (set apart from the data: see
        :meth:`app.fit_tab.FitTab.set_data`)."""
        self.figs[1].visible = shown

    def show_data(self, m: Measurements) -> None:
        """Measured points, one colour per pressure; clears the fitted curves."""
        pressures = list(m.pressures)
        colors = pressure_colors(len(pressures))
        for key, x in (("D", m.deflection), ("c", m.counter_deflection)):
            ok = np.isfinite(x)
            idx = [pressures.index(P) for P in m.pressure[ok]]
            self.points[key].data = {
                "x": x[ok] * 1e3,
                "F": m.load[ok] * 1e-3,
                "color": [colors[i] for i in idx],
                "label": [f"{pressures[i] * 1e-5:g} bar data" for i in idx],
                "line": m.line[ok].tolist(),
            }
            self.curves[key].data = {"xs": [], "ys": [], "color": [], "fit_label": []}

    def show_fit(self, result: FitResult) -> None:
        """Data and the fitted model at each pressure."""
        self.show_data(result.measurements)
        colors = pressure_colors(len(result.params_by_pressure))
        for key, attr in (("D", "deflection"), ("c", "counter_deflection")):
            self.curves[key].data = {
                "xs": [getattr(c, attr) * 1e3 for c in result.curves],
                "ys": [c.load * 1e-3 for c in result.curves],
                "color": colors,
                "fit_label": [f"{P * 1e-5:g} bar fit" for P, _ in result.params_by_pressure],
            }

    def clear(self) -> None:
        for key in ("D", "c"):
            self.points[key].data = {"x": [], "F": [], "color": [], "label": [], "line": []}
            self.curves[key].data = {"xs": [], "ys": [], "color": [], "fit_label": []}


class InflationTorsionFigures:
    """The other two tests: expansion vs pressure (inflation) and torque vs rotation
    (torsion), data (dots) and the fitted model (lines); each hidden without its data."""

    def __init__(self) -> None:
        self.inflation_points = ColumnDataSource(
            {"P": [], "u": [], "line": []}, name="fit_inflation_points"
        )
        self.inflation_model = ColumnDataSource({"P": [], "u": []}, name="fit_inflation_model")
        f = figure(
            title="Inflation test: belt radius growth from 0 bar",
            width=520,
            height=340,
            tools=TOOLS,
            x_axis_label="inflation pressure P [bar]",
            y_axis_label="expansion of the belt radius [mm]",
            name="fit_fig_inflation",
            visible=False,
        )
        r = f.scatter("P", "u", source=self.inflation_points, size=7, legend_label="data")
        f.line(
            "P",
            "u",
            source=self.inflation_model,
            line_width=2,
            color="#d62728",
            legend_label="fit: u_r0 = R²(P·b − F_p)/EA (2.4.3)",
        )
        f.add_tools(HoverTool(renderers=[r], tooltips=[("line", "@line"), ("mm", "@u{0.0000}")]))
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
            y_axis_label="torque T [N·m]",
            name="fit_fig_torsion",
            visible=False,
        )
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
        g.add_tools(HoverTool(renderers=[r], tooltips=[("line", "@line"), ("N·m", "@T{0.0}")]))
        g.legend.location = "top_left"
        g.legend.label_text_font_size = "10px"
        self.torsion_fig = g
        self.figs = (self.inflation_fig, self.torsion_fig)

    def show_data(
        self, inflation: InflationMeasurements | None, torsion: TorsionMeasurements | None
    ) -> None:
        """The measured points (and no model lines)."""
        self.inflation_fig.visible = inflation is not None
        self.torsion_fig.visible = torsion is not None
        self.inflation_model.data = {"P": [], "u": []}
        self.torsion_model.data = {"xs": [], "ys": [], "color": [], "fit_label": []}
        if inflation is not None:
            self.inflation_points.data = {
                "P": inflation.pressure * 1e-5,
                "u": inflation.expansion * 1e3,
                "line": inflation.line.tolist(),
            }
        if torsion is not None:
            pressures = list(torsion.pressures)
            colors = pressure_colors(len(pressures))
            idx = [pressures.index(P) for P in torsion.pressure]
            self.torsion_points.data = {
                "rot": np.degrees(torsion.rotation),
                "T": torsion.torque,
                "color": [colors[i] for i in idx],
                "label": [f"{pressures[i] * 1e-5:g} bar data" for i in idx],
                "line": torsion.line.tolist(),
            }

    def show_fit(self, result: FitResult) -> None:
        """Data and the fitted model of the tests the fit used."""
        self.show_data(result.inflation, result.torsion)
        if result.inflation is not None:
            m = result.inflation
            ok = np.isfinite(result.model_expansion)
            order = np.argsort(m.pressure[ok])
            self.inflation_model.data = {
                "P": np.r_[0.0, m.pressure[ok][order] * 1e-5],
                "u": np.r_[0.0, result.model_expansion[ok][order] * 1e3],
            }
        if result.torsion is not None:
            t = result.torsion
            pressures = list(t.pressures)
            colors = pressure_colors(len(pressures))
            xs, ys = [], []
            for P in pressures:
                sel = np.flatnonzero(t.pressure == P)
                order = sel[np.argsort(t.rotation[sel])]
                xs.append(np.r_[0.0, np.degrees(t.rotation[order])])
                ys.append(np.r_[0.0, result.model_torque[order]])
            self.torsion_model.data = {
                "xs": xs,
                "ys": ys,
                "color": colors,
                "fit_label": [f"{P * 1e-5:g} bar fit (2.1.22)" for P in pressures],
            }
