"""Thesis section 3.4 (Figs. 3.14–3.17) and 6.2: the P* correction against a geometrically
nonlinear finite-element model of the same 2-D tire (tire2d_core.fe).

The thesis reports that the corrected load matches a nonlinear FE model of the
non-pneumatic tire (Fig. 3.15) and, at 22.6 mm, that P* with N(θ_L) = 0 gives the FE load
precisely (Fig. 3.17).  For the inflated tire the FE is run with the springs as entered and
with the membrane sidewall of thesis 2.1 (issue 13).  Where the thesis claims agreement, the
test says what it claims and pins what is achieved; elsewhere the tests pin down what the FE
finds (docs/fe.md, "Findings"), so a change to either model that moves these numbers is
noticed.
"""

from __future__ import annotations

import pytest

from tire2d_core import preset
from tire2d_core.fe.compare import compare_with_analytical

ANGLES = (5.0, 10.0, 15.0, 20.0)


@pytest.fixture(scope="module")
def rows():
    return {
        name: compare_with_analytical(preset(name), ANGLES, n_elements=180)
        for name in ("non-pneumatic", "thesis-0bar", "thesis-2bar")
    }


def _rel(a: float, ref: float) -> float:
    return a / ref - 1.0


# Measured at c1bf09b with 180 elements (360 gives the same to 1e-3: these are the models'
# differences, not the mesh's). Each finding is pinned to ±1 percentage point (±0.01 on the
# ratios; ±1 % on the ratios above 4 and on the stiffnesses), so a change to either model
# that moves it by that much is noticed.
PIN = 0.01


def test_non_pneumatic_correction_against_fe_where_the_thesis_says_precisely(rows):
    """Figs. 3.15/3.17: the corrected load "softens to match" the nonlinear FE and, at
    D = 22.6 mm (θ_L = 10°), "precisely" matches it. Here it matches to 0.3 % at 5° and is
    2.4 % below the FE at 22.6 mm: the thesis's "precisely" is not reproduced to better
    than that (its evidence is a plot; its FE was Abaqus, ours the geometrically exact beam
    of tire2d_core.fe). The linear solution is 7.7 % and 16 % high, 26 and 7 times farther
    from the FE."""
    r5, r10 = rows["non-pneumatic"][:2]
    assert r10.deflection == pytest.approx(22.6e-3, abs=0.05e-3)
    assert _rel(r5.load_corrected, r5.load_fe) == pytest.approx(-0.0029, abs=0.002)
    assert _rel(r10.load_corrected, r10.load_fe) == pytest.approx(-0.024, abs=PIN)
    assert _rel(r5.load_linear, r5.load_fe) == pytest.approx(0.077, abs=PIN)
    assert _rel(r10.load_linear, r10.load_fe) == pytest.approx(0.163, abs=PIN)


def test_non_pneumatic_correction_underestimates_at_large_angles(rows):
    """Finding: the corrected load falls increasingly below the FE beyond 10°
    (−6.4 % at 15°, −12.4 % at 20°), the linear one lies above it (+26 %, +37 %)."""
    r15, r20 = rows["non-pneumatic"][2:]
    assert _rel(r15.load_corrected, r15.load_fe) == pytest.approx(-0.064, abs=PIN)
    assert _rel(r20.load_corrected, r20.load_fe) == pytest.approx(-0.1245, abs=PIN)
    assert _rel(r15.load_linear, r15.load_fe) == pytest.approx(0.260, abs=PIN)
    assert _rel(r20.load_linear, r20.load_fe) == pytest.approx(0.370, abs=PIN)


def test_counter_deflection_is_overestimated_by_both_analytical_forms(rows):
    """Finding: the counter-deflection is not corrected by P* (the displacements are those
    of the P* structural solution, which equal the linear ones to 1e-3), and it is larger
    than the FE's: +8.9 %, +19 %, +30 %, +42 % at 5–20° for the non-pneumatic tire."""
    for r, measured in zip(rows["non-pneumatic"], (0.089, 0.187, 0.295, 0.417), strict=True):
        assert r.counter_corrected == pytest.approx(r.counter_linear, rel=2e-3)
        assert _rel(r.counter_corrected, r.counter_fe) == pytest.approx(measured, abs=PIN)


def test_deflated_tire_correction_good_at_small_angles_only(rows):
    """thesis-0bar: 1.3 % below the FE at 5°, 6.0 % at 10°, 19 % at 20°."""
    for r, measured in zip(rows["thesis-0bar"], (-0.0129, -0.060, -0.124, -0.192), strict=True):
        assert _rel(r.load_corrected, r.load_fe) == pytest.approx(measured, abs=PIN)


# thesis-2bar at 5, 10, 15, 20°, measured at b77a373 (180 elements), as ratios to the
# analytical corrected solution: FE with the springs (load, counter-deflection, contact length),
# FE with one / two membrane sidewalls (load, counter-deflection). Pinned to ±PIN, the ratios
# above 4 (springs' counter-deflection, FE load over the linear one) to ±1 %.
SPRINGS = {"load": (0.370, 0.348, 0.345, 0.353), "counter": (7.93, 7.14, 6.35, 5.59)}
SPRINGS_OVER_LINEAR = (6.26, 5.63, 4.98, 4.33)
SPRINGS_LENGTH = (0.368, 0.344, 0.341, 0.350)
MEMBRANE_1 = {"load": (1.076, 0.989, 0.968, 0.993), "counter": (2.00, 1.87, 1.70, 1.50)}
MEMBRANE_2 = {"load": (1.390, 1.302, 1.280, 1.305), "counter": (1.235, 1.215, 1.147, 1.051)}


def test_inflated_tire_springs_as_entered_carry_no_membrane_load(rows):
    """Finding (thesis-2bar): in the 2-D model the pressure on the closed belt has no
    resultant, so the ground load reaches the rim only through the sidewall.  The Table 3.1
    springs carry no membrane part (P − P*)·A: the FE with them carries 34–37 % of the
    corrected load at the same deflection (4.3–6.3 times the linear one), with a
    counter-deflection 5.6–7.9 times larger and a patch 34–37 % as long."""
    for i, r in enumerate(rows["thesis-2bar"]):
        assert r.load_fe / r.load_corrected == pytest.approx(SPRINGS["load"][i], abs=PIN)
        assert r.counter_fe / r.counter_corrected == pytest.approx(SPRINGS["counter"][i], rel=0.01)
        assert r.length_fe / r.length_corrected == pytest.approx(SPRINGS_LENGTH[i], abs=PIN)
        assert r.load_fe / r.load_linear == pytest.approx(SPRINGS_OVER_LINEAR[i], rel=0.01)


def test_inflated_tire_membrane_sidewall_carries_the_membrane_load(rows):
    """Finding (issue 13): with the membrane sidewall of thesis 2.1 (the "non-linear
    inextensible membrane" of section 2.6, step 3) the FE carries the corrected load's
    magnitude: one sidewall within 8 % of it at 5–20°, two sidewalls (the default) 28–39 %
    above it; counter-deflections 1.05–2.0 times the analytical ones (springs: 5.6–7.9×), a
    vertical stiffness over 5–20° of 235 N/mm with two sidewalls, 178 N/mm with one
    (springs: 64 N/mm; the analytical corrected load 184 N/mm). Ratios pinned to ±PIN,
    stiffnesses to ±1 %."""
    r2 = rows["thesis-2bar"]
    for i, r in enumerate(r2):
        for pinned, load, counter in (
            (MEMBRANE_1, r.load_membrane_1, r.counter_membrane_1),
            (MEMBRANE_2, r.load_membrane, r.counter_membrane),
        ):
            assert load / r.load_corrected == pytest.approx(pinned["load"][i], abs=PIN)
            assert counter / r.counter_corrected == pytest.approx(pinned["counter"][i], abs=PIN)
    dD = (r2[-1].deflection - r2[0].deflection) * 1e3  # mm
    for attr, measured in (("load_membrane", 234.7), ("load_membrane_1", 177.5), ("load_fe", 63.9)):
        k = (getattr(r2[-1], attr) - getattr(r2[0], attr)) / dD  # N/mm
        assert k == pytest.approx(measured, rel=0.01), attr
    # no membrane law at P = 0
    assert all(r.load_membrane != r.load_membrane for r in rows["non-pneumatic"])
