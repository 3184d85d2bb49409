""" "Check with nonlinear FE": the finite-element load curve of the current design, computed
in a background thread and overlaid on the load–deflection and counter-deflection plots.

The work runs as an :class:`app.jobs.Job`: the worker thread never touches the page, progress
and the result arrive on the session's event loop, so sliders keep redrawing while the FE
runs.  The result belongs to
one parameter set: when the design's parameters change, a running check is cancelled and a
shown curve is cleared (θ_L, m, the P* switch and the sidewall law do not change the FE).
"""

from __future__ import annotations

import os
from functools import partial
from typing import Any

import panel as pn

from tire2d_core import ConvergenceError, TireParams
from tire2d_core.fe import DEFAULT_ELEMENTS, FECurve, fe_load_curve

from .design import DesignSource
from .jobs import Job, JobContext, Outcome
from .text import literal

__all__ = ["FECheck", "FE_POINTS", "fe_elements"]

#: Points of the FE curve (deflections up to the analytical D at θ_L = 20°).
FE_POINTS = 20


def fe_elements() -> int:
    """Elements on the half ring for the dashboard's check: ``TIRE2D_FE_ELEMENTS`` or the
    library default (the browser tests raise it to make a run last long enough to cancel)."""
    try:
        return int(os.environ.get("TIRE2D_FE_ELEMENTS", DEFAULT_ELEMENTS))
    except ValueError:
        return DEFAULT_ELEMENTS


class FECheck(pn.viewable.Viewer):
    """Button, progress bar, cancel and a message; draws into ``plots.fe_curve``.

    ``start()`` runs the check for the source's current design (as the button does),
    ``cancel()`` stops it (as Cancel does); ``job`` is the background job."""

    def __init__(self, source: DesignSource, plots: Any, **params: Any) -> None:
        super().__init__(**params)
        self.source = source
        self._plots = plots
        self._params: TireParams | None = None  # parameters of the running/shown curve
        self._cache: dict[TireParams, tuple[FECurve, float]] = {}
        # threaded even without a server session, so a check can be cancelled while it runs
        self.job = Job("tire2d-fe-check", "the FE check", threaded=True)
        self.button = pn.widgets.Button(
            label="Check with nonlinear FE",
            color="primary",
            width=200,
            css_classes=["fe-check-button"],
            description="Compute the geometrically nonlinear finite-element load curve of "
            "this design (docs/fe.md) and overlay it on the load curves.",
        )
        self.button.on_click(self.start)
        self.cancel_button = pn.widgets.Button(
            label="Cancel",
            color="default",
            width=90,
            disabled=True,
            css_classes=["fe-cancel-button"],
        )
        self.cancel_button.on_click(self.cancel)
        self.progress = pn.indicators.Progress(
            value=0,
            max=FE_POINTS,
            width=160,
            visible=False,
            css_classes=["fe-progress"],
            margin=(12, 5),
        )
        self.message = pn.pane.HTML("", width=560, css_classes=["fe-message"], margin=(5, 5))

    def __panel__(self):
        return pn.Row(
            self.button,
            self.cancel_button,
            self.progress,
            self.message,
            margin=(5, 10),
            css_classes=["fe-check"],
        )

    # ------------------------------------------------------------------------------ actions
    @property
    def running(self) -> bool:
        return self.job.running

    def start(self, event=None) -> None:
        """Run the FE check of the current design (the button)."""
        if self.running:
            return
        try:
            params = self.source.current_design().params
        except ValueError as e:
            self.message.object = (
                f"<span style='color:#b00'>{literal(f'Cannot run the FE: {e}')}</span>"
            )
            return
        if params in self._cache:
            self._params = params
            self._show(*self._cache[params])
            return
        self._params = params
        with pn.io.hold():
            self._plots.set_fe_curve(None)
            self.button.disabled = True
            self.cancel_button.disabled = False
            self.progress.value = 0
            self.progress.visible = True
            self.message.object = (
                "Computing the nonlinear FE curve "
                f"({FE_POINTS} deflections, {fe_elements()} elements)…"
            )
        self.job.start(partial(self._work, params), self._on_done)

    def cancel(self, event=None) -> None:
        """Stop a running check (the Cancel button)."""
        if self.running:
            self.job.cancel()
            self.cancel_button.disabled = True
            self.message.object = "Cancelling…"

    def design_changed(self, params: TireParams) -> None:
        """Called by the dashboard after each redraw: a result for other parameters is
        cleared (and a run for them cancelled)."""
        if self._params is None or params == self._params:
            return
        if self.running:
            self.job.drop()  # its late messages are ignored
            self._finish()
        self._params = None
        self._plots.set_fe_curve(None)
        self.message.object = (
            "The FE curve was cleared: the design changed (press the button to check this one)."
        )

    # ------------------------------------------------------------------------------ worker
    def _work(self, params: TireParams, ctx: JobContext) -> tuple[TireParams, FECurve]:
        curve = fe_load_curve(
            params,
            n_points=FE_POINTS,
            n_elements=fe_elements(),
            cancel=ctx.cancel,
            progress=lambda i, n: ctx.post(self._on_progress, i),
        )
        return params, curve

    # ------------------------------------------------------------------------------ on the loop
    def _on_progress(self, done: int) -> None:
        self.progress.value = done

    def _on_done(self, outcome: Outcome[tuple[TireParams, FECurve]]) -> None:
        with pn.io.hold():
            self._finish()
            if outcome.cancelled:
                self.message.object = "The FE check was cancelled."
            elif isinstance(outcome.error, (ValueError, ConvergenceError)):
                self.message.object = (
                    f"<span style='color:#b00'>"
                    f"{literal(f'The FE did not finish: {outcome.error}')}</span>"
                )
            elif outcome.error is not None:  # never a traceback in the page
                e = outcome.error
                self.message.object = (
                    f"<span style='color:#b00'>"
                    f"{literal(f'Unexpected error in the FE ({type(e).__name__}: {e})')}</span>"
                )
            else:
                params, curve = outcome.value
                self._cache = {params: (curve, outcome.seconds)}
                self._show(curve, outcome.seconds)

    def _finish(self) -> None:
        self.button.disabled = False
        self.cancel_button.disabled = True
        self.progress.visible = False

    def _show(self, curve: FECurve, seconds: float) -> None:
        with pn.io.hold():
            self._plots.set_fe_curve(curve)
            L, F = self._plots.u["length"], self._plots.u["force"]  # the units shown
            self.message.object = (
                f"Nonlinear FE ({curve.n_elements} elements on the half ring, {len(curve.load)}"
                f" deflections, {seconds:.1f} s): squares on the load curves. At D = "
                f"{L.to_display(curve.deflection[-1]):.4g} {L.label} the FE load is "
                f"{F.to_display(curve.load[-1]):.4g} {F.label}."
            )
