"""What a screen reader and a colour-blind reader get of the Design tab's figures.

Bokeh draws titles and axes on a canvas, which a screen reader cannot read, so each figure's
element gets ``role="img"`` and an ``aria-label`` naming what it shows (:func:`describe_figures`).
The region colours are Okabe–Ito's vermillion, blue and bluish green (distinct under red–green
colour blindness, checked in the tests) and the regions also differ by dash
(:data:`app.plots.REGION_DASH`).
"""

from __future__ import annotations

from typing import Any

from bokeh.models import SaveTool

__all__ = ["FIGURE_LABELS", "describe_figures", "figures_of"]

#: aria-label of each figure, by its Bokeh name
FIGURE_LABELS = {
    "fig_shape": "Plot: deformed belt over the unloaded inflated belt and the ground, coloured "
    "by sidewall region, with the angles θ_L and θ_S marked",
    "fig_pressure": "Plot: contact pressure along the patch [bar] against the position along "
    "the ground [mm], with the inflation pressure P and the mean contact pressure",
    "fig_N": "Plot: belt normal force N [kN] around the tire, θ from −180° to 180°",
    "fig_V": "Plot: belt shear force V [kN] around the tire, θ from −180° to 180°",
    "fig_M": "Plot: belt bending moment M [N·m] around the tire, θ from −180° to 180°",
    "fig_curve_D": "Plot: vertical load F [kN] against deflection D [mm] for θ_L from 0.5° to "
    "20°, the current θ_L marked, pinned designs dashed",
    "fig_curve_c": "Plot: vertical load F [kN] against counter-deflection at the top [mm] for "
    "θ_L from 0.5° to 20°, the current θ_L marked",
}


def figures_of(plots: Any) -> list:
    """The seven figures of a :class:`~app.plots.Plots`."""
    return [
        plots.fig_shape,
        plots.fig_pressure,
        plots.fig_N,
        plots.fig_V,
        plots.fig_M,
        plots.fig_curve_D,
        plots.fig_curve_c,
    ]


def describe_figures(plots: Any) -> None:
    """Give every figure of ``plots`` a role, an aria-label and a save tool (PNG)."""
    for f in figures_of(plots):
        f.html_attributes = {
            **f.html_attributes,
            "role": "img",
            "aria-label": FIGURE_LABELS[f.name],
        }
        if not any(isinstance(t, SaveTool) for t in f.tools):
            f.add_tools(SaveTool())
