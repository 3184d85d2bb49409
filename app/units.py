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
========  =====================  ======================

A model input keeps its own engineering unit in SI (:attr:`ParamSpec.display_unit`: EA and GA
in kN, the sidewall stiffnesses in kPa); in US it takes the unit of its SI dimension (EA in
lbf, EI in lbf·in², K_θ in psi, F_p in lbf/in). The factors are exact by definition:
1 in = 0.0254 m, 1 lbf = 0.45359237 kg × 9.80665 m/s² = 4.4482216152605 N, 1 psi = 1 lbf/in².
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tire2d_core.model.params import ParamSpec

__all__ = [
    "INCH",
    "LBF",
    "PSI",
    "UNIT_SYSTEMS",
    "Unit",
    "unit",
    "spec_unit",
    "csv_suffix",
]

#: One inch [m] (exact).
INCH = 0.0254
#: One pound-force [N] (exact: the avoirdupois pound times standard gravity).
LBF = 0.45359237 * 9.80665
#: One pound-force per square inch [Pa] (≈ 6894.757).
PSI = LBF / INCH**2
#: The unit systems offered (label -> key; the key is the URL's ``units=`` value).
UNIT_SYSTEMS = {"SI (mm, kN, bar)": "si", "US (in, lbf, psi)": "us"}


@dataclass(frozen=True)
class Unit:
    """A display unit: ``display = SI value × scale``."""

    label: str
    scale: float

    def to_display(self, si_value):
        """SI value(s) -> display value(s) (floats or numpy arrays)."""
        return si_value * self.scale

    def from_display(self, value):
        """Display value(s) -> SI value(s)."""
        return value / self.scale


_DEG = 180.0 / math.pi
#: The display unit of each SI unit, in each system.
_TABLE: dict[str, dict[str, Unit]] = {
    "m": {"si": Unit("mm", 1e3), "us": Unit("in", 1.0 / INCH)},
    "N": {"si": Unit("kN", 1e-3), "us": Unit("lbf", 1.0 / LBF)},
    "Pa": {"si": Unit("bar", 1e-5), "us": Unit("psi", 1.0 / PSI)},
    "N·m": {"si": Unit("N·m", 1.0), "us": Unit("lbf·in", 1.0 / (LBF * INCH))},
    "N·m²": {"si": Unit("N·m²", 1.0), "us": Unit("lbf·in²", 1.0 / (LBF * INCH**2))},
    "N/m": {"si": Unit("N/m", 1.0), "us": Unit("lbf/in", INCH / LBF)},
    "1/m": {"si": Unit("1/m", 1.0), "us": Unit("1/in", INCH)},
    "rad": {"si": Unit("deg", _DEG), "us": Unit("deg", _DEG)},
}


def _check(system: str) -> None:
    if system not in UNIT_SYSTEMS.values():
        raise ValueError(f"units = {system!r}; choose one of {', '.join(UNIT_SYSTEMS.values())}")


def unit(si_unit: str, system: str) -> Unit:
    """The display unit of a quantity whose SI unit is ``si_unit`` ("m", "N", "Pa", ...)."""
    _check(system)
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
