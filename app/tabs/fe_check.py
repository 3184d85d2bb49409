""" "Check with nonlinear FE": the finite-element load curve of the current design, computed
in a background thread and overlaid on the load–deflection and counter-deflection plots.

The work runs as an :class:`app.jobs.Job`: the worker thread never touches the page, progress
and the result arrive on the session's event loop, so sliders keep redrawing while the FE
runs.  The result belongs to one parameter set: when the design's parameters change, a running
check is cancelled and a shown curve is cleared (θ_L, m, the P* switch and the sidewall law
of the analytical model do not change the FE).

The FE's sidewall law is chosen here: the membrane sidewall of thesis 2.1 (chord L, bulge W,
one or two sidewalls), the default while P > 0 and the user has not chosen, or the springs as
entered.  The overlay's legend says which.  When the FE and the P*-corrected analytical load
differ by more than 1.5× at the largest deflection, the page says why in two sentences.  Bad
sidewall input (W ≤ 0, L ≤ 2W, P = 0 with the membrane, a deflection the membrane cannot take)
gives a one-line message and the last good curve stays.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import partial
from html import escape  # the why-box is the app's own text; outside text goes through literal
from typing import Any

import numpy as np
import panel as pn

from tire2d_core import ConvergenceError, TireParams
from tire2d_core.fe import (
    DEFAULT_ELEMENTS,
    DEFAULT_SIDEWALLS,
    FECurve,
    fe_load_curve,
    membrane_sidewall,
)
from tire2d_core.fe.membrane import L_REFERENCE, W_REFERENCE, check_membrane_geometry
from tire2d_core.model.solver import load_curve

from ..design import DesignSource
from ..jobs import Job, JobContext, Outcome
from ..page.controls import UnitInput
from ..text import literal
from ..units import unit

__all__ = ["FECheck", "FE_POINTS", "DIFFERENCE_RATIO", "SidewallChoice", "fe_elements"]

#: Points of the FE curve (deflections up to the analytical D at θ_L = 20°).
FE_POINTS = 20
#: FE/analytical load ratio (either way) above which the page explains the difference.
DIFFERENCE_RATIO = 1.5

LAWS = {"membrane sidewall (thesis 2.1)": "membrane", "sidewall springs as entered": "springs"}
COUNTS = {"2 (a tire has two)": 2, "1": 1}


def fe_elements() -> int:
    """Elements on the half ring for the dashboard's check: ``TIRE2D_FE_ELEMENTS`` or the
    library default (the browser tests raise it to make a run last long enough to cancel)."""
    try:
        return int(os.environ.get("TIRE2D_FE_ELEMENTS", DEFAULT_ELEMENTS))
    except ValueError:
        return DEFAULT_ELEMENTS


@dataclass(frozen=True)
class SidewallChoice:
    """The FE's sidewall law as chosen in the page; L and W in metres."""

    law: str = "springs"
    L: float = L_REFERENCE
    W: float = W_REFERENCE
    count: int = DEFAULT_SIDEWALLS

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`fe_load_curve`."""
        if self.law == "springs":
            return {"sidewall": "springs"}
        return {
            "sidewall": "membrane",
            "sidewall_L": self.L,
            "sidewall_W": self.W,
            "sidewalls": self.count,
        }

    def check(self, params: TireParams, units: str = "si") -> None:
        """InputError (one line, value and allowed range) if the FE cannot use it."""
        if self.law == "membrane":  # the geometry first, in the page's units (mm or in)
            length = unit("m", units)
            check_membrane_geometry(
                self.L, self.W, params.R, names=("L", "W"), scale=length.scale, unit=length.label
            )
            membrane_sidewall(params.P, params.b, params.R, self.L, self.W, self.count)


@dataclass(frozen=True)
class _Result:
    curve: FECurve
    analytical: np.ndarray  # P*-corrected analytical load at the FE's deflections [N]
    seconds: float


def explanation(choice: SidewallChoice, params: TireParams, ratio: float) -> str:
    """Why the FE load is ``ratio`` × the corrected analytical one (two sentences), or ""
    when they agree within :data:`DIFFERENCE_RATIO`."""
    if 1.0 / DIFFERENCE_RATIO <= ratio <= DIFFERENCE_RATIO:
        return ""
    times = f"{ratio:.2f}×" if ratio > 1.0 else f"1/{1.0 / ratio:.2f}"
    if choice.law == "springs" and params.P > 0.0 and ratio < 1.0:
        return (
            f"The FE carries {times} of the P*-corrected load because the sidewall springs "
            "as entered carry no membrane load: in this 2-D model the air pressure on the "
            "closed belt has no resultant, so the correction's membrane part (P − P*)·A has no "
            "path to the rim through them. The membrane sidewall of thesis 2.1 does carry it, "
            "through its pressure tension T = P·R₁ — choose it above to compare like with like."
        )
    if choice.law == "membrane":
        return (
            f"The FE with the membrane sidewall carries {times} the P*-corrected load: its "
            "sidewall stiffness follows from P, L and W alone (the entered K_r and F_p are "
            "not used), and the analytical model's springs as entered do not represent that "
            "sidewall. Change L, W or the number of sidewalls, or fit the analytical springs to "
            "the membrane (thesis 2.1), to compare like with like."
        )
    return (
        f"The geometrically exact FE carries {times} the P*-corrected load: the correction "
        "(thesis 2.6) is a linear solution plus the pressure term (P − P*)·A, and for these "
        "stiffnesses and deflections it departs from large-deformation mechanics. docs/fe.md "
        "lists where it holds (within 3 % up to θ_L = 10° for the non-pneumatic tire)."
    )


class FECheck(pn.viewable.Viewer):
    """Sidewall law, button, progress bar, cancel and a message; draws into
    ``plots.fe_curve``.

    ``start()`` runs the check for the source's current design (as the button does),
    ``cancel()`` stops it (as Cancel does); ``job`` is the background job."""

    def __init__(self, source: DesignSource, plots: Any, **params: Any) -> None:
        super().__init__(**params)
        self.source = source
        self._plots = plots
        self._params: TireParams | None = None  # parameters of the running/shown curve
        self._shown: SidewallChoice | None = None  # sidewall law of the shown curve
        self._cache: dict[tuple[TireParams, SidewallChoice], _Result] = {}
        self._law_chosen = False  # the user picked a law: no more automatic default
        self._setting_law = False
        # threaded even without a server session, so a check can be cancelled while it runs
        self.job = Job("tire2d-fe-check", "the FE check", threaded=True)
        self.law = pn.widgets.Select(
            label="FE sidewall law",
            options=LAWS,
            value="membrane",
            width=230,
            css_classes=["fe-sidewall-law"],
        )
        self.units = source.units
        # the boxes hold L and W in SI; they show them in the page's units (the names stay)
        self.L_box, self.W_box = (
            UnitInput(
                label,
                "m",
                value,
                self.units,
                step=1.0,
                width=140,
                css_classes=[css],
            )
            for label, value, css in (
                ("sidewall chord L [{m}]", L_REFERENCE, "fe-sidewall-L"),
                ("sidewall bulge W [{m}]", W_REFERENCE, "fe-sidewall-W"),
            )
        )
        self.L_mm, self.W_mm = self.L_box.widget, self.W_box.widget
        source.on_units(self.set_units)
        self.count = pn.widgets.Select(
            label="sidewalls", options=COUNTS, value=DEFAULT_SIDEWALLS, width=140
        )
        self.law.param.watch(self._on_law, "value")
        self.button = pn.widgets.Button(
            label="Check with nonlinear FE",
            color="primary",
            width=200,
            css_classes=["fe-check-button"],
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
        self.why = pn.pane.HTML(
            "", width=1000, visible=False, css_classes=["fe-why"], margin=(0, 5, 5, 5)
        )
        try:
            self._default_law(source.current_params())  # no solve
        except ValueError:
            pass
        self._sync_fields()

    def __panel__(self):
        return pn.Column(
            pn.Row(self.law, self.L_mm, self.W_mm, self.count, margin=0),
            pn.Row(self.button, self.cancel_button, self.progress, self.message, margin=0),
            self.why,
            margin=(5, 10),
            css_classes=["fe-check"],
        )

    # ------------------------------------------------------------------------------ sidewall
    def choice(self) -> SidewallChoice:
        """The sidewall law the widgets describe (not checked)."""
        L, W = self.L_box.si_value, self.W_box.si_value
        return SidewallChoice(
            law=self.law.value,
            L=float("nan") if L is None else float(L),
            W=float("nan") if W is None else float(W),
            count=int(self.count.value),
        )

    #: the help texts of the law's choice and the button (:class:`app.page.help.PageHelp`)
    HELP_TEXTS = {
        "fe-sidewall-law": (
            "FE sidewall law",
            "Membrane: the inflated inextensible sidewall of thesis 2.1 (its pull follows from "
            "P, L and W; needs P > 0). Springs: F_p, K_r^T, K_r^C as entered.",
        ),
        "fe-check-button": (
            "Check with nonlinear FE",
            "Compute the geometrically nonlinear finite-element load curve of this design "
            "(docs/fe.md) and overlay it on the load curves.",
        ),
    }

    def set_units(self, units: str) -> None:
        """The boxes and the result shown in ``units`` (the curve itself: the Plots)."""
        self.units = units
        with pn.io.hold():
            self.L_box.set_system(units)
            self.W_box.set_system(units)
            result = None if self._shown is None else self._cache.get((self._params, self._shown))
            if result is not None and not self.running:
                self._show(self._shown, result)

    def _on_law(self, event) -> None:
        if not self._setting_law:
            self._law_chosen = True
        self._sync_fields()

    def _sync_fields(self) -> None:
        membrane = self.law.value == "membrane"
        for w in (self.L_mm, self.W_mm, self.count):
            w.visible = membrane

    def _default_law(self, params: TireParams) -> None:
        """Membrane while P > 0, springs at P = 0, until the user picks one."""
        if self._law_chosen:
            return
        self._setting_law = True
        try:
            self.law.value = "membrane" if params.P > 0.0 else "springs"
        finally:
            self._setting_law = False

    # ------------------------------------------------------------------------------ actions
    @property
    def running(self) -> bool:
        return self.job.running

    def _refuse(self, text: str) -> None:
        kept = " The plots still show the last good FE curve." if self._shown else ""
        self.message.object = (
            f"<span style='color:#b00'>Cannot run the FE: {literal(text)}</span>{kept}"
        )

    def start(self, event=None) -> None:
        """Run the FE check of the current design (the button)."""
        if self.running:
            return
        try:
            params = self.source.current_params()
            choice = self.choice()
            choice.check(params, self.units)
        except ValueError as e:
            self._refuse(str(e))
            return
        key = (params, choice)
        self._params = params
        if key in self._cache:
            self._show(choice, self._cache[key])
            return
        with pn.io.hold():
            self.button.disabled = True
            self.cancel_button.disabled = False
            self.progress.value = 0
            self.progress.visible = True
            self.message.object = (
                f"Computing the nonlinear FE curve with the {literal(_short(choice, self.units))} "
                f"({FE_POINTS} deflections, {fe_elements()} elements)…"
            )
        self.job.start(partial(self._work, params, choice), self._on_done)

    def cancel(self, event=None) -> None:
        """Stop a running check (the Cancel button)."""
        if self.running:
            self.job.cancel()
            self.cancel_button.disabled = True
            self.message.object = "Cancelling…"

    def design_changed(self, params: TireParams) -> None:
        """Called by the dashboard after each redraw: a result for other parameters is
        cleared (and a run for them cancelled); the default sidewall law follows P."""
        self._default_law(params)
        if self._params is None or params == self._params:
            return
        if self.running:
            self.job.drop()  # its late messages are ignored
            self._finish()
        self._params = None
        self._shown = None
        with pn.io.hold():
            self._plots.set_fe_curve(None)
            self.why.visible = False
            self.message.object = (
                "The FE curve was cleared: the design changed (press the button to check this one)."
            )

    # ------------------------------------------------------------------------------ worker
    def _work(
        self, params: TireParams, choice: SidewallChoice, ctx: JobContext
    ) -> tuple[TireParams, SidewallChoice, FECurve, np.ndarray]:
        curve = fe_load_curve(
            params,
            n_points=FE_POINTS,
            n_elements=fe_elements(),
            cancel=ctx.cancel,
            progress=lambda i, n: ctx.post(self._on_progress, i),
            **choice.kwargs(),
        )
        ana = load_curve(params)  # P*-corrected, to the same θ_L = 20° as the FE's range
        order = np.argsort(ana.deflection)
        F = np.interp(curve.deflection, ana.deflection[order], ana.load[order])
        return params, choice, curve, F

    # ------------------------------------------------------------------------------ on the loop
    def _on_progress(self, done: int) -> None:
        self.progress.value = done

    def _on_done(self, outcome: Outcome) -> None:
        with pn.io.hold():
            self._finish()
            kept = " The plots still show the last good FE curve." if self._shown else ""
            if outcome.cancelled:
                self.message.object = "The FE check was cancelled." + kept
            elif isinstance(outcome.error, (ValueError, ConvergenceError)):
                self.message.object = (
                    f"<span style='color:#b00'>The FE did not finish: "
                    f"{literal(str(outcome.error))}</span>{kept}"
                )
            elif outcome.error is not None:  # never a traceback in the page
                e = outcome.error
                self.message.object = (
                    f"<span style='color:#b00'>Unexpected error in the FE "
                    f"({type(e).__name__}: {literal(str(e))})</span>{kept}"
                )
            else:
                params, choice, curve, F = outcome.value
                result = _Result(curve, F, outcome.seconds)
                self._cache = {
                    **dict(list(self._cache.items())[-3:]),
                    (params, choice): result,
                }
                self._show(choice, result)

    def _finish(self) -> None:
        self.button.disabled = False
        self.cancel_button.disabled = True
        self.progress.visible = False

    def _show(self, choice: SidewallChoice, result: _Result) -> None:
        curve = result.curve
        F_fe, F_an = float(curve.load[-1]), float(result.analytical[-1])
        ratio = F_fe / F_an if F_an > 0.0 else float("inf")
        why = explanation(choice, curve.params, ratio)
        with pn.io.hold():
            self._plots.set_fe_curve(curve)
            for item in self._plots.fe_items:
                item.label = {"value": f"nonlinear FE, {_short(choice, self.units)}"}
            self._shown = choice
            L, F = unit("m", self.units), unit("N", self.units)
            self.message.object = (
                f"Nonlinear FE with the {literal(curve.sidewall.text())} ({curve.n_elements} "
                f"elements on the half ring, {len(curve.load)} deflections, "
                f"{result.seconds:.1f} s): squares on the load curves. At D = "
                f"{L.to_display(curve.deflection[-1]):.4g} {L.label} the FE load is "
                f"{F.to_display(F_fe):.4g} {F.label}, the P*-corrected analytical load "
                f"{F.to_display(F_an):.4g} {F.label}."
            )
            self.why.object = (
                "<div style='background:#fff4e5;border-left:4px solid #e6550d;padding:4px 8px;"
                f"font-size:13px'><b>Why they differ ({ratio:.2f}×):</b> {escape(why)}</div>"
                if why
                else ""
            )
            self.why.visible = bool(why)


def _short(choice: SidewallChoice, units: str = "si") -> str:
    """Legend text: which sidewall law the FE used."""
    if choice.law == "springs":
        return "sidewall springs as entered"
    L = unit("m", units)
    return (
        f"membrane sidewall ({choice.count}×, L = {L.to_display(choice.L):.4g} {L.label}, "
        f"W = {L.to_display(choice.W):.4g} {L.label})"
    )
