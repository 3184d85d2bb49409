""" "Check with nonlinear FE": the finite-element load curve of the current design, computed
in a background thread and overlaid on the load–deflection and counter-deflection plots.

The worker thread never touches the page: progress, the result and errors go to the Bokeh
document through ``doc.add_next_tick_callback`` (Bokeh's thread-safe entry point), so the
event loop stays free and sliders keep redrawing while the FE runs.  The result belongs to
one parameter set: when the design's parameters change, a running check is cancelled and a
shown curve is cleared (θ_L, m, the P* switch and the sidewall law do not change the FE).
"""

from __future__ import annotations

import logging
import os
import threading
import time
from functools import partial
from typing import Any

import panel as pn

from tire2d_core import ConvergenceError, TireParams
from tire2d_core.errors import Cancelled
from tire2d_core.fe import DEFAULT_ELEMENTS, FECurve, fe_load_curve

__all__ = ["FECheck", "FE_POINTS", "fe_elements"]

log = logging.getLogger(__name__)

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
    """Button, progress bar, cancel and a message; draws into ``plots.fe_curve``."""

    def __init__(self, dashboard: Any, plots: Any, **params: Any) -> None:
        super().__init__(**params)
        self._dashboard = dashboard
        self._plots = plots
        self._cancel: threading.Event | None = None
        self._token = 0
        self._params: TireParams | None = None  # parameters of the running/shown curve
        self._cache: dict[TireParams, tuple[FECurve, float]] = {}
        self._worker: threading.Thread | None = None
        self.button = pn.widgets.Button(
            label="Check with nonlinear FE",
            color="primary",
            width=200,
            css_classes=["fe-check-button"],
            description="Compute the geometrically nonlinear finite-element load curve of "
            "this design (docs/fe.md) and overlay it on the load curves.",
        )
        self.button.on_click(self._on_check)
        self.cancel_button = pn.widgets.Button(
            label="Cancel",
            color="default",
            width=90,
            disabled=True,
            css_classes=["fe-cancel-button"],
        )
        self.cancel_button.on_click(self._on_cancel)
        self.progress = pn.indicators.Progress(
            value=0,
            max=FE_POINTS,
            width=160,
            visible=False,
            css_classes=["fe-progress"],
            margin=(12, 5),
        )
        self.message = pn.pane.HTML("", width=560, css_classes=["fe-message"], margin=(5, 5))
        doc = pn.state.curdoc
        if doc is not None and doc.session_context is not None:
            pn.state.on_session_destroyed(self._on_session_destroyed)

    def _on_session_destroyed(self, session_context) -> None:
        if self._cancel is not None:  # the page was closed: stop the worker
            self._cancel.set()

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
        return self._cancel is not None

    def _on_check(self, event=None) -> None:
        if self.running:
            return
        try:
            params = self._dashboard.current_design().params
        except ValueError as e:
            self.message.object = f"<span style='color:#b00'>Cannot run the FE: {e}</span>"
            return
        if params in self._cache:
            self._params = params
            self._show(*self._cache[params])
            return
        self._token += 1
        self._params = params
        self._cancel = threading.Event()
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
        doc = pn.state.curdoc
        self._worker = threading.Thread(
            target=self._work,
            name="tire2d-fe-check",
            daemon=True,
            args=(params, self._cancel, self._token, doc),
        )
        self._worker.start()

    def _on_cancel(self, event=None) -> None:
        if self._cancel is not None:
            self._cancel.set()
            self.cancel_button.disabled = True
            self.message.object = "Cancelling…"

    def design_changed(self, params: TireParams) -> None:
        """Called by the dashboard after each redraw: a result for other parameters is
        cleared (and a run for them cancelled)."""
        if self._params is None or params == self._params:
            return
        if self._cancel is not None:
            self._cancel.set()
            self._token += 1  # its late messages are ignored
            self._finish()
        self._params = None
        self._plots.set_fe_curve(None)
        self.message.object = (
            "The FE curve was cleared: the design changed (press the button to check this one)."
        )

    # ------------------------------------------------------------------------------ worker
    def _work(self, params: TireParams, cancel: threading.Event, token: int, doc) -> None:
        t0 = time.perf_counter()
        try:
            curve = fe_load_curve(
                params,
                n_points=FE_POINTS,
                n_elements=fe_elements(),
                cancel=cancel,
                progress=lambda i, n: self._post(doc, partial(self._on_progress, token, i)),
            )
        except Cancelled:
            self._post(doc, partial(self._on_stopped, token, "The FE check was cancelled."))
        except (ValueError, ConvergenceError) as e:
            self._post(
                doc,
                partial(
                    self._on_stopped,
                    token,
                    f"<span style='color:#b00'>The FE did not finish: {e}</span>",
                ),
            )
        except Exception as e:  # never a traceback in the page
            log.exception("unexpected error in the FE check")
            self._post(
                doc,
                partial(
                    self._on_stopped,
                    token,
                    f"<span style='color:#b00'>Unexpected error in the FE "
                    f"({type(e).__name__}: {e})</span>",
                ),
            )
        else:
            self._post(doc, partial(self._on_done, token, params, curve, time.perf_counter() - t0))

    @staticmethod
    def _post(doc, fn) -> None:
        if doc is None or doc.session_context is None:
            fn()
            return
        try:
            doc.add_next_tick_callback(fn)  # thread-safe; runs with the document locked
        except Exception:  # the session has gone meanwhile
            log.debug("FE check: session closed before the result arrived", exc_info=True)

    # ------------------------------------------------------------------------------ on the loop
    def _on_progress(self, token: int, done: int) -> None:
        if token == self._token and self.running:
            self.progress.value = done

    def _on_stopped(self, token: int, text: str) -> None:
        if token != self._token:
            return
        with pn.io.hold():
            self._finish()
            self.message.object = text

    def _on_done(self, token: int, params: TireParams, curve: FECurve, seconds: float) -> None:
        if token != self._token:
            return
        self._cache = {params: (curve, seconds)}
        with pn.io.hold():
            self._finish()
            self._show(curve, seconds)

    def _finish(self) -> None:
        self._cancel = None
        self.button.disabled = False
        self.cancel_button.disabled = True
        self.progress.visible = False

    def _show(self, curve: FECurve, seconds: float) -> None:
        with pn.io.hold():
            self._plots.set_fe_curve(curve)
            self.message.object = (
                f"Nonlinear FE ({curve.n_elements} elements on the half ring, {len(curve.load)}"
                f" deflections, {seconds:.1f} s): squares on the load curves. At D = "
                f"{curve.deflection[-1] * 1e3:.1f} mm the FE load is "
                f"{curve.load[-1] * 1e-3:.3f} kN."
            )
