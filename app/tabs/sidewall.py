"""The "Sidewall" tab: the model's sidewall parameters from the inflated sidewall's shape
(thesis 2.1).

The sidewall's chord L and sagitta W (default the thesis's reference, 90 mm and 20 mm), the
pressure (it follows the sidebar's P), the structural part D of K_θ and the cord length SW
are the inputs; the tab draws the inflated and deformed sidewall (Fig. 2.1), the tilted cord
of a rotated belt (Fig. 2.3) and the membrane's radial load against the displacement with its
bilinear fit (Fig. 2.2), and gives K_r^T, K_r^C, F_p, K_θ = C·P + D, the fit's error and its
range. "Apply to the sliders" puts K_r^T, K_r^C, F_p (and K_θ, if ticked) and the pressure
into the sidebar. Everything is computed in the page's own tick (a few ms: no worker thread).
The boxes, axes and numbers are in the sidebar's units (SI: mm, bar, kPa, kN/m; US: in, psi,
lbf/in; :mod:`app.units`); the boxes hold their values in SI, so switching changes nothing
computed.
"""

from __future__ import annotations

import math
from typing import Any

import panel as pn
import param

from tire2d_core.errors import InputError
from tire2d_core.model.params import parameter_specs
from tire2d_core.sidewall import L_REFERENCE, W_REFERENCE, SidewallSummary, sidewall_summary

from ..design import Design, DesignSource
from ..page.controls import UnitInput
from ..plots.sidewall import SidewallFigures
from ..text import literal, message_box
from ..units import error_text, unit

__all__ = ["SidewallTab", "tab_inputs"]

_MAX_PRESSURE = next(s.maximum for s in parameter_specs() if s.name == "P")  # [Pa]
#: the boxes: attribute, label template, SI unit, SI engineering unit (None: the table's)
_BOXES = (
    ("L_input", "Chord L [{m}]", "m", None),
    ("W_input", "Sagitta W [{m}]", "m", None),
    ("P_input", "Pressure P [{Pa}]", "Pa", None),
    ("D_input", "Structural K_θ part D [{Pa|kPa}]", "Pa", "kPa"),
    ("SW_input", "Cord length SW [{m}]", "m", None),
)


def tab_inputs(
    L: float | None,
    W: float | None,
    P: float | None,
    D: float | None,
    SW: float | None,
    units: str = "si",
) -> tuple[float, float, float, float, float | None]:
    """(P [Pa], L [m], W [m], D [Pa], SW [m] or None) from the boxes' values in ``units``
    (SI: L, W, SW [mm], P [bar], D [kPa]; US: [in], [psi], [psi]); InputError naming the box
    and its allowed range (in those units) otherwise."""

    def check(label: str, x: float | None, si: str, eng: str | None, hi: float, strict: bool):
        u = unit(si, units, eng)
        top = u.to_display(hi)
        ok = x is not None and math.isfinite(x) and (x > 0 if strict else x >= 0) and x <= top
        if not ok:
            end = f" … {top:.4g}" if math.isfinite(top) else ""
            rng = f"{'>' if strict else '≥'} 0" if not end else f"0{end}"
            raise InputError(f"{label} = {x} {u.label} is out of range; allowed: {rng} {u.label}")
        return round_si(u.from_display(float(x)))

    inf = math.inf
    L_si = check("Chord L", L, "m", None, inf, True)
    W_si = check("Sagitta W", W, "m", None, inf, True)
    P_si = check("Pressure P", P, "Pa", None, _MAX_PRESSURE, False)
    D_si = check("Structural part D of K_θ", D, "Pa", "kPa", inf, False)
    SW_si = None if SW is None else check("Cord length SW", SW, "m", None, inf, True)
    return P_si, L_si, W_si, D_si, SW_si


def round_si(x: float) -> float:
    """An SI value from a box, to 12 digits (2.5 bar is 250000 Pa, as the box holds it)."""
    return float(f"{x:.12g}")


class SidewallTab(pn.viewable.Viewer):
    """Sidewall designer (thesis 2.1) over the sidebar's pressure.

    Public surface: the input boxes (``L_input``, ``W_input``, ``P_input``, ``D_input``,
    ``SW_input``), ``with_k_theta`` (the checkbox), ``request()``, ``apply()``; ``summary``
    (the :class:`SidewallSummary` shown) and ``compute_count``. ``shown`` is set by the page
    while the tab is selected (it follows the sidebar only then, and catches up when shown).
    """

    shown = param.Boolean(default=True, doc="Whether the tab is on screen.")

    def __init__(self, source: DesignSource, **params: Any) -> None:
        super().__init__(**params)
        self.source = source
        self.summary: SidewallSummary | None = None
        self.compute_count = 0
        self._shown_key: tuple | None = None
        self.units = source.units
        self.figs = SidewallFigures(self.units)
        try:
            P = source.current_params().P  # no solve: the tab opens at once
        except ValueError:
            P = 2e5
        self._sidebar_P = P
        self._build_widgets(P)
        source.on_design(self._on_design)
        source.on_units(self.set_units)

    # ------------------------------------------------------------------------------ widgets
    def _build_widgets(self, P: float) -> None:
        self.boxes: dict[str, UnitInput] = {}
        templates = {name: (label, si, eng) for name, label, si, eng in _BOXES}

        def box(name: str, value: float | None, css: str, **kw: Any) -> pn.widgets.FloatInput:
            label, si, eng = templates[name]
            b = UnitInput(
                label,
                si,
                value,
                self.units,
                si=eng,
                on_change=self._on_widget,
                width=150,
                css_classes=[css],
                **kw,
            )
            self.boxes[name] = b
            return b.widget

        self.L_input = box(
            "L_input",
            L_REFERENCE,
            "sw-L",
            step=1.0,
        )
        self.W_input = box(
            "W_input",
            W_REFERENCE,
            "sw-W",
            step=1.0,
        )
        self.P_input = box(
            "P_input",
            P,
            "sw-P",
            step=0.1,
            description="Inflation pressure; follows the sidebar's P (type another to explore; "
            "the next change of the sidebar's P sets it again).",
        )
        self.D_input = box(
            "D_input",
            0.0,
            "sw-D",
            step=10.0,
        )
        self.SW_input = box(
            "SW_input",
            None,
            "sw-SW",
            placeholder="empty: = L",
            description="Distance between a cord's ends, for C = F_p/(P·SW) (2.1.21); "
            "default the chord L.",
        )
        self._describe()
        self.with_k_theta = pn.widgets.Checkbox(
            label="also K_θ = C·P + D", value=False, css_classes=["sw-with-k"], margin=(28, 10)
        )
        self.apply_button = pn.widgets.Button(
            label="Apply to the sliders",
            color="success",
            width=190,
            css_classes=["sw-apply"],
            margin=(22, 10),
            description="Put K_r^T, K_r^C, F_p (and K_θ if ticked) and this pressure into the "
            "sidebar's design.",
        )
        self.apply_button.on_click(self.apply)
        self.status = message_box("sw-status")
        self.numbers = pn.pane.HTML("", width=1060, margin=(5, 10), css_classes=["sw-numbers"])
        self.apply_note = pn.pane.HTML(
            "", width=1060, margin=(0, 10), css_classes=["sw-apply-note"]
        )

    def __panel__(self):
        intro = pn.pane.Markdown(
            "Where the sidewall springs come from (thesis 2.1): the sidewall as an inflated "
            "inextensible membrane — a circular arc of chord L and sagitta W — pulls on the "
            "belt with a load that depends on how far the belt moves from its inflated "
            "position; a continuous bilinear spring (K_r^T, K_r^C about F_p) is fitted to it, "
            "and the cord tension tilted by a belt rotation gives K_θ = C·P + D. These are "
            "the *membrane* values: Table 3.1's sidewall values are effective parameters of "
            "the corrected model fitted to measured curves (model notes §9), and with these "
            "the model's tire is stiffer.",
            width=1060,
            margin=(5, 10),
        )
        return pn.Column(
            intro,
            pn.Row(
                self.L_input,
                self.W_input,
                self.P_input,
                self.D_input,
                self.SW_input,
                margin=(0, 5),
            ),
            self.status,
            pn.Row(*(pn.pane.Bokeh(f, margin=(5, 10)) for f in self.figs.figs)),
            self.numbers,
            pn.Row(self.apply_button, self.with_k_theta, margin=(0, 5)),
            self.apply_note,
            margin=0,
            css_classes=["sidewall-tab"],
        )

    # ------------------------------------------------------------------------------ events
    def _on_design(self, design: Design) -> None:
        P = design.params.P
        if P != self._sidebar_P:  # follow the sidebar's pressure
            self._sidebar_P = P
            self.boxes["P_input"].set_si(P)  # recomputes

    def _describe(self) -> None:
        """The tooltips that give numbers, in the units shown."""
        L, P = unit("m", self.units), unit("Pa", self.units)
        self.L_input.description = (
            "Straight distance from bead to belt of the inflated sidewall (Fig. 2.1); the "
            f"thesis's reference tire: {L.text(L_REFERENCE)}."
        )
        self.W_input.description = (
            "Axial bulge of the inflated sidewall from its chord (Fig. 2.1); reference: "
            f"{L.text(W_REFERENCE)}. W = L/2 is a half circle."
        )
        self.D_input.description = (
            "K_θ = C·P + D (2.1.20): the membrane gives C·P; D is the rubber between the cords "
            f"(at {P.text(2e5)} about half of K_θ, thesis 2.1.2)."
        )

    def set_units(self, units: str) -> None:
        """Show the boxes, figures and numbers in ``units``; nothing is recomputed."""
        self.units = units
        with pn.io.hold():
            self._describe()
            for b in self.boxes.values():
                b.set_system(units)
            self.figs.set_units(units)
            if self.summary is not None:
                self.numbers.object = _numbers_html(self.summary, units)
            if self.status.visible:  # the message again, in these units
                self._shown_key = None
                self.request()

    def _on_widget(self, event=None) -> None:
        self.request()

    @param.depends("shown", watch=True)
    def _on_shown_changed(self) -> None:
        if self.shown:
            self.request()

    # ------------------------------------------------------------------------------ work
    def _inputs(self) -> tuple[float, float, float, float, float | None]:
        """The inputs [SI] as the boxes hold them (exactly, whatever the units shown), once
        :func:`tab_inputs` has checked what the boxes show."""
        tab_inputs(*(self.boxes[name].display_value for name, *_ in _BOXES), units=self.units)
        b = {name: box.si_value for name, box in self.boxes.items()}
        return b["P_input"], b["L_input"], b["W_input"], b["D_input"], b["SW_input"]

    def request(self) -> None:
        """Recompute for the current inputs (while shown), unless they are already shown."""
        if not self.shown:
            return
        try:
            key = self._inputs()
            if key == self._shown_key:
                return
            s = sidewall_summary(*key[:4], SW=key[4])
        except ValueError as e:
            self._show_error(f"Invalid input: {e}")
            return
        with pn.io.hold():
            self.figs.update(s)
            self.numbers.object = _numbers_html(s, self.units)
            self.status.visible = False
            self.summary = s
            self._shown_key = key
            self.compute_count += 1

    def apply(self, event=None) -> None:
        """Put the fitted sidewall into the sidebar (the "Apply to the sliders" button)."""
        s = self.summary
        if s is None:
            return
        try:
            base = self.source.current_params()
        except ValueError as e:
            self._show_error(
                f"The sidebar's inputs are invalid, nothing applied: {error_text(e, self.units)}"
            )
            return
        values = {"P": s.P, "K_rT": s.K_rT, "K_rC": s.K_rC, "F_p": s.F_p}
        if self.with_k_theta.value:
            values["K_theta"] = s.K_theta
        try:
            params = base.replace(**values)
        except ValueError as e:
            self._show_error(
                f"Cannot apply these values to the sidebar's design: {error_text(e, self.units)}"
            )
            return
        self.status.visible = False
        self._sidebar_P = s.P
        self.source.apply_params(params)
        names = ", ".join(["K_r^T", "K_r^C", "F_p"] + (["K_θ"] if "K_theta" in values else []))
        self.apply_note.object = (
            f"Applied {names} and P = {unit('Pa', self.units).text(s.P)} to the sidebar (see the "
            "Design tab). "
            "These membrane values make a stiffer tire than Table 3.1's effective ones "
            "(model notes §9)."
        )

    def _show_error(self, text: str) -> None:
        self.status.object = text + " — the plots still show the last valid sidewall."
        self.status.visible = True


def _numbers_html(s: SidewallSummary, units: str = "si") -> str:
    L = unit("m", units)
    K = unit("Pa", units, "kPa")  # stiffnesses per unit area: kPa in SI, psi in US
    F = unit("N/m", units, "kN/m")  # load per unit length: kN/m in SI, lbf/in in US

    def row(key: str, symbol: str, value: float, u, what: str) -> str:
        shown, label = (value, "-") if u is None else (u.to_display(value), u.label)
        return (
            f"<tr><td>{symbol}</td><td data-q='{key}' style='text-align:right'>"
            f"<b>{shown:.5g}</b></td><td data-q='{key}_unit'>{label}</td>"
            f"<td style='color:#555'>{what}</td></tr>"
        )

    def mm(x: float, sign: str = "") -> str:
        return f"{L.to_display(x):{sign}.4g}"

    lo, hi = s.fit_range
    slo, shi = s.shape_range
    rel = (
        f" ({100 * s.relative_rms_error:.3g} % RMS, {100 * s.relative_max_error:.3g} % largest, "
        "of the largest load)"
        if math.isfinite(s.relative_rms_error)
        else ""
    )
    warn = "".join(f"<div style='color:#a00'>warning: {literal(w)}</div>" for w in s.warnings)
    style = "border-collapse:collapse;font-size:13px"
    return (
        f"<table style='{style}' cellpadding='3'>"
        + row("K_rT", "K_r^T", s.K_rT, K, "bilinear fit, tension (Δ > 0)")
        + row("K_rC", "K_r^C", s.K_rC, K, "bilinear fit, compression (Δ < 0)")
        + row(
            "F_p",
            "F_p",
            s.F_p,
            F,
            "membrane load at the inflated position, P(L² − 4W²)/(8W)",
        )
        + row("C", "C", s.C, None, f"F_p/(P·SW), SW = {mm(s.SW)} {L.label} (2.1.21)")
        + row(
            "K_theta",
            "K_θ",
            s.K_theta,
            K,
            f"C·P + D with D = {K.to_display(s.D):.4g} {K.label} (2.1.20)",
        )
        + "</table>"
        + f"<div style='font-size:13px;margin-top:4px'>Fit error over "
        f"{mm(lo, '+')} … {mm(hi, '+')} {L.label}: RMS <b data-q='rms'>"
        f"{F.to_display(s.rms_error):.4g}</b> {F.label}, largest "
        f"{F.to_display(s.max_error):.4g} {F.label}{rel}.</div>"
        f"<div style='font-size:13px'>Valid: the membrane has a shape for "
        f"{mm(slo, '+')} &lt; Δ &lt; {mm(shi, '+')} {L.label} (cords straight at the upper "
        f"end); zero load at Δ = {mm(s.zero_load_displacement, '+')} {L.label} (a half "
        f"circle); the bilinear law is fitted over the range above; K_θ needs u_θ0 ≪ SW. "
        f"Sidewall arc: radius {mm(s.R0)} {L.label}, angle {math.degrees(s.theta0):.4g}°, cord "
        f"length {mm(s.arc_length)} {L.label}. One membrane of (2.1.7), as the thesis lumps it."
        "</div>" + warn
    )
