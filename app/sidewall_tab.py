"""The "Sidewall" tab: the model's sidewall parameters from the inflated sidewall's shape
(thesis 2.1).

The sidewall's chord L and sagitta W (default the thesis's reference, 90 mm and 20 mm), the
pressure (it follows the sidebar's P), the structural part D of K_θ and the cord length SW
are the inputs; the tab draws the inflated and deformed sidewall (Fig. 2.1), the tilted cord
of a rotated belt (Fig. 2.3) and the membrane's radial load against the displacement with its
bilinear fit (Fig. 2.2), and gives K_r^T, K_r^C, F_p, K_θ = C·P + D, the fit's error and its
range. "Apply to the sliders" puts K_r^T, K_r^C, F_p (and K_θ, if ticked) and the pressure
into the sidebar. Everything is computed in the page's own tick (a few ms: no worker thread).
"""

from __future__ import annotations

import math
from typing import Any

import panel as pn
import param

from tire2d_core.errors import InputError
from tire2d_core.sidewall import L_REFERENCE, W_REFERENCE, SidewallSummary, sidewall_summary

from .design import Design, DesignSource
from .sidewall_plots import SidewallFigures
from .text import TextAlert, literal

__all__ = ["SidewallTab", "tab_inputs"]

_MAX_PRESSURE_BAR = 10.0  # TireParams.P ≤ 1e6 Pa


def tab_inputs(
    L_mm: float | None,
    W_mm: float | None,
    P_bar: float | None,
    D_kPa: float | None,
    SW_mm: float | None,
) -> tuple[float, float, float, float, float | None]:
    """(P [Pa], L [m], W [m], D [Pa], SW [m] or None) from the boxes; InputError naming the
    box and its allowed range otherwise."""

    def check(label: str, x: float | None, lo: float, hi: float, unit: str, strict: bool):
        ok = x is not None and math.isfinite(x) and (x > lo if strict else x >= lo) and x <= hi
        if not ok:
            top = f" … {hi:g}" if math.isfinite(hi) else ""
            rng = f"{'>' if strict else '≥'} {lo:g}" if not top else f"{lo:g}{top}"
            raise InputError(f"{label} = {x} {unit} is out of range; allowed: {rng} {unit}")
        return float(x)

    inf = math.inf
    L = check("Chord L", L_mm, 0.0, inf, "mm", True) * 1e-3
    W = check("Sagitta W", W_mm, 0.0, inf, "mm", True) * 1e-3
    P = check("Pressure P", P_bar, 0.0, _MAX_PRESSURE_BAR, "bar", False) * 1e5
    D = check("Structural part D of K_θ", D_kPa, 0.0, inf, "kPa", False) * 1e3
    SW = None if SW_mm is None else check("Cord length SW", SW_mm, 0.0, inf, "mm", True) * 1e-3
    return P, L, W, D, SW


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
        self.figs = SidewallFigures()
        try:
            P_bar = source.current_design().params.P / 1e5
        except ValueError:
            P_bar = 2.0
        self._sidebar_P_bar = P_bar
        self._build_widgets(P_bar)
        source.on_design(self._on_design)

    # ------------------------------------------------------------------------------ widgets
    def _build_widgets(self, P_bar: float) -> None:
        def box(label: str, value: float | None, css: str, **kw: Any) -> pn.widgets.FloatInput:
            w = pn.widgets.FloatInput(label=label, value=value, width=150, css_classes=[css], **kw)
            w.param.watch(self._on_widget, "value")
            return w

        self.L_input = box(
            "Chord L [mm]",
            L_REFERENCE * 1e3,
            "sw-L",
            step=1.0,
            description="Straight distance from bead to belt of the inflated sidewall (Fig. "
            "2.1); the thesis's reference tire: 90 mm.",
        )
        self.W_input = box(
            "Sagitta W [mm]",
            W_REFERENCE * 1e3,
            "sw-W",
            step=1.0,
            description="Axial bulge of the inflated sidewall from its chord (Fig. 2.1); "
            "reference: 20 mm. W = L/2 is a half circle.",
        )
        self.P_input = box(
            "Pressure P [bar]",
            P_bar,
            "sw-P",
            step=0.1,
            description="Inflation pressure; follows the sidebar's P (type another to explore; "
            "the next change of the sidebar's P sets it again).",
        )
        self.D_input = box(
            "Structural K_θ part D [kPa]",
            0.0,
            "sw-D",
            step=10.0,
            description="K_θ = C·P + D (2.1.20): the membrane gives C·P; D is the rubber "
            "between the cords (at 2 bar about half of K_θ, thesis 2.1.2).",
        )
        self.SW_input = box(
            "Cord length SW [mm]",
            None,
            "sw-SW",
            placeholder="empty: = L",
            description="Distance between a cord's ends, for C = F_p/(P·SW) (2.1.21); "
            "default the chord L.",
        )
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
        self.status = TextAlert(
            "",
            alert_type="danger",
            visible=False,
            width=1060,
            margin=(5, 10),
            css_classes=["sw-status"],
        )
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
        P_bar = design.params.P / 1e5
        if P_bar != self._sidebar_P_bar:  # follow the sidebar's pressure
            self._sidebar_P_bar = P_bar
            self.P_input.value = P_bar  # its watcher recomputes

    def _on_widget(self, event=None) -> None:
        self.request()

    @param.depends("shown", watch=True)
    def _on_shown_changed(self) -> None:
        if self.shown:
            self.request()

    # ------------------------------------------------------------------------------ work
    def _inputs(self) -> tuple[float, float, float, float, float | None]:
        return tab_inputs(
            self.L_input.value,
            self.W_input.value,
            self.P_input.value,
            self.D_input.value,
            self.SW_input.value,
        )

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
            self.numbers.object = _numbers_html(s)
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
            base = self.source.current_design().params
        except ValueError as e:
            self._show_error(f"The sidebar's design is invalid, nothing applied: {e}")
            return
        values = {"P": s.P, "K_rT": s.K_rT, "K_rC": s.K_rC, "F_p": s.F_p}
        if self.with_k_theta.value:
            values["K_theta"] = s.K_theta
        try:
            params = base.replace(**values)
        except ValueError as e:
            self._show_error(f"Cannot apply these values to the sidebar's design: {e}")
            return
        self.status.visible = False
        self._sidebar_P_bar = s.P / 1e5
        self.source.apply_params(params)
        names = ", ".join(["K_r^T", "K_r^C", "F_p"] + (["K_θ"] if "K_theta" in values else []))
        self.apply_note.object = (
            f"Applied {names} and P = {s.P * 1e-5:g} bar to the sidebar (see the Design tab). "
            "These membrane values make a stiffer tire than Table 3.1's effective ones "
            "(model notes §9)."
        )

    def _show_error(self, text: str) -> None:
        self.status.object = text + " — the plots still show the last valid sidewall."
        self.status.visible = True


def _numbers_html(s: SidewallSummary) -> str:
    def row(key: str, symbol: str, value: float, unit: str, what: str) -> str:
        return (
            f"<tr><td>{symbol}</td><td data-q='{key}' style='text-align:right'>"
            f"<b>{value:.5g}</b></td><td>{unit}</td><td style='color:#555'>{what}</td></tr>"
        )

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
        + row("K_rT", "K_r^T", s.K_rT * 1e-3, "kPa", "bilinear fit, tension (Δ > 0)")
        + row("K_rC", "K_r^C", s.K_rC * 1e-3, "kPa", "bilinear fit, compression (Δ < 0)")
        + row(
            "F_p",
            "F_p",
            s.F_p * 1e-3,
            "kN/m",
            "membrane load at the inflated position, P(L² − 4W²)/(8W)",
        )
        + row("C", "C", s.C, "-", f"F_p/(P·SW), SW = {s.SW * 1e3:.4g} mm (2.1.21)")
        + row(
            "K_theta",
            "K_θ",
            s.K_theta * 1e-3,
            "kPa",
            f"C·P + D with D = {s.D * 1e-3:.4g} kPa (2.1.20)",
        )
        + "</table>"
        + f"<div style='font-size:13px;margin-top:4px'>Fit error over "
        f"{lo * 1e3:+.4g} … {hi * 1e3:+.4g} mm: RMS <b data-q='rms'>{s.rms_error * 1e-3:.4g}"
        f"</b> kN/m, largest {s.max_error * 1e-3:.4g} kN/m{rel}.</div>"
        f"<div style='font-size:13px'>Valid: the membrane has a shape for "
        f"{slo * 1e3:+.4g} &lt; Δ &lt; {shi * 1e3:+.4g} mm (cords straight at the upper end); "
        f"zero load at Δ = {s.zero_load_displacement * 1e3:+.4g} mm (a half circle); the "
        f"bilinear law is fitted over the range above; K_θ needs u_θ0 ≪ SW. Sidewall arc: "
        f"radius {s.R0 * 1e3:.4g} mm, angle {math.degrees(s.theta0):.4g}°, cord length "
        f"{s.arc_length * 1e3:.4g} mm. One membrane of (2.1.7), as the thesis lumps it.</div>"
        + warn
    )
