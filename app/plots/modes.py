"""Bokeh figures of the Modes tab (issue 23, docs/dynamics.md): the natural frequencies against
the circumferential wavenumber n (free tire, each branch; the loaded tire's modes beside them),
one mode shape animated in the browser, and the rolling ring's Campbell diagram; the table of
the numbers and its CSV.

The animation runs in the browser only: the shape source holds the ring at rest (``x0``,
``y0``), the mode's displacement at an amplitude of the whole radius (``dx``, ``dy``) and the
section rotation (``dphi``); :data:`ANIMATE_JS`, started by the tab's play button, moves
``x``, ``y`` in place on every animation frame and redraws (``change.emit()``: no property is
set, so nothing is sent to the server). The amplitude shown is the magnification slider's
percentage of the radius, read on every frame.

Built once and updated in place; sources carry ``name=`` so the browser tests find them.
Lengths in the page's units (mm or in), speeds in km/h or mph, frequencies in Hz.
"""

from __future__ import annotations

import csv
import html
import io
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from bokeh.models import (
    ColumnDataSource,
    HoverTool,
    Label,
    Range1d,
    Span,
)
from bokeh.plotting import figure

from tire2d_core.dynamics.ring import BRANCHES

if TYPE_CHECKING:  # the results are only read here (the FE's modules load with the tab)
    from tire2d_core.dynamics.loaded import LoadedModes
    from tire2d_core.dynamics.ring import FreeModes
    from tire2d_core.dynamics.rolling import Campbell

from ..units import Labels, number_text, unit
from .tools import TOOLS

__all__ = [
    "AMPLITUDE_JS",
    "ANIMATE_JS",
    "BRANCH_STYLE",
    "SYMMETRY_STYLE",
    "ModeShape",
    "ModesFigures",
    "ModesShown",
    "free_shape",
    "loaded_shape",
    "modes_csv",
    "modes_figures",
    "modes_table_html",
]

#: marker and colour of each free branch (Okabe–Ito colours)
BRANCH_STYLE = {
    "flexural": ("circle", "#0072B2"),
    "extensional": ("triangle", "#E69F00"),
    "shear": ("square", "#009E73"),
}
#: marker and colour of the loaded modes by symmetry about the contact centre
SYMMETRY_STYLE = {
    "symmetric": ("diamond", "#D55E00"),
    "antisymmetric": ("inverted_triangle", "#CC79A7"),
}
#: where the loaded modes are drawn beside their dominant wavenumber
LOADED_OFFSET = 0.3
#: points around the ring of a free mode's shape, and section lines drawn
_N_RING = 361
_N_SECTIONS = 36
#: the displayed period of every mode [s] (the true ones are 5 ms to 50 ms)
DISPLAY_PERIOD_S = 1.5
#: largest amplitude offered [% of the radius] (the ranges leave room for it)
MAX_AMPLITUDE_PCT = 30.0

#: what a screen reader is told of each figure (Bokeh draws on a canvas)
FIGURE_LABELS = (
    "Plot: natural frequencies [Hz, log scale] against the circumferential wavenumber n of the "
    "free inflated tire (flexural, extensional and shear branches) and of the loaded tire "
    "(symmetric and antisymmetric modes, at their strongest n)",
    "Plot: the mode chosen, drawn as the deformed ring over the ring at rest (animated)",
    "Plot: Campbell diagram, frequencies seen from the ground [Hz] of the forward and backward "
    "flexural waves against the rolling speed, the standing-wave speed marked if any",
)
#: ``draw(s)``: the ring and its section lines at ``s`` × the stored displacement, in place
#: (``src`` the shape source, ``sec`` the section lines; ``change.emit()`` redraws without
#: setting a property, so nothing is sent to the server)
_DRAW_JS = """
function draw(s) {
  const d = src.data;
  const x = d.x, y = d.y, x0 = d.x0, y0 = d.y0, dx = d.dx, dy = d.dy;
  for (let i = 0; i < x.length; i++) { x[i] = x0[i] + s * dx[i]; y[i] = y0[i] + s * dy[i]; }
  const e = sec.data;
  for (let i = 0; i < e.xa.length; i++) {
    const cx = e.x0[i] + s * e.dx[i], cy = e.y0[i] + s * e.dy[i];
    const a = s * e.dphi[i], c = Math.cos(a), si = Math.sin(a);
    const nx = (e.nx[i] * c - e.ny[i] * si) * e.h[i], ny = (e.nx[i] * si + e.ny[i] * c) * e.h[i];
    e.xa[i] = cx - nx; e.ya[i] = cy - ny; e.xb[i] = cx + nx; e.yb[i] = cy + ny;
  }
  src.change.emit(); sec.change.emit();
}
"""
#: The play toggle's callback (``cb_obj``; ``mag`` the amplitude slider [% of the radius],
#: ``period`` [s]): one animation-frame loop per source while active; paused, the mode is
#: drawn at its full amplitude. ``window.__tire2d_mode_frames`` counts the frames drawn
#: (tests, benchmark).
ANIMATE_JS = (
    _DRAW_JS
    + """
if (src._tire2d_raf) { cancelAnimationFrame(src._tire2d_raf); src._tire2d_raf = null; }
cb_obj.label = cb_obj.active ? '❚❚ Pause' : '▶ Animate';
if (!cb_obj.active) { draw(mag.value / 100); return; }
const t0 = performance.now();
window.__tire2d_mode_frames = window.__tire2d_mode_frames || 0;
function frame(now) {
  draw(mag.value / 100 * Math.sin(2 * Math.PI * (now - t0) / (1000 * period)));
  window.__tire2d_mode_frames += 1;
  src._tire2d_raf = requestAnimationFrame(frame);
}
src._tire2d_raf = requestAnimationFrame(frame);
"""
)
#: The amplitude slider's callback: while paused, the mode at the new amplitude (playing,
#: the next frame reads it).
AMPLITUDE_JS = _DRAW_JS + "if (!src._tire2d_raf) draw(cb_obj.value / 100);"


@dataclass(frozen=True)
class ModeShape:
    """One mode drawn around the ring [m, rad]: the ring at rest (x0, y0; the rim centre at the
    origin, the contact centre at the bottom), the displacement (dx, dy) and section rotation
    dphi at an amplitude of one radius (largest displacement = the inflated radius a), the
    ground's height (None: free), and a title."""

    x0: np.ndarray
    y0: np.ndarray
    dx: np.ndarray
    dy: np.ndarray
    dphi: np.ndarray
    radius: float
    ground: float | None
    title: str


def free_shape(fm: FreeModes, n: int, branch: str) -> ModeShape:
    """The free mode (n, branch) around the inflated ring, θ from the contact centre
    (u_r = W cos nθ, u_θ = U sin nθ, φ = Φ sin nθ; e_r = (sin θ, −cos θ))."""
    theta = np.linspace(-math.pi, math.pi, _N_RING)
    a = fm.foundation.radius
    u_r, u_t, phi = fm.shape(n, branch, theta)
    s, c = np.sin(theta), np.cos(theta)
    f = fm.frequency(n, branch)
    return ModeShape(
        x0=a * s,
        y0=-a * c,
        dx=a * (u_r * s + u_t * c),
        dy=a * (-u_r * c + u_t * s),
        dphi=a * phi,
        radius=a,
        ground=None,
        title=f"Free tire: n = {n}, {branch}, {number_text(f)} Hz",
    )


def loaded_shape(lm: LoadedModes, i: int) -> ModeShape:
    """Loaded mode ``i`` (ascending) about the static contact state (the ring closed)."""
    a = float(np.max(np.hypot(lm.x, lm.y)))
    close = np.r_[np.arange(len(lm.x)), 0]
    u_x, u_y, phi = (lm.shapes[i, k][close] for k in range(3))
    return ModeShape(
        x0=lm.x[close],
        y0=lm.y[close],
        dx=a * u_x,
        dy=a * u_y,
        dphi=a * phi,
        radius=a,
        ground=float(np.min(lm.y)),
        title=f"Loaded tire: mode {i + 1}, {lm.symmetry[i]}, {number_text(lm.f_Hz[i])} Hz",
    )


@dataclass(frozen=True)
class ModesShown:
    """What the Modes tab shows (the report redraws it): the free modes, the loaded ones and
    the Campbell diagram (None: not computed), the mode drawn and its amplitude [% of the
    radius], the units."""

    free: FreeModes
    loaded: LoadedModes | None
    campbell: Campbell | None
    mode: ModeShape | None
    amplitude_pct: float
    units: str


def _legend(fig, where: str = "top_left") -> None:
    fig.legend.location = where
    fig.legend.label_text_font_size = "10px"
    fig.legend.spacing = 0
    fig.legend.padding = 4
    fig.legend.background_fill_alpha = 0.8
    fig.toolbar.autohide = True


class ModesFigures:
    """The tab's three figures: :attr:`freq`, :attr:`shape` and :attr:`campbell`."""

    def __init__(self, units: str = "si") -> None:
        self.units = units
        self.labels = Labels()
        self._free: FreeModes | None = None
        self._loaded: LoadedModes | None = None
        self._campbell: Campbell | None = None
        self._mode: ModeShape | None = None
        self._selected: tuple[float, float] | None = None
        self._build_freq()
        self._build_shape()
        self._build_campbell()
        self.figs = [self.freq, self.shape, self.campbell]
        for fig, what in zip(self.figs, FIGURE_LABELS, strict=True):
            fig.html_attributes = {**fig.html_attributes, "role": "img", "aria-label": what}
        self.labels.apply(units)

    # ------------------------------------------------------------------------------ build
    def _build_freq(self) -> None:
        f = self.freq = figure(
            title="Natural frequencies: free inflated tire and loaded tire",
            width=560,
            height=430,
            tools=TOOLS,
            y_axis_type="log",
            y_range=Range1d(10.0, 1e5),
            toolbar_location="above",
            name="fig_modes_freq",
        )
        f.xaxis.axis_label = "circumferential wavenumber n"
        f.yaxis.axis_label = "frequency [Hz]"
        self.branch_sources = {}
        for b in BRANCHES:
            marker, color = BRANCH_STYLE[b]
            src = ColumnDataSource({"n": [], "f": [], "what": []}, name=f"modes_free_{b}")
            self.branch_sources[b] = src
            f.line("n", "f", source=src, line_color=color, line_alpha=0.4)
            f.scatter(
                "n",
                "f",
                source=src,
                marker=marker,
                size=8,
                color=color,
                legend_label=f"free, {b}",
            )
        self.loaded_sources = {}
        for sym, (marker, color) in SYMMETRY_STYLE.items():
            src = ColumnDataSource({"n": [], "f": [], "what": []}, name=f"modes_loaded_{sym}")
            self.loaded_sources[sym] = src
            f.scatter(
                "n",
                "f",
                source=src,
                marker=marker,
                size=9,
                color=color,
                line_color="black",
                line_width=0.5,
                legend_label=f"loaded, {sym}",
            )
        self.selected_source = ColumnDataSource({"n": [], "f": []}, name="modes_selected")
        f.scatter(
            "n",
            "f",
            source=self.selected_source,
            size=18,
            fill_color=None,
            line_color="black",
            line_width=2,
            legend_label="drawn at the right",
        )
        f.add_tools(HoverTool(tooltips=[("", "@what")]))
        _legend(f, "top_left")
        f.legend.ncols = 2  # in the decade left free above the highest frequency

    def _build_shape(self) -> None:
        lim = 1.0
        f = self.shape = figure(
            title="Mode shape",
            frame_width=330,
            frame_height=330,
            tools=TOOLS,
            x_range=Range1d(-lim, lim),
            y_range=Range1d(-lim, lim),
            toolbar_location="above",
            name="fig_modes_shape",
        )
        self.labels.add(f.xaxis[0], "axis_label", "x [{m}]")
        self.labels.add(f.yaxis[0], "axis_label", "y [{m}]")
        self.rest_source = ColumnDataSource({"x": [], "y": []}, name="modes_rest")
        f.line("x", "y", source=self.rest_source, line_color="#999", line_dash="dashed")
        empty = {k: [] for k in ("x0", "y0", "dx", "dy", "x", "y")}
        self.shape_source = ColumnDataSource(dict(empty), name="modes_shape_source")
        f.line("x", "y", source=self.shape_source, line_color="#0072B2", line_width=3)
        sec = {k: [] for k in ("x0", "y0", "dx", "dy", "dphi", "nx", "ny", "h")}
        sec.update({k: [] for k in ("xa", "ya", "xb", "yb")})
        self.section_source = ColumnDataSource(sec, name="modes_section_source")
        f.segment("xa", "ya", "xb", "yb", source=self.section_source, line_color="#333")
        self.ground = Span(location=0, dimension="width", line_color="#8c6d31", visible=False)
        f.add_layout(self.ground)
        f.toolbar.autohide = True

    def _build_campbell(self) -> None:
        f = self.campbell = figure(
            title="Rolling free ring: Campbell diagram (flexural waves)",
            width=560,
            height=430,
            tools=TOOLS,
            toolbar_location="above",
            name="fig_modes_campbell",
        )
        self.labels.add(f.xaxis[0], "axis_label", "rolling speed V [{m/s}]")
        f.yaxis.axis_label = "frequency seen from the ground [Hz]"
        self.forward_source = ColumnDataSource({"xs": [], "ys": [], "n": []}, name="modes_fwd")
        self.backward_source = ColumnDataSource({"xs": [], "ys": [], "n": []}, name="modes_bwd")
        f.multi_line(
            "xs",
            "ys",
            source=self.forward_source,
            line_color="#0072B2",
            line_width=1.5,
            legend_label="forward wave",
        )
        f.multi_line(
            "xs",
            "ys",
            source=self.backward_source,
            line_color="#D55E00",
            line_dash="dashed",
            line_width=1.5,
            legend_label="backward wave",
        )
        self.n_labels = ColumnDataSource({"x": [], "y": [], "text": []}, name="modes_n_labels")
        f.text(
            "x",
            "y",
            "text",
            source=self.n_labels,
            text_font_size="9px",
            text_baseline="middle",
            x_offset=3,
        )
        f.add_layout(Span(location=0, dimension="width", line_color="#aaa"))
        self.critical = Span(
            location=0, dimension="height", line_color="black", line_width=2, visible=False
        )
        f.add_layout(self.critical)
        self.critical_label = Label(
            x=0,
            y=8,
            text="",
            text_font_size="10px",
            text_align="right",
            visible=False,
            y_units="screen",
            background_fill_color="white",
            background_fill_alpha=0.8,
        )
        f.add_layout(self.critical_label)
        f.add_tools(HoverTool(tooltips=[("n", "@n")]))
        _legend(f, "top_left")

    # ------------------------------------------------------------------------------ update
    def set_units(self, units: str) -> None:
        """Redraw what is shown in ``units`` (the results are SI; nothing is recomputed)."""
        self.units = units
        self.labels.apply(units)
        self.update_campbell(self._campbell)

    def _frequency_range(self) -> None:
        """The log axis from below the lowest mode to a decade above the highest (room for
        the legend)."""
        f = [self._free.f_Hz.ravel()] if self._free is not None else []
        if self._loaded is not None:
            f.append(self._loaded.f_Hz)
        f = np.concatenate(f) if f else np.array([10.0, 1e4])
        f = f[f > 0]
        lo, hi = (float(f.min()), float(f.max())) if f.size else (10.0, 1e4)
        self.freq.y_range.update(start=lo / 1.6, end=hi * 12.0)

    def update_free(self, fm: FreeModes) -> None:
        self._free = fm
        self._frequency_range()
        for b, src in self.branch_sources.items():
            f = fm.branch_f_Hz(b)
            src.data = {
                "n": fm.n.astype(float),
                "f": f,
                "what": [
                    f"free n = {n}, {b}: {number_text(x)} Hz" for n, x in zip(fm.n, f, strict=True)
                ],
            }

    def update_loaded(self, lm: LoadedModes | None) -> None:
        self._loaded = lm
        self._frequency_range()
        for sym, src in self.loaded_sources.items():
            if lm is None:
                src.data = {"n": [], "f": [], "what": []}
                continue
            idx = [i for i, s in enumerate(lm.symmetry) if s == sym]
            src.data = {
                "n": [lm.dominant_n[i] + LOADED_OFFSET for i in idx],
                "f": [float(lm.f_Hz[i]) for i in idx],
                "what": [
                    f"loaded mode {i + 1}, {sym} (strongest n = {lm.dominant_n[i]}): "
                    f"{number_text(lm.f_Hz[i])} Hz"
                    for i in idx
                ],
            }

    def mark(self, n: float | None, f_Hz: float | None) -> None:
        """Ring the mode drawn in the frequency figure (None: none)."""
        if n is None or f_Hz is None:
            self.selected_source.data = {"n": [], "f": []}
        else:
            self.selected_source.data = {"n": [n], "f": [f_Hz]}

    def show_mode(self, shape: ModeShape, amplitude_pct: float) -> None:
        """Draw ``shape`` at its largest displacement, ``amplitude_pct`` of the radius; the
        browser animates it (:data:`ANIMATE_JS`)."""
        self._mode = shape
        L = unit("m", self.units)
        x0, y0 = L.to_display(shape.x0), L.to_display(shape.y0)
        dx, dy = L.to_display(shape.dx), L.to_display(shape.dy)
        s = amplitude_pct / 100.0
        self.rest_source.data = {"x": x0, "y": y0}
        self.shape_source.data = {
            "x0": x0,
            "y0": y0,
            "dx": dx,
            "dy": dy,
            "x": x0 + s * dx,
            "y": y0 + s * dy,
        }
        k = np.linspace(0, len(x0) - 1, _N_SECTIONS, endpoint=False).astype(int)
        r = np.hypot(x0[k], y0[k])
        h = np.full(len(k), 0.06 * L.to_display(shape.radius))
        nx, ny = x0[k] / r, y0[k] / r
        cx, cy, rot = x0[k] + s * dx[k], y0[k] + s * dy[k], s * shape.dphi[k]
        ex, ey = nx * np.cos(rot) - ny * np.sin(rot), nx * np.sin(rot) + ny * np.cos(rot)
        self.section_source.data = {
            "x0": x0[k],
            "y0": y0[k],
            "dx": dx[k],
            "dy": dy[k],
            "dphi": shape.dphi[k],
            "nx": nx,
            "ny": ny,
            "h": h,
            "xa": cx - h * ex,
            "ya": cy - h * ey,
            "xb": cx + h * ex,
            "yb": cy + h * ey,
        }
        lim = L.to_display(shape.radius) * (1.0 + MAX_AMPLITUDE_PCT / 100.0 + 0.1)
        self.shape.x_range.update(start=-lim, end=lim)
        self.shape.y_range.update(start=-lim, end=lim)
        self.shape.title.text = shape.title
        self.ground.visible = shape.ground is not None
        if shape.ground is not None:
            self.ground.location = L.to_display(shape.ground)

    def update_campbell(self, c: Campbell | None) -> None:
        self._campbell = c
        if c is None:
            for src in (self.forward_source, self.backward_source):
                src.data = {"xs": [], "ys": [], "n": []}
            self.n_labels.data = {"x": [], "y": [], "text": []}
            self.critical.visible = self.critical_label.visible = False
            return
        V = unit("m/s", self.units)
        v = V.to_display(c.speed)
        j = BRANCHES.index("flexural")
        n = [int(k) for k in c.n]
        self.forward_source.data = {
            "xs": [v] * len(n),
            "ys": [c.forward[:, k, j] for k in range(len(n))],
            "n": n,
        }
        self.backward_source.data = {
            "xs": [v] * len(n),
            "ys": [c.backward[:, k, j] for k in range(len(n))],
            "n": n,
        }
        self.n_labels.data = {
            "x": [float(v[-1])] * len(n) if len(v) else [],
            "y": [float(c.forward[-1, k, j]) for k in range(len(n))] if len(v) else [],
            "text": [f"n={k}" for k in n] if len(v) else [],
        }
        crit = c.critical_speed
        self.critical.visible = self.critical_label.visible = crit is not None
        if crit is not None:
            self.critical.location = V.to_display(crit)
            self.critical_label.x = V.to_display(crit)
            self.critical_label.text = f"standing wave n = {c.critical_n}: {V.text(crit)} "


# ---------------------------------------------------------------------------------- numbers
def modes_table_html(fm: FreeModes | None, lm: LoadedModes | None) -> str:
    """The frequencies [Hz] as two HTML tables: free (n × branch) and loaded (ascending)."""
    cell = "style='text-align:right;padding:1px 8px'"
    parts = []
    if fm is not None:
        head = "".join(f"<th {cell}>{b} [Hz]</th>" for b in BRANCHES)
        rows = "".join(
            f"<tr><td {cell}>{int(n)}</td>"
            + "".join(
                f"<td {cell} data-q='free-{int(n)}-{b}'>{fm.frequency(int(n), b):.2f}</td>"
                for b in BRANCHES
            )
            + "</tr>"
            for n in fm.n
        )
        parts.append(
            "<div><b>Free inflated tire</b> "
            f"({html.escape(fm.foundation.text())})"
            f"<table class='modes-free' style='font-size:12px;border-collapse:collapse'>"
            f"<tr><th {cell}>n</th>{head}</tr>{rows}</table></div>"
        )
    if lm is not None:
        rows = "".join(
            f"<tr><td {cell}>{i + 1}</td><td {cell} data-q='loaded-{i + 1}'>{f:.2f}</td>"
            f"<td {cell}>{s}</td><td {cell}>{n}</td></tr>"
            for i, (f, s, n) in enumerate(zip(lm.f_Hz, lm.symmetry, lm.dominant_n, strict=True))
        )
        parts.append(
            "<div><b>Loaded tire</b> (FE, "
            f"{lm.n_elements} elements on the half ring, patch "
            f"{'sliding' if lm.slip else 'stuck'})"
            "<table class='modes-loaded' style='font-size:12px;border-collapse:collapse'>"
            f"<tr><th {cell}>mode</th><th {cell}>f [Hz]</th><th {cell}>symmetry</th>"
            f"<th {cell}>strongest n</th></tr>{rows}</table></div>"
        )
    return "<div style='display:flex;gap:30px;align-items:flex-start'>" + "".join(parts) + "</div>"


def modes_csv(fm: FreeModes | None, lm: LoadedModes | None) -> str:
    """The frequencies as CSV: ``tire,n,branch,symmetry,f_Hz`` (free rows, then loaded)."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["tire", "n", "branch", "symmetry", "f_Hz"])
    if fm is not None:
        for k, n in enumerate(fm.n):
            for f, b in zip(fm.f_Hz[k], fm.branch[k], strict=True):
                w.writerow(["free", int(n), b, "", f"{f:.10g}"])
    if lm is not None:
        for f, s, n in zip(lm.f_Hz, lm.symmetry, lm.dominant_n, strict=True):
            w.writerow(["loaded", n, "", s, f"{f:.10g}"])
    return out.getvalue()


def modes_figures(shown: ModesShown) -> ModesFigures:
    """New figures drawing what the tab showed (the report: the live ones stay in the
    session's document)."""
    figs = ModesFigures(shown.units)
    figs.update_free(shown.free)
    figs.update_loaded(shown.loaded)
    figs.update_campbell(shown.campbell)
    if shown.mode is not None:
        figs.show_mode(shown.mode, shown.amplitude_pct)
    return figs
