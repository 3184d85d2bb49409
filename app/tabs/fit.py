"""The "Fit to data" tab: stiffness parameters from measured load–deflection data, and
optionally the thesis's other two tests (inflation pressure vs expansion, torque vs rotation).

Upload a CSV (``pressure_bar, deflection_mm, load_kN[, counter_deflection_mm]``, at most
1 MB) and, optionally, an inflation CSV (``pressure_bar, expansion_mm``) and a torsion CSV
(``pressure_bar, rotation_deg, torque_Nm``), choose the free parameters and their bounds
(engineering units, from the ParamSpecs), run :func:`tire2d_core.studies.fit.fit` — in a
worker thread in a server session, with the number of model evaluations shown as it goes and
a Cancel button — then see the fitted curves over the data at each pressure (and the tests'
data with their model), the values ± standard errors, the warnings, and apply the fitted set
at a chosen pressure to the sidebar's sliders. Start values and every fixed parameter are the
sidebar's design (and its model options: m, P* correction, sidewall law).

The files keep their documented units (bar, mm, kN, deg, N·m) whatever the page's units: a
file's header names them, and a measurement file does not change with a display setting.
What the tab shows of them (summaries, the data table, the plots, the bounds, the fitted
values and residuals) is in the sidebar's units (SI or US, :mod:`app.units`).
"""

from __future__ import annotations

import dataclasses
import io
import math
import time
from functools import partial
from typing import Any

import numpy as np
import panel as pn

from tire2d_core import preset
from tire2d_core.errors import ConvergenceError, InputError
from tire2d_core.model.params import parameter_specs
from tire2d_core.studies.fit import (
    K_THETA_C,
    K_THETA_D,
    STIFFNESS_NAMES,
    FitResult,
    fit,
    synthetic_inflation,
    synthetic_measurements,
    synthetic_torsion,
)
from tire2d_core.studies.measurements import (
    MAX_BYTES,
    InflationMeasurements,
    Measurements,
    TorsionMeasurements,
    read_inflation,
    read_measurements,
    read_torsion,
)

from ..design import DesignSource
from ..jobs import Job, JobContext, Outcome
from ..page.controls import UnitInput
from ..plots.fit import FitFigures, InflationTorsionFigures
from ..text import literal, message_box
from ..units import Unit, error_text, spec_unit, unit

__all__ = [
    "FitTab",
    "EXAMPLE_TRUE",
    "example_measurements",
    "example_inflation",
    "example_torsion",
]

DEFAULT_FREE = ("EI", "GA", "K_rT")
MAX_NFEV = 100
#: The "true" design of the example data set: the thesis's 2 bar tire with three stiffnesses
#: changed, so a fit from the thesis values has something to find.
EXAMPLE_TRUE = preset("thesis-2bar").replace(EI=9.0, GA=1100.0, K_rT=1.4e5)
_PROGRESS_EVERY_S = 0.15


def example_measurements() -> Measurements:
    """Synthetic data: :data:`EXAMPLE_TRUE` at 1, 2 and 3 bar, 10 deflections 4–40 mm, with
    counter-deflections, 1 % noise (seed 1)."""
    m = synthetic_measurements(
        EXAMPLE_TRUE,
        [1e5, 2e5, 3e5],
        np.linspace(4e-3, 40e-3, 10),
        noise=0.01,
        counter_deflection=True,
        seed=1,
    )
    return dataclasses.replace(m, source="example data (synthetic)")


def example_inflation() -> InflationMeasurements:
    """Synthetic inflation test of :data:`EXAMPLE_TRUE`: 0.5–3 bar in 6 steps, 1 % noise."""
    m = synthetic_inflation(EXAMPLE_TRUE, np.linspace(0.5e5, 3e5, 6), noise=0.01, seed=2)
    return dataclasses.replace(m, source="example inflation test (synthetic)")


def example_torsion() -> TorsionMeasurements:
    """Synthetic torsion test of :data:`EXAMPLE_TRUE`: 0.5–2° at 1, 2 and 3 bar, 1 % noise."""
    m = synthetic_torsion(
        EXAMPLE_TRUE, [1e5, 2e5, 3e5], np.radians([0.5, 1.0, 1.5, 2.0]), noise=0.01, seed=3
    )
    return dataclasses.replace(m, source="example torsion test (synthetic)")


_SPECS = {s.name: s for s in parameter_specs()}
#: SI unit and SI engineering unit of the fitted values that are not inputs: K_θ = C·P + D
_EXTRA_UNITS: dict[str, tuple[str | None, str | None]] = {
    K_THETA_C: (None, None),
    K_THETA_D: ("Pa", "kPa"),
}


def _row_unit(name: str, units: str) -> Unit | None:
    """Display unit of a fitted parameter (None: a pure number, as C of K_θ = C·P + D)."""
    spec = _SPECS.get(name)
    if spec is not None:
        return spec_unit(spec, units)
    si_unit, eng = _EXTRA_UNITS[name]
    return None if si_unit is None else unit(si_unit, units, eng)


class _ParamRow:
    """Free / per-pressure checkboxes and bounds of one parameter, in display units (the
    bounds kept in SI, so switching units does not move them)."""

    def __init__(
        self,
        name: str,
        symbol: str,
        label: str,
        lo: float | None,
        hi: float | None,
        free: bool,
        units: str,
        per_pressure: bool = True,
    ):
        self.name = name
        cls = name.replace("_", "-")
        self.free = pn.widgets.Checkbox(
            label="", value=free, width=24, margin=(12, 2, 0, 8), css_classes=[f"fit-free-{cls}"]
        )
        self.label = pn.pane.HTML(
            f"<span style='font-size:12.5px'>{symbol}</span> "
            f"<span style='font-size:11px;color:#666'>{label}</span>",
            width=270,
            margin=(10, 5, 0, 5),
        )
        self.per_pressure = pn.widgets.Checkbox(
            label="per pressure",
            value=False,
            width=105,
            margin=(12, 5, 0, 5),
            visible=per_pressure,
            css_classes=[f"fit-pp-{cls}"],
        )
        spec = _SPECS.get(name)
        # the spec's own unit in SI; D of K_θ = C·P + D in kPa as K_θ; C a pure number
        si_unit, eng = (spec.unit, spec.display_unit) if spec else _EXTRA_UNITS[name]
        self.boxes = {
            end: UnitInput(
                f"{end} [{{{si_unit}|{eng}}}]" if si_unit else f"{end} [-]",
                si_unit,
                value,
                units,
                si=eng,
                width=110,
                placeholder="default",
                css_classes=[f"fit-{end[:2]}-{cls}"],
                format="0[.][000000]",
            )
            for end, value in (("lower", lo), ("upper", hi))
        }
        self.lo, self.hi = self.boxes["lower"].widget, self.boxes["upper"].widget
        self.set_units(units)
        self.panel = pn.Row(
            self.free,
            self.label,
            self.lo,
            self.hi,
            self.per_pressure,
            margin=0,
            css_classes=[f"fit-row-{cls}"],
        )

    def set_units(self, units: str) -> None:
        """Show the bounds in ``units`` (their SI values stay)."""
        u = _row_unit(self.name, units)
        self.unit = "-" if u is None else u.label
        for box in self.boxes.values():
            box.set_system(units)

    def bounds_si(self) -> tuple[float, float] | None:
        lo, hi = self.lo.value, self.hi.value
        if lo is None and hi is None:
            return None
        if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
            raise InputError(
                f"bounds of {self.name}: give both lower and upper "
                f"[{self.unit}] (or leave both empty for the default range)"
            )
        if not lo < hi:
            raise InputError(
                f"bounds of {self.name}: lower ({lo:g} {self.unit}) must be below "
                f"upper ({hi:g} {self.unit})"
            )
        return self.boxes["lower"].si_value, self.boxes["upper"].si_value


class FitTab(pn.viewable.Viewer):
    """Upload data, choose free parameters, fit, see and apply the result.

    Public surface (what the buttons do): ``use_example()``, ``set_data()``, ``run()``,
    ``cancel()``, ``apply()``; ``data``, ``result`` and ``job`` (the background fit)."""

    def __init__(self, source: DesignSource, **params: Any) -> None:
        super().__init__(**params)
        self.source = source
        self.data: Measurements | None = None
        self.inflation: InflationMeasurements | None = None
        self.torsion: TorsionMeasurements | None = None
        self.result: FitResult | None = None
        self.job = Job("tire2d-fit", "the fit")
        self.run_count = 0
        self.units = source.units
        self.figs = FitFigures(self.units)
        self.test_figs = InflationTorsionFigures(self.units)
        self._build_widgets()
        source.on_units(self.set_units)

    # ------------------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        self.upload = pn.widgets.FileDropper(
            accepted_filetypes=[".csv", ".txt", "text/csv", "text/plain"],
            multiple=False,
            max_file_size=f"{MAX_BYTES // 1000}KB",
            layout="compact",
            width=420,
            css_classes=["fit-upload"],
            margin=(8, 10),
        )
        self.upload.param.watch(self._on_upload, "value")
        self.uploads = {}
        for kind in ("inflation", "torsion"):
            w = pn.widgets.FileDropper(
                accepted_filetypes=[".csv", ".txt", "text/csv", "text/plain"],
                multiple=False,
                max_file_size=f"{MAX_BYTES // 1000}KB",
                layout="compact",
                width=330,
                css_classes=[f"fit-upload-{kind}"],
                margin=(8, 10),
            )
            w.param.watch(partial(self._on_test_upload, kind), "value")
            self.uploads[kind] = w
        self.example_tests_button = pn.widgets.Button(
            label="Use example inflation + torsion tests",
            color="default",
            width=270,
            css_classes=["fit-example-tests"],
        )
        self.example_tests_button.on_click(self.use_example_tests)
        self.tests_summary = pn.pane.HTML(
            "", width=1060, margin=(0, 10), css_classes=["fit-tests-summary"]
        )
        self.example_button = pn.widgets.Button(
            label="Use example data",
            color="default",
            width=150,
            css_classes=["fit-example"],
        )
        self._describe_examples()
        self.example_button.on_click(self.use_example)
        self.example_download = pn.widgets.FileDownload(
            callback=lambda: io.StringIO(example_measurements().to_csv()),
            filename="tire2d_example_measurements.csv",
            label="Example CSV",
            width=130,
            color="default",
            embed=False,
            css_classes=["fit-example-download"],
        )
        self.data_status = message_box("fit-data-status")
        self.data_summary = pn.pane.HTML(
            "", width=1060, margin=(0, 10), css_classes=["fit-data-summary"]
        )
        self.table = pn.pane.HTML(
            "",
            width=520,
            height=300,
            margin=(5, 10),
            styles={"overflow-y": "auto"},
            css_classes=["fit-table"],
        )

        self.rows: dict[str, _ParamRow] = {}
        for name in STIFFNESS_NAMES:
            s = _SPECS[name]
            lo = s.minimum if s.minimum > 0 or not s.log else s.log_floor
            self.rows[name] = _ParamRow(
                name,
                s.symbol,
                s.label + (" (≤ P·b at each pressure)" if name == "F_p" else ""),
                lo,
                s.maximum,
                free=name in DEFAULT_FREE,
                units=self.units,
            )
        self.k_linear = pn.widgets.Checkbox(
            label="K_θ = C·P + D (thesis 2.1.20): fit C and D instead of one K_θ "
            "(data at two or more pressures)",
            value=False,
            css_classes=["fit-k-linear"],
            margin=(8, 10),
        )
        self.rows[K_THETA_C] = _ParamRow(
            K_THETA_C,
            "C",
            "pressure coefficient of K_θ",
            None,
            None,
            free=True,
            units=self.units,
            per_pressure=False,
        )
        self.rows[K_THETA_D] = _ParamRow(
            K_THETA_D,
            "D",
            "structural K_θ (at P = 0)",
            None,
            None,
            free=True,
            units=self.units,
            per_pressure=False,
        )
        for key in (K_THETA_C, K_THETA_D):
            self.rows[key].free.disabled = True
        self.k_linear.param.watch(self._on_k_linear, "value")
        self._on_k_linear()

        self.run_button = pn.widgets.Button(
            label="Run fit", color="primary", width=120, css_classes=["fit-run"], disabled=True
        )
        self.run_button.on_click(self.run)
        self.cancel_button = pn.widgets.Button(
            label="Cancel", color="default", width=90, css_classes=["fit-cancel"], disabled=True
        )
        self.cancel_button.on_click(self.cancel)
        self.progress = pn.indicators.Progress(
            value=0,
            max=100,
            width=260,
            visible=False,
            margin=(14, 10),
            css_classes=["fit-progress"],
        )
        self.progress_text = pn.pane.HTML(
            "", width=420, margin=(8, 10), css_classes=["fit-progress-text"]
        )
        self.status = message_box("fit-status")
        self.warnings = message_box("fit-warnings", "warning")
        self.result_html = pn.pane.HTML("", width=1060, margin=(5, 10), css_classes=["fit-result"])
        self.apply_select = pn.widgets.Select(
            label="Fitted set to apply (pressure)",
            options={},
            width=240,
            disabled=True,
            css_classes=["fit-apply-pressure"],
            description="Per-pressure parameters and K_θ = C·P + D differ between pressures; "
            "the sidebar takes the whole set at the pressure chosen here, P "
            "included.",
        )
        self.apply_button = pn.widgets.Button(
            label="Apply fitted values to the sliders",
            color="success",
            width=260,
            disabled=True,
            css_classes=["fit-apply"],
            margin=(22, 10),
        )
        self.apply_button.on_click(self.apply)
        self.apply_note = pn.pane.HTML(
            "", width=500, margin=(24, 10), css_classes=["fit-apply-note"]
        )

    def __panel__(self):
        intro = pn.pane.Markdown(
            "Fit stiffnesses to measured data (the thesis's hard part, 3.5 and 5.2–5.3). "
            "Upload a CSV with the header `pressure_bar, deflection_mm, load_kN` and optionally "
            f"`counter_deflection_mm` (at most {MAX_BYTES // 1_000_000} MB; an empty cell "
            "means not measured). Tick the parameters to fit and their bounds; the others, "
            "and the start values, are the **sidebar's design**. Parameters are shared by all "
            "pressures unless *per pressure* is ticked. Optionally add the thesis's other "
            "two tests (3.2, 5.2–5.3): an **inflation** test (`pressure_bar, expansion_mm`, "
            "the growth of the belt radius from 0 bar: it determines EA) and a **torsion** "
            "test (`pressure_bar, rotation_deg, torque_Nm`: it determines K_θ, and C and D "
            "with K_θ = C·P + D at several pressures). The files are always in these units "
            "(bar, mm, kN, deg, N·m), whatever the units chosen in the sidebar; what the tab "
            "shows follows the sidebar.",
            width=1060,
            margin=(5, 10),
        )
        tests_row = pn.Row(
            pn.Column(
                pn.pane.HTML("<b>Inflation test</b> (optional)", margin=(0, 10)),
                self.uploads["inflation"],
                margin=0,
            ),
            pn.Column(
                pn.pane.HTML("<b>Torsion test</b> (optional)", margin=(0, 10)),
                self.uploads["torsion"],
                margin=0,
            ),
            pn.Column(pn.Spacer(height=18), self.example_tests_button, margin=0),
            margin=(0, 5),
        )
        head = pn.Row(
            pn.pane.HTML("<b>free</b>", width=34, margin=(0, 0, 0, 8)),
            pn.pane.HTML("<b>parameter</b>", width=270, margin=(0, 5)),
            pn.pane.HTML("<b>bounds</b> (the sidebar's units)", width=240, margin=(0, 5)),
            margin=0,
        )
        rows = [self.rows[n].panel for n in STIFFNESS_NAMES]
        return pn.Column(
            intro,
            pn.Row(self.upload, self.example_button, self.example_download, margin=(0, 5)),
            tests_row,
            self.data_status,
            self.data_summary,
            self.tests_summary,
            pn.Row(
                pn.Column(
                    head,
                    *rows,
                    self.k_linear,
                    self.rows[K_THETA_C].panel,
                    self.rows[K_THETA_D].panel,
                    margin=0,
                    width=800,
                ),
                margin=(0, 5),
            ),
            pn.Row(
                self.run_button,
                self.cancel_button,
                self.progress,
                self.progress_text,
                margin=(0, 5),
            ),
            self.status,
            self.warnings,
            self.result_html,
            pn.Row(*(pn.pane.Bokeh(f, margin=(5, 10)) for f in self.figs.figs)),
            pn.Row(*(pn.pane.Bokeh(f, margin=(5, 10)) for f in self.test_figs.figs)),
            pn.Row(self.apply_select, self.apply_button, self.apply_note, margin=(0, 5)),
            pn.pane.HTML("<b>Data</b> (first lines)", margin=(5, 10)),
            self.table,
            margin=0,
            css_classes=["fit-tab"],
        )

    # ------------------------------------------------------------------------------ data
    def _on_k_linear(self, event=None) -> None:
        on = self.k_linear.value
        for key in (K_THETA_C, K_THETA_D):
            self.rows[key].panel.visible = on
        self.rows["K_theta"].free.disabled = on

    def _on_upload(self, event) -> None:
        if not event.new:
            return
        # the newest file: a replaced one may still be in the dict until its delete arrives
        name, value = list(event.new.items())[-1]
        try:
            data = read_measurements(
                value if isinstance(value, bytes) else value.encode(), name=name
            )
        except ValueError as e:
            self.set_data(None, str(e))
            return
        self.set_data(data)

    def _on_test_upload(self, kind: str, event) -> None:
        if not event.new:  # the file was removed from the dropper
            self.set_tests(**{kind: None})
            return
        name, value = next(iter(event.new.items()))
        reader = read_inflation if kind == "inflation" else read_torsion
        try:
            data = reader(value if isinstance(value, bytes) else value.encode(), name=name)
        except ValueError as e:
            self.set_tests(**{kind: None}, error=str(e))
            return
        self.set_tests(**{kind: data})

    def use_example_tests(self, event=None) -> None:
        """Load the example inflation and torsion tests (their button)."""
        self.set_tests(inflation=example_inflation(), torsion=example_torsion())

    _KEEP = object()

    def set_tests(self, inflation: Any = _KEEP, torsion: Any = _KEEP, error: str = "") -> None:
        """Set the inflation and/or torsion test (None: none; not given: kept), with
        ``error`` said; a running fit is dropped."""
        self.job.drop()
        with pn.io.hold():
            if inflation is not self._KEEP:
                self.inflation = inflation
            if torsion is not self._KEEP:
                self.torsion = torsion
            self.cancel_button.disabled = True
            self.progress.visible = False
            self.result = None
            self._clear_result()
            self.data_status.object = error
            self.data_status.visible = bool(error)
            self.test_figs.show_data(self.inflation, self.torsion)
            if self.data is not None:
                self.figs.show_data(self.data)
            self._show_tests_summary()

    def _show_tests_summary(self) -> None:
        parts = []
        if self.inflation is not None:
            n0 = int((self.inflation.pressure > 0).sum())
            parts.append(
                f"<b>{literal(self.inflation.source)}</b>: {len(self.inflation)} "
                f"inflation points ({n0} above 0 {unit('Pa', self.units).label})"
            )
        if self.torsion is not None:
            parts.append(
                f"<b>{literal(self.torsion.source)}</b>: {len(self.torsion)} torsion "
                f"points at {self._pressures(self.torsion.pressures)}"
            )
        self.tests_summary.object = "; ".join(parts) + ("." if parts else "")

    def _pressures(self, pressures: Any) -> str:
        """Pressures [Pa] as text in the units shown: ``1, 2, 3 bar``."""
        u = unit("Pa", self.units)
        return ", ".join(f"{u.to_display(P):.4g}" for P in pressures) + f" {u.label}"

    def _pressure(self, P: float) -> str:
        return unit("Pa", self.units).text(P)

    def _describe_examples(self) -> None:
        """The example buttons' tooltips, numbers in the units shown."""
        P, L = unit("Pa", self.units), unit("m", self.units)
        t = EXAMPLE_TRUE

        def v(name: str) -> str:
            return spec_unit(_SPECS[name], self.units).text(getattr(t, name), 4)

        bars = ", ".join(f"{P.to_display(x):.3g}" for x in (1e5, 2e5, 3e5)) + f" {P.label}"
        self.example_button.description = (
            f"Synthetic data of the thesis's 2 bar tire with EI = {v('EI')}, GA = {v('GA')}, "
            f"K_r^T = {v('K_rT')}, at {bars}, deflections {L.text(4e-3, 3)} to "
            f"{L.text(40e-3, 3)}, 1 % noise."
        )
        self.example_tests_button.description = (
            f"Synthetic inflation ({P.to_display(0.5e5):.3g}–{P.text(3e5, 3)}) and torsion "
            f"(0.5–2° at {bars}) tests of the example data's tire (EA = {v('EA')}, "
            f"K_θ = {v('K_theta')}), 1 % noise."
        )

    # ------------------------------------------------------------------------------ units
    def set_units(self, units: str) -> None:
        """Everything shown in ``units`` ("si"/"us"); the data, the bounds [SI] and the
        result do not change (a running fit goes on)."""
        self.units = units
        with pn.io.hold():
            self._describe_examples()
            for row in self.rows.values():
                row.set_units(units)
            self.figs.set_units(units)
            self.test_figs.set_units(units)
            self._show_tests_summary()
            if self.data is not None:
                self._show_data_summary(self.data)
            if self.result is not None:
                self.result_html.object = _result_html(self.result, units)
                P = self.apply_select.value
                self.apply_select.options = self._apply_options(self.result)
                self.apply_select.value = P

    def use_example(self, event=None) -> None:
        """Load the example data set (the "Use example data" button)."""
        self.set_data(example_measurements())

    def set_data(self, data: Measurements | None, error: str = "") -> None:
        """Show ``data`` (None: none, with ``error`` said); a running fit is dropped."""
        self.job.drop()  # new data: a running fit is of the old data
        with pn.io.hold():
            self.data = data
            self.cancel_button.disabled = True
            self.progress.visible = False
            self.result = None
            self.data_status.alert_type = "danger"
            self.data_status.object = error
            self.data_status.visible = bool(error)
            self.run_button.disabled = data is None
            self._clear_result()
            self.test_figs.show_data(self.inflation, self.torsion)
            if data is None:
                self.figs.clear()
                self.data_summary.object = ""
                self.table.object = ""
                return
            self.figs.show_counter_figure(data.has_counter_deflection)
            self._show_data_summary(data)
            too_few = self._too_few_points()
            if too_few:
                self.data_status.alert_type = "warning"
                self.data_status.object = too_few
                self.data_status.visible = True
        # the points on the next tick, in a message of their own: BokehJS (3.9) updates a
        # glyph's data and its colours in steps (GlyphRendererView.update_data awaits between
        # them); a layout change in the same message (a figure or a message box shown or
        # hidden) repaints the legend in between, reads the new point's colour from the old,
        # empty colours ("RangeError: Offset is outside the bounds of the DataView") and the
        # rest of the message is lost: a file without counter-deflections showed no summary
        pn.state.execute(partial(self._show_points, data), schedule=True)

    def _show_points(self, data: Measurements) -> None:
        if self.data is data:  # not replaced in the meantime
            with pn.io.hold():
                self.figs.show_data(data)

    def _too_few_points(self) -> str:
        """What is missing when the data hold too few values for the ticked unknowns (a fit
        of k unknowns needs more than k measured values, as the fit itself checks), else ""."""
        m = self.data
        try:
            options = self._options()
        except ValueError:
            return ""  # no free parameter or a bad bound: Run fit says so
        n_p = len(m.pressures)
        per = set(options["per_pressure"])
        k = sum(n_p if n in per else 1 for n in options["free"])
        k += 2 * options["k_theta_linear_in_pressure"]
        loads = int(np.isfinite(m.deflection).sum())
        counters = int(np.isfinite(m.counter_deflection).sum())
        tests = (int((self.inflation.pressure > 0).sum()) if self.inflation is not None else 0) + (
            len(self.torsion) if self.torsion is not None else 0
        )
        have = loads + counters + tests
        if have > k:
            return ""
        parts = [f"{loads} load value(s)"]
        if counters:
            parts.append(f"{counters} counter-deflection(s)")
        if tests:
            parts.append(f"{tests} inflation/torsion value(s)")
        return (
            f"Too few points to fit: {m.source} gives {have} measured value(s) "
            f"({', '.join(parts)}); the {k} unknown(s) ticked now need at least {k + 1}. "
            "Add points or free fewer parameters."
        )

    def _show_data_summary(self, data: Measurements) -> None:
        n_c = int(np.isfinite(data.counter_deflection).sum())
        self.data_summary.object = (
            f"<b>{literal(data.source)}</b>: {len(data)} point{'s' * (len(data) != 1)} at "
            f"{self._pressures(data.pressures)}"
            + (f", {n_c} with counter-deflection" if n_c else "")
            + "."
        )
        self.table.object = _table_html(data, self.units)

    # ------------------------------------------------------------------------------ fit
    def _options(self) -> dict[str, Any]:
        """fit() keyword arguments from the widgets and the sidebar; ValueError if bad."""
        if self.data is None:
            raise InputError("no data: upload a CSV or use the example data first")
        design = self.source.design_request()  # the inputs and options: no solve
        linear = self.k_linear.value
        free = [
            n
            for n in STIFFNESS_NAMES
            if self.rows[n].free.value and not (linear and n == "K_theta")
        ]
        if not free and not linear:
            raise InputError("no free parameter: tick at least one")
        bounds = {}
        for n in free + ([K_THETA_C, K_THETA_D] if linear else []):
            b = self.rows[n].bounds_si()
            if b is not None:
                bounds[n] = b
        per_pressure = [n for n in free if self.rows[n].per_pressure.value]
        return dict(
            free=free,
            start=design.params,
            bounds=bounds,
            per_pressure=per_pressure,
            k_theta_linear_in_pressure=linear,
            inflation=self.inflation,
            torsion=self.torsion,
            max_nfev=MAX_NFEV,
            m=design.m,
            corrected=design.corrected,
            sidewall_law=design.sidewall_law,
        )

    def run(self, event=None) -> None:
        """Start the fit (the "Run fit" button); inline without a server session."""
        try:
            options = self._options()
        except ValueError as e:
            self._show_error(f"Invalid input: {e}")
            return
        k = (
            len(options["free"]) * (len(self.data.pressures) if options["per_pressure"] else 1)
            + 2 * options["k_theta_linear_in_pressure"]
        )
        with pn.io.hold():
            self.status.visible = False
            self.run_button.disabled = True
            self.cancel_button.disabled = False
            self.progress.max = MAX_NFEV * (k + 1)
            self.progress.value = 0
            self.progress.visible = True
            self.progress_text.object = "starting…"
        self.job.start(partial(self._compute, self.data, options), self._finish)

    def _compute(self, data: Measurements, options: dict[str, Any], ctx: JobContext) -> FitResult:
        last = [0.0]

        def progress(nfev: int, rms: float) -> None:
            now = time.perf_counter()
            if now - last[0] > _PROGRESS_EVERY_S:
                last[0] = now
                ctx.post(self._show_progress, nfev, rms)

        return fit(data, progress=progress, cancel=ctx.cancel, **options)

    def _show_progress(self, nfev: int, rms: float) -> None:
        self.progress.value = min(nfev, self.progress.max)
        F = unit("N", self.units)
        rms_text = f" · best RMS load residual {F.text(rms)}" if math.isfinite(rms) else ""
        self.progress_text.object = f"model evaluations: {nfev}{rms_text}"

    def cancel(self, event=None) -> None:
        """Stop a running fit (the Cancel button)."""
        self.job.cancel()
        self.progress_text.object = "cancelling…"

    def _finish(self, outcome: Outcome[FitResult]) -> None:
        e = outcome.error
        with pn.io.hold():
            self.run_button.disabled = self.data is None
            self.cancel_button.disabled = True
            self.progress.visible = False
            if e is not None:
                self.progress_text.object = ""
                if outcome.cancelled:
                    text = "Fit cancelled; the plots show the data and the last result."
                elif isinstance(e, (ValueError, ConvergenceError)):
                    text = f"The fit could not run: {error_text(e, self.units)}"
                else:  # never a traceback in the page (the job logged it)
                    text = f"Unexpected error in the fit ({type(e).__name__}: {e})"
                self._show_error(text, "warning" if outcome.cancelled else "danger")
                return
            self._show_result(outcome.value)
            self.run_count += 1

    def _show_result(self, r: FitResult) -> None:
        self.result = r
        self.status.visible = False
        self.progress_text.object = (
            f"done: {r.nfev} model evaluations, "
            + ("converged" if r.success else "<b>not converged</b>")
            + f" ({literal(r.message)})"
        )
        self.figs.show_fit(r)
        self.test_figs.show_fit(r)
        self.result_html.object = _result_html(r, self.units)
        lines = [*r.warnings, *(f"note: {n}" for n in r.notes)]
        self.warnings.object = "\n".join(lines)
        self.warnings.alert_type = "warning" if r.warnings else "info"
        self.warnings.visible = bool(lines)
        opts = self._apply_options(r)
        try:
            sidebar_P = self.source.current_params().P
        except ValueError:
            sidebar_P = r.params.P
        nearest = min(opts.values(), key=lambda P: abs(P - sidebar_P))
        self.apply_select.options = opts
        self.apply_select.value = nearest
        self.apply_select.disabled = self.apply_button.disabled = False
        self.apply_note.object = ""

    def _apply_options(self, r: FitResult) -> dict[str, float]:
        return {self._pressure(P): P for P, _ in r.params_by_pressure}

    def _clear_result(self) -> None:
        self.result_html.object = ""
        self.warnings.visible = False
        self.progress_text.object = ""
        self.apply_select.options = {}
        self.apply_select.disabled = self.apply_button.disabled = True
        self.apply_note.object = ""

    def _show_error(self, text: str, kind: str = "danger") -> None:
        self.status.alert_type = kind
        self.status.object = text
        self.status.visible = True

    def apply(self, event=None) -> None:
        """Put the fitted set at the chosen pressure into the sidebar (the Apply button)."""
        if self.result is None:
            return
        P = self.apply_select.value
        params = dict(self.result.params_by_pressure)[P]
        self.source.apply_params(params)
        self.apply_note.object = (
            f"Applied the fitted set at {self._pressure(P)} to the sidebar (see the Design tab)."
        )


def _fmt(x: float) -> str:
    return "—" if not math.isfinite(x) else f"{x:.4g}"


def _result_html(r: FitResult, units: str = "si") -> str:
    L, F, T, P = (unit(si, units) for si in ("m", "N", "N·m", "Pa"))
    Fp = unit("N/m", units, "kN/m")  # a sidewall load: kN/m in SI, lbf/in in US
    rows = []
    for label in r.free:
        u = _row_unit(label.split("@")[0], units) or Unit("-", 1.0)
        v, se = u.to_display(r.values[label]), u.to_display(r.stderr[label])
        lo, hi = (u.to_display(x) for x in r.ci95[label])
        rows.append(
            f"<tr><td>{literal(label)}</td><td data-v='{literal(label)}'>{_fmt(v)}</td>"
            f"<td>± {_fmt(se)}</td><td data-u='{literal(label)}'>{literal(u.label)}</td>"
            f"<td>[{_fmt(lo)}, {_fmt(hi)}]</td></tr>"
        )
    rms_c = (
        f", counter-deflection {L.text(r.rms_counter_deflection_m)}"
        if math.isfinite(r.rms_counter_deflection_m)
        else ""
    )
    if math.isfinite(r.rms_expansion_m):
        rms_c += f", expansion {L.text(r.rms_expansion_m)}"
    if math.isfinite(r.rms_torque_Nm):
        rms_c += f", torque {T.text(r.rms_torque_Nm)}"
    implied = "".join(
        f"<div style='font-size:13px'>F_p implied by C at {P.text(p)} (C·P·SW, 2.1.21, "
        f"SW = {L.to_display(r.SW):.4g} {L.label}): <b data-q='Fp-implied'>"
        f"{Fp.to_display(f):.4g}</b> {Fp.label}, 95 % "
        f"interval [{Fp.to_display(lo):.4g}, {Fp.to_display(hi):.4g}]</div>"
        for p, f, (lo, hi) in r.implied_F_p
    )
    style = "border-collapse:collapse;font-size:13px"
    return (
        f"<table style='{style}' cellpadding='4'><tr style='background:#eef'>"
        "<th>parameter</th><th>fitted</th><th>standard error</th><th>unit</th>"
        "<th>95 % interval</th></tr>" + "".join(rows) + "</table>"
        f"<div style='font-size:13px;margin-top:4px'>RMS residual: load "
        f"<b data-q='rms'>{F.to_display(r.rms_load_N):.4g}</b> {F.label}{rms_c}; condition "
        f"number {r.condition_number:.3g}.</div>" + implied
    )


def _table_html(m: Measurements, units: str = "si", limit: int = 200) -> str:
    L, F, P = (unit(si, units) for si in ("m", "N", "Pa"))
    cells = []
    for i in range(min(len(m), limit)):
        vals = (
            P.to_display(m.pressure[i]),
            L.to_display(m.deflection[i]),
            F.to_display(m.load[i]),
            L.to_display(m.counter_deflection[i]),
        )
        cells.append(
            f"<tr><td>{int(m.line[i]) or i + 1}</td>"
            + "".join(f"<td>{'' if math.isnan(v) else f'{v:.5g}'}</td>" for v in vals)
            + "</tr>"
        )
    more = (
        f"<div style='color:#666'>… and {len(m) - limit} more lines</div>" if len(m) > limit else ""
    )
    return (
        "<table style='border-collapse:collapse;font-size:12px' cellpadding='3'>"
        f"<tr style='background:#eef'><th>line</th><th>pressure [{P.label}]</th>"
        f"<th>deflection [{L.label}]</th><th>load [{F.label}]</th>"
        f"<th>counter-defl. [{L.label}]</th></tr>" + "".join(cells) + "</table>" + more
    )
