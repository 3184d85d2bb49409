"""The belt's mass: ρA and ρI, their specs, validation and the presets' defaults (issue 23).

The static model needs no mass; the modal model (:mod:`tire2d_core.dynamics`) needs two
numbers per unit circumferential length of the belt, both per unit length of the
*uninflated* belt (radius R; the belt's mass is 2πR·ρA whatever the pressure):

* ρA [kg/m]: the belt's mass per unit length (tread, belt plies, carcass under the belt, and
  the share of the sidewalls' mass lumped onto it, below);
* ρI [kg·m]: the rotary inertia of its cross-section per unit length (kg·m²/m).

**Where the sidewall's mass goes.** The 2-D model's sidewall is massless springs (or the
massless membrane of thesis 2.1). Its mass is *lumped onto the belt, one third of it*: if
the sidewall's velocity grows linearly from the rim (at rest) to the belt, its kinetic
energy is ½·(m_sw/3)·v², so a third of its mass moving with the belt has the same kinetic
energy (the Rayleigh share of a spring's own mass).  The defaults below include it; a user
with a measured belt mass adds m_sw/3 per unit length the same way.

**Defaults** (:data:`MASS_PRESETS`). The thesis gives no masses; they are estimates from the
presets' own geometry, stated so that they can be checked:

* ``thesis-2bar`` and ``thesis-0bar`` (R = 326.3 mm, b = 182.9 mm, a passenger tire of
  about 8 kg): a belt package (tread, two steel belts, cap and the carcass under them)
  h = 14 mm thick of mean density 1180 kg/m³ over b: 1180·0.1829·0.014 = 3.02 kg/m, plus a
  third of two sidewalls of about 1.1 kg each spread over the mean sidewall circumference
  (≈ 1.8 m, 1.22 kg/m): 0.41 kg/m.  ρA = 3.43 kg/m, i.e. a ring of 7.0 kg;
  ρI = ρA·h²/12 (a solid section of the package thickness) = 5.6e-5 kg·m.
* ``non-pneumatic`` (R = 200 mm, b = 60 mm, Table 3.2's shear band): the band between its
  two inextensible membranes has EI = EA·d²/4, d = 2√(EI/EA) = 8.7 mm; with a tread, a
  band h = 15 mm thick of density 1150 kg/m³: ρA = 1150·0.06·0.015 = 1.04 kg/m (the spokes
  of a Tweel are not sidewalls and are left out), ρI = ρA·h²/12 = 1.9e-5 kg·m.

docs/dynamics.md compares the frequencies these give with published tire data.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import InputError, OutOfRangeError
from ..model.params import RHO_A_SPEC, RHO_I_SPEC, ParamSpec

__all__ = [
    "BeltMass",
    "MASS_PRESETS",
    "mass_preset",
    "mass_specs",
]


def mass_specs() -> tuple[ParamSpec, ParamSpec]:
    """The :class:`ParamSpec` of ρA and ρI (the dashboard's boxes and the CLI's help)."""
    return (RHO_A_SPEC, RHO_I_SPEC)


def _checked(spec: ParamSpec, value: object) -> float:
    """:meth:`ParamSpec.check`, with its own message for a mass ≤ 0."""
    if isinstance(value, (int, float)) and not isinstance(value, bool) and value <= 0.0:
        raise OutOfRangeError(
            f"{spec.name} = {value:g} {spec.unit} must be positive (a belt has mass); "
            f"allowed range {spec.range_text()}",
            quantity=spec.name,
            value=float(value),
            unit=spec.unit,
            low=spec.minimum,
            high=spec.maximum,
        )
    return spec.check(value)


@dataclass(frozen=True)
class BeltMass:
    """The belt's mass per unit length (SI), validated on construction.

    Parameters
    ----------
    rho_A : float
        Mass per unit length of the uninflated belt [kg/m], in :data:`RHO_A_SPEC`'s range.
    rho_I : float
        Rotary inertia of the cross-section per unit length [kg·m], in :data:`RHO_I_SPEC`'s
        range.
    """

    rho_A: float
    rho_I: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "rho_A", _checked(RHO_A_SPEC, self.rho_A))
        object.__setattr__(self, "rho_I", _checked(RHO_I_SPEC, self.rho_I))

    def to_dict(self) -> dict[str, float]:
        """``{"rho_A": ..., "rho_I": ...}`` [SI]."""
        return {"rho_A": self.rho_A, "rho_I": self.rho_I}


#: Default belt mass of each preset (module docstring: where the numbers come from).
MASS_PRESETS: dict[str, BeltMass] = {
    "thesis-2bar": BeltMass(rho_A=3.43, rho_I=5.6e-5),
    "thesis-0bar": BeltMass(rho_A=3.43, rho_I=5.6e-5),
    "non-pneumatic": BeltMass(rho_A=1.04, rho_I=1.9e-5),
}


def mass_preset(name: str) -> BeltMass:
    """The default :class:`BeltMass` of a preset (``thesis-2bar``, ``thesis-0bar``,
    ``non-pneumatic``)."""
    try:
        return MASS_PRESETS[name]
    except KeyError:
        raise InputError(
            f"unknown preset {name!r}; choose one of {', '.join(MASS_PRESETS)}"
        ) from None
