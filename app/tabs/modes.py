"""The "Modes" tab: in-plane vibration of the sidebar's tire (issue 23, docs/dynamics.md).

The belt's mass ρA [kg/m] and rotary inertia ρI [kg·m] (boxes made from the core's
``RHO_A_SPEC``/``RHO_I_SPEC``, defaults the preset's :func:`~tire2d_core.dynamics.mass_preset`,
kept in the state and so in the URL); the natural frequencies against the wavenumber n of the
free inflated tire (closed form, every branch: computed in the page's tick, a millisecond),
with the loaded tire's modes beside them (the FE linearized about its static contact state at
the sidebar's θ_L: in a :class:`~app.jobs.Job`, with progress and a cancel button); one mode
chosen from a list, drawn as the deformed ring and animated in the browser
(:data:`app.plots.modes.ANIMATE_JS`: no server message per frame) with a client-side
amplitude; the rolling free ring's Campbell diagram to 250 km/h (a job of its own: the
standing-wave search takes up to half a second); the numbers as a table and a CSV.

The tab follows the sidebar while it is shown and catches up when shown again. Numbers in the
sidebar's units (lengths mm/in, speeds km/h/mph, masses kg/m or lb/in, g·m or lb·in;
frequencies in Hz); the state stays SI.
"""

from __future__ import annotations

import io
import math
from collections.abc import Callable
from functools import partial
from typing import Any

import panel as pn
import param
from bokeh.models import CustomJS, Row, Slider, Toggle
from panel.io.state import set_curdoc

from tire2d_core.dynamics.loaded import LoadedModes, loaded_modes
from tire2d_core.dynamics.mass import BeltMass
from tire2d_core.dynamics.ring import BRANCHES, SIDEWALL_TANGENTS, FreeModes, free_modes
from tire2d_core.dynamics.rolling import Campbell, campbell
from tire2d_core.errors import ConvergenceError
from tire2d_core.model.params import RHO_A_SPEC, RHO_I_SPEC, TireParams

from ..design import Design, DesignRequest
from ..jobs import COMPUTING, Cancelled, Job, JobContext, Outcome
from ..page.controls import ParamControl
from ..page.url import push_url
from ..plots.modes import (
    AMPLITUDE_JS,
    ANIMATE_JS,
    DISPLAY_PERIOD_S,
    LOADED_OFFSET,
    MAX_AMPLITUDE_PCT,
    ModesFigures,
    ModeShape,
    ModesShown,
    free_shape,
    loaded_shape,
    modes_csv,
    modes_table_html,
)
from ..state import INPUT_NAMES, DesignState
from ..text import message_box
from ..units import error_text, spec_unit, unit

__all__ = ["ModesTab", "ModesShown", "mass_inputs", "N_MAX_CHOICES"]

#: the wavenumbers offered (the free modes are drawn for n = 0 … n_max)
N_MAX_CHOICES = (6, 8, 10, 12, 15, 20)
#: how the sidewall's kink is linearized (label -> the core's ``sidewall=``)
SIDEWALL_OPTIONS = {
    "mean of K_r^T and K_r^C (default)": "mean",
    "K_r^T (tension branch)": "tension",
    "K_r^C (compression branch)": "compression",
    "membrane sidewall tangent (thesis 2.1)": "membrane",
}
assert set(SIDEWALL_OPTIONS.values()) == set(SIDEWALL_TANGENTS)
#: who carries the rolling ring's centrifugal hoop force (label -> ``hoop_share``)
HOOP_OPTIONS = {"the belt (no standing wave)": 1.0, "the sidewall (standing wave)": 0.0}
DEFAULT_MODE = ("free", 2, "flexural")
#: the background runs start once the inputs have rested this long [s]
SETTLE_S = 0.3


def mass_inputs(rho_A: float, rho_I: float, units: str = "si") -> BeltMass:
    """The belt mass from the boxes' SI values; an error naming the box, its value and the
    allowed range in the units shown (ρI's SI box is in g·m) otherwise."""
    for spec, v in ((RHO_A_SPEC, rho_A), (RHO_I_SPEC, rho_I)):
        u = spec_unit(spec, units)
        ok = isinstance(v, (int, float)) and math.isfinite(v)
        if not (ok and spec.minimum <= v <= spec.maximum):
            shown = f"{u.to_display(v):.5g}" if ok else str(v)
            why = " (a belt has mass)" if ok and v <= 0 else ""
            raise ValueError(
                f"{spec.label} {spec.symbol} = {shown} {u.label} is out of range{why}; "
                f"allowed {u.to_display(spec.minimum):.4g} … {u.to_display(spec.maximum):.4g} "
                f"{u.label}"
            )
    return BeltMass(rho_A, rho_I)


class ModesTab(pn.viewable.Viewer):
    """Natural frequencies and mode shapes of the sidebar's tire, free and loaded.

    Public surface: the mass controls ``rho_A_control``, ``rho_I_control`` (slider + box),
    ``n_max_select``, ``sidewall_select``, ``hoop_select``, ``loaded_check``, ``slip_check``,
    ``mode_select`` (the mode drawn), ``request()``; what is shown: ``free`` (the
    :class:`~tire2d_core.dynamics.FreeModes`), ``loaded``, ``campbell_result``,
    ``status`` (the message line), ``shown_data()`` (for the report), ``csv()``;
    ``shown`` is set by the page while the tab is selected."""

    shown = param.Boolean(default=True, doc="Whether the tab is on screen.")

    def __init__(self, state: DesignState, **params: Any) -> None:
        super().__init__(**params)
        self.state = state
        self.units = state.units
        self.figs = ModesFigures(self.units)
        self.free: FreeModes | None = None
        self.loaded: LoadedModes | None = None
        self.campbell_result: Campbell | None = None
        self.mode_shape: ModeShape | None = None
        self.compute_count = 0
        self._free_key: tuple | None = None
        self._campbell_key: tuple | None = None  # shown or in flight
        self._loaded_key: tuple | None = None  # shown or in flight
        self._wanted_mode: tuple = DEFAULT_MODE
        self._listing = False
        self._settling: dict[str, object] = {}
        self.campbell_job = Job("tire2d-campbell", "the Campbell diagram")
        self.loaded_job = Job("tire2d-loaded-modes", "the loaded modes")
        self._build_widgets()
        state.on_design(self._on_design)
        state.on_units(self.set_units)
        state.param.watch(self._on_mass, list(DesignState.MASS_PARAMETERS))
        state.param.watch(self._on_inputs, list(INPUT_NAMES))

    # ------------------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        self.rho_A_control = ParamControl(
            RHO_A_SPEC, self.state, unit=spec_unit(RHO_A_SPEC, self.units), width=330
        )
        self.rho_I_control = ParamControl(
            RHO_I_SPEC, self.state, unit=spec_unit(RHO_I_SPEC, self.units), width=330
        )
        self.n_max_select = pn.widgets.Select(
            label="Wavenumbers n = 0 … n_max",
            options=list(N_MAX_CHOICES),
            value=10,
            width=170,
            css_classes=["modes-nmax"],
        )
        self.sidewall_select = pn.widgets.Select(
            label="Sidewall stiffness for vibration",
            options=SIDEWALL_OPTIONS,
            value="mean",
            width=270,
            css_classes=["modes-sidewall"],
            description="The bilinear sidewall has a kink at the inflated radius; a vibration "
            "about it goes both ways. The mean, either branch (bounds), or the smooth tangent "
            "of the inflated membrane sidewall (docs/dynamics.md).",
        )
        self.hoop_select = pn.widgets.RadioButtonGroup(
            label="Centrifugal hoop force carried by",
            options=HOOP_OPTIONS,
            value=1.0,
            css_classes=["modes-hoop"],
            margin=(5, 10),
        )
        self.loaded_check = pn.widgets.Checkbox(
            label="loaded tire (FE at the sidebar's θ_L)",
            value=True,
            css_classes=["modes-loaded-check"],
            margin=(8, 10),
        )
        self.slip_check = pn.widgets.Checkbox(
            label="patch slides (else it sticks)",
            value=False,
            css_classes=["modes-slip"],
            margin=(8, 10),
        )
        for w in (self.n_max_select, self.sidewall_select, self.hoop_select):
            w.param.watch(self._on_widget, "value")
        for w in (self.loaded_check, self.slip_check):
            w.param.watch(self._on_widget, "value")
        self.progress = pn.indicators.Progress(
            value=0,
            max=3,
            width=160,
            visible=False,
            margin=(12, 10),
            css_classes=["modes-progress"],
        )
        self.loaded_note = pn.pane.HTML("", margin=(8, 10), css_classes=["modes-loaded-note"])
        self.cancel_button = pn.widgets.Button(
            label="Cancel", width=90, visible=False, css_classes=["modes-cancel"], margin=(5, 10)
        )
        self.cancel_button.on_click(self.cancel_loaded)
        self.rerun_button = pn.widgets.Button(
            label="Compute loaded modes",
            width=190,
            visible=False,
            css_classes=["modes-rerun"],
            margin=(5, 10),
        )
        self.rerun_button.on_click(lambda event: self.request(force_loaded=True))
        self.mode_select = pn.widgets.Select(
            label="Mode drawn", options={}, width=330, css_classes=["modes-mode"]
        )
        self.mode_select.param.watch(self._on_mode_chosen, "value")
        # bare Bokeh widgets with CustomJS (not Panel's jscallback, whose link hook then walks
        # every page the process sends; see app.page.present.collapsible)
        self.mag_slider = Slider(
            title="Amplitude shown [% of the radius]",
            start=0.0,
            end=MAX_AMPLITUDE_PCT,
            step=0.5,
            value=8.0,
            width=250,
            margin=(5, 10, 5, 10),
            css_classes=["modes-mag"],
        )
        self.play = Toggle(
            label="▶ Animate",
            active=False,
            width=110,
            margin=(22, 10, 22, 10),
            css_classes=["modes-play"],
        )
        self.play.js_on_change(
            "active",
            CustomJS(
                code=ANIMATE_JS,
                args={
                    "src": self.figs.shape_source,
                    "sec": self.figs.section_source,
                    "mag": self.mag_slider,
                    "period": DISPLAY_PERIOD_S,
                },
            ),
        )
        self.mag_slider.js_on_change(
            "value",
            CustomJS(
                code=AMPLITUDE_JS,
                args={"src": self.figs.shape_source, "sec": self.figs.section_source},
            ),
        )
        self.status = message_box("modes-status")
        self.table = pn.pane.HTML("", width=1060, margin=(5, 10), css_classes=["modes-table"])
        self.download = pn.widgets.FileDownload(
            callback=lambda: io.StringIO(self.csv()),
            filename="tire2d_modes.csv",
            label="Frequencies CSV",
            width=170,
            css_classes=["modes-csv"],
            embed=False,
        )
        self.caption = pn.pane.HTML("", width=1060, margin=(0, 10), css_classes=["modes-caption"])

    def __panel__(self):
        intro = pn.pane.Markdown(
            "In-plane vibration of the sidebar's tire (docs/dynamics.md): the belt as a "
            "stretchable, shearable ring with mass on the sidewall springs, inflated. Left: "
            "natural frequencies of the free tire for each circumferential wavenumber n "
            "(flexural, extensional and shear branches) and of the tire pressed on the ground "
            "at the sidebar's θ_L (finite elements, drawn at each mode's strongest n). Right: "
            "the mode chosen, animated (slowed to one cycle in "
            f"{DISPLAY_PERIOD_S:g} s). Below: the rolling ring's forward and backward waves "
            "seen from the road. No damping, no out-of-plane modes, rim fixed.",
            width=1060,
            margin=(5, 10),
        )
        return pn.Column(
            intro,
            pn.Row(
                self.rho_A_control.panel,
                self.rho_I_control.panel,
                self.n_max_select,
                self.sidewall_select,
                margin=(0, 5),
            ),
            pn.Row(
                self.loaded_check,
                self.slip_check,
                self.progress,
                self.cancel_button,
                self.rerun_button,
                self.loaded_note,
                margin=(0, 5),
            ),
            self.status,
            pn.Row(
                pn.pane.Bokeh(self.figs.freq, margin=(5, 10)),
                pn.Column(
                    pn.pane.Bokeh(self.figs.shape, margin=(5, 10)),
                    pn.pane.Bokeh(Row(children=[self.play, self.mag_slider], margin=0)),
                    self.mode_select,
                    margin=0,
                ),
                margin=0,
            ),
            pn.Row(
                pn.Column(
                    pn.pane.Bokeh(self.figs.campbell, margin=(5, 10)),
                    pn.Row(
                        pn.pane.HTML("Centrifugal hoop force carried by:", margin=(12, 10)),
                        self.hoop_select,
                        margin=0,
                    ),
                    margin=0,
                ),
                pn.Column(self.table, self.download, margin=0),
                margin=0,
            ),
            self.caption,
            margin=0,
            css_classes=["modes-tab"],
        )

    # ------------------------------------------------------------------------------ events
    def _on_design(self, design: Design) -> None:
        if self.shown:
            self.request()

    def _on_inputs(self, *events) -> None:
        """A model input changed: the free modes follow now, before the sidebar's design is
        solved and drawn (they need only the inputs; the tab shown is updated first), the
        loaded modes and the Campbell diagram once it is (:meth:`_on_design`)."""
        if self.shown:
            self.request(free_only=True)

    def _on_mass(self, *events) -> None:
        """A belt mass typed (or loaded with a preset): the modes follow; a valid one goes
        into the link (as the sidebar's inputs do after a successful redraw)."""
        with pn.io.hold():
            self.rho_A_control.flush()
            self.rho_I_control.flush()
            self.request()
            try:
                mass_inputs(self.state.rho_A, self.state.rho_I)
            except ValueError:
                return  # the message says why; the link keeps the last valid mass
            push_url(self.state)

    def _on_widget(self, event=None) -> None:
        self.request()

    @param.depends("shown", watch=True)
    def _on_shown_changed(self) -> None:
        if self.shown:
            self.request()
            self._start_animation()
        else:
            self.play.active = False  # no frames drawn for a hidden figure

    def _start_animation(self) -> None:
        """Play once the tab's figures are in the browser: on the next tick in a session
        (a change made with the tab's first drawing would reach the page with it, and start
        nothing)."""
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None:
            return
        doc.add_next_tick_callback(partial(setattr, self.play, "active", True))

    def set_units(self, units: str) -> None:
        """Show everything in ``units``; nothing is recomputed."""
        self.units = units
        with pn.io.hold():
            self.rho_A_control.set_unit(spec_unit(RHO_A_SPEC, units))
            self.rho_I_control.set_unit(spec_unit(RHO_I_SPEC, units))
            self.figs.set_units(units)
            if self.mode_shape is not None:
                self.figs.show_mode(self.mode_shape, self.mag_slider.value)
            if self.status.visible:  # the message again, in these units
                self._free_key = None
                self.request()

    def _on_mode_chosen(self, event) -> None:
        if self._listing:
            return
        if event.new is not None and event.new != event.old:
            self._wanted_mode = event.new
            self._draw_mode()

    def cancel_loaded(self, event=None) -> None:
        """Stop the loaded modes' computation (the "Cancel" button), or its start if it is
        still waiting for the inputs to settle."""
        if self._settling.pop("loaded", None) is not None:
            self._loaded_done(self._loaded_key, Outcome(error=Cancelled("cancelled")))
            return
        self.loaded_job.cancel()

    # ------------------------------------------------------------------------------ work
    def request(self, force_loaded: bool = False, free_only: bool = False) -> None:
        """Recompute what the current inputs change: the free modes now, the Campbell
        diagram and the loaded modes in their jobs (while shown). ``free_only``: the free
        modes of the sidebar's inputs, without solving its design (θ_L). Nothing here solves
        on the event loop: the θ_L of a prescribed load or deflection is found in the loaded
        modes' worker (issue 22)."""
        if not self.shown:
            return
        try:
            if free_only:
                params = self.state.current_params()
                wanted = None
            else:
                wanted = self.state.design_request()
                params = wanted.params
            mass = mass_inputs(self.state.rho_A, self.state.rho_I, self.units)
        except ValueError as e:
            self._show_error(f"Invalid input: {error_text(e, self.units)}")
            return
        sidewall, n_max = self.sidewall_select.value, int(self.n_max_select.value)
        free_key = (params, mass, n_max, sidewall)
        if free_only and free_key == self._free_key:
            return
        try:
            if free_key != self._free_key:
                fm = free_modes(params, mass.rho_A, mass.rho_I, n_max=n_max, sidewall=sidewall)
            else:
                fm = self.free
        except ValueError as e:
            hint = (
                " (here: choose a bilinear 'Sidewall stiffness for vibration')"
                if sidewall == "membrane"
                else ""
            )
            self._show_error(f"No free modes: {error_text(e, self.units)}{hint}")
            return
        with pn.io.hold():
            self.status.visible = False
            if free_key != self._free_key:
                self.free, self._free_key = fm, free_key
                self.figs.update_free(fm)
                self.compute_count += 1
            if wanted is None:  # the rest once the design is asked for
                if self.loaded is not None and self.loaded.params != params:
                    self._set_loaded(None)
                self._options()
                self._table()
                return
            loaded_key = (params, mass, _where(wanted), sidewall, self.slip_check.value)
            if not self.loaded_check.value:
                self._settling.pop("loaded", None)
                self.loaded_job.drop()
                self._loaded_key = None
                self._set_loaded(None)
                self._loaded_busy(False, "")
            elif force_loaded or loaded_key != self._loaded_key:
                self.loaded_job.drop()  # stop the run for older inputs now
                self._set_loaded(None)
                self._loaded_key = loaded_key
                self._loaded_busy(True, f"loaded modes at {self._where_text(wanted)}: {COMPUTING}")
                self._after_settling(
                    "loaded", partial(self._start_loaded, loaded_key, wanted, mass, sidewall)
                )
            self._options()
            self._table()
            campbell_key = (*free_key, self.hoop_select.value)
            if campbell_key != self._campbell_key:
                self.campbell_job.drop()
                self._campbell_key = campbell_key
                start = partial(
                    self.campbell_job.start,
                    partial(_campbell, params, mass, n_max, sidewall, self.hoop_select.value),
                    partial(self._campbell_done, campbell_key),
                )
                self._after_settling("campbell", start)

    def _after_settling(self, what: str, start: Callable[[], None]) -> None:
        """``start()`` once the inputs have rested :data:`SETTLE_S` (in a session; now
        otherwise): a value typed or dragged past costs no background run, and no worker
        thread competes with the next value's free modes for the interpreter. A newer
        request for ``what`` replaces an older one still waiting."""
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None:
            start()
            return
        self._settling[what] = token = object()

        def fire() -> None:
            if self._settling.get(what) is token:
                del self._settling[what]
                with set_curdoc(doc):
                    start()

        doc.add_timeout_callback(fire, int(SETTLE_S * 1e3))

    def _where_text(self, request: DesignRequest) -> str:
        """Where the loaded tire is, as the sidebar prescribes it (θ_L, D or F)."""
        if request.prescribe == "theta_L":
            return f"θ_L = {request.value:.4g}°"
        if request.prescribe == "load":
            return f"F = {unit('N', self.units).text(request.value, 3)}"
        return f"D = {unit('m', self.units).text(request.value, 3)}"

    def _start_loaded(
        self, key: tuple, wanted: DesignRequest, mass: BeltMass, sidewall: str
    ) -> None:
        if key != self._loaded_key:  # the inputs changed again, or the box was unticked
            return
        self.loaded_job.start(
            partial(_loaded, wanted, mass, sidewall, self.slip_check.value, self._progress),
            partial(self._loaded_done, key),
        )

    def _loaded_busy(self, busy: bool, note: str) -> None:
        self.progress.value = 0
        self.progress.visible = self.cancel_button.visible = busy
        self.rerun_button.visible = False
        self.loaded_note.object = note

    def _progress(self, done: int, total: int) -> None:
        self.progress.max = total
        self.progress.value = done

    def _loaded_done(self, key: tuple, outcome: Outcome) -> None:
        with pn.io.hold():
            self.progress.visible = self.cancel_button.visible = False
            e = outcome.error
            if outcome.cancelled:
                self._loaded_key = None
                self.loaded_note.object = "loaded modes cancelled"
                self.rerun_button.visible = True
                return
            if e is not None:
                self._loaded_key = None
                kind = (
                    "did not converge" if isinstance(e, ConvergenceError) else "could not be found"
                )
                msg = (
                    error_text(e, self.units)
                    if isinstance(e, ValueError | ConvergenceError)
                    else (f"unexpected error ({type(e).__name__}: {e})")
                )
                self.loaded_note.object = ""
                self._show_error(f"The loaded tire's modes {kind}: {msg}")
                return
            lm = outcome.value
            F, L = unit("N", self.units), unit("m", self.units)
            self.loaded_note.object = (
                f"loaded: F = {F.text(lm.load, 3)}, D = {L.text(lm.deflection, 3)}, "
                f"{lm.contact_nodes} patch nodes held ({outcome.seconds:.2g} s)"
            )
            self._set_loaded(lm)
            self._options()
            self._table()

    def _campbell_done(self, key: tuple, outcome: Outcome) -> None:
        with pn.io.hold():
            if outcome.error is not None:
                self._campbell_key = None
                self.figs.update_campbell(None)
                self.caption.object = ""
                if not outcome.cancelled:
                    self._show_error(
                        f"No Campbell diagram: {error_text(outcome.error, self.units)}"
                    )
                return
            c = outcome.value
            self.campbell_result = c
            self.figs.update_campbell(c)
            self.caption.object = self._caption(c)

    def _set_loaded(self, lm: LoadedModes | None) -> None:
        self.loaded = lm
        self.figs.update_loaded(lm)

    def _caption(self, c: Campbell) -> str:
        V = unit("m/s", self.units)
        if c.hoop_share >= 1.0:
            what = (
                "The belt carries the centrifugal hoop force: its waves outrun it and no "
                "backward wave stands still."
            )
        elif c.critical_speed is not None:
            lim = c.critical_speed_limit
            what = (
                f"The sidewall carries the centrifugal hoop force: the backward wave n = "
                f"{c.critical_n} stands still on the road at {V.text(c.critical_speed)} "
                f"(the standing-wave speed; n → ∞ limit {V.text(lim) if lim else '—'})."
            )
        else:
            what = "The sidewall carries the centrifugal hoop force; no standing wave below "
            what += f"{V.text(250 / 3.6)}."
        if c.unstable_speed is not None:
            what += f" The spinning ring is unstable from {V.text(c.unstable_speed)}."
        return f"<span style='color:#444;font-size:13px'>Campbell diagram: {what}</span>"

    # ------------------------------------------------------------------------------ modes
    def _options(self) -> None:
        """The modes offered: every free (n, branch), then the loaded ones."""
        fm, lm = self.free, self.loaded
        opts: dict[str, tuple] = {}
        if fm is not None:
            for n in fm.n:
                for b in BRANCHES:
                    f = fm.frequency(int(n), b)
                    opts[f"free: n = {int(n)}, {b} ({f:.1f} Hz)"] = ("free", int(n), b)
        if lm is not None:
            for i, (f, s) in enumerate(zip(lm.f_Hz, lm.symmetry, strict=True)):
                opts[f"loaded {i + 1}: {s} ({f:.1f} Hz)"] = ("loaded", i)
        values = set(opts.values())
        value = self._wanted_mode if self._wanted_mode in values else DEFAULT_MODE
        if value not in values:
            value = next(iter(opts.values()), None)
        self._listing = True  # a loaded mode chosen comes back with the loaded modes
        try:
            self.mode_select.param.update(options=opts, value=value)
        finally:
            self._listing = False
        self._draw_mode()

    def _draw_mode(self) -> None:
        key = self.mode_select.value
        fm, lm = self.free, self.loaded
        if key is None or fm is None:
            return
        if key[0] == "free":
            shape = free_shape(fm, key[1], key[2])
            mark = (float(key[1]), fm.frequency(key[1], key[2]))
        elif lm is not None and key[1] < len(lm.f_Hz):
            shape = loaded_shape(lm, key[1])
            mark = (lm.dominant_n[key[1]] + LOADED_OFFSET, float(lm.f_Hz[key[1]]))
        else:
            return
        with pn.io.hold():
            self.mode_shape = shape
            self.figs.show_mode(shape, self.mag_slider.value)
            self.figs.mark(*mark)

    def _table(self) -> None:
        self.table.object = modes_table_html(self.free, self.loaded)

    def _show_error(self, text: str) -> None:
        self.status.object = text + " — the plots still show the last valid modes."
        self.status.visible = True

    # ------------------------------------------------------------------------------ files
    def csv(self) -> str:
        """The frequencies shown as CSV (the "Frequencies CSV" download; Hz)."""
        return modes_csv(self.free, self.loaded)

    def shown_data(self) -> ModesShown | None:
        """What the tab shows, for the report (None before the first free modes)."""
        if self.free is None:
            return None
        return ModesShown(
            self.free,
            self.loaded,
            self.campbell_result,
            self.mode_shape,
            self.mag_slider.value,
            self.units,
        )


def _where(request: DesignRequest) -> tuple:
    """What the loaded tire's θ_L depends on: θ_L itself, or the prescribed load or
    deflection with the model options that the root find uses."""
    if request.prescribe == "theta_L":
        return (request.value,)
    return (request.prescribe, request.value, *request.curve_key[1:])


def _campbell(
    params: TireParams, mass: BeltMass, n_max: int, sidewall: str, hoop: float, ctx: JobContext
) -> Campbell:
    return campbell(params, mass.rho_A, mass.rho_I, n_max=n_max, sidewall=sidewall, hoop_share=hoop)


def _loaded(
    request: DesignRequest,
    mass: BeltMass,
    sidewall: str,
    slip: bool,
    on_progress: Callable[[int, int], None],
    ctx: JobContext,
) -> LoadedModes:
    design = request.design()  # the θ_L root find of a prescribed load or deflection, here
    assert design is not None
    return loaded_modes(
        design.params,
        mass.rho_A,
        mass.rho_I,
        theta_L_deg=design.theta_L_deg,
        sidewall=sidewall,
        slip=slip,
        progress=lambda done, total: ctx.post(on_progress, done, total),
        cancel=ctx.cancel,
    )
