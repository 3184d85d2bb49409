"""The "Report" download: one self-contained HTML file of the design shown.

It holds the Design tab's plots (a fresh :class:`~app.plots.design.Plots` drawn from the same
solution, so the live session's figures are never moved into another document), the results
table, the parameters against the preset's, the model options and the model's cautions, and,
once the Modes tab has been opened, its figures and frequency table
(:func:`app.plots.modes.modes_figures`, new figures too); its title is the date and what
differs from the preset. BokehJS is inlined, so the file opens offline; every text is
HTML-escaped. Units: those the page shows (SI: mm, kN, bar, deg and each input's own unit;
US: in, lbf, psi, deg; :mod:`app.units`), named in the report, as the user saw them.
"""

from __future__ import annotations

import datetime as dt
import html
import math
from collections.abc import Sequence

from bokeh.embed import components
from bokeh.resources import Resources

from tire2d_core.model.params import PRESET_TITLES, PRESETS, parameter_specs

from ..design import Design
from ..plots.design import Plots
from ..plots.modes import ModesShown, modes_figures, modes_table_html
from ..units import spec_unit, unit
from .accessibility import describe_figures

__all__ = ["report_html", "preset_differences", "report_filename", "RESULT_ROWS"]

#: results table: (label, Solution attribute [SI], its SI unit)
RESULT_ROWS: tuple[tuple[str, str, str], ...] = (
    ("Deflection D", "deflection", "m"),
    ("Vertical load F", "load", "N"),
    ("Structural load F_s", "load_structural", "N"),
    ("P* (N(θ_L) = 0)", "p_star", "Pa"),
    ("Bifurcation angle θ_S", "theta_s", "rad"),
    ("Contact length", "contact_length", "m"),
    ("Counter-deflection (top)", "counter_deflection", "m"),
    ("Mean contact pressure", "mean_pressure", "Pa"),
    ("Peak contact pressure", "peak_pressure", "Pa"),
    ("Edge belt force N(θ_L)", "N_edge", "N"),
)
#: how the report names each system's units
UNITS_TEXT = {"si": "mm, kN, bar, deg", "us": "in, lbf, psi, deg"}
#: the model options of a preset as loaded (Reset)
DEFAULT_OPTIONS = {"theta_L_deg": 10.0, "m": None, "corrected": True, "sidewall_law": "bilinear"}

#: BokehJS itself, inline (the figures use no widget, table or MathJax models). Only its raw
#: code: with Panel imported, Bokeh's resources also list Panel's models' external scripts
#: (a module shim on the server), which an offline file cannot load.
_BOKEH_JS = Resources(mode="inline", components=["bokeh"])


def _inline_bokeh_js() -> str:
    return "".join(f"<script>{js}</script>" for js in _BOKEH_JS.js_raw)


_STYLE = """
body{font-family:system-ui,sans-serif;margin:16px 24px;color:#222}
h1{font-size:20px;margin:0 0 4px} h2{font-size:16px;margin:18px 0 6px}
table{border-collapse:collapse;font-size:13px} td,th{padding:2px 8px;border-bottom:1px solid #ddd;
text-align:left} td.v{text-align:right;font-family:monospace}
.figs{display:flex;flex-wrap:wrap;gap:12px} .note{color:#555;font-size:12px}
.assumptions{margin:10px 0;padding:6px 10px;border-left:4px solid #b35c00;background:#fff4e5;
color:#5a2e00} .assumptions ul{margin:4px 0 0;padding-left:20px}
"""


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _num(x: float, digits: int = 4) -> str:
    """``digits`` significant digits, plain notation for everyday sizes."""
    if x is None or not math.isfinite(x):
        return "—"
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if -4 <= mag < 7:
        return f"{x:.{max(digits - 1 - mag, 0)}f}"
    return f"{x:.{digits - 1}e}"


def _series(m: int | None) -> str:
    return "converged" if m is None else f"m = {m}"


def preset_differences(design: Design, preset_key: str, units: str = "si") -> list[str]:
    """What differs from the preset as loaded (θ_L = 10°, converged, corrected, bilinear),
    in the display units of ``units``; empty when nothing does."""
    base = PRESETS[preset_key]
    out = []
    for spec in parameter_specs():
        a, b = getattr(design.params, spec.name), getattr(base, spec.name)
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-300):
            u = spec_unit(spec, units)
            label = f" {u.label}" if u.label else ""
            out.append(
                f"{spec.symbol} = {_num(u.to_display(a), 4)}{label} "
                f"(preset {_num(u.to_display(b), 4)})"
            )
    if not math.isclose(design.theta_L_deg, DEFAULT_OPTIONS["theta_L_deg"]):
        out.append(f"θ_L = {_num(design.theta_L_deg, 4)}°")
    if design.m != DEFAULT_OPTIONS["m"]:
        out.append(f"series {_series(design.m)}")
    if design.corrected != DEFAULT_OPTIONS["corrected"]:
        out.append("P* correction off")
    if design.sidewall_law != DEFAULT_OPTIONS["sidewall_law"]:
        out.append(f"{design.sidewall_law} sidewall law")
    return out


def report_title(design: Design, preset_key: str, day: dt.date, units: str = "si") -> str:
    diffs = preset_differences(design, preset_key, units)
    what = f"{preset_key}" + (f" with {', '.join(diffs)}" if diffs else " (as preset)")
    return f"tire2d report {day.isoformat()}: {what}"


def report_filename(day: dt.date | None = None) -> str:
    return f"tire2d_report_{(day or dt.date.today()).isoformat()}.html"


def _table(head: Sequence[str], rows: Sequence[Sequence[str]], css: str) -> str:
    """An HTML table of already-escaped cells: a name, values, a unit."""
    th = "".join(f"<th>{h}</th>" for h in head)
    body = "".join(
        "<tr>"
        + "".join(
            f"<td{' class=v' if 0 < k < len(r) - 1 else ''}>{c}</td>" for k, c in enumerate(r)
        )
        + "</tr>"
        for r in rows
    )
    return f"<table class='{css}'><tr>{th}</tr>{body}</table>"


def _assumptions(warnings: Sequence[str]) -> str:
    """The report's "outside the model's assumptions: …" box, or "" inside them."""
    if not warnings:
        return ""
    items = "".join(f"<li>{_e(w)}</li>" for w in warnings)
    return (
        "<div class='assumptions' data-q='assumptions' role='alert'>"
        f"<b>Outside the model's assumptions:</b><ul>{items}</ul></div>"
    )


def report_html(
    design: Design,
    sol,
    curve,
    preset_key: str,
    *,
    mag: int = 1,
    pins: Sequence[tuple[object, str]] = (),
    notes: Sequence[str] = (),
    day: dt.date | None = None,
    units: str = "si",
    modes: ModesShown | None = None,
) -> str:
    """The whole report as one HTML document (inline BokehJS; opens offline).

    ``sol``/``curve`` are the design's :class:`~tire2d_core.Solution` and load curve,
    ``pins`` the pinned designs' ``(curve, label)``, ``notes`` further cautions to list,
    ``units`` the page's display units ("si" or "us"), ``modes`` what the Modes tab showed
    (its figures and table are added; None: the tab was never opened)."""
    day = day or dt.date.today()
    plots = Plots(units)
    plots.update_solution(sol, mag)
    plots.update_curves(curve, sol, list(pins))
    describe_figures(plots)
    plots.fields_column.name = "fields_column"
    roots = [
        plots.fig_shape,
        plots.fig_pressure,
        plots.fields_column,
        plots.fig_curve_D,
        plots.fig_curve_c,
    ]
    title = report_title(design, preset_key, day, units)
    diffs = preset_differences(design, preset_key, units)
    header = (
        f"<h1 data-q='title'>{_e(title)}</h1>"
        f"<div class='note'>Preset: {_e(PRESET_TITLES.get(preset_key, preset_key))}. "
        f"Made with the tire2d dashboard on {_e(day.isoformat())}; analytical 2-D model "
        f"after T. R. Lewis. Units: {UNITS_TEXT[units]}.</div>"
        + _assumptions(sol.assumption_warnings)
        + "<h2>Differences from the preset</h2>"
        + (
            "<ul>" + "".join(f"<li>{_e(d)}</li>" for d in diffs) + "</ul>"
            if diffs
            else "<p>None: the preset as loaded.</p>"
        )
    )
    results = [
        (_e(label), _e(_num(u.to_display(getattr(sol, attr)))), _e(u.label))
        for label, attr, si in RESULT_ROWS
        for u in (unit(si, units),)
    ]
    results.append(("Sidewall regions", _e(", ".join(sol.region_kinds)), ""))
    base = PRESETS[preset_key]
    params = []
    for spec in parameter_specs():
        v, b = getattr(design.params, spec.name), getattr(base, spec.name)
        u = spec_unit(spec, units)
        params.append(
            (
                _e(f"{spec.label} ({spec.symbol})"),
                _e(_num(u.to_display(v), 6)),
                _e(_num(u.to_display(b), 6)),
                _e(u.label),
            )
        )
    options = [
        (_e("Contact half-angle θ_L"), _e(_num(design.theta_L_deg, 6)), _e("deg")),
        (_e("Contact-pressure series"), _e(_series(design.m)), ""),
        (_e("P* correction (thesis §2.6)"), "on" if design.corrected else "off", ""),
        (_e("Sidewall law"), _e(design.sidewall_law), ""),
        (_e("Display magnification (deformed belt)"), _e(f"×{mag}"), ""),
    ]
    cautions = [*sol.warnings, *notes]
    tables = (
        f"<h2>Results at θ_L = {_e(_num(design.theta_L_deg, 4))}°</h2>"
        + _table(("quantity", "value", "unit"), results, "results")
        + "<h2>Parameters</h2>"
        + _table(("parameter", "value", "preset", "unit"), params, "params")
        + "<h2>Model options</h2>"
        + _table(("option", "value", ""), options, "options")
        + "<h2>Cautions</h2>"
        + (
            "<ul class='cautions'>" + "".join(f"<li>{_e(c)}</li>" for c in cautions) + "</ul>"
            if cautions
            else "<p>None: the solution is within the model's assumptions.</p>"
        )
    )
    n_design = len(roots)
    modes_html = ""
    if modes is not None:
        figs = modes_figures(modes)
        roots += figs.figs
        mass = modes.free.mass
        modes_html = (
            "<h2>Modes (in-plane vibration)</h2>"
            f"<div class='note modes-note'>Belt mass ρA = {_e(_num(mass.rho_A, 4))} kg/m, "
            f"ρI = {_e(_num(mass.rho_I, 4))} kg·m; {_e(modes.free.foundation.text())}. "
            "Undamped, in-plane, rim fixed (docs/dynamics.md); the mode drawn at "
            f"{_e(_num(modes.amplitude_pct, 3))} % of the radius.</div>"
        )
    script, divs = components(roots)
    fig_divs = "".join(f"<div class='fig'>{d}</div>" for d in divs[:n_design])
    if modes is not None:
        modes_html += (
            "<div class='figs modes-figs'>"
            + "".join(f"<div class='fig'>{d}</div>" for d in divs[n_design:])
            + "</div>"
            + modes_table_html(modes.free, modes.loaded)
        )
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        f"<title>{_e(title)}</title><style>{_STYLE}</style>{_inline_bokeh_js()}</head>"
        f"<body>{header}<div class='figs'>{fig_divs}</div>{tables}{modes_html}"
        f"{script}</body></html>"
    )
