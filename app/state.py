"""The dashboard's state: the sidebar's design as :mod:`param` parameters.

The ten model inputs are declared from the core's :class:`~tire2d_core.model.params.ParamSpec`
metadata (name, range, label, unit and description are never retyped here), plus the contact
half-angle θ_L [deg] or, instead of it, a prescribed load [N] or deflection [m]
(:attr:`DesignState.prescribe`), the model options, the display magnification, the display
units and the preset, and the belt's mass ρA, ρI (the Modes tab's inputs, issue 23; a preset
loads its :func:`~tire2d_core.dynamics.mass_preset`). Values are SI, as in
:class:`~tire2d_core.TireParams`, whatever the display units. Widgets are made from these
parameters and the dashboard watches them; tabs use the :class:`~app.design.DesignSource` methods.

The ranges are ``softbounds`` (slider ends), not hard bounds: the state holds whatever the user
typed, out of range included, so that the core's validation (:class:`~tire2d_core.TireParams`)
reports it in its own words and the page keeps the last valid design.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import param

from tire2d_core.dynamics.mass import mass_preset
from tire2d_core.errors import InputError
from tire2d_core.model.params import (
    DEFLECTION_SPEC,
    LOAD_SPEC,
    PRESET_TITLES,
    PRESETS,
    RHO_A_SPEC,
    RHO_I_SPEC,
    THETA_L_MAX_DEG,
    THETA_L_SPEC,
    ParamSpec,
    TireParams,
    parameter_specs,
)

from .design import Design, DesignRequest, m_choices
from .plots.design import MAGNIFICATIONS
from .units import UNIT_SYSTEMS

__all__ = [
    "DesignState",
    "ModelInputs",
    "DEFAULT_PRESET",
    "DEFAULTS",
    "SIDEWALL_LAWS",
    "THETA_L_MIN_DEG",
    "THETA_L_MAX_DEG",
    "CONVERGED",
    "PRESCRIBED_INPUTS",
]

#: Smallest θ_L the dashboard offers [deg] (the load curves start there).
THETA_L_MIN_DEG = 0.5
#: Value of :attr:`DesignState.m` for the converged (exact) series.
CONVERGED = "converged"
#: What the sidebar prescribes (label -> key; the key is the URL's ``prescribe=`` value): the
#: thesis's contact half-angle, or the load or deflection an engineer knows.
PRESCRIBED_INPUTS = {
    "angle θ_L": "theta_L",
    "deflection D": "deflection",
    "load F": "load",
}
SIDEWALL_LAWS = {
    "true bilinear law (default)": "bilinear",
    "thesis three-region law": "three-region",
}
DEFAULT_PRESET = "thesis-2bar"
DEFAULTS: dict[str, Any] = {
    "theta_L_deg": 10.0,
    "m": None,
    "corrected": True,
    "sidewall_law": "bilinear",
    "mag": 1,
    "preset": DEFAULT_PRESET,
    "prescribe": "theta_L",
    "load": 4000.0,
    "deflection": 0.02,
    "units": "si",
}
#: Names of the ten model inputs (the TireParams fields, in declaration order).
INPUT_NAMES: tuple[str, ...] = tuple(s.name for s in parameter_specs())


def _input(spec: ParamSpec, default: float) -> param.Number:
    unit = f" [{spec.unit}]" if spec.unit else ""
    return param.Number(
        default=default,
        softbounds=(spec.minimum, spec.maximum),
        label=f"{spec.label} ({spec.symbol}){unit}",
        doc=spec.description,
    )


#: The ten model inputs as parameters [SI], defaults from the default preset.
ModelInputs = param.parameterized_class(
    "ModelInputs",
    {s.name: _input(s, getattr(PRESETS[DEFAULT_PRESET], s.name)) for s in parameter_specs()},
)


class DesignState(ModelInputs):
    """The sidebar's design. ``state.EI = 12.0`` (SI) redraws the dashboard that owns it."""

    rho_A = _input(RHO_A_SPEC, mass_preset(DEFAULT_PRESET).rho_A)
    rho_I = _input(RHO_I_SPEC, mass_preset(DEFAULT_PRESET).rho_I)

    theta_L_deg = param.Number(
        default=DEFAULTS["theta_L_deg"],
        softbounds=(THETA_L_MIN_DEG, THETA_L_MAX_DEG),
        label=f"{THETA_L_SPEC.label} ({THETA_L_SPEC.symbol}) [{THETA_L_SPEC.display_unit}]",
        doc=THETA_L_SPEC.description,
    )
    m = param.Selector(
        objects={
            "converged (exact, m → ∞)": CONVERGED,
            **{f"m = {k} ({k + 1} pressure terms)": k for k in m_choices()},
        },
        default=CONVERGED,
        label="Contact-pressure series terms m",
        doc="The thesis writes the contact pressure as a cosine series with m + 1 terms; "
        "'converged' is its exact limit.",
    )  # "converged" rather than None: a Panel Select renders a None value as no selection
    corrected = param.Boolean(
        default=DEFAULTS["corrected"],
        label="P* correction (thesis §2.6)",
        doc="Whether the solution includes the thesis's P* correction (off: the linear model).",
    )
    sidewall_law = param.Selector(
        objects=SIDEWALL_LAWS,
        default=DEFAULTS["sidewall_law"],
        label="Sidewall law",
        doc="Bilinear: K_r^C or K_r^T wherever the belt is inside or outside its inflated "
        "radius. Three-region: the thesis's single switch at θ_S.",
    )
    mag = param.Selector(
        objects={("×1 (true scale)" if k == 1 else f"×{k}"): k for k in MAGNIFICATIONS},
        default=DEFAULTS["mag"],
        label="Display magnification of the displacements",
        doc="Multiplies the belt displacements in the deformed-shape plot only.",
    )
    preset = param.Selector(
        objects={title: key for key, title in PRESET_TITLES.items()},
        default=DEFAULT_PRESET,
        label="Preset (thesis parameter sets)",
        doc="Load one of the thesis's parameter sets (Tables 3.1 and 3.2).",
    )
    prescribe = param.Selector(
        objects=PRESCRIBED_INPUTS,
        default=DEFAULTS["prescribe"],
        label="Prescribed input",
        doc="What the design is solved for: the thesis prescribes θ_L; prescribe the load or "
        "the deflection instead and the θ_L that gives it is solved for.",
    )
    load = param.Number(
        default=DEFAULTS["load"],
        softbounds=(LOAD_SPEC.minimum, LOAD_SPEC.maximum),
        label=f"{LOAD_SPEC.label} ({LOAD_SPEC.symbol}) [{LOAD_SPEC.unit}]",
        doc=LOAD_SPEC.description,
    )
    deflection = param.Number(
        default=DEFAULTS["deflection"],
        softbounds=(DEFLECTION_SPEC.minimum, DEFLECTION_SPEC.maximum),
        label=f"{DEFLECTION_SPEC.label} ({DEFLECTION_SPEC.symbol}) [{DEFLECTION_SPEC.unit}]",
        doc=DEFLECTION_SPEC.description,
    )
    units = param.Selector(
        objects=UNIT_SYSTEMS,
        default=DEFAULTS["units"],
        label="Units",
        doc="Units of every number shown (the state, the core and the JSON download stay SI).",
    )
    last_design = param.ClassSelector(
        class_=Design,
        default=None,
        allow_None=True,
        constant=True,
        precedence=-1,
        doc="The last design solved and shown (set by the dashboard after each redraw).",
    )

    #: the parameters that change what is computed or shown (the preset loads inputs; the
    #: dashboard watches ``prescribe``, which carries the current value over, and ``units``,
    #: which changes only what is shown, on their own)
    DESIGN_PARAMETERS = (
        *INPUT_NAMES,
        "theta_L_deg",
        "load",
        "deflection",
        "m",
        "corrected",
        "sidewall_law",
        "mag",
    )

    #: the belt's mass (the Modes tab watches these; the static design does not use them)
    MASS_PARAMETERS = ("rho_A", "rho_I")

    @param.depends("preset", watch=True)
    def _load_preset(self) -> None:
        self.param.update(**PRESETS[self.preset].to_dict(), **mass_preset(self.preset).to_dict())

    # ------------------------------------------------------------------------------ reading
    def si_values(self) -> dict[str, float]:
        """The ten model inputs by name [SI] (as typed: possibly invalid)."""
        return {n: getattr(self, n) for n in INPUT_NAMES}

    def mass_values(self) -> dict[str, float]:
        """``{"rho_A": [kg/m], "rho_I": [kg·m]}`` as typed (possibly invalid)."""
        return {n: getattr(self, n) for n in self.MASS_PARAMETERS}

    @property
    def series_m(self) -> int | None:
        """:attr:`m` as the solver takes it (None: converged)."""
        return None if self.m == CONVERGED else int(self.m)

    def current_params(self) -> TireParams:
        """The ten model inputs as :class:`~tire2d_core.TireParams` (cheap: no solve); raises
        ValueError naming a bad input."""
        return TireParams(**self.si_values())

    def design_request(self) -> DesignRequest:
        """What the state asks for, before any solve (cheap); raises ValueError naming a bad
        input or a θ_L out of range."""
        params = self.current_params()
        if self.prescribe != "theta_L":
            value = getattr(self, self.prescribe)
        else:
            value = self.theta_L_deg
            if not (math.isfinite(value) and THETA_L_MIN_DEG <= value <= THETA_L_MAX_DEG):
                raise InputError(
                    f"θ_L = {value:g}° is out of range; allowed range "
                    f"[{THETA_L_MIN_DEG:g}, {THETA_L_MAX_DEG:g}] deg"
                )
            value = float(value)
        return DesignRequest(
            params, self.prescribe, value, self.series_m, self.corrected, self.sidewall_law
        )

    def current_design(self) -> Design:
        """The design the state describes; raises ValueError naming a bad input (or a load or
        deflection out of reach, naming the reachable range). Under a prescribed load or
        deflection this solves for θ_L (seconds for some designs): a page's callbacks use
        :meth:`current_params` or :meth:`design_request` and solve in a worker (issue 22)."""
        design = self.design_request().design()
        assert design is not None
        return design

    # ------------------------------------------------------------------------------ writing
    def apply_params(self, params: TireParams) -> None:
        """Put a whole parameter set into the sidebar (e.g. fitted values): one update."""
        self.param.update(**params.to_dict())

    def reset(self) -> None:
        """Back to the selected preset (its belt mass too), θ_L = 10° prescribed, converged
        series, ×1 (one update; the units stay)."""
        self.param.update(
            **PRESETS[self.preset].to_dict(),
            **mass_preset(self.preset).to_dict(),
            prescribe=DEFAULTS["prescribe"],
            theta_L_deg=DEFAULTS["theta_L_deg"],
            m=CONVERGED,
            corrected=DEFAULTS["corrected"],
            sidewall_law=DEFAULTS["sidewall_law"],
            mag=DEFAULTS["mag"],
        )

    def set_last_design(self, design: Design) -> None:
        """Called by the dashboard after a successful redraw; tells :meth:`on_design`'s
        subscribers."""
        with param.edit_constant(self):
            self.last_design = design

    def on_design(self, callback: Callable[[Design], None]) -> None:
        """Call ``callback(design)`` after every successful redraw of the sidebar's design."""
        self.param.watch(lambda event: callback(event.new), "last_design")

    def on_units(self, callback: Callable[[str], None]) -> None:
        """Call ``callback(units)`` when the display units change ("si" or "us")."""
        self.param.watch(lambda event: callback(event.new), "units")
