"""The "Design space" tab: a sweep's Parquet output as a scatter of any output against any
input, coloured by a third column, with the sidebar's current design marked.

Load a file written by ``tire2d sweep`` (upload in the page, or :meth:`DesignSpace.load_path`
from Python). Columns are shown in engineering units with their labels; the file itself is
SI. The current design's point is computed with the sweep's own settings (stored in the
file), so it is comparable with the sweep's points; it follows the sidebar, and so do the
units shown (SI or US, :mod:`app.units`; the file stays SI).

A design with an entry in the sweep's ``assumption_warnings`` column (outside the model's
assumptions somewhere on its curve, :mod:`tire2d_core.model.validity`) is drawn hollow, its
outline in the colour of the scale, under the legend entry "outside the model's
assumptions"; its hover says which; the "hide" box takes them off the plot.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import panel as pn
import param
from bokeh.models import (
    BooleanFilter,
    CDSView,
    ColorBar,
    ColumnDataSource,
    HoverTool,
    LinearColorMapper,
)
from bokeh.palettes import Viridis256
from bokeh.plotting import figure

from tire2d_core.model.params import TireParams, parameter_specs

from ..design import Design, DesignSource, Memo
from ..jobs import Job
from ..plots.tools import TOOLS
from ..text import TextAlert, literal, plain
from ..units import Unit, spec_unit, unit

__all__ = ["DesignSpace", "MAX_UPLOAD_BYTES", "MAX_POINTS", "column_info"]

#: Largest file accepted [bytes] (the server's websocket limit is set above this).
MAX_UPLOAD_BYTES = 100 * 2**20
#: Most points drawn; a larger sweep is shown as a fixed random sample of this size.
MAX_POINTS = 20_000
_METADATA_KEY = b"tire2d.sweep"
#: the legend entry of the designs outside the model's assumptions
WARNED_LABEL = "outside the model's assumptions"
_SPECS = {s.name: s for s in parameter_specs()}


@dataclass(frozen=True)
class ColumnInfo:
    """How a column of a sweep output is shown: label, engineering unit, SI → unit factor."""

    name: str
    label: str
    unit: str
    scale: float
    kind: str  # "input", "output" or "carried"

    def title(self, log10: bool = False) -> str:
        unit = f" [{self.unit}]" if self.unit else ""
        return f"log₁₀ {self.label}{unit}" if log10 else f"{self.label}{unit}"


def _at(text: str) -> str:
    return f" at {text}"


def column_info(settings: Any, carried: list[str], units: str = "si") -> dict[str, ColumnInfo]:
    """Display information of every numeric column of an output written with ``settings``
    (a :class:`tire2d_core.studies.sweep.SweepSettings`), in ``units`` ("si"/"us")."""
    out: dict[str, ColumnInfo] = {}
    for s in parameter_specs():
        u = spec_unit(s, units)
        out[s.name] = ColumnInfo(s.name, f"{s.label} {s.symbol}", u.label, u.scale, "input")
    L, F = unit("m", units), unit("N", units)
    for d, name in zip(settings.deflections_m, settings.load_columns(), strict=True):
        out[name] = ColumnInfo(
            name, f"Load{_at(f'D = {L.to_display(d):.4g} {L.label}')}", F.label, F.scale, "output"
        )
    f = _at(f"F = {F.to_display(settings.load_N):.4g} {F.label}")
    ref = settings.reference_columns()
    for name, (label, u) in zip(
        ref,
        [
            ("Vertical stiffness", unit("N/m", units, "kN/mm")),
            ("Contact half-angle θ_L", Unit("deg", 1.0)),  # a column in degrees
            ("Deflection", L),
            ("Counter-deflection", L),
            ("Contact length", L),
            ("P*", unit("Pa", units)),
        ],
        strict=True,
    ):
        out[name] = ColumnInfo(name, label + f, u.label, u.scale, "output")
    last = f"θ_L = {settings.curve_deg[-1]:g}°"
    out["max_deflection_m"] = ColumnInfo(
        "max_deflection_m", f"Deflection{_at(last)}", L.label, L.scale, "output"
    )
    out["max_load_N"] = ColumnInfo("max_load_N", f"Load{_at(last)}", F.label, F.scale, "output")
    for name in carried:
        out[name] = ColumnInfo(name, name, "", 1.0, "carried")
    return out


def _outputs(params: TireParams, settings: Any) -> tuple[dict[str, float], str]:
    from tire2d_core.studies.sweep_outputs import evaluate_design

    try:
        values, _ = evaluate_design(params, settings)
    except Exception as e:  # shown as a note, never raised into the page
        return {}, f"{type(e).__name__}: {e}"
    return values, ""


#: the current design's outputs with a sweep's settings, and the error if it has none (a
#: load curve: computed off the event loop in a server session, :meth:`DesignSpace._point`)
_current_outputs = Memo(_outputs, maxsize=64)


class DesignSpace(pn.viewable.Viewer):
    """Scatter of a sweep's designs. ``DesignSpace(source)`` marks the current design of
    ``source`` (a :class:`~app.design.DesignSource`, e.g. the dashboard's ``state``) and
    follows it (the last valid one, like the Design tab); without a source nothing is marked.
    ``shown`` is set by the page while the tab is selected (the marker waits otherwise)."""

    shown = param.Boolean(default=True, doc="Whether the tab is on screen.")

    def __init__(self, source: DesignSource | None = None, **params: Any) -> None:
        super().__init__(**params)
        self.source = source
        self._data: dict[str, np.ndarray] | None = None
        self._info: dict[str, ColumnInfo] = {}
        self._settings: Any = None
        self._name = ""
        self._notes: list[str] = []
        self._params: TireParams | None = None  # of the sidebar's last valid design
        self._stale = False
        self._carried: list[str] = []
        #: computes the current design's point off the event loop (a load curve)
        self.marker_job = Job("tire2d-design-space", "the design space's current point")
        self._marker_key: tuple | None = None
        self.units = "si" if source is None else source.units
        self._build()
        if source is not None:
            source.on_units(self.set_units)
            try:
                self._params = source.current_params()  # the marker needs no solve
            except ValueError:
                self._params = None
            source.on_design(self._on_design)

    # ------------------------------------------------------------------------------ widgets
    def _build(self) -> None:
        # a FileDropper, not a FileInput: it refuses a file over the limit in the browser,
        # before sending it (with a message in the drop area), and sends a file in chunks
        # (a FileInput sends one websocket message; past the server's largest message the
        # session dropped without a word)
        self.upload = pn.widgets.FileDropper(
            multiple=False,
            max_file_size=f"{MAX_UPLOAD_BYTES // 1000}KB",  # the browser counts 1 KB = 1000 B
            layout="compact",
            width=330,
            css_classes=["ds-upload"],
        )
        self.upload.param.watch(self._on_upload, "value")
        common = dict(width=330, disabled=True)
        self.x_select = pn.widgets.Select(label="x axis (an input)", css_classes=["ds-x"], **common)
        self.y_select = pn.widgets.Select(
            label="y axis (an output)", css_classes=["ds-y"], **common
        )
        self.c_select = pn.widgets.Select(label="colour", css_classes=["ds-c"], **common)
        self.logx = pn.widgets.Checkbox(label="log x", css_classes=["ds-logx"], disabled=True)
        self.logy = pn.widgets.Checkbox(label="log y", css_classes=["ds-logy"], disabled=True)
        self.hide_warned = pn.widgets.Checkbox(
            label="hide designs outside the model's assumptions",
            css_classes=["ds-hide-warned"],
            disabled=True,
        )
        for w in (
            self.x_select,
            self.y_select,
            self.c_select,
            self.logx,
            self.logy,
            self.hide_warned,
        ):
            w.param.watch(self._on_axes, "value")
        self.message = TextAlert(
            "", alert_type="danger", visible=False, width=1040, css_classes=["ds-message"]
        )
        self.summary = pn.pane.HTML(
            "Load the Parquet output of <code>tire2d sweep</code> (at most "
            f"{MAX_UPLOAD_BYTES // 2**20} MB).",
            width=1040,
            css_classes=["ds-summary"],
        )
        self.points = ColumnDataSource(
            {"x": [], "y": [], "c": [], "design": [], "assumptions": []}, name="ds_points"
        )
        # the designs inside the model's assumptions, and those outside (drawn hollow)
        self.inside_filter = BooleanFilter(booleans=[], name="ds_inside")
        self.warned_filter = BooleanFilter(booleans=[], name="ds_warned")
        self.current = ColumnDataSource({"x": [], "y": []}, name="ds_current")
        self.mapper = LinearColorMapper(palette=Viridis256, low=0.0, high=1.0, nan_color="#bbbbbb")
        f = figure(
            width=880,
            height=560,
            tools=TOOLS,
            output_backend="webgl",
            name="ds_figure",
            title="Design space",
        )
        colour = {"field": "c", "transform": self.mapper}
        r = f.scatter(
            "x",
            "y",
            source=self.points,
            view=CDSView(filter=self.inside_filter),
            size=6,
            alpha=0.8,
            line_color=None,
            fill_color=colour,
            legend_label="designs of the sweep",
        )
        self.warned_renderer = f.scatter(
            "x",
            "y",
            source=self.points,
            view=CDSView(filter=self.warned_filter),
            size=7,
            fill_color=None,
            line_color=colour,
            line_width=2,
            legend_label=WARNED_LABEL,
            name="ds_warned_points",
        )
        f.scatter(
            "x",
            "y",
            source=self.current,
            marker="star",
            size=22,
            fill_color="#d62728",
            line_color="black",
            line_width=1.5,
            legend_label="current design (sidebar)",
        )
        self.colorbar = ColorBar(
            color_mapper=self.mapper, title="", width=14, title_text_font_size="11px"
        )
        f.add_layout(self.colorbar, "right")
        tips = [
            ("design", "@design"),
            ("x", "@x{0.[000]}"),
            ("y", "@y{0.[000]}"),
            ("colour", "@c{0.[000]}"),
        ]
        f.add_tools(HoverTool(renderers=[r], tooltips=tips))
        f.add_tools(
            HoverTool(
                renderers=[self.warned_renderer],
                tooltips=[*tips, (WARNED_LABEL, "@assumptions")],  # field values are text
            )
        )
        f.legend.location = "top_left"
        f.legend.background_fill_alpha = 0.7
        f.legend.label_text_font_size = "11px"
        self.figure = f
        self.plot_pane = pn.pane.Bokeh(f, visible=False)  # shown once a sweep is loaded

    def __panel__(self):
        if getattr(self, "_layout", None) is None:
            controls = pn.Column(
                pn.pane.HTML(
                    "<b>Sweep output</b> (<code>tire2d sweep --out FILE.parquet</code>)",
                    margin=(5, 5, 0, 5),
                ),
                self.upload,
                self.x_select,
                self.logx,
                self.y_select,
                self.logy,
                self.c_select,
                self.hide_warned,
                width=340,
            )
            self._layout = pn.Column(
                self.message, self.summary, pn.Row(controls, self.plot_pane), margin=0
            )
        return self._layout

    # ------------------------------------------------------------------------------ loading
    def _on_upload(self, event) -> None:
        if event.new:
            # the newest file: a replaced one may still be in the dict until its delete arrives
            name, value = list(event.new.items())[-1]
            self.load_bytes(value if isinstance(value, bytes) else value.encode(), name)

    def load_path(self, path: str | Path) -> bool:
        """Load a sweep output from a file on this machine; False (and a message) if bad."""
        path = Path(path)
        try:
            data = path.read_bytes()
        except OSError as e:
            return self._fail(f"{path}: cannot read ({e.strerror})")
        return self.load_bytes(data, path.name)

    def load_bytes(self, data: bytes, name: str = "file") -> bool:
        """Load a sweep output from its bytes; False (and a message in the page) if bad."""
        import pyarrow as pa
        import pyarrow.parquet as pq

        if len(data) > MAX_UPLOAD_BYTES:
            return self._fail(
                f"{name} is {len(data) / 2**20:.0f} MB; the limit is "
                f"{MAX_UPLOAD_BYTES // 2**20} MB. Load a sample of the sweep, "
                "or call DesignSpace.load_path from Python."
            )
        try:
            table = pq.read_table(pa.BufferReader(data))
        except (pa.ArrowException, OSError) as e:
            return self._fail(f"{name} is not a readable Parquet file ({e}).")
        return self.load_table(table, name)

    def load_table(self, table: Any, name: str = "table") -> bool:
        """Load a sweep output already read as a ``pyarrow.Table``."""
        from tire2d_core.studies.sweep_outputs import SweepSettings

        raw = (table.schema.metadata or {}).get(_METADATA_KEY)
        if raw is None:
            return self._fail(
                f"{name} is not the output of tire2d sweep (its sweep metadata "
                "is missing); write one with: tire2d sweep … --out FILE.parquet"
            )
        try:
            meta = json.loads(raw)
            settings = SweepSettings.from_dict(meta["settings"])
        except (ValueError, KeyError, TypeError) as e:
            return self._fail(f"{name}: the sweep metadata cannot be read ({e}).")
        inputs = [s.name for s in parameter_specs()]
        numeric = {
            n
            for n, t in zip(table.column_names, table.schema.types, strict=True)
            if str(t) in ("double", "float", "int64", "int32")
        }
        missing = [
            n for n in (*inputs, *settings.load_columns(), "status") if n not in table.column_names
        ]
        if missing:
            return self._fail(f"{name} lacks column(s) {', '.join(missing)}.")
        if table.num_rows == 0:
            return self._fail(f"{name} holds no designs.")
        known = set(inputs) | {"design", "status", "error", "warnings"}
        carried = [
            n
            for n in table.column_names
            if n in numeric and n not in known and n not in column_info(settings, []).keys()
        ]
        info = {k: v for k, v in column_info(settings, carried, self.units).items() if k in numeric}
        data = {n: table.column(n).to_numpy(zero_copy_only=False).astype(float) for n in info}
        data["design"] = table.column("design").to_numpy(zero_copy_only=False)
        has_validity = "assumption_warnings" in table.column_names
        if has_validity:
            texts = table.column("assumption_warnings").to_pylist()
            data["assumptions"] = np.array([t or "" for t in texts], dtype=object)
        else:  # a sweep written before the validity figures (format 1)
            data["assumptions"] = np.full(table.num_rows, "", dtype=object)
        status = np.asarray(table.column("status").to_pylist(), dtype=object)
        n_err = int(np.sum(status == "error"))
        n = table.num_rows
        if n > MAX_POINTS:
            keep = np.sort(np.random.default_rng(0).choice(n, MAX_POINTS, replace=False))
            data = {k: v[keep] for k, v in data.items()}
        self._data, self._info, self._settings = data, info, settings
        self._carried = carried
        self._name = name
        self._notes = [f"{n:,} designs".replace(",", " ")]
        if n > MAX_POINTS:
            self._notes.append(f"showing a random sample of {MAX_POINTS:,}".replace(",", " "))
        if n_err:
            self._notes.append(f"{n_err} with errors (status “error”, no outputs) not plotted")
        if not has_validity:
            self._notes.append("no assumption warnings in this file (a sweep made before them)")
        self._set_options(inputs, carried)
        with pn.io.hold():
            self.message.visible = False
            self.plot_pane.visible = True
            self._redraw()
        return True

    def _set_options(self, inputs: list[str], carried: list[str]) -> None:
        info, data = self._info, self._data
        assert data is not None
        spread = [n for n in inputs if np.unique(data[n]).size > 1]
        xs = {
            info[n].title(): n
            for n in [*spread, *[i for i in inputs if i not in spread], *carried]
            if n in info
        }
        outs = [n for n, c in info.items() if c.kind == "output"]
        ys = {info[n].title(): n for n in outs}
        cs = {
            info[n].title(): n
            for n in [*spread, *outs, *carried, *[i for i in inputs if i not in spread]]
        }
        x0 = spread[0] if spread else inputs[0]
        c0 = spread[1] if len(spread) > 1 else outs[0]
        with pn.io.hold():
            self._suspend = True
            try:
                self.x_select.options, self.x_select.value = xs, x0
                self.y_select.options, self.y_select.value = ys, outs[0]
                self.c_select.options, self.c_select.value = cs, c0
                self.logx.value = bool(_SPECS.get(x0) and _SPECS[x0].log and np.all(data[x0] > 0))
                self.logy.value = False
                for w in (
                    self.x_select,
                    self.y_select,
                    self.c_select,
                    self.logx,
                    self.logy,
                    self.hide_warned,
                ):
                    w.disabled = False
            finally:
                self._suspend = False

    def set_units(self, units: str) -> None:
        """Labels and values in ``units``; the axes chosen stay."""
        self.units = units
        if self._data is None:
            return
        self._info = {
            k: v
            for k, v in column_info(self._settings, self._carried, units).items()
            if k in self._info
        }
        with pn.io.hold():
            self._suspend = True
            try:
                for w in (self.x_select, self.y_select, self.c_select):
                    value = w.value
                    w.options = {self._info[n].title(): n for n in w.options.values()}
                    w.value = value
            finally:
                self._suspend = False
            self._redraw()

    def _fail(self, text: str) -> bool:
        with pn.io.hold():
            self.message.object = text
            self.message.visible = True
        return False

    # ------------------------------------------------------------------------------ drawing
    def _on_axes(self, event=None) -> None:
        if not getattr(self, "_suspend", False):
            self._redraw()

    def _axis(self, name: str, values: np.ndarray, log10: bool) -> np.ndarray:
        v = values * self._info[name].scale
        if log10:
            with np.errstate(divide="ignore", invalid="ignore"):
                v = np.where(v > 0, np.log10(np.where(v > 0, v, 1.0)), np.nan)
        return v

    def _redraw(self) -> None:
        if self._data is None:
            return
        xn, yn, cn = self.x_select.value, self.y_select.value, self.c_select.value
        d = self._data
        x = self._axis(xn, d[xn], self.logx.value)
        y = self._axis(yn, d[yn], self.logy.value)
        c = d[cn] * self._info[cn].scale
        finite_c = c[np.isfinite(c)]
        lo, hi = (float(finite_c.min()), float(finite_c.max())) if finite_c.size else (0.0, 1.0)
        if hi <= lo:
            hi = lo + (abs(lo) or 1.0) * 1e-9
        warned = d["assumptions"] != ""
        hide = self.hide_warned.value
        on_plot = np.isfinite(x) & np.isfinite(y)
        shown = int(np.sum(on_plot & ~warned)) if hide else int(np.sum(on_plot))
        n_warned = int(np.sum(on_plot & warned))
        with pn.io.hold():
            self.points.data = {
                "x": x,
                "y": y,
                "c": c,
                "design": d["design"],
                "assumptions": d["assumptions"],
            }
            self.inside_filter.booleans = (~warned).tolist()
            self.warned_filter.booleans = warned.tolist()
            self.warned_renderer.visible = not hide
            self.mapper.update(low=lo, high=hi)
            self.colorbar.title = plain(self._info[cn].title())
            self.figure.xaxis.axis_label = plain(self._info[xn].title(self.logx.value))
            self.figure.yaxis.axis_label = plain(self._info[yn].title(self.logy.value))
            self.figure.title.text = plain(f"{self._info[yn].label} against {self._info[xn].label}")
            note = self._update_marker()
            notes = [*self._notes, f"{shown} points on this plot"]
            if n_warned:
                how = "hidden" if hide else "hollow"
                notes.append(f"{n_warned} outside the model's assumptions ({how})")
            if note:
                notes.append(note)
            text = "; ".join(notes) + "."
            self.summary.object = f"<b>{literal(self._name)}</b>: {literal(text)}"

    # ------------------------------------------------------------------------------ marker
    def _on_design(self, design: Design) -> None:
        """The sidebar's design changed (and solved): move the marker, now if shown."""
        self._params = design.params
        if self._data is None:
            return
        if not self.shown:
            self._stale = True
            return
        doc = pn.state.curdoc
        if doc is not None and doc.session_context is not None:
            pn.state.execute(self._redraw, schedule=True)  # after the sidebar's message
        else:
            self._redraw()

    @param.depends("shown", watch=True)
    def _on_shown_changed(self) -> None:
        if self.shown:
            self.on_shown()

    def on_shown(self) -> None:
        """Called when the tab is selected: catch up with the sidebar."""
        if self._stale:
            self._stale = False
            self._redraw()

    def _update_marker(self) -> str:
        """Put the current design's point on the plot; return a note if it cannot be."""
        self.current.data = {"x": [], "y": []}
        params = self._params
        if params is None:
            return "" if self.source is None else "current design not marked: it is invalid"
        values: dict[str, float] = {}
        coords = []
        for name, log10 in (
            (self.x_select.value, self.logx.value),
            (self.y_select.value, self.logy.value),
        ):
            kind = self._info[name].kind
            if kind == "carried":
                return f"current design not marked: it has no {name}"
            if kind == "input":
                v = getattr(params, name)
            else:
                if not values:
                    if not self._point_ready(params):
                        return "current design: computing its point…"
                    values, err = _current_outputs(params, self._settings)
                    if err:
                        return f"current design not marked: {err}"
                v = values.get(name, math.nan)
            coords.append(float(self._axis(name, np.array([v]), log10)[0]))
        if not all(math.isfinite(v) for v in coords):
            return (
                "current design not marked: its value is outside its curve or not "
                "positive on a log axis"
            )
        self.current.data = {"x": [coords[0]], "y": [coords[1]]}
        return ""

    def _point_ready(self, params: TireParams) -> bool:
        """Whether the current design's outputs can be read now; in a server session one
        that is not memoized is computed by :attr:`marker_job` and the plot redrawn then
        (the newest design wins)."""
        key = (params, self._settings)
        doc = pn.state.curdoc
        if _current_outputs.cached(*key) or doc is None or doc.session_context is None:
            return True
        if key != self._marker_key or not self.marker_job.running:
            self._marker_key = key
            self.marker_job.start(lambda ctx: _current_outputs(*key), lambda out: self._redraw())
        return False

    # ------------------------------------------------------------------------------ testing
    def state(self) -> dict[str, Any]:
        """What is shown (for tests): axes, number of points, marker."""
        return {
            "x": self.x_select.value,
            "y": self.y_select.value,
            "c": self.c_select.value,
            "n": len(self.points.data["x"]),
            "n_warned": int(sum(self.warned_filter.booleans)),
            "warned_shown": self.warned_renderer.visible,
            "current": dict(self.current.data),
            "message": self.message.object if self.message.visible else "",
        }
