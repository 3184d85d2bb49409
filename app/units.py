"""Display units of the dashboard, SI or US customary: the one table of conversion factors.

The core and the JSON download stay SI; the dashboard shows every number in the units of
the system chosen in the sidebar (``units=us`` in the URL). A quantity's display unit is
derived from its SI unit (its dimension) here, and nowhere else:

========  =====================  ======================
SI unit   "SI (mm, kN, bar)"     "US (in, lbf, psi)"
========  =====================  ======================
m         mm                     in
N         kN                     lbf
Pa        bar                    psi
N·m       N·m                    lbf·in
N·m²      N·m²                   lbf·in²
N/m       N/m                    lbf/in
1/m       1/m                    1/in
rad       deg                    deg
kg/m      kg/m                   lb/in
kg·m      kg·m                   lb·in
m/s       km/h                   mph
Hz        Hz                     Hz
========  =====================  ======================

A model input keeps its own engineering unit in SI (:attr:`ParamSpec.display_unit`: EA and GA
in kN, the sidewall stiffnesses in kPa); in US it takes the unit of its SI dimension (EA in
lbf, EI in lbf·in², K_θ in psi, F_p in lbf/in). The factors are exact by definition:
1 in = 0.0254 m, 1 lb = 0.45359237 kg, 1 lbf = 1 lb × 9.80665 m/s² = 4.4482216152605 N,
1 psi = 1 lbf/in², 1 mile = 1609.344 m.

A tab may show a quantity in SI in another engineering unit of the same dimension than the
table's (kPa for the sidewall stiffnesses, kN/m for a sidewall load, kN/mm for a vertical
stiffness): ``unit("Pa", system, si="kPa")``; those units are listed here too
(:data:`SI_ALTERNATIVES`), so no factor is typed anywhere else. In US the table's unit is
always used.

Number boxes show a value converted from the (SI) state to :attr:`Unit.digits` significant
digits: 10 in SI (the value as typed), 5 in US (a converted value has no more meaningful
digits; 29.008 psi rather than 29.007548). The state keeps the exact SI value.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tire2d_core.errors import OutOfRangeError
from tire2d_core.model.params import ParamSpec

__all__ = [
    "INCH",
    "LB",
    "LBF",
    "MILE",
    "PSI",
    "UNIT_SYSTEMS",
    "Unit",
    "unit",
    "spec_unit",
    "csv_suffix",
    "SI_ALTERNATIVES",
    "Labels",
    "round_sig",
    "number_text",
    "error_text",
]

#: One inch [m] (exact).
INCH = 0.0254
#: One avoirdupois pound [kg] (exact).
LB = 0.45359237
#: One pound-force [N] (exact: the avoirdupois pound times standard gravity).
LBF = LB * 9.80665
#: One statute mile [m] (exact).
MILE = 1609.344
#: One pound-force per square inch [Pa] (≈ 6894.757).
PSI = LBF / INCH**2
#: The unit systems offered (label -> key; the key is the URL's ``units=`` value).
UNIT_SYSTEMS = {"SI (mm, kN, bar)": "si", "US (in, lbf, psi)": "us"}


def number_text(x: float, digits: int = 4) -> str:
    """Number text with ``digits`` significant digits, no exponent for everyday sizes."""
    if x is None or not math.isfinite(x):
        return "—"
    if x == 0:
        return "0"
    mag = math.floor(math.log10(abs(x)))
    if -4 <= mag < 7:
        decimals = max(digits - 1 - mag, 0)
        return f"{x:,.{decimals}f}".replace(",", " ")
    return f"{x:.{digits - 1}e}"


def round_sig(x: float, digits: int = 3) -> float:
    """Round to ``digits`` significant digits."""
    if x == 0 or not math.isfinite(x):
        return x
    return round(x, digits - 1 - int(math.floor(math.log10(abs(x)))))


@dataclass(frozen=True)
class Unit:
    """A display unit: ``display = SI value × scale``; number boxes show ``digits``
    significant digits of a value converted to it."""

    label: str
    scale: float
    digits: int = 10

    def to_display(self, si_value):
        """SI value(s) -> display value(s) (floats or numpy arrays)."""
        return si_value * self.scale

    def from_display(self, value):
        """Display value(s) -> SI value(s)."""
        return value / self.scale

    def shown(self, si_value: float) -> float:
        """An SI value as a number box shows it: converted, to :attr:`digits` digits."""
        return round_sig(self.to_display(si_value), self.digits)

    def text(self, si_value: float, digits: int = 4) -> str:
        """An SI value as text with its unit, e.g. ``"985.5 lbf"``."""
        return f"{self.to_display(si_value):.{digits}g} {self.label}".rstrip()


_DEG = 180.0 / math.pi
#: The display unit of each SI unit, in each system.
_TABLE: dict[str, dict[str, Unit]] = {
    "m": {"si": Unit("mm", 1e3), "us": Unit("in", 1.0 / INCH, 5)},
    "N": {"si": Unit("kN", 1e-3), "us": Unit("lbf", 1.0 / LBF, 5)},
    "Pa": {"si": Unit("bar", 1e-5), "us": Unit("psi", 1.0 / PSI, 5)},
    "N·m": {"si": Unit("N·m", 1.0), "us": Unit("lbf·in", 1.0 / (LBF * INCH), 5)},
    "N·m²": {"si": Unit("N·m²", 1.0), "us": Unit("lbf·in²", 1.0 / (LBF * INCH**2), 5)},
    "N/m": {"si": Unit("N/m", 1.0), "us": Unit("lbf/in", INCH / LBF, 5)},
    "1/m": {"si": Unit("1/m", 1.0), "us": Unit("1/in", INCH, 5)},
    "rad": {"si": Unit("deg", _DEG), "us": Unit("deg", _DEG)},
    "kg/m": {"si": Unit("kg/m", 1.0), "us": Unit("lb/in", INCH / LB, 5)},
    "kg·m": {"si": Unit("kg·m", 1.0), "us": Unit("lb·in", 1.0 / (LB * INCH), 5)},
    "m/s": {"si": Unit("km/h", 3.6), "us": Unit("mph", 3600.0 / MILE, 5)},
    "Hz": {"si": Unit("Hz", 1.0), "us": Unit("Hz", 1.0)},
}
#: Other SI engineering units a tab uses, by SI unit (``unit(..., si=label)``).
SI_ALTERNATIVES: dict[str, dict[str, Unit]] = {
    "Pa": {"kPa": Unit("kPa", 1e-3)},
    "N/m": {"kN/m": Unit("kN/m", 1e-3), "kN/mm": Unit("kN/mm", 1e-6)},
    "kg·m": {"g·m": Unit("g·m", 1e3)},
}


def _check(system: str) -> None:
    if system not in UNIT_SYSTEMS.values():
        raise ValueError(f"units = {system!r}; choose one of {', '.join(UNIT_SYSTEMS.values())}")


def unit(si_unit: str, system: str, si: str | None = None) -> Unit:
    """The display unit of a quantity whose SI unit is ``si_unit`` ("m", "N", "Pa", ...);
    ``si``: the SI engineering unit to use instead of the table's (see
    :data:`SI_ALTERNATIVES`; US units are always the table's)."""
    _check(system)
    if system == "si" and si is not None and si != _TABLE[si_unit]["si"].label:
        return SI_ALTERNATIVES[si_unit][si]
    return _TABLE[si_unit][system]


def spec_unit(spec: ParamSpec, system: str) -> Unit:
    """The display unit of a model input: its own engineering unit in SI, the unit of its SI
    dimension in US."""
    _check(system)
    if system == "si":
        return Unit(spec.display_unit, spec.display_scale)
    return unit(spec.unit, system)


def csv_suffix(u: Unit) -> str:
    """A unit as a CSV column suffix: ``lbf·in`` -> ``lbf_in``, ``1/in`` -> ``1_per_in``."""
    return u.label.replace("1/", "1_per_").replace("·", "_").replace("/", "_per_")


class Labels:
    """Texts of figures and widgets that name units: templates such as ``"load F [{N}]"``
    whose keys are SI units (``{m}``, ``{N}``, ``{Pa}``, ``{N·m}``...) or an SI unit with
    a tab's own SI engineering unit (``{Pa|kPa}``), filled in at every :meth:`apply`; a
    literal brace is doubled (``"@F{{0.000}} {N}"``, a Bokeh hover format)."""

    def __init__(self) -> None:
        self._items: list[tuple[object, str, object]] = []

    def add(self, model: object, attr: str, template: str | list[tuple[str, str]]) -> None:
        """Fill ``model.attr`` from ``template`` (a string, or hover tooltips: a list of
        (name, template)) at every :meth:`apply`."""
        self._items.append((model, attr, template))

    def apply(self, system: str) -> None:
        """Fill every template in the units of ``system``."""
        for model, attr, template in self._items:
            if isinstance(template, str):
                setattr(model, attr, fill(template, system))
            else:
                setattr(model, attr, [(k, fill(t, system)) for k, t in template])


class _Names(dict):
    def __init__(self, system: str) -> None:
        super().__init__()
        self.system = system

    def __missing__(self, key: str) -> str:
        si_unit, _, si = key.partition("|")
        return unit(si_unit, self.system, si or None).label


def fill(template: str, system: str) -> str:
    """``template`` with each ``{SI unit}`` or ``{SI unit|SI label}`` replaced by the display
    unit's name in ``system``, e.g. ``fill("F [{N}]", "us") == "F [lbf]"``."""
    return template.format_map(_Names(system))


def error_text(error: BaseException, system: str) -> str:
    """The text of an error for the page: in SI the core's own; in US an
    :class:`~tire2d_core.errors.OutOfRangeError` is said again with its numbers in US units
    (the core's message names them in SI)."""
    if system == "si" or not isinstance(error, OutOfRangeError):
        return str(error)
    u = unit(error.unit, system)
    lo, hi = u.to_display(error.low), u.to_display(error.high)
    text = f"{error.quantity} = {u.to_display(error.value):.5g} {u.label} is {error.what}; "
    if math.isfinite(hi):
        text += f"{error.allowed} {lo:.5g} {u.label} to {hi:.5g} {u.label}"
    else:  # no upper end: a positive number
        text += f"{error.allowed} > {lo:.5g} {u.label}"
    return text + (f" {error.detail}" if error.detail else "")
