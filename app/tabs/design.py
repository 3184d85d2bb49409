"""The Design tab: the status line, the results card, the pinned designs, the downloads, the
seven figures of the sidebar's design, the FE check and the teaching text; and the redraw.

The state's watchers ask for a redraw; a server session runs it on the next tick of the
event loop (the newest state wins: one solve for any number of changes), inside one
``pn.io.hold()``. A design that is not memoized is computed in a worker thread meanwhile
(:meth:`DesignTab.refresh`): one session never holds the event loop, and so never the other
pages of the server. After each redraw :attr:`DesignTab.last_result` holds the design, the
solution and the load curve shown.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from functools import partial
from typing import Any

import panel as pn

from tire2d_core.errors import ConvergenceError

from ..design import (
    Design,
    DesignRequest,
    cached_curve,
    cached_solve,
    diff_text,
    reachable_range,
)
from ..jobs import COMPUTING, Job, Outcome
from ..page.downloads import Downloads
from ..page.present import PRESENT, projector_grid
from ..page.sidebar import Sidebar
from ..page.teaching import teaching_markdown
from ..page.url import push_url
from ..plots.design import MAX_PINS, PIN_COLORS, REGION_STYLE, Plots
from ..state import DesignState
from ..text import TextAlert, literal
from ..units import error_text, number_text, unit

__all__ = [
    "DesignTab",
    "assumptions_html",
    "COMPUTING_TEXT",
    "compute",
    "is_memoized",
    "LIVE_INTERVAL_S",
    "LIVE_DELAY_S",
    "LIVE_CURVE_INTERVAL_S",
]

log = logging.getLogger("tire2d.app")

#: a held slider redraws at most once per LIVE_INTERVAL_S [s], the first time LIVE_DELAY_S [s]
#: after the hand moved (a click or key press, whose release follows at once, then costs one
#: redraw, not two), and its load curves at most once per LIVE_CURVE_INTERVAL_S [s]
LIVE_INTERVAL_S = 0.06
LIVE_DELAY_S = 0.02
LIVE_CURVE_INTERVAL_S = 0.3


#: a page computes at most MAX_WORKERS designs at once: a newer request starts beside a slow
#: one (whose result will be dropped), beyond that it waits for the newest worker
MAX_WORKERS = 2
#: a computation longer than this [s] is worth a line in the server's log
SLOW_S = 0.5
#: the status says COMPUTING_TEXT when a worker has not answered within this [s]
COMPUTING_DELAY_S = 0.25
#: the status line while a design is computed off the event loop
COMPUTING_TEXT = f"{COMPUTING} (this design takes a while; the page stays live meanwhile)"


@dataclass(frozen=True)
class Computed:
    """What one redraw shows: the design, its solution, its load ``curve`` (None when a held
    slider's redraw leaves the curves), the pins' curves with their labels, the range a
    prescribed load or deflection can reach, and the ``seconds`` it took."""

    design: Design
    sol: Any
    curve: Any
    pin_curves: list[tuple[Any, str]]
    reach: tuple[float, float] | None
    seconds: float
    pins: tuple[Design, ...] = ()


def compute(
    request: DesignRequest, pins: tuple[Design, ...], with_curves: bool, units: str
) -> Computed:
    """Everything a redraw of ``request`` needs (thread-safe: the memoized solves only)."""
    t0 = time.perf_counter()
    design = request.design()
    sol = cached_solve(
        design.params, design.theta_L_deg, design.m, design.corrected, design.sidewall_law
    )
    curve, pin_curves = None, []
    if with_curves:
        curve = cached_curve(*request.curve_key)
        pin_curves = [
            (
                cached_curve(p.params, p.m, p.corrected, p.sidewall_law),
                f"pin {k + 1}: {diff_text(p, design, units)}",
            )
            for k, p in enumerate(pins)
        ]
    reach = None
    if request.prescribe != "theta_L":
        reach = reachable_range(request.params, request.prescribe, *request.curve_key[1:])
    return Computed(design, sol, curve, pin_curves, reach, time.perf_counter() - t0, pins)


def assumptions_html(warnings: tuple[str, ...]) -> str:
    """The card's "outside the model's assumptions: …" box (each phrase as text), or ""
    when the design is inside them."""
    if not warnings:
        return ""
    items = "".join(f"<li>{literal(w)}</li>" for w in warnings)
    return (
        "<div data-q='assumptions' role='alert' style='margin:4px 0;padding:4px 8px;"
        "border-left:4px solid #b35c00;background:#fff4e5;color:#5a2e00;font-size:12px'>"
        "<b>Outside the model's assumptions:</b>"
        f"<ul style='margin:2px 0 0 0;padding-left:18px'>{items}</ul></div>"
    )


def _timed(work, ctx) -> Computed:
    """``work()`` in a worker thread; a computation longer than the event loop may wait
    (:data:`SLOW_S`) is logged."""
    result = work()
    if result.seconds > SLOW_S:
        log.info("a design took %.2f s to compute (off the event loop)", result.seconds)
    return result


def is_memoized(request: DesignRequest, pins: tuple[Design, ...], with_curves: bool) -> bool:
    """Whether :func:`compute` would only read memoized results (then it is drawn at once)."""
    design = request.design(cached_only=True)
    if design is None:
        return False
    calls: list[tuple[Any, tuple]] = [
        (
            cached_solve,
            (design.params, design.theta_L_deg, design.m, design.corrected, design.sidewall_law),
        )
    ]
    if with_curves:
        calls.append((cached_curve, request.curve_key))
        calls += [(cached_curve, (p.params, p.m, p.corrected, p.sidewall_law)) for p in pins]
    if request.prescribe != "theta_L":
        calls.append((reachable_range, (request.params, request.prescribe, *request.curve_key[1:])))
    # a stand-in without a memory (tests replace cached_solve) counts as not memoized
    return all(getattr(fn, "cached", lambda *a: False)(*args) for fn, args in calls)


class DesignTab(pn.viewable.Viewer):
    """The first tab, over the sidebar's design. ``fe_check`` is the FE check shown under the
    figures (:class:`app.tabs.fe_check.FECheck`, given: tabs do not import each other); it
    hears of every design drawn (``design_changed``). ``mode``: "present" (projector mode)
    or ""."""

    def __init__(
        self,
        state: DesignState,
        sidebar: Sidebar,
        plots: Plots,
        fe_check: Any,
        downloads: Downloads,
        mode: str = "",
        **params: Any,
    ) -> None:
        super().__init__(**params)
        self.state, self.sidebar, self.plots = state, sidebar, plots
        self.fe_check, self.downloads, self.mode = fe_check, downloads, mode
        st = state
        self.pins: list[Design] = []
        self.last_result: tuple[Design, Any, Any] | None = None
        #: the load curve drawn for each pin (the report reads these, not the memo: a class's
        #: later designs may have pushed them out of it, and the report runs on the loop)
        self._pin_curves: dict[Design, Any] = {}
        self._dirty = False
        self._scheduled = False
        self._full = False  # a pending redraw must be a full one (not only a held slider's)
        self._scheduled_live = False  # the pending redraw waits on a held slider's timer
        self._live_at = -math.inf  # when the last held slider's redraw began [monotonic s]
        self._curve_key: tuple | None = None  # what the load curves shown were computed for
        self._curve_at = -math.inf
        self.update_count = 0
        #: computes a design that is not memoized, off the event loop (:meth:`refresh`)
        self.job = Job("tire2d-design", "the Design tab's solve")
        self._token = 0  # of the newest request; a worker's result for an older one is dropped
        self._queued: tuple | None = None  # (notices, live) of a request waiting for a worker
        self._workers: list = []  # this page's worker threads still running (dropped ones too)
        #: a design is being computed by the worker (or waits for it); :meth:`wait`
        self.computing = False
        self.last_update_ms = float("nan")
        self.status = TextAlert(
            "", alert_type="info", visible=False, width=1060, css_classes=["status"], margin=(5, 10)
        )
        self.card = pn.pane.HTML("", width=460, css_classes=["results-card"], margin=(5, 10))

        #: the pinned designs' rows, made with the page: its first redraw (no pins) finds
        #: them shown, so that it adds no models to a page already sent (issue 24)
        self.pins_column = pn.Column(margin=0, css_classes=["pins"])
        self._pins_shown: tuple | None = None
        self._pin_labels: list = []
        self._show_pin_rows([])
        self.teaching_text = pn.pane.Markdown(
            teaching_markdown(st.units), width=1040, css_classes=["teaching"]
        )
        sidebar.pin_button.on_click(self.pin)
        sidebar.pin_button.on_click(lambda event: sidebar.player.stop())
        st.param.watch(self._on_state, list(DesignState.DESIGN_PARAMETERS))
        st.param.watch(self._on_preset, "preset")
        st.param.watch(self._on_prescribe, "prescribe")
        st.param.watch(self._on_units, "units")

    def __panel__(self):
        if getattr(self, "_layout", None) is not None:
            return self._layout
        figs = self.plots.figures()
        bokeh = lambda fig: pn.pane.Bokeh(fig, margin=(5, 10))  # noqa: E731
        pins_box = pn.Column(
            pn.pane.HTML("<b>Pinned designs</b> (dashed on the load curves)", margin=(0, 5)),
            self.pins_column,
            margin=(5, 10),
            width=460,
        )
        downloads = self.downloads
        teaching = pn.Card(
            self.teaching_text,
            title="About the model: inputs, regions, P* — read me first",
            collapsed=True,
            width=1060,
            margin=(5, 10),
            css_classes=["teaching-card"],
        )
        if self.mode == PRESENT:  # the four main plots first, on one 1280 x 720 screen
            self._layout = pn.Column(
                self.status,
                projector_grid(figs),
                pn.Row(pn.Column(self.card, pins_box, downloads), bokeh(figs["curve_c"])),
                self.fe_check,
                teaching,
                margin=0,
            )
        else:
            self._layout = pn.Column(
                self.status,
                pn.Row(bokeh(figs["shape"]), pn.Column(self.card, pins_box, downloads)),
                pn.Row(bokeh(figs["pressure"]), bokeh(figs["fields"])),
                pn.Row(bokeh(figs["curve_D"]), bokeh(figs["curve_c"])),
                self.fe_check,
                teaching,
                margin=0,
            )
        return self._layout

    def _on_state(self, *events) -> None:
        self._request_refresh(live=self.sidebar.dragging())

    def _on_preset(self, event) -> None:
        self._request_refresh()  # the preset's values have been loaded (DesignState)

    def _on_prescribe(self, event) -> None:
        """Another prescribed input: it starts at the value the design shown has (the design
        does not move), and its control replaces the previous one."""
        self.sidebar.show_prescribed()
        name = "theta_L_deg" if event.new == "theta_L" else event.new
        if self.last_result is not None:
            sol = self.last_result[1]
            value = sol.theta_L_deg if event.new == "theta_L" else getattr(sol, event.new)
            if float(value) != getattr(self.state, name):
                setattr(self.state, name, float(value))  # redraws (DESIGN_PARAMETERS)
                return
        self._request_refresh()

    def _on_units(self, event) -> None:
        """Every number in the other units; the state (SI) and so the design do not change."""
        units = event.new
        self.sidebar.set_units(units)
        self.plots.set_units(units)
        self.teaching_text.object = teaching_markdown(units)
        self.downloads.set_units()
        self._request_refresh()

    def pin(self, event=None) -> None:
        """Pin the design shown (the "Pin this design" button)."""
        if self.last_result is None:
            return
        design = self.last_result[0]
        if len(self.pins) >= MAX_PINS:
            self._show("warning", f"At most {MAX_PINS} pinned designs; remove one first.")
            return
        if design in self.pins:
            self._show("warning", "This design is already pinned.")
            return
        self.pins.append(design)
        self._request_refresh()

    def pinned_curves(self) -> list[tuple[Design, Any]]:
        """Each pin with its load curve: the one drawn, else (pinned since the last redraw
        with curves) the memoized one, computed if it is not memoized."""
        drawn = self._pin_curves

        def curve(p: Design) -> Any:
            return cached_curve(p.params, p.m, p.corrected, p.sidewall_law)

        return [(p, drawn[p] if p in drawn else curve(p)) for p in self.pins]

    def remove_pin(self, index: int) -> None:
        """Remove pin ``index`` (0-based; its ✕ button)."""
        if 0 <= index < len(self.pins):
            del self.pins[index]
        self._request_refresh()

    def _show(self, kind: str, text: str) -> None:
        self.status.alert_type = kind
        self.status.object = text
        self.status.visible = bool(text)

    def _request_refresh(self, live: bool = False) -> None:
        """Redraw soon. In a server session the work runs on the next tick of the event loop,
        so widget events that arrive meanwhile (fast key presses, several programmatic
        changes) collapse into one solve and one message: the latest state wins.

        ``live``: the change comes from a held slider. Its redraw waits until
        :data:`LIVE_INTERVAL_S` after the previous live one began (at least
        :data:`LIVE_DELAY_S`), so a held slider costs at most one solve per interval however
        fast the browser reports the hand, and one pending redraw at most: changes never
        queue, the newest wins. A release or any other change makes it a full redraw."""
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None:
            self.refresh(live=live)
            return
        self._dirty = True
        if not live:
            self._full = True
        if self._scheduled:
            if not live and self._scheduled_live:  # a release: now, not when the timer fires
                self._scheduled_live = False
                pn.state.execute(self._run_scheduled, schedule=True)
            return
        self._scheduled = True
        self._scheduled_live = live
        if live:
            wait = max(LIVE_DELAY_S, self._live_at + LIVE_INTERVAL_S - time.monotonic())
            doc.add_timeout_callback(self._run_scheduled, int(wait * 1e3))
        else:
            pn.state.execute(self._run_scheduled, schedule=True)

    def _run_scheduled(self) -> None:
        self._scheduled = self._scheduled_live = False
        if self._dirty:
            self._dirty = False
            live, self._full = not self._full, False
            if live:
                self._live_at = time.monotonic()
            self.refresh(live=live)

    def refresh(self, notices: list[str] | None = None, live: bool = False) -> None:
        """Solve the current design and redraw everything in one message.

        A design whose solves are memoized (the usual case under a held slider, a preset, a
        design seen before) and every design outside a server session is drawn now. Any
        other is computed by a worker thread (:attr:`job`, :func:`compute`) while the status
        says :data:`COMPUTING_TEXT`, so the event loop, and every other page of the server,
        never waits on it; it is drawn when done unless a newer request came meanwhile: the
        newest wins (a stale result is dropped and the newest is computed next, one worker
        at a time). :meth:`wait` waits for it (scripts and tests driving a served page).

        ``live`` (a held slider): the deformed shape, the numbers and the other plots of the
        solution follow; the load curves follow too if they are those of the last curve
        (θ_L moved: only the marker moves), else at most every :data:`LIVE_CURVE_INTERVAL_S`
        (a curve costs about ten solves); the release redraws everything. The study tabs
        and the downloads follow the released design only."""
        t0 = time.perf_counter()
        self._token += 1
        token = self._token
        self._queued = None
        try:
            request = self.state.design_request()
        except ValueError as e:
            self._failed(e, notices)
            return
        with_curves = (
            not live
            or request.curve_key == self._curve_key
            or time.monotonic() - self._curve_at >= LIVE_CURVE_INTERVAL_S
        )
        pins = tuple(self.pins)
        work = partial(compute, request, pins, with_curves, self.state.units)
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None or is_memoized(request, pins, with_curves):
            try:
                result = work()
            except Exception as e:
                self._failed(e, notices, log_it=True)
                return
            self._show_result(result, notices, live, t0)
            return
        self.computing = True
        # said only if it takes a while: a quick result then comes without a flicker
        say = partial(self._say_computing, token, notices)
        doc.add_timeout_callback(say, int(COMPUTING_DELAY_S * 1e3))
        self._workers = [t for t in self._workers if t.is_alive()]
        if self.job.running and len(self._workers) >= MAX_WORKERS:
            self._queued = (notices, live)  # runs when the newest worker is done
            return
        # a worker's result may only be posted once the session is served (app.jobs)
        pn.state.onload(partial(self._start, token, work, notices, live, t0))

    def _start(self, token: int, work, notices, live: bool, t0: float) -> None:
        """Compute ``work`` in a new worker; a run still going is dropped (the solver cannot
        be interrupted: its thread ends by itself, and what it returns is ignored)."""
        self.job.start(partial(_timed, work), partial(self._computed, token, notices, live, t0))
        self._workers.append(self.job.thread)

    def _say_computing(self, token: int, notices: list[str] | None) -> None:
        if self.computing and token == self._token:
            self._show("info", "\n".join([*(notices or []), COMPUTING_TEXT]))

    def wait(self, timeout: float = 120.0) -> tuple[Design, Any, Any] | None:
        """Wait until no design is being computed (a worker's result has been drawn, or its
        error shown) and return :attr:`last_result`. For code driving a served page from
        another thread; outside a server session :meth:`refresh` has already drawn."""
        deadline = time.monotonic() + timeout
        while self.computing:
            if time.monotonic() > deadline:
                raise TimeoutError(f"the design was still being computed after {timeout:g} s")
            time.sleep(0.01)
        return self.last_result

    def _computed(self, token: int, notices, live: bool, t0: float, outcome: Outcome) -> None:
        """A worker's result, on the event loop: drawn if it is still the newest request."""
        if token != self._token:  # a newer request came meanwhile
            if self._queued is not None:
                notices, live = self._queued
                self.refresh(notices, live)  # memoized now if the state came back
            return
        if not outcome.ok:
            self._failed(outcome.error, notices)
            return
        self._show_result(outcome.value, notices, live, t0)

    def _failed(self, e: BaseException, notices: list[str] | None, log_it: bool = False) -> None:
        if isinstance(e, (ValueError, ConvergenceError)):
            kind = "Invalid input" if isinstance(e, ValueError) else "The solver did not converge"
            self._error(f"{kind}: {error_text(e, self.state.units)}", notices)
            return
        if log_it:  # (a worker's unexpected error is logged by the Job)
            log.error("unexpected error while solving", exc_info=e)
        self._error(f"Unexpected error while solving ({type(e).__name__}: {e})", notices)

    def _show_result(self, result: Computed, notices, live: bool, t0: float) -> None:
        design, sol, curve = result.design, result.sol, result.curve
        self.computing = False
        card = self._card_html(
            design, sol, update=self.update_count + 1, compute_ms=result.seconds * 1e3
        )
        if live:  # the numbers first, in a message of their own; the plots on the next tick
            with pn.io.hold():
                self.sidebar.flush()
                self.card.object = card
            pn.state.execute(partial(self._draw, result, notices, live), schedule=True)
        else:
            self._draw(result, notices, live, card)
        self.update_count += 1
        if curve is not None:
            self.last_result = (design, sol, curve)
            drawn = zip(result.pins, result.pin_curves, strict=True)
            self._pin_curves = {p: c for p, (c, _) in drawn}
            self._curve_key = (design.params, design.m, design.corrected, design.sidewall_law)
            self._curve_at = time.monotonic()
        if not live:
            self.state.set_last_design(design)  # tells the tabs (DesignState.on_design)
        self.last_update_ms = (time.perf_counter() - t0) * 1e3

    def _draw(self, result: Computed, notices, live: bool, card: str | None = None) -> None:
        """The plots (and ``card``, when given) of one solved design, in one message."""
        design, sol, curve = result.design, result.sol, result.curve
        with pn.io.hold():
            self.sidebar.flush()
            self.plots.update_solution(sol, self.state.mag)
            if curve is not None:
                self.plots.update_curves(curve, sol, result.pin_curves)
            if card is not None:
                self.card.object = card
            self._update_pins_list(design)
            self.sidebar.update_reach_note(sol, result.reach)
            # the card lists the assumptions left (assumptions_html); the status line adds
            # the solver's own longer explanations of the same (what to change)
            short = set(sol.assumption_warnings)
            cautions = [
                f"Outside the model's assumptions: {w}" for w in sol.warnings if w not in short
            ]
            if notices or cautions:
                self._show("warning", "\n".join([*(notices or []), *cautions]))
            else:
                self._show("info", "")
            if not live:  # the address follows the released value
                push_url(self.state)
            if curve is not None:
                self.fe_check.design_changed(design.params)

    def _error(self, text: str, notices: list[str] | None) -> None:
        self.computing = False
        # a frame of Play θ_L that cannot be drawn ends the play: its button says Play again
        # (the player would otherwise wait for a redraw that never comes)
        self.sidebar.player.stop()
        msg = text
        if self.last_result is not None:
            msg += " — the plots and numbers still show the last valid design."
        if notices:
            msg = "\n".join([*notices, msg])
        with pn.io.hold():
            self.sidebar.flush()
            self._show("danger", msg)
            if self.last_result is not None:
                self.card.object = self._card_html(
                    self.last_result[0], self.last_result[1], stale=True, update=self.update_count
                )

    def _update_pins_list(self, current: Design) -> None:
        """Rows of the pinned designs. Rebuilt only when the pins change (new models re-lay
        out the page); otherwise only their labels' text is updated."""
        labels = [
            f"<span style='color:{PIN_COLORS[k]};font-weight:700'>— — pin {k + 1}</span>"
            f": {literal(diff_text(p, current, self.state.units))}"
            for k, p in enumerate(self.pins)
        ]
        if tuple(self.pins) == self._pins_shown:
            for pane, text in zip(self._pin_labels, labels, strict=True):
                if pane.object != text:
                    pane.object = text
            return
        self._show_pin_rows(labels)

    def _show_pin_rows(self, labels: list[str]) -> None:
        """New rows for the pins (``labels``: their texts), or the "None yet" line."""
        self._pins_shown = tuple(self.pins)
        rows, self._pin_labels = [], []
        for k, text in enumerate(labels):
            btn = pn.widgets.Button(
                label="✕",
                width=34,
                height=30,
                margin=(0, 4),
                css_classes=[f"unpin-{k + 1}"],
                description=f"Remove pin {k + 1}",
            )
            btn.on_click(lambda event, k=k: self.remove_pin(k))
            label = pn.pane.HTML(text, width=400, margin=(4, 4), css_classes=[f"pin-label-{k + 1}"])
            self._pin_labels.append(label)
            rows.append(pn.Row(btn, label, margin=0))
        if not rows:
            rows = [
                pn.pane.HTML(
                    "<i style='color:#666'>None yet: “Pin this design”, then change "
                    "an input to compare.</i>",
                    margin=(0, 5),
                )
            ]
        self.pins_column.objects = rows

    # ------------------------------------------------------------------------------ card
    def _card_html(
        self,
        design: Design,
        sol,
        stale: bool = False,
        update: int = 0,
        compute_ms: float = float("nan"),
    ) -> str:
        p = design.params
        units = self.state.units
        L, F, P, ang = (unit(si, units) for si in ("m", "N", "Pa", "rad"))
        kinds = [k for k in sol.region_kinds]
        region_text = ", ".join(  # a colour swatch, the name in dark text (contrast)
            f"<span style='display:inline-block;width:9px;height:9px;margin-right:3px;"
            f"background:{REGION_STYLE[k][0]}'></span>{k}"
            for k in kinds
        )
        n_switch = len(sol.switch_angles)
        rows = [
            ("deflection", "Deflection D", sol.deflection, L),
            ("load", "Vertical load F", sol.load, F),
            ("load_structural", "Structural load F_s", sol.load_structural, F),
            ("p_star", "P* (N(θ_L) = 0)", sol.p_star, P),
            ("theta_s", "Bifurcation angle θ_S", sol.theta_s, ang),
            ("contact_length", "Contact length", sol.contact_length, L),
            ("counter_deflection", "Counter-deflection (top)", sol.counter_deflection, L),
            ("mean_pressure", "Mean contact pressure", sol.mean_pressure, P),
            ("peak_pressure", "Peak contact pressure", sol.peak_pressure, P),
            ("N_edge", "Edge belt force N(θ_L)", sol.N_edge, F),
        ]
        body = "".join(
            f"<tr><td>{label}</td><td class='v' data-q='{key}'>"
            f"{number_text(u.to_display(value))}</td>"
            f"<td data-q='{key}_unit'>{u.label}</td></tr>"
            for key, label, value, u in rows
        )
        body += (
            f"<tr><td>Sidewall regions</td><td class='v' data-q='regions' colspan=2>"
            f"{region_text}{f' ({n_switch} switches)' if n_switch > 1 else ''}"
            f"</td></tr>"
        )
        outside = assumptions_html(sol.assumption_warnings)
        stale_note = (
            "<div data-q='stale' style='color:#a00;font-weight:600'>Last valid design "
            "(the current inputs have an error)</div>"
            if stale
            else ""
        )
        return (
            "<style>table.res{border-collapse:collapse;font-size:13px;width:100%}"
            "table.res td{padding:2px 6px;border-bottom:1px solid #eee}"
            "table.res td.v{text-align:right;font-family:monospace;font-size:13px}</style>"
            f"<div style='font-weight:700;font-size:15px'>Results at θ_L = "
            f"<span data-q='theta_L'>{design.theta_L_deg:.2f}</span>°, "
            f"P = {number_text(P.to_display(p.P), 3)} {P.label}</div>"
            f"<div style='color:#555;font-size:12px'>{design.model_text()}</div>{stale_note}"
            f"{outside}<table class='res'>{body}</table>"
            f"<span data-q='update' style='display:none'>{update}</span>"
            f"<span data-q='compute_ms' style='display:none'>{compute_ms:.1f}</span>"
            # the solved numbers exactly [SI], whatever the units shown (tests compare them)
            f"<span data-q='exact_si' style='display:none'>{float(sol.theta_L)!r} "
            f"{float(sol.deflection)!r} {float(sol.load)!r}</span>"
        )
