"""The sidebar: preset, units, the prescribed input (θ_L, a load or a deflection), Play θ_L, the
ten inputs' sliders and the model options, all made from :class:`~app.state.DesignState`'s
parameters (a widget sets the state; the Design tab redraws from the state).

It holds the "Pin this design" button too (next to Reset); the Design tab says what it does.

Every control is a bare Bokeh widget (:mod:`app.page.bound`, :class:`ParamControl`), and the
sidebar is one Bokeh column in one Panel pane: made with a prebuilt set, it costs a page
almost nothing when it is sent (issue 24).
"""

from __future__ import annotations

import math
from typing import Any

import panel as pn
from bokeh.models import Button, Column, Div, Row

from tire2d_core.model.params import DEFLECTION_SPEC, LOAD_SPEC, THETA_L_SPEC, parameter_specs

from ..plots.design import MAX_PINS
from ..state import THETA_L_MIN_DEG, DesignState
from ..units import number_text, spec_unit, unit
from . import bound
from .controls import ParamControl, round_sig
from .player import ThetaPlayer

__all__ = ["Sidebar", "SIDEBAR_WIDTH"]

SIDEBAR_WIDTH = 330


class Sidebar(pn.viewable.Viewer):
    """The controls of the design, over every tab. ``controls`` are the inputs' sliders by
    name, ``prescribed_controls`` those of θ_L, the load and the deflection by
    :attr:`DesignState.prescribe` key (the load's and the deflection's made when first
    chosen)."""

    def __init__(self, state: DesignState, **params: Any) -> None:
        super().__init__(**params)
        self.state = st = state
        self._specs = parameter_specs()
        self._units = st.units  # those the controls show
        w = SIDEBAR_WIDTH - 20
        self.preset_select = bound.select(st, "preset", width=w, css_classes=["preset-select"])
        self.reset_button = Button(
            label="Reset to preset",
            button_type="default",
            width=w // 2 - 5,
            margin=bound.WIDGET_MARGIN,
            css_classes=["reset-button"],
        )
        self.reset_button.on_click(lambda event: st.reset())
        self.units_select = bound.radio_buttons(
            st, "units", width=w, css_classes=["units-select"], button_type="default"
        )
        self.controls = {
            spec.name: ParamControl(spec, st, unit=spec_unit(spec, st.units), width=w)
            for spec in self._specs
        }
        self.theta_control = ParamControl(
            THETA_L_SPEC,
            st,
            "theta_L_deg",
            from_state=math.radians,
            to_state=lambda rad: round_sig(math.degrees(rad), 10),
            minimum=math.radians(THETA_L_MIN_DEG),
            unit=unit("rad", st.units),
            width=w,
        )
        self.prescribed_controls = {"theta_L": self.theta_control}
        self._prescribed_box = Column(children=[self.theta_control.panel], margin=0)
        self.prescribe_select = bound.radio_buttons(
            st, "prescribe", width=w, css_classes=["prescribe-select"], button_type="default"
        )
        self.reach_note = Div(
            text="", width=w, margin=(0, 5), css_classes=["reach-note"], visible=False
        )
        self.show_prescribed()
        self.player = ThetaPlayer(st, width=w)
        self.mag_select = bound.select(st, "mag", width=w, css_classes=["mag-select"])
        self.m_select = bound.select(st, "m", width=w, css_classes=["m-select"])
        self.corrected_box = bound.checkbox(st, "corrected", css_classes=["corrected-box"])
        self.law_select = bound.select(st, "sidewall_law", width=w, css_classes=["law-select"])
        self.pin_button = Button(
            label="Pin this design",
            button_type="primary",
            width=w // 2 - 5,
            margin=bound.WIDGET_MARGIN,
            css_classes=["pin-button"],
            stylesheets=[bound.PRIMARY_CSS],
        )

    def __panel__(self):
        if getattr(self, "_layout", None) is not None:
            return self._layout
        w = SIDEBAR_WIDTH - 20
        head = lambda text: Div(  # noqa: E731
            text=f"<div style='font-weight:600;font-size:13px;margin-top:6px;color:#333'>{text}"
            "</div>",
            margin=(2, 5),
            width=w,
        )
        stiff = [
            self.controls[n].panel for n in ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p")
        ]
        rest = [self.controls[n].panel for n in ("P", "R", "b")]
        #: the sidebar's Bokeh column (its CSS classes and stylesheets are the sidebar's)
        self.column = Column(
            children=[
                self.preset_select,
                Row(children=[self.reset_button, self.pin_button], margin=0),
                head("Units"),
                self.units_select,
                head("Prescribed input (θ_L, or the deflection or load you know)"),
                self.prescribe_select,
                self._prescribed_box,
                self.reach_note,
                self.player.column,
                head("Belt and sidewall stiffnesses"),
                *stiff,
                head("Pressure and size"),
                *rest,
                head("Model and display"),
                self.m_select,
                self.corrected_box,
                self.law_select,
                self.mag_select,
            ],
            width=SIDEBAR_WIDTH,
            styles={"background": "#f6f7f9", "border-radius": "6px"},
            margin=(5, 5),
            css_classes=["sidebar"],
        )
        self._layout = pn.pane.Bokeh(self.column)
        return self._layout

    def slider_names(self) -> dict[str, str]:
        """Accessible name of each slider, by its CSS class."""
        return {
            f"slider-{ctl.spec.name}": f"{ctl.spec.label} ({ctl.spec.symbol})"
            for ctl in (*self.controls.values(), self.theta_control)
        }

    def help_texts(self) -> dict[str, tuple[str, str]]:
        """The sidebar's help texts (:class:`app.page.help.PageHelp`): the number boxes' (in
        the units shown), the buttons' and the choices' (their parameters' docs)."""
        st = self.state.param
        texts = {
            f"input-{ctl.spec.name}": (f"{ctl.spec.label} ({ctl.spec.symbol})", ctl.help_text)
            for ctl in (*self.controls.values(), *self.prescribed_controls.values())
        }
        texts["reset-button"] = (
            "Reset to preset",
            "Back to the selected preset, θ_L = 10°, converged series.",
        )
        texts["pin-button"] = (
            "Pin this design",
            f"Keep the current design's curves for comparison (up to {MAX_PINS}).",
        )
        for key, name in (
            ("preset-select", "preset"),
            ("units-select", "units"),
            ("prescribe-select", "prescribe"),
            ("m-select", "m"),
            ("law-select", "sidewall_law"),
            ("mag-select", "mag"),
        ):
            texts[key] = (st[name].label, st[name].doc)
        return texts

    def show_prescribed(self) -> None:
        """Show the control of the prescribed input (made when first chosen), hide the others."""
        key = self.state.prescribe
        if key not in self.prescribed_controls:
            spec, si_unit = (LOAD_SPEC, "N") if key == "load" else (DEFLECTION_SPEC, "m")
            ctl = ParamControl(
                spec,
                self.state,
                key,
                unit=unit(si_unit, self.state.units),
                width=SIDEBAR_WIDTH - 20,
            )
            self.prescribed_controls[key] = ctl
            self._prescribed_box.children = [*self._prescribed_box.children, ctl.panel]
        for key, ctl in self.prescribed_controls.items():
            ctl.panel.visible = key == self.state.prescribe
        self.reach_note.visible = self.state.prescribe != "theta_L"

    def follow_state(self) -> None:
        """Show the state's units and prescribed input, after the state was set elsewhere
        than by these controls (a page's URL, read after the sidebar was made)."""
        if self.state.units != self._units:
            self.set_units(self.state.units)
        self.show_prescribed()

    def set_units(self, units: str) -> None:
        """Every control in ``units`` ("si"/"us"); the values (SI) do not change."""
        self._units = units
        for spec in self._specs:
            self.controls[spec.name].set_unit(spec_unit(spec, units))
        self.theta_control.set_unit(unit("rad", units))
        for key, si_unit in (("load", "N"), ("deflection", "m")):
            if key in self.prescribed_controls:
                self.prescribed_controls[key].set_unit(unit(si_unit, units))

    def flush(self) -> None:
        """Let every control show the state's value (see :meth:`ParamControl.flush`)."""
        for ctl in (*self.controls.values(), *self.prescribed_controls.values()):
            ctl.flush()

    def dragging(self) -> bool:
        """Whether the change being handled comes from a slider still held."""
        return any(ctl.dragging for ctl in (*self.controls.values(), self.theta_control))

    def update_reach_note(self, sol, reach: tuple[float, float] | None) -> None:
        """Under a prescribed load or deflection: the θ_L found and the range reachable,
        ``reach`` = :func:`app.design.reachable_range` of the design (computed with it)."""
        quantity = self.state.prescribe
        if quantity == "theta_L" or reach is None:
            return
        spec = LOAD_SPEC if quantity == "load" else DEFLECTION_SPEC
        u = unit(spec.unit, self.state.units)
        lo, hi = reach
        self.reach_note.text = (
            f"<div style='font-size:12px;color:#444'>θ_L = <span data-q='reach_theta'>"
            f"{sol.theta_L_deg:.4f}</span>° gives {spec.symbol} = "
            f"{number_text(u.to_display(getattr(sol, quantity)))} {u.label}. Reachable for this "
            f"design (θ_L 0.5°–30°): {number_text(u.to_display(lo))} – "
            f"{number_text(u.to_display(hi))} {u.label}</div>"
        )
