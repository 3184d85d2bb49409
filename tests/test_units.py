"""The dashboard's unit table (app/units.py): known factors, round trips, every input covered."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from app.units import INCH, LBF, PSI, UNIT_SYSTEMS, csv_suffix, spec_unit, unit
from tire2d_core.model.params import (
    DEFLECTION_SPEC,
    LOAD_SPEC,
    THETA_L_SPEC,
    parameter_specs,
)


def test_known_factors():
    """NIST SP 811: 1 psi = 6.894 757 kPa, 1 lbf = 4.448 222 N, 1 in = 25.4 mm (exact)."""
    assert PSI == pytest.approx(6894.757, abs=5e-4)
    assert LBF == pytest.approx(4.4482216, abs=5e-8)
    assert INCH == 0.0254
    assert unit("Pa", "us").to_display(6894.757293168) == pytest.approx(1.0, rel=1e-12)
    assert unit("N", "us").to_display(4.4482216152605) == pytest.approx(1.0, rel=1e-14)
    assert unit("m", "us").to_display(0.0254) == pytest.approx(1.0, rel=1e-15)
    assert unit("Pa", "si").to_display(2e5) == pytest.approx(2.0)  # bar
    # lbf·in² and lbf·in from the same factors: 1 lbf·in² = 4.4482216 N × (0.0254 m)²
    assert unit("N·m²", "us").from_display(1.0) == pytest.approx(2.869815e-3, rel=1e-6)
    assert unit("N·m", "us").from_display(1.0) == pytest.approx(0.1129848, rel=1e-6)
    assert unit("N/m", "us").from_display(1.0) == pytest.approx(175.1268, rel=1e-6)
    assert unit("rad", "us").to_display(math.pi) == pytest.approx(180.0)


def test_every_input_has_a_us_unit_of_its_dimension():
    expected = {
        "EA": "lbf",
        "EI": "lbf·in²",
        "GA": "lbf",
        "K_theta": "psi",
        "K_rT": "psi",
        "K_rC": "psi",
        "F_p": "lbf/in",
        "P": "psi",
        "R": "in",
        "b": "in",
    }
    assert {s.name: spec_unit(s, "us").label for s in parameter_specs()} == expected
    assert spec_unit(LOAD_SPEC, "us").label == "lbf"
    assert spec_unit(DEFLECTION_SPEC, "us").label == "in"
    assert spec_unit(THETA_L_SPEC, "us").label == "deg"
    for s in parameter_specs():  # SI keeps each input's engineering unit
        u = spec_unit(s, "si")
        assert (u.label, u.scale) == (s.display_unit, s.display_scale)


@given(
    x=st.floats(min_value=1e-12, max_value=1e12),
    si=st.sampled_from(["m", "N", "Pa", "N·m", "N·m²", "N/m", "1/m", "rad"]),
    system=st.sampled_from(list(UNIT_SYSTEMS.values())),
)
def test_round_trip(x, si, system):
    u = unit(si, system)
    assert u.from_display(u.to_display(x)) == pytest.approx(x, rel=1e-15)


def test_csv_suffixes_and_bad_system():
    assert csv_suffix(unit("N·m", "us")) == "lbf_in"
    assert csv_suffix(unit("1/m", "us")) == "1_per_in"
    assert csv_suffix(unit("N/m", "us")) == "lbf_per_in"
    with pytest.raises(ValueError, match="choose one of si, us"):
        unit("m", "imperial")
