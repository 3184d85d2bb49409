"""The teaching panel: what the model is, what each input means, the regions, and P*.

Parameter names, units and descriptions come from the core's metadata; the numbers are in the
display units chosen in the sidebar (:mod:`app.units`).
"""

from __future__ import annotations

import functools

from tire2d_core.model.params import THETA_L_SPEC, parameter_specs

from ..units import PSI, spec_unit, unit

__all__ = ["teaching_markdown"]

_INTRO = """
### Where the model comes from

This is the two-dimensional tire model of T. R. Lewis, *Development of a two-dimensional model
of a pneumatic tire* (M.S. thesis, Clemson University). It looks at one slice through the
middle of the tire, in the plane of the wheel, and describes the tire as two parts:

* the **belt** — the stiff band under the tread — treated as a curved beam (the theory of
  Gasmi et al., 2011) that can stretch (EA), bend (EI) and shear (GA): a *Timoshenko* beam,
  one whose cross-sections may tilt relative to its centre line;
* the **sidewalls**, treated as a bed of springs that ties the belt to the rigid wheel rim,
  radially (K_r) and around the circumference (K_θ).

The air pressure P pushes the belt outward; the tire is then pressed onto flat, rigid,
frictionless ground. Pressures act over the belt width b; forces and loads are for the whole
tire. The equations are
linear in each region and are solved exactly (no meshing), which is why every change redraws
in milliseconds. You choose the **contact half-angle θ_L** (half the angle the flat patch
subtends at the wheel centre); the deflection and the load follow from it. Or prescribe the
load or the deflection you know ("Prescribed input"): the θ_L that gives it is solved for.
"""

_REGIONS = """
### The regions around the tire

u_r is the belt's radial displacement (outward positive) and u_r0 its value in the inflated,
unloaded tire; θ is the angle around the wheel from the centre of the contact patch.

* **Contact patch** (|θ| ≤ θ_L): the belt lies flat on the ground, which pushes back with the
  contact pressure shown in the pressure plot.
* **Compression support**: outside the patch, where the belt has moved *inward* from its
  inflated radius (u_r < u_r0). The sidewall cords go slack and the sidewall bulges, so its
  radial stiffness is K_r^C.
* **Tension support**: where the belt has moved *outward* (u_r > u_r0). The sidewall cords are
  pulled taut, with radial stiffness K_r^T.

The **bifurcation angle θ_S** is where the belt first crosses back through its inflated radius,
the boundary between compression and tension support. The thesis assumes exactly one such
crossing (its *three-region* law); the default here follows the true two-stiffness (bilinear)
spring law wherever the belt crosses, which can add small extra regions (e.g. for the deflated
0 bar tire). The **counter-deflection** is how far the top of the tire rises, u_r(π) − u_r0.
"""

_PSTAR = """
### What the P* correction does

In a purely linear ring model the inflation pressure acts only through a hoop tension
N = R·b·P in the belt, and a tire pressed onto the ground carries very little load. In a
real tire, where the belt is flattened on the ground, the air pushes the belt straight down onto
the ground: that part of the load is carried by the air, not by the structure. Thesis section
2.6 corrects the linear model for this change of geometry: the structure is solved at the
reduced pressure **P\\*** at which the belt's hoop force vanishes at the contact edge,
N(θ_L) = 0, and the remainder (P − P\\*) is added back as a membrane (air) part — to the contact
pressure, to N, and to the load as (P − P\\*) × contact area. The load becomes
**F = F_s + (P − P\\*)·A**, where **F_s** is the load the structure alone carries. Untick
"P* correction" to see the uncorrected linear result.

The **number of pressure terms m** selects the thesis's finite series for the contact pressure
(m + 1 terms); "converged" is the exact limit. Stepping m up shows the series converge.

The thesis validated this two-step procedure against a geometrically nonlinear finite-element
model of a non-pneumatic tire, and compared load–deflection curves with measurements on a
pneumatic tire from 0 to {four_bar}.
"""

_UNITS = """
### Results and units

D is the vertical deflection measured from the inflated, unloaded tire; F the total vertical
load; contact length the length of the flat patch. {units_sentence} Angles are in degrees. The
CSV downloads are in {csv_units} (each column's name carries its unit); the JSON download is
in SI units (m, N, Pa).
"""
_UNITS_TEXT = {
    "si": (
        "Lengths are in mm, forces in kN, pressures in bar (1 bar = 100 kPa); the inputs in "
        "the units of the table above.",
        "SI units (m, N, Pa)",
    ),
    "us": (
        "Lengths are in inches (1 in = 25.4 mm), forces in pound-force (1 lbf = 4.448 N), "
        f"pressures in psi (1 psi = {PSI * 1e-3:.4g} kPa); the inputs in the units of the "
        "table above.",
        "US units (in, lbf, psi)",
    ),
}


@functools.cache
def teaching_markdown(units: str = "si") -> str:
    """The whole teaching text (Markdown) in ``units`` ("si" or "us"), the parameter table
    generated from the metadata (made once per process and unit system: every session shows
    the same text)."""
    rows = ["| input | unit here | range | what it is |", "|---|---|---|---|"]
    for spec in (*parameter_specs(), THETA_L_SPEC):
        u = unit("rad", units) if spec is THETA_L_SPEC else spec_unit(spec, units)
        lo = u.to_display(spec.minimum)
        hi = u.to_display(spec.maximum)
        if spec is THETA_L_SPEC:
            lo = 0.5
        rows.append(
            f"| **{spec.symbol}** {spec.label.lower()} | {u.label} | "
            f"{lo:.4g} – {hi:.4g} | {spec.description} |"
        )
    params = (
        "### The inputs\n\n" + "\n".join(rows) + "\n\nF_p cannot exceed P·b. The "
        "sliders of inputs spanning several decades are logarithmic; type an exact value "
        "(0 included where allowed) in the box next to a slider.\n"
    )
    four_bar = "4 bar" if units == "si" else f"{unit('Pa', units).to_display(4e5):.0f} psi"
    pstar = _PSTAR.format(four_bar=four_bar)
    sentence, csv_units = _UNITS_TEXT[units]
    units_text = _UNITS.format(units_sentence=sentence, csv_units=csv_units)
    return _INTRO + "\n" + params + "\n" + _REGIONS + "\n" + pstar + "\n" + units_text
