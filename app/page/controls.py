"""Input controls generated from the core's parameter metadata (never retyped here).

One :class:`ParamControl` per :class:`tire2d_core.ParamSpec`: a slider (logarithmic when
``spec.log``) plus a number box for typing an exact value, both in a display unit (the spec's
own by default; :meth:`ParamControl.set_unit` switches it, e.g. to US units), bound to one
parameter of a :class:`param.Parameterized` state (:class:`app.state.DesignState`):
a user change sets the parameter, a change of the parameter (preset, reset, URL, fitted
values) moves both widgets. The box shows a value to :attr:`Unit.digits` significant
digits (5 in US units); the state keeps the exact SI value. A held slider reports as it
moves (``value``, with :attr:`ParamControl.dragging` set: the page redraws what is cheap,
at a bounded rate, see :meth:`app.tabs.design.DesignTab._request_refresh`) and again on
release (``value_throttled``: everything is redrawn for exactly the released value).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import panel as pn
import param
from bokeh.models import Row, Slider, Spinner

from tire2d_core.model.params import ParamSpec

from ..units import Unit, fill, round_sig
from ..units import unit as unit_of
from .bound import Echoes

__all__ = ["ParamControl", "UnitInput", "round_sig", "fmt_display"]


def fmt_display(x: float) -> str:
    """Compact text of a display value (no float noise)."""
    return f"{x:.6g}"


#: the slider's title as the label above it was: a little smaller, and wrapping
_TITLE_CSS = ".bk-input-group > label, .bk-slider-title { font-size: 12.5px; white-space: normal; }"


def _identity(x: float) -> float:
    return x


class ParamControl:
    """Slider + exact-value box for one parameter of ``state``.

    The parameter is ``name`` (default ``spec.name``); ``from_state`` / ``to_state`` convert
    its value to SI and back (default: it is SI). ``minimum`` / ``maximum`` [SI] narrow the
    slider's range (default the spec's); ``unit`` is the display unit (default the spec's).
    A user change (slider release or a committed number) sets the parameter; the sibling
    widget follows with the next redraw (:meth:`flush`, the same message). A change of the
    parameter from elsewhere shows in both widgets.

    The widgets are bare Bokeh models (:attr:`slider` a ``Slider``, :attr:`input` a
    ``Spinner``, :attr:`panel` the ``Row`` of both), not Panel widgets: a page's controls
    are then made once, with the rest of a prebuilt set (:mod:`app.serve.pool`), and cost
    nothing more when the page is sent; as Panel widgets they were most of a session's
    Panel→Bokeh conversion (issue 24). A value this class sets is remembered until Bokeh
    reports it back (at once, or when a held document lets go), so that only the user's
    own changes set the state.
    """

    def __init__(
        self,
        spec: ParamSpec,
        state: param.Parameterized,
        name: str | None = None,
        *,
        from_state: Callable[[float], float] = _identity,
        to_state: Callable[[float], float] = _identity,
        minimum: float | None = None,
        maximum: float | None = None,
        unit: Unit | None = None,
        width: int = 300,
    ):
        self.spec = spec
        self.state = state
        self.name = name or spec.name
        self._from_state, self._to_state = from_state, to_state
        si_value = from_state(getattr(state, self.name))
        self._writing = False
        self._pending: tuple | None = None
        #: values this class set on a widget that Bokeh has not reported back yet
        self._echoes = {"slider": Echoes(), "input": Echoes()}
        self.minimum = spec.minimum if minimum is None else minimum
        self.maximum = spec.maximum if maximum is None else maximum
        self.unit = unit or Unit(spec.display_unit, spec.display_scale)
        #: True while the change being reported comes from a slider still held
        self.dragging = False
        self.log = spec.log
        scale_note = " · log scale" if self.log else ""
        # the slider's own title is the label: no separate text pane and column per control
        self.slider = Slider(
            title=spec.label + scale_note,
            show_value=False,
            start=0.0,
            end=1.0,
            step=0.01,
            value=0.0,
            width=width - 105,
            margin=(2, 8, 2, 8),
            css_classes=[f"slider-{spec.name}"],
            stylesheets=[_TITLE_CSS],
        )
        self.input = Spinner(
            mode="float",
            step=0.1,
            width=95,
            margin=(0, 5, 4, 0),
            css_classes=[f"input-{spec.name}"],
            format="0[.][000000]",
        )
        self.slider.on_change("value", self._slider_moved)
        self.slider.on_change("value_throttled", self._slider_released)
        self.input.on_change("value", self._input_committed)
        self.set_unit(self.unit, si_value)  # reported back at once: nothing left expected
        state.param.watch(self._state_changed, self.name)
        self.panel = Row(
            children=[self.slider, self.input],
            margin=0,
            width=width,
            css_classes=[f"control-{spec.name}"],
        )

    def set_unit(self, unit: Unit, si_value: float | None = None) -> None:
        """Show the control in another display unit (the state's value is not touched): the
        slider's range and step, the box's label and help text, and both values."""
        spec = self.spec
        self.unit = unit
        if si_value is None:
            si_value = self._from_state(getattr(self.state, self.name))
        lo, hi = unit.to_display(self.minimum), unit.to_display(self.maximum)
        self.lo_display, self.hi_display = lo, hi
        # range and value in one update: a value outside the new range for a moment
        # could be clamped by the browser and sent back as a user change
        if self.log:
            floor = lo if lo > 0 else unit.to_display(spec.log_floor)
            self._log_lo, self._log_hi = math.log10(floor), math.log10(hi)
            ends = dict(start=self._log_lo, end=self._log_hi, step=0.01)
        else:
            span = hi - lo
            step = 10 ** math.floor(math.log10(span / 200)) if span > 0 else 1.0
            ends = dict(start=lo, end=hi, step=step)
        self._show("slider", self._to_slider(unit.to_display(si_value)), **ends)
        tip = f"{spec.label} ({spec.symbol}): {spec.description}"
        tip += f" Allowed: {lo:.4g} to {hi:.4g} {unit.label}." if unit.label else ""
        if self.log:
            tip += " The slider is logarithmic; type an exact value (0 too, where allowed) here."
        #: the box's help text (shown by :class:`app.page.help.PageHelp`)
        self.help_text = tip
        self.input.title = f"{spec.symbol} [{unit.label}]" if unit.label else spec.symbol
        self.set_si(si_value)

    # --- conversions -------------------------------------------------------------------------
    def _to_slider(self, display: float) -> float:
        if not self.log:
            return min(max(display, self.lo_display), self.hi_display)
        if display <= 0:
            return self._log_lo
        return min(max(math.log10(display), self._log_lo), self._log_hi)

    def _from_slider(self, pos: float) -> float:
        return round_sig(10**pos if self.log else pos, 3 if self.log else 6)

    # --- widgets -----------------------------------------------------------------------------
    def _show(self, key: str, value: float | None, **props: float) -> None:
        """Set a widget's value (and ``props``) without it counting as a user change."""
        widget = self.slider if key == "slider" else self.input
        self._echoes[key].expect(widget.value, value)
        widget.update(**props, value=value)

    # --- events ------------------------------------------------------------------------------
    def _slider_moved(self, attr, old, new) -> None:
        """The hand moved a held slider (the browser reports every move)."""
        if self._echoes["slider"].seen(new) or new is None:
            return
        display = self._from_slider(new)
        self._pending = ("input", display)
        self.dragging = True
        try:
            self._write(round_sig(self.unit.from_display(display), 12), force=False)
        finally:
            self.dragging = False

    def _slider_released(self, attr, old, new) -> None:
        if new is None:
            return
        display = self._from_slider(new)
        self._pending = ("input", display)  # shown with the next redraw, same message
        self._write(round_sig(self.unit.from_display(display), 12))

    def _input_committed(self, attr, old, new) -> None:
        if self._echoes["input"].seen(new) or new is None:
            return
        display = new
        if math.isfinite(display):
            self._pending = ("slider", self._to_slider(display))
        self._write(round_sig(self.unit.from_display(display), 12))

    def _write(self, si_value: float, force: bool = True) -> None:
        """Set the state's parameter (a user change); an unchanged value still counts as a
        change (the page redraws, as for any committed input) unless not ``force``."""
        value = self._to_state(si_value)
        self._writing = True
        try:
            if value == getattr(self.state, self.name):
                if force:
                    self.state.param.trigger(self.name)
            else:
                setattr(self.state, self.name, value)
        finally:
            self._writing = False

    def _state_changed(self, event) -> None:
        if not self._writing:  # set elsewhere: show it in both widgets
            self.set_si(self._from_state(event.new))

    def flush(self) -> None:
        """Move the sibling widget to the last user change (call inside ``pn.io.hold()``, so
        it goes out in the same message as the redraw)."""
        pending, self._pending = self._pending, None
        if pending is not None:
            self._show(*pending)

    def set_si(self, si_value: float) -> None:
        """Show a value (from a preset, reset or the URL) without reporting a change."""
        display = self.unit.to_display(si_value)
        self._pending = None
        self._show("input", self.unit.shown(si_value) if display else display)
        self._show("slider", self._to_slider(display))

    @property
    def si_value(self) -> float:
        v = self.input.value
        return self.unit.from_display(v) if v is not None else float("nan")


class UnitInput:
    """A number box of a tab's input in display units, holding the exact SI value.

    ``label`` is a :func:`app.units.fill` template (``"Chord L [{m}]"``); the box shows the
    value in ``unit(si_unit, system, si)`` (``si_unit`` None: a pure number). A number typed
    sets :attr:`si_value` exactly (``None``: empty); :meth:`set_system` relabels and shows
    the same SI value in other units without reporting a change, so switching units never
    changes what the tab computes.
    ``on_change(si_value)`` is called for a value typed or set with :meth:`set_si`.
    """

    def __init__(
        self,
        label: str,
        si_unit: str | None,
        si_value: float | None,
        system: str,
        *,
        si: str | None = None,
        on_change: Callable[[float | None], None] | None = None,
        **widget: object,
    ) -> None:
        self._template, self._si_unit, self._si = label, si_unit, si
        self.si_value = si_value
        self._on_change = on_change
        self._silent = False
        self.widget = pn.widgets.FloatInput(**widget)
        self.widget.param.watch(self._typed, "value")
        self.set_system(system)

    def _typed(self, event) -> None:
        if self._silent:
            return
        v = event.new
        # as ParamControl: 12 digits, so that 2.5 bar is 250000 Pa, not 249999.99999999997
        self.si_value = None if v is None else round_sig(self.unit.from_display(v), 12)
        if self._on_change is not None:
            self._on_change(self.si_value)

    def _show(self) -> None:
        v = self.si_value
        self._silent = True
        try:
            if v is None or not math.isfinite(v):
                self.widget.value = v
            else:
                self.widget.value = self.unit.shown(v)
        finally:
            self._silent = False

    def set_system(self, system: str) -> None:
        """Show the box in the units of ``system`` (the SI value stays)."""
        self.unit = (
            Unit("-", 1.0) if self._si_unit is None else unit_of(self._si_unit, system, self._si)
        )
        self.widget.label = fill(self._template, system)
        self._show()

    def set_si(self, si_value: float | None) -> None:
        """Set the value [SI] from elsewhere (the sidebar): shown, and reported."""
        self.si_value = si_value
        self._show()
        if self._on_change is not None:
            self._on_change(si_value)

    @property
    def display_value(self) -> float | None:
        """The value as shown (display units), for messages."""
        return self.widget.value
