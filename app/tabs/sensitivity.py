"""The "Sensitivity" tab: thesis Chapter 4 for the design in the sidebar.

One input varied over levels (the curve families of Figs. 4.1–4.13) and a tornado chart of
the normalized sensitivities ∂ln F/∂ln p of the seven stiffnesses, P, R and b. The study
follows the sidebar: when the design changes it is recomputed (in a worker thread in a
server session, so the sidebar stays responsive, the tab saying "computing…"; the θ_L of a
prescribed load or deflection is solved for there too, never on the event loop), but only
while the tab is shown; otherwise on the next visit. Its numbers, axes and messages are in
the sidebar's units (SI or US, :mod:`app.units`); switching them redraws what is shown and
computes nothing.
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any

import numpy as np
import panel as pn
import param

from tire2d_core.errors import ConvergenceError, InputError, OutOfRangeError
from tire2d_core.model.params import THETA_L_MAX_DEG, parameter_specs
from tire2d_core.studies.sensitivity import (
    DEFAULT_FACTORS,
    SENSITIVITY_NAMES,
    normalized_sensitivities,
    parameter_sweep,
)

from ..design import Design, DesignRequest, DesignSource, cached_solve
from ..jobs import COMPUTING, Job, JobContext, Outcome
from ..page.controls import UnitInput
from ..plots.sensitivity import SweepFigures, TornadoFigure
from ..text import message_box
from ..units import error_text, spec_unit, unit

__all__ = ["SensitivityTab", "study_levels"]

MAX_LEVELS = 9


def study_levels(smallest: float | None, largest: float | None, n: int | None) -> np.ndarray:
    """Levels ``smallest … largest`` (× the base value) in equal ratios; ValueError naming
    the bad input otherwise."""
    for label, x in (("Smallest level", smallest), ("Largest level", largest)):
        if x is None or not math.isfinite(x) or x <= 0.0:
            raise InputError(f"{label} = {x} is not allowed; give a factor > 0 (× the base value)")
    if not largest > smallest:
        raise InputError(f"Largest level (×{largest:g}) must exceed the smallest (×{smallest:g})")
    if n is None or not 2 <= n <= MAX_LEVELS:
        raise InputError(f"Number of levels = {n} is out of range; allowed 2 … {MAX_LEVELS}")
    levels = np.geomspace(smallest, largest, n)
    near_one = np.isclose(levels, 1.0, rtol=1e-9)
    levels[near_one] = 1.0
    return levels


class SensitivityTab(pn.viewable.Viewer):
    """Curve families and tornado chart for the sidebar's design (thesis Chapter 4).

    ``request()`` recomputes for the current inputs (in a :class:`~app.jobs.Job`);
    ``shown`` is set by the page while the tab is selected (the study follows the sidebar
    only then, and catches up when it becomes shown)."""

    shown = param.Boolean(default=True, doc="Whether the tab is on screen.")

    def __init__(self, source: DesignSource, **params: Any) -> None:
        super().__init__(**params)
        self.source = source
        self._specs = {s.name: s for s in parameter_specs()}
        self._shown_key: tuple | None = None
        self._pending_key: tuple | None = None  # of the run in flight
        self.job = Job("tire2d-sensitivity", "the sensitivity study")
        self.compute_count = 0
        self.units = source.units
        self.sweep_figs = SweepFigures(self.units)
        self.tornado = TornadoFigure()
        self._shown: tuple | None = None  # (sensitivities, D [m]) shown, to redraw in other units
        self._build_widgets()
        source.on_design(self._on_design)
        source.on_units(self.set_units)

    # ------------------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        self.name_select = pn.widgets.Select(
            label="Input to vary",
            options=self._name_options(),
            value="GA",
            width=260,
            css_classes=["sens-name"],
            description="The curves show the sidebar design with this one input scaled.",
        )
        self.lo_input = pn.widgets.FloatInput(
            label="Smallest level [× base]",
            value=DEFAULT_FACTORS[0],
            step=0.1,
            width=150,
            css_classes=["sens-lo"],
        )
        self.hi_input = pn.widgets.FloatInput(
            label="Largest level [× base]",
            value=DEFAULT_FACTORS[-1],
            step=0.1,
            width=150,
            css_classes=["sens-hi"],
        )
        self.n_input = pn.widgets.IntInput(
            label=f"Levels (2 … {MAX_LEVELS})",
            value=len(DEFAULT_FACTORS),
            start=2,
            end=MAX_LEVELS,
            width=120,
            css_classes=["sens-n"],
        )
        self.d_box = UnitInput(
            "Deflection D for the tornado [{m}]",
            "m",
            None,
            self.units,
            on_change=self._on_widget,
            width=230,
            placeholder="empty: the sidebar design's D",
            css_classes=["sens-d"],
        )
        self.d_input = self.d_box.widget
        for w in (self.name_select, self.lo_input, self.hi_input, self.n_input):
            w.param.watch(self._on_widget, "value")
        self.spinner = pn.indicators.LoadingSpinner(
            value=False, size=28, margin=(22, 10), visible=False, css_classes=["sens-busy"]
        )
        self.busy_text = pn.pane.HTML(
            f"<span style='color:#444'>{COMPUTING} the curve families and the tornado (the "
            "page stays live meanwhile)</span>",
            visible=False,
            width=1060,
            margin=(0, 10),
            css_classes=["sens-busy-text"],
        )
        self.status = message_box("sens-status")
        self.caption = pn.pane.HTML("", width=1060, margin=(0, 10), css_classes=["sens-caption"])

    def __panel__(self):
        intro = pn.pane.Markdown(
            "How each input shapes the load curves (thesis Chapter 4, Figs. 4.1–4.13), for "
            "the design in the sidebar. Top: one input scaled over levels, the base design "
            "in black. Bottom: the normalized sensitivity ∂ln F/∂ln p of every input, at a "
            "deflection D (blue) and at the counter-deflection the base design has at that "
            "D (orange). An input whose base value is 0 (often K_r^C or F_p) has no bar.",
            width=1060,
            margin=(5, 10),
        )
        return pn.Column(
            intro,
            pn.Row(
                self.name_select,
                self.lo_input,
                self.hi_input,
                self.n_input,
                self.d_input,
                self.spinner,
                margin=(0, 5),
            ),
            self.busy_text,
            self.status,
            self.caption,
            pn.Row(*(pn.pane.Bokeh(f, margin=(5, 10)) for f in self.sweep_figs.figs)),
            pn.pane.Bokeh(self.tornado.fig, margin=(5, 10)),
            margin=0,
            css_classes=["sensitivity-tab"],
        )

    def _name_options(self) -> dict[str, str]:
        return {
            f"{s.label} ({s.symbol}) [{spec_unit(s, self.units).label}]": n
            for n in SENSITIVITY_NAMES
            for s in (self._specs[n],)
        }

    # ------------------------------------------------------------------------------ units
    def set_units(self, units: str) -> None:
        """Show everything in ``units`` ("si"/"us"): the same study, nothing recomputed."""
        self.units = units
        with pn.io.hold():
            name = self.name_select.value
            self.name_select.options = self._name_options()
            self.name_select.value = name
            self.d_box.set_system(units)
            self.sweep_figs.set_units(units)
            if self._shown is not None:
                self._show_study(*self._shown)
        if self.status.visible:  # the message again, in these units
            self._shown_key = None
            self.request()

    # ------------------------------------------------------------------------------ events
    def _on_design(self, design: Design) -> None:
        if self.shown:
            self.request()

    def _on_widget(self, event=None) -> None:
        self.request()

    @param.depends("shown", watch=True)
    def _on_shown_changed(self) -> None:
        if self.shown:
            self.on_shown()

    def on_shown(self) -> None:
        """The tab was selected: catch up with the sidebar."""
        self.request()

    # ------------------------------------------------------------------------------ work
    def _inputs(self) -> tuple[DesignRequest, np.ndarray, float | None]:
        request = self.source.design_request()  # no solve: the worker solves (issue 22)
        levels = study_levels(self.lo_input.value, self.hi_input.value, self.n_input.value)
        d = self.d_box.si_value
        if d is not None and (not math.isfinite(d) or d <= 0.0):
            u = self.d_box.unit.label
            raise InputError(
                f"Deflection D for the tornado = {self.d_box.display_value} {u} is not "
                f"allowed; give D > 0 {u}, or leave it empty for the sidebar design's D"
            )
        return request, levels, d

    def request(self) -> None:
        """Recompute for the current inputs unless they are already shown."""
        try:
            design_request, levels, d = self._inputs()
        except ValueError as e:
            self._show_error(error_text(e, self.units))
            return
        name = self.name_select.value
        key = (design_request, name, tuple(levels), d)
        if key == self._shown_key and not self.job.running:
            return
        if key == self._pending_key and self.job.running:
            return  # the run in flight computes exactly this: restarting it would only delay it
        self._pending_key = key
        self._busy(True)
        self.job.start(
            partial(self._compute, design_request, name, levels, d), partial(self._apply, key)
        )

    def _busy(self, busy: bool) -> None:
        self.spinner.value = self.spinner.visible = self.busy_text.visible = busy

    @staticmethod
    def _compute(
        request: DesignRequest, name: str, levels: np.ndarray, d: float | None, ctx: JobContext
    ) -> tuple[Any, Any, float, Design]:
        """(sweep, sensitivities, D [m], the base design); ValueError naming a bad input
        (or a prescribed load or deflection out of reach)."""
        design = request.design()
        assert design is not None
        opts = {"m": design.m, "corrected": design.corrected, "sidewall_law": design.sidewall_law}
        if d is None:
            d = cached_solve(
                design.params,
                design.theta_L_deg,
                design.m,
                design.corrected,
                design.sidewall_law,
            ).deflection
        else:
            reach = cached_solve(
                design.params, THETA_L_MAX_DEG, design.m, design.corrected, design.sidewall_law
            ).deflection
            if d > reach:
                where = f"beyond what this design reaches at θ_L = {THETA_L_MAX_DEG:g}°"
                raise OutOfRangeError(
                    f"Deflection D for the tornado = {d * 1e3:g} mm is {where} "
                    f"({reach * 1e3:.4g} mm); give 0 < D ≤ {reach * 1e3:.4g} mm",
                    quantity="Deflection D for the tornado",
                    value=d,
                    unit="m",
                    low=0.0,
                    high=reach,
                    what=where,
                    allowed="give D from",
                )
        sweep = parameter_sweep(design.params, name, levels, **opts)
        sens = normalized_sensitivities(design.params, d, **opts)
        return sweep, sens, d, design

    def _apply(self, key: tuple, outcome: Outcome) -> None:
        with pn.io.hold():
            self._busy(False)
            e = outcome.error
            if isinstance(e, (ValueError, ConvergenceError)):
                kind = (
                    "Invalid input" if isinstance(e, ValueError) else "The solver did not converge"
                )
                self._show_error(f"{kind}: {error_text(e, self.units)}")
                return
            if e is not None:  # never a traceback in the page (the job logged it)
                self._show_error(
                    f"Unexpected error in the sensitivity study ({type(e).__name__}: {e})"
                )
                return
            sweep, sens, d, design = outcome.value
            self.sweep_figs.update(sweep)
            self._show_study(design, sens, d)
            self.status.visible = False
            self._shown_key = key
            self.compute_count += 1

    def _show_study(self, design: Design, sens: Any, d: float) -> None:
        """The tornado and the caption in the units shown (the curves: SweepFigures)."""
        self._shown = (design, sens, d)
        L = unit("m", self.units)
        self.tornado.update(sens, d, L)
        self.caption.object = (
            f"<span style='color:#444'>Base design: the sidebar ({design.model_text()}); "
            f"tornado at D = {L.to_display(d):.4g} {L.label}.</span>"
        )

    def _show_error(self, text: str) -> None:
        self._busy(False)
        self.status.object = text + " — the plots still show the last valid study."
        self.status.visible = True
