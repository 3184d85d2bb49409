"""Model inputs: one frozen dataclass, its metadata, and the presets.

Every field of :class:`TireParams` carries a :class:`ParamSpec` (label, symbol, SI unit,
engineering display unit, allowed range, description).  That metadata is the single
source of truth: validation here, the CLI's help and the dashboard's sliders are all
generated from it.  Values are SI inside the core.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from ..errors import InputError, OutOfRangeError

__all__ = [
    "ParamSpec",
    "TireParams",
    "PRESETS",
    "preset",
    "parameter_specs",
    "THETA_L_SPEC",
    "THETA_L_MAX_DEG",
    "LOAD_SPEC",
    "DEFLECTION_SPEC",
    "RHO_A_SPEC",
    "RHO_I_SPEC",
    "validate_theta_L_deg",
]


@dataclass(frozen=True)
class ParamSpec:
    """Metadata of one model input.

    Attributes
    ----------
    name : str
        Field name in :class:`TireParams` (and in JSON/CSV files).
    symbol : str
        Symbol as in the thesis (unicode).
    label : str
        Short human label.
    unit : str
        SI unit of the stored value.
    display_unit : str
        Engineering unit used at the edges (CLI tables, dashboard).
    display_scale : float
        ``display_value = SI_value * display_scale``.
    minimum, maximum : float
        Allowed range [SI], inclusive.
    log : bool
        Whether a slider over the range should be logarithmic (range spans decades).
    log_floor : float
        Smallest positive value [SI] a logarithmic slider starts at when ``minimum`` is 0;
        exact zero is still allowed (typed in).
    description : str
        One sentence saying what the parameter is physically.
    """

    name: str
    symbol: str
    label: str
    unit: str
    display_unit: str
    display_scale: float
    minimum: float
    maximum: float
    log: bool
    description: str
    log_floor: float = 0.0

    def to_display(self, value: float) -> float:
        """SI value -> engineering display value."""
        return value * self.display_scale

    def from_display(self, value: float) -> float:
        """Engineering display value -> SI value."""
        return value / self.display_scale

    def range_text(self) -> str:
        """The allowed range in SI, for error messages."""
        return f"[{self.minimum:g}, {self.maximum:g}] {self.unit}"

    def check(self, value: object) -> float:
        """``value`` as a float [SI] if it is a finite number in the range; otherwise an
        :class:`InputError` (not a number, not finite) or :class:`OutOfRangeError` naming
        the input, its value and the allowed range."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            try:
                value = float(value)
            except (TypeError, ValueError):
                raise InputError(
                    f"{self.name} must be a number in {self.unit}, got {value!r}"
                ) from None
        value = float(value)
        if not math.isfinite(value):
            raise InputError(
                f"{self.name} = {value} is not a finite number; allowed range {self.range_text()}"
            )
        if not self.minimum <= value <= self.maximum:
            raise OutOfRangeError(
                f"{self.name} = {value:g} {self.unit} is out of range; allowed range "
                f"{self.range_text()}",
                quantity=self.name,
                value=value,
                unit=self.unit,
                low=self.minimum,
                high=self.maximum,
            )
        return value


def _spec(**kw: Any) -> dict[str, ParamSpec]:
    return {"spec": ParamSpec(**kw)}


@dataclass(frozen=True)
class TireParams:
    """Inputs of the 2-D tire model (SI units). Defaults are the thesis's 2 bar set (Table 3.1).

    Hashable and immutable, so solves can be cached.  Construction validates every value;
    a non-finite or out-of-range value raises ``ValueError`` naming the parameter, the
    value and the allowed range.  Use :func:`preset` for the thesis's sets and
    :meth:`replace` to vary one value.

    Parameters
    ----------
    EA : float
        Extensional stiffness of the belt [N].
    EI : float
        Bending stiffness of the belt [N·m²].
    GA : float
        Shear stiffness of the belt [N].
    K_theta : float
        Circumferential stiffness of the sidewall (carcass) per unit belt area [Pa].
    K_rT : float
        Radial sidewall stiffness in tension (belt outside the inflated radius) [Pa].
    K_rC : float
        Radial sidewall stiffness in compression (belt inside the inflated radius) [Pa].
    F_p : float
        Sidewall pre-tension per unit circumferential length at the inflated radius [N/m];
        at most ``P*b``.
    P : float
        Inflation pressure [Pa].
    R : float
        Belt radius of the uninflated tire [m].
    b : float
        Belt width [m].
    """

    EA: float = field(
        default=1e7,
        metadata=_spec(
            name="EA",
            symbol="EA",
            label="Belt extensional stiffness",
            unit="N",
            display_unit="kN",
            display_scale=1e-3,
            minimum=1e5,
            maximum=1e8,
            log=True,
            description="Force that stretches the belt by 100 %: how hard the belt is to stretch "
            "around its circumference.",
        ),
    )
    EI: float = field(
        default=6.0,
        metadata=_spec(
            name="EI",
            symbol="EI",
            label="Belt bending stiffness",
            unit="N·m²",
            display_unit="N·m²",
            display_scale=1.0,
            minimum=0.1,
            maximum=1e3,
            log=True,
            description=(
                "Moment per unit curvature change of the belt: how hard the belt is to bend."
            ),
        ),
    )
    GA: float = field(
        default=800.0,
        metadata=_spec(
            name="GA",
            symbol="GA",
            label="Belt shear stiffness",
            unit="N",
            display_unit="kN",
            display_scale=1e-3,
            minimum=10.0,
            maximum=1e5,
            log=True,
            description="Transverse shear force per unit shear angle of the belt cross-section "
            "(Timoshenko shear stiffness).",
        ),
    )
    K_theta: float = field(
        default=6e4,
        metadata=_spec(
            name="K_theta",
            symbol="K_θ",
            label="Sidewall circumferential stiffness",
            unit="Pa",
            display_unit="kPa",
            display_scale=1e-3,
            minimum=0.0,
            maximum=1e7,
            log=True,
            log_floor=1e2,
            description="Circumferential force per unit belt area per metre of circumferential "
            "belt displacement, from the sidewall rubber and the inflated cords.",
        ),
    )
    K_rT: float = field(
        default=1e5,
        metadata=_spec(
            name="K_rT",
            symbol="K_r^T",
            label="Sidewall radial stiffness, tension",
            unit="Pa",
            display_unit="kPa",
            display_scale=1e-3,
            minimum=0.0,
            maximum=1e7,
            log=True,
            log_floor=1e2,
            description="Radial force per unit belt area per metre where the belt has moved "
            "outward from its inflated radius (sidewall cords pulled taut).",
        ),
    )
    K_rC: float = field(
        default=0.0,
        metadata=_spec(
            name="K_rC",
            symbol="K_r^C",
            label="Sidewall radial stiffness, compression",
            unit="Pa",
            display_unit="kPa",
            display_scale=1e-3,
            minimum=0.0,
            maximum=1e7,
            log=True,
            log_floor=1e2,
            description="Radial force per unit belt area per metre where the belt has moved "
            "inward from its inflated radius (sidewall bulging, cords slack).",
        ),
    )
    F_p: float = field(
        default=0.0,
        metadata=_spec(
            name="F_p",
            symbol="F_p",
            label="Sidewall pre-tension",
            unit="N/m",
            display_unit="N/m",
            display_scale=1.0,
            minimum=0.0,
            maximum=1e6,
            log=False,
            description="Inward pull of the inflated sidewall cords on the belt per unit "
            "circumferential length; it cannot exceed the pressure load P·b.",
        ),
    )
    P: float = field(
        default=2e5,
        metadata=_spec(
            name="P",
            symbol="P",
            label="Inflation pressure",
            unit="Pa",
            display_unit="bar",
            display_scale=1e-5,
            minimum=0.0,
            maximum=1e6,
            log=False,
            description="Gauge pressure of the air inside the tire (0 for a deflated or "
            "non-pneumatic tire).",
        ),
    )
    R: float = field(
        default=0.3263,
        metadata=_spec(
            name="R",
            symbol="R",
            label="Belt radius",
            unit="m",
            display_unit="mm",
            display_scale=1e3,
            minimum=0.1,
            maximum=1.5,
            log=False,
            description="Radius of the belt's mid-line in the uninflated, unloaded tire.",
        ),
    )
    b: float = field(
        default=0.1829,
        metadata=_spec(
            name="b",
            symbol="b",
            label="Belt width",
            unit="m",
            display_unit="mm",
            display_scale=1e3,
            minimum=0.02,
            maximum=1.0,
            log=False,
            description="Axial width of the belt, over which pressures act.",
        ),
    )

    def __post_init__(self) -> None:
        for spec in parameter_specs():
            object.__setattr__(self, spec.name, spec.check(getattr(self, spec.name)))
        limit = self.P * self.b
        if self.F_p > limit * (1 + 1e-12):
            why = "(the sidewall cannot pull harder than the air pushes)"
            raise OutOfRangeError(
                f"F_p = {self.F_p:g} N/m is out of range; allowed range [0, P·b] = "
                f"[0, {limit:g}] N/m for P = {self.P:g} Pa and b = {self.b:g} m " + why,
                quantity="F_p",
                value=self.F_p,
                unit="N/m",
                low=0.0,
                high=limit,
                allowed="allowed range [0, P·b] =",
                detail=why,
            )

    def replace(self, **changes: float) -> TireParams:
        """A copy with some values changed (validated), e.g. ``p.replace(GA=1600.0)``."""
        unknown = set(changes) - {s.name for s in parameter_specs()}
        if unknown:
            raise InputError(
                f"unknown parameter(s) {sorted(unknown)}; known: "
                f"{[s.name for s in parameter_specs()]}"
            )
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, float]:
        """All values by name [SI]."""
        return {s.name: getattr(self, s.name) for s in parameter_specs()}

    @classmethod
    def from_dict(cls, values: dict[str, Any], base: TireParams | None = None) -> TireParams:
        """Build from a mapping of SI values; names not given come from ``base`` (default:
        the thesis 2 bar set). Unknown names raise ``ValueError``."""
        base = base if base is not None else cls()
        return base.replace(**values)


def parameter_specs() -> tuple[ParamSpec, ...]:
    """The :class:`ParamSpec` of every :class:`TireParams` field, in declaration order."""
    return _SPECS


_SPECS: tuple[ParamSpec, ...] = tuple(f.metadata["spec"] for f in dataclasses.fields(TireParams))

#: Largest contact half-angle the solver accepts [deg]; the maximum of :data:`THETA_L_SPEC`.
THETA_L_MAX_DEG = 30.0
THETA_L_SPEC = ParamSpec(
    name="theta_L",
    symbol="θ_L",
    label="Contact half-angle",
    unit="rad",
    display_unit="deg",
    display_scale=180.0 / math.pi,
    minimum=0.0,
    maximum=math.radians(THETA_L_MAX_DEG),
    log=False,
    description="Half of the angle the flat contact patch subtends at the wheel centre; "
    "the solver's prescribed input (the load and deflection follow from it).",
)


# The two inputs that can be prescribed instead of θ_L (solve(p, load=F) / deflection=D). The
# range a design reaches is its own (θ_L from 0.5° to 30°, tire2d_core.model.inverse); these
# ranges are what a slider offers and cover the presets and the stiff and soft corners.
LOAD_SPEC = ParamSpec(
    name="load",
    symbol="F",
    label="Vertical load",
    unit="N",
    display_unit="kN",
    display_scale=1e-3,
    minimum=10.0,
    maximum=2e5,
    log=True,
    description="Total vertical load on the tire, prescribed: the contact half-angle θ_L "
    "that carries it is solved for.",
)
DEFLECTION_SPEC = ParamSpec(
    name="deflection",
    symbol="D",
    label="Deflection",
    unit="m",
    display_unit="mm",
    display_scale=1e3,
    minimum=1e-4,
    maximum=0.3,
    log=True,
    description="Vertical deflection from the inflated, unloaded tire, prescribed: the "
    "contact half-angle θ_L that gives it is solved for.",
)


# The belt's mass per unit length, the inputs of the modal analysis (issue 23,
# tire2d_core.dynamics: validation, the presets' defaults and where the sidewall's mass goes).
RHO_A_SPEC = ParamSpec(
    name="rho_A",
    symbol="ρA",
    label="Belt mass per unit length",
    unit="kg/m",
    display_unit="kg/m",
    display_scale=1.0,
    minimum=0.05,
    maximum=100.0,
    log=True,
    description="Mass of the belt (tread, plies, and a third of the sidewalls' mass) per "
    "metre of its circumference, measured on the uninflated belt.",
)
RHO_I_SPEC = ParamSpec(
    name="rho_I",
    symbol="ρI",
    label="Belt rotary inertia per unit length",
    unit="kg·m",
    display_unit="g·m",
    display_scale=1e3,
    minimum=1e-9,
    maximum=1.0,
    log=True,
    description="Rotary inertia of the belt's cross-section about its mid-line per metre of "
    "circumference (about ρA·h²/12 for a belt of thickness h).",
)


def validate_theta_L_deg(theta_L_deg: float) -> float:
    """Check a contact half-angle in degrees; return it in radians.

    Allowed: 0 < θ_L ≤ :data:`THETA_L_MAX_DEG` (30 deg).
    """
    try:
        value = float(theta_L_deg)
    except (TypeError, ValueError):
        raise InputError(f"theta_L_deg must be a number in degrees, got {theta_L_deg!r}") from None
    if not math.isfinite(value) or not 0.0 < value <= THETA_L_MAX_DEG:
        raise InputError(
            f"theta_L_deg = {value:g} deg is out of range; allowed range "
            f"(0, {THETA_L_MAX_DEG:g}] deg"
        )
    return math.radians(value)


PRESETS: dict[str, TireParams] = {
    # Thesis Table 3.1, P = 2 bar.
    "thesis-2bar": TireParams(
        EA=1e7,
        EI=6.0,
        GA=800.0,
        K_theta=6e4,
        K_rT=1e5,
        K_rC=0.0,
        F_p=0.0,
        P=2e5,
        R=0.3263,
        b=0.1829,
    ),
    # Thesis Table 3.1, P = 0.
    "thesis-0bar": TireParams(
        EA=8e5,
        EI=15.0,
        GA=923.45,
        K_theta=6.82e5,
        K_rT=1e5,
        K_rC=0.0,
        F_p=0.0,
        P=0.0,
        R=0.3263,
        b=0.1829,
    ),
    # Thesis Table 3.2, Tweel model (K_theta = 0).
    "non-pneumatic": TireParams(
        EA=9e6,
        EI=168.75,
        GA=3600.0,
        K_theta=0.0,
        K_rT=1e6,
        K_rC=0.0,
        F_p=0.0,
        P=0.0,
        R=0.200,
        b=0.060,
    ),
}

PRESET_TITLES: dict[str, str] = {
    "thesis-2bar": "Thesis pneumatic tire, 2 bar (Table 3.1)",
    "thesis-0bar": "Thesis pneumatic tire, deflated (Table 3.1)",
    "non-pneumatic": "Non-pneumatic tire, Tweel model (Table 3.2)",
}


def preset(name: str) -> TireParams:
    """One of the thesis's parameter sets: ``thesis-2bar``, ``thesis-0bar``, ``non-pneumatic``."""
    try:
        return PRESETS[name]
    except KeyError:
        raise InputError(f"unknown preset {name!r}; choose one of {', '.join(PRESETS)}") from None
