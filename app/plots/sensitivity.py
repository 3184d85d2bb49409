"""Bokeh figures of the sensitivity tab: the Chapter 4 curve families and the tornado chart.

Built once and updated in place (``source.data = ...``); sources carry ``name=`` so the
browser tests can find them. Engineering units on every axis, in the page's units
(:meth:`SweepFigures.set_units`: mm, kN or in, lbf; :mod:`app.units`).
"""

from __future__ import annotations

import numpy as np
from bokeh.models import ColumnDataSource, FactorRange, HoverTool, Legend, Span
from bokeh.palettes import Viridis256
from bokeh.plotting import figure
from bokeh.transform import dodge

from tire2d_core.model.params import ParamSpec, parameter_specs
from tire2d_core.studies.sensitivity import ParameterSweep, Sensitivity

from ..units import Labels, Unit, spec_unit, unit
from .tools import TOOLS

__all__ = ["SweepFigures", "TornadoFigure", "level_colors", "level_label"]

_SPECS: dict[str, ParamSpec] = {s.name: s for s in parameter_specs()}
#: the two bars of each parameter: (source column, legend text, colour)
TORNADO_BARS = (
    ("at_D", "load at the chosen deflection D", "#1f77b4"),
    ("at_c", "load at the counter-deflection the base design has at D", "#ff7f0e"),
)


def level_colors(n: int) -> list[str]:
    """``n`` colours from dark (smallest level) to light (largest), base level in black."""
    if n == 1:
        return ["#000000"]
    idx = np.linspace(0, 200, n).round().astype(int)
    return [Viridis256[i] for i in idx]


def level_label(spec: ParamSpec, factor: float, value: float, units: str = "si") -> str:
    """Legend text of one level, e.g. ``EI ×0.71 = 4.24 N·m²``, in ``units``."""
    u = spec_unit(spec, units)
    return f"{spec.symbol} ×{factor:.3g} = {u.to_display(value):.4g} {u.label}"


class SweepFigures:
    """Load vs deflection and load vs counter-deflection, one line per level (Figs. 4.1–4.13)."""

    def __init__(self, units: str = "si") -> None:
        self.units = units
        self.labels = Labels()
        self._sweep: ParameterSweep | None = None
        self.lines = ColumnDataSource(
            {"D": [], "c": [], "F": [], "color": [], "label": [], "width": []},
            name="sens_sweep_source",
        )
        self.figs = []
        for xcol, xlabel, title in (
            ("D", "deflection D (from the inflated tire) [{m}]", "Load vs deflection"),
            (
                "c",
                "counter-deflection at the top, u_r(π) − u_r0 [{m}]",
                "Load vs counter-deflection",
            ),
        ):
            f = figure(
                title=title,
                width=520,
                height=360,
                tools=TOOLS,
                name=f"fig_sens_{xcol}",
            )
            self.labels.add(f.xaxis[0], "axis_label", xlabel)
            self.labels.add(f.yaxis[0], "axis_label", "vertical load F [{N}]")
            r = f.multi_line(
                xcol,
                "F",
                source=self.lines,
                line_color="color",
                line_width="width",
                legend_field="label",
            )
            f.add_tools(HoverTool(renderers=[r], tooltips=[("level", "@label")]))
            f.legend.location = "top_left"
            f.legend.label_text_font_size = "10px"
            f.legend.background_fill_alpha = 0.75
            f.toolbar.autohide = True
            self.figs.append(f)
        self.labels.apply(units)

    def set_units(self, units: str) -> None:
        """Labels and the sweep shown in ``units`` ("si" or "us"; call inside hold())."""
        self.units = units
        self.labels.apply(units)
        if self._sweep is not None:
            self.update(self._sweep)

    def update(self, sweep: ParameterSweep) -> None:
        """Show one :class:`ParameterSweep` (call inside ``pn.io.hold()``)."""
        self._sweep = sweep
        spec = _SPECS[sweep.name]
        L, F = unit("m", self.units), unit("N", self.units)
        colors = level_colors(len(sweep.factors))
        base = int(np.argmin(np.abs(np.log(sweep.factors))))
        if np.isclose(sweep.factors[base], 1.0):
            colors[base] = "#000000"
        self.lines.data = {
            "D": [L.to_display(c.deflection) for c in sweep.curves],
            "c": [L.to_display(c.counter_deflection) for c in sweep.curves],
            "F": [F.to_display(c.load) for c in sweep.curves],
            "color": colors,
            "label": [
                level_label(spec, f, v, self.units)
                for f, v in zip(sweep.factors, sweep.values, strict=True)
            ],
            "width": [
                3.0 if k == base and np.isclose(sweep.factors[k], 1.0) else 2.0
                for k in range(len(sweep.factors))
            ],
        }
        for f in self.figs:
            f.title.text = (
                f"{f.title.text.split(':')[0]}: {spec.label} ({spec.symbol}) "
                f"varied ×{sweep.factors[0]:.3g} … ×{sweep.factors[-1]:.3g}"
            )


class TornadoFigure:
    """Normalized sensitivities ∂ln F/∂ln p, two bars per input, largest on top."""

    def __init__(self) -> None:
        self.bars = ColumnDataSource(
            {"name": [], "key": [], "at_D": [], "at_c": [], "note": []}, name="sens_tornado_source"
        )
        f = figure(
            y_range=FactorRange(factors=[]),
            width=1060,
            height=420,
            tools="save",
            title="Tornado: normalized sensitivity of the load, ∂ln F/∂ln p",
            x_axis_label="∂ln F/∂ln p [-]  (+1: 1 % more of the input carries 1 % "
            "more load at the same deflection)",
            name="fig_sens_tornado",
        )
        f.add_layout(Legend(location="bottom_right", label_text_font_size="11px"))
        for (col, text, color), offset in zip(TORNADO_BARS, (0.18, -0.18), strict=True):
            r = f.hbar(
                y=dodge("name", offset, range=f.y_range),
                right=col,
                height=0.34,
                source=self.bars,
                color=color,
                legend_label=text,
            )
            f.add_tools(
                HoverTool(
                    renderers=[r],
                    tooltips=[
                        ("input", "@name"),
                        ("∂ln F/∂ln p", f"@{col}{{0.000}}"),
                        ("", "@note"),
                    ],
                )
            )
        f.add_layout(Span(location=0, dimension="height", line_color="#444", line_width=1))
        f.ygrid.grid_line_color = None
        f.toolbar.autohide = True
        self.fig = f

    def update(self, sens: tuple[Sensitivity, ...], deflection: float, length: Unit) -> None:
        """Show the sensitivities at ``deflection`` [m] (its title in ``length``), sorted so
        the largest |bar| is on top (call in hold())."""
        order = sorted(
            sens, key=lambda s: max(abs(s.load_at_deflection), abs(s.load_at_counter_deflection))
        )
        names = [
            f"{_SPECS[s.name].label} ({_SPECS[s.name].symbol})"
            + (" — 0 in this design" if s.base_value == 0.0 else "")
            for s in order
        ]
        self.fig.y_range.factors = names
        self.bars.data = {
            "name": names,
            "key": [s.name for s in order],
            "at_D": [s.load_at_deflection for s in order],
            "at_c": [s.load_at_counter_deflection for s in order],
            "note": ["" if s.base_value != 0.0 else "base value 0: not varied" for s in order],
        }
        self.fig.title.text = (
            "Tornado: normalized sensitivity of the load, ∂ln F/∂ln p, "
            f"at D = {length.to_display(deflection):.3g} {length.label}"
        )
