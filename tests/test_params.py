"""Parameter metadata, presets and validation (tire2d_core.model.params)."""

from __future__ import annotations

import math

import pytest

from tire2d_core import PRESETS, THETA_L_SPEC, TireParams, parameter_specs, preset
from tire2d_core.model.params import validate_theta_L_deg

NOTES_RANGES = {  # model notes §1, "sensible range"
    "EA": (1e5, 1e8),
    "EI": (0.1, 1e3),
    "GA": (10, 1e5),
    "K_theta": (0, 1e7),
    "K_rT": (0, 1e7),
    "K_rC": (0, 1e7),
    "P": (0, 1e6),
    "R": (0.1, 1.5),
    "b": (0.02, 1.0),
}


def test_specs_cover_every_field_with_unit_range_and_description():
    names = [s.name for s in parameter_specs()]
    assert names == ["EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p", "P", "R", "b"]
    for s in parameter_specs():
        assert s.unit and s.display_unit and s.label and s.description.endswith(".")
        assert s.minimum < s.maximum
        if s.name in NOTES_RANGES:
            assert (s.minimum, s.maximum) == NOTES_RANGES[s.name]
        if s.log:
            assert s.minimum > 0 or s.log_floor > 0
    assert THETA_L_SPEC.display_unit == "deg"
    assert math.degrees(THETA_L_SPEC.maximum) == pytest.approx(30.0)


def test_display_units_are_engineering_units():
    spec = {s.name: s for s in parameter_specs()}
    assert spec["P"].display_unit == "bar" and spec["P"].to_display(2e5) == pytest.approx(2.0)
    assert spec["R"].display_unit == "mm" and spec["R"].to_display(0.3263) == pytest.approx(326.3)
    assert spec["b"].from_display(182.9) == pytest.approx(0.1829)


def test_presets_are_the_thesis_tables():
    p = preset("thesis-2bar")
    assert (p.EA, p.EI, p.GA, p.K_theta, p.K_rT, p.K_rC, p.F_p, p.P, p.R, p.b) == (
        1e7,
        6,
        800,
        6e4,
        1e5,
        0,
        0,
        2e5,
        0.3263,
        0.1829,
    )
    q = preset("thesis-0bar")
    assert (q.EA, q.EI, q.GA, q.K_theta, q.P) == (8e5, 15, 923.45, 6.82e5, 0)
    n = preset("non-pneumatic")
    assert (n.EA, n.EI, n.GA, n.K_theta, n.K_rT, n.R, n.b) == (9e6, 168.75, 3600, 0, 1e6, 0.2, 0.06)
    assert set(PRESETS) == {"thesis-2bar", "thesis-0bar", "non-pneumatic"}
    assert TireParams() == p


def test_params_are_hashable_and_frozen():
    p = preset("thesis-2bar")
    assert hash(p) == hash(TireParams())
    with pytest.raises(AttributeError):
        p.EA = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "name,value",
    [
        ("EA", 1e4),
        ("EI", 2e3),
        ("GA", 5.0),
        ("K_theta", -1.0),
        ("R", 2.0),
        ("b", 0.0),
        ("P", 2e6),
        ("K_rC", 1e8),
    ],
)
def test_out_of_range_value_names_parameter_value_and_range(name, value):
    with pytest.raises(ValueError) as e:
        preset("thesis-2bar").replace(**{name: value})
    msg = str(e.value)
    spec = {s.name: s for s in parameter_specs()}[name]
    assert msg.startswith(f"{name} = ") and f"{value:g}" in msg and spec.range_text() in msg


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_value_rejected(value):
    with pytest.raises(ValueError, match="EI = .* not a finite number"):
        TireParams(EI=value)


def test_non_number_rejected():
    with pytest.raises(ValueError, match="GA must be a number"):
        TireParams(GA="soft")  # type: ignore[arg-type]


def test_pretension_limited_by_pressure_load():
    p = preset("thesis-2bar")
    assert p.replace(F_p=p.P * p.b).F_p == pytest.approx(36580.0)
    with pytest.raises(ValueError, match=r"F_p = .* \[0, P·b\]"):
        p.replace(F_p=p.P * p.b * 1.01)
    with pytest.raises(ValueError, match="F_p"):
        preset("thesis-0bar").replace(F_p=1.0)


def test_unknown_names_and_presets():
    with pytest.raises(ValueError, match="unknown parameter"):
        preset("thesis-2bar").replace(E=1.0)
    with pytest.raises(ValueError, match="unknown preset 'winter'.*thesis-2bar"):
        preset("winter")


def test_round_trip_dict():
    p = preset("non-pneumatic")
    assert TireParams.from_dict(p.to_dict()) == p
    assert TireParams.from_dict({"GA": 1600.0}, base=p) == p.replace(GA=1600.0)


@pytest.mark.parametrize("bad", [0.0, -1.0, 30.0001, math.nan, "x"])
def test_theta_L_range(bad):
    with pytest.raises(ValueError, match="theta_L_deg"):
        validate_theta_L_deg(bad)
    assert validate_theta_L_deg(30.0) == pytest.approx(math.radians(30))
