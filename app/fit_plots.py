"""Bokeh figures of the fit tab: measured points and fitted curves at each pressure.

Built once and updated in place (``source.data = ...``); sources carry ``name=`` so the
browser tests can find them. Engineering units on every axis (mm, kN).
"""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, HoverTool
from bokeh.palettes import Category10_10
from bokeh.plotting import figure

from tire2d_core.studies.fit import FitResult
from tire2d_core.studies.measurements import Measurements

__all__ = ["FitFigures", "pressure_colors"]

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
        self.figs[1].visible = m.has_counter_deflection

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
