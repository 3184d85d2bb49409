"""Sampling specs of design-space sweeps: Latin hypercube and grid designs, and clear errors
for bad specs (every bound checked against the parameter's own ParamSpec range)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tire2d_core import parameter_specs, preset
from tire2d_core.errors import SpecError
from tire2d_core.studies.sampling import parse_spec, sample_values

NAMES = [s.name for s in parameter_specs()]
col = NAMES.index


def lhs(n=50, seed=3, **ranges):
    return parse_spec({"method": "lhs", "n": n, "seed": seed, "ranges": ranges})


def test_latin_hypercube_one_sample_per_stratum_within_bounds():
    spec = lhs(
        n=40,
        EI={"min": 1.0, "max": 100.0, "scale": "log"},
        P={"min": 1e5, "max": 3e5, "scale": "linear"},
    )
    v = sample_values(spec)
    assert v.shape == (40, 10)
    ei, p = v[:, col("EI")], v[:, col("P")]
    assert ei.min() >= 1.0 and ei.max() <= 100.0 and p.min() >= 1e5 and p.max() <= 3e5
    # each of the 40 equal strata (in log EI, in P) holds exactly one sample
    strata_ei = np.floor(40 * np.log(ei / 1.0) / np.log(100.0)).astype(int)
    strata_p = np.floor(40 * (p - 1e5) / 2e5).astype(int)
    assert sorted(np.minimum(strata_ei, 39)) == list(range(40))
    assert sorted(np.minimum(strata_p, 39)) == list(range(40))
    # parameters without a range keep the base preset's values
    base = preset("thesis-2bar")
    for name in NAMES:
        if name not in ("EI", "P"):
            assert np.all(v[:, col(name)] == getattr(base, name))


def test_latin_hypercube_is_reproducible_by_seed():
    r = {"GA": {"min": 100.0, "max": 1e4}}
    a, b = sample_values(lhs(seed=7, **r)), sample_values(lhs(seed=7, **r))
    c = sample_values(lhs(seed=8, **r))
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_scale_defaults_to_the_parameters_log_flag():
    spec = lhs(EA={"min": 1e6, "max": 1e8}, R={"min": 0.2, "max": 0.4})
    scales = {r.name: r.scale for r in spec.ranges}
    specs = {s.name: s for s in parameter_specs()}
    assert scales == {
        "EA": "log" if specs["EA"].log else "linear",
        "R": "log" if specs["R"].log else "linear",
    }
    assert scales == {"EA": "log", "R": "linear"}


def test_grid_full_factorial_first_range_slowest():
    spec = parse_spec(
        {
            "method": "grid",
            "n": 9,
            "ranges": {
                "EI": {"min": 1.0, "max": 100.0, "scale": "log"},
                "P": {"min": 1e5, "max": 3e5},
            },
        }
    )
    v = sample_values(spec)
    assert v[:, col("EI")].tolist() == pytest.approx(
        [1, 1, 1, 10, 10, 10, 100, 100, 100], rel=1e-15
    )
    assert v[0, col("EI")] == 1.0 and v[-1, col("EI")] == 100.0  # the bounds exactly
    assert v[:, col("P")].tolist() == pytest.approx([1e5, 2e5, 3e5] * 3)


def test_grid_levels_per_range():
    spec = parse_spec(
        {
            "method": "grid",
            "ranges": {
                "EI": {"min": 1, "max": 2, "levels": 2},
                "GA": {"min": 100, "max": 300, "levels": 3, "scale": "linear"},
            },
        }
    )
    assert spec.n == 6
    v = sample_values(spec)
    assert {(a, b) for a, b in v[:, [col("EI"), col("GA")]]} == {
        (a, b) for a in (1.0, 2.0) for b in (100.0, 200.0, 300.0)
    }


def test_to_dict_round_trips():
    spec = lhs(EI={"min": 1.0, "max": 10.0})
    assert parse_spec(spec.to_dict()) == spec


@pytest.mark.parametrize(
    "data,needle",
    [
        ({"n": 5, "ranges": {"XX": {"min": 1, "max": 2}}}, "unknown parameter 'XX'"),
        ({"n": 5, "ranges": {"EI": {"min": 5, "max": 1}}}, "min = 5 must be less than max = 1"),
        ({"n": 5, "ranges": {"EI": {"min": 1, "max": 1}}}, "must be less than max"),
        (
            {"n": 5, "ranges": {"EI": {"min": 0.01, "max": 1}}},
            "ranges.EI.min = 0.01 N·m² is outside the allowed range of EI, [0.1, 1000] N·m²",
        ),
        ({"n": 5, "ranges": {"P": {"min": 0, "max": 2e6}}}, "ranges.P.max = 2e+06 Pa is outside"),
        (
            {"n": 5, "ranges": {"K_rC": {"min": 0, "max": 1e5, "scale": "log"}}},
            "a log scale needs min > 0",
        ),
        ({"n": 5, "ranges": {"K_rC": {"min": 0, "max": 1e5}}}, "a log scale needs min > 0"),
        (
            {"n": 5, "ranges": {"EI": {"min": 1, "max": 2, "scale": "cubic"}}},
            "scale = 'cubic'; choose one of linear, log",
        ),
        ({"n": 5, "ranges": {"EI": {"min": 1}}}, "ranges.EI: missing 'max'"),
        ({"n": 5, "ranges": {"EI": {"min": "one", "max": 2}}}, "ranges.EI.min must be a number"),
        ({"n": 5, "ranges": {"EI": {"min": float("nan"), "max": 2}}}, "not a finite number"),
        ({"n": 5, "ranges": {"EI": {"min": 1, "max": 2, "step": 1}}}, "unknown key(s) ['step']"),
        ({"n": 5, "ranges": {}}, "give at least one parameter range"),
        ({"n": 5}, "give at least one parameter range"),
        ({"ranges": {"EI": {"min": 1, "max": 2}}}, "n: give the number of designs"),
        ({"n": 0, "ranges": {"EI": {"min": 1, "max": 2}}}, "n = 0 must be at least 1"),
        ({"n": 2.5, "ranges": {"EI": {"min": 1, "max": 2}}}, "n must be an integer"),
        ({"n": 5, "seed": -1, "ranges": {"EI": {"min": 1, "max": 2}}}, "seed = -1"),
        ({"n": 20_000_000, "ranges": {"EI": {"min": 1, "max": 2}}}, "more than the 1e+07"),
        (
            {"method": "sobol", "n": 5, "ranges": {"EI": {"min": 1, "max": 2}}},
            "method = 'sobol'; choose one of lhs, grid",
        ),
        ({"base": "car", "n": 5, "ranges": {"EI": {"min": 1, "max": 2}}}, "base = 'car'"),
        ({"n": 5, "samples": 3, "ranges": {"EI": {"min": 1, "max": 2}}}, "unknown key(s)"),
        (
            {
                "method": "grid",
                "n": 10,
                "ranges": {"EI": {"min": 1, "max": 2}, "P": {"min": 1e5, "max": 2e5}},
            },
            "grid: n = 10 is not L**2 for an integer L ≥ 2 (L levels for each of the 2 ranges); "
            "use n = 9 or 16",
        ),
        ({"method": "grid", "ranges": {"EI": {"min": 1, "max": 2}}}, "grid: give n"),
        (
            {"method": "grid", "n": 7, "ranges": {"EI": {"min": 1, "max": 2, "levels": 3}}},
            "grid: n = 7 but the levels given multiply to 3",
        ),
        (
            {
                "method": "grid",
                "ranges": {"EI": {"min": 1, "max": 2, "levels": 3}, "P": {"min": 1e5, "max": 2e5}},
            },
            "give 'levels' for every range or for none (missing for P)",
        ),
        ({"n": 5, "ranges": {"EI": {"min": 1, "max": 2, "levels": 3}}}, "'levels' is for method"),
        ([1, 2], "must be a JSON object"),
    ],
)
def test_bad_specs_name_the_problem(data, needle):
    with pytest.raises(SpecError) as e:
        parse_spec(data)
    assert needle in str(e.value)


def test_sampled_bounds_never_leave_the_range_by_rounding():
    spec = lhs(n=200, EA={"min": 1e5, "max": 1e8, "scale": "log"})
    v = sample_values(spec)[:, col("EA")]
    assert v.min() >= 1e5 and v.max() <= 1e8
    assert math.log10(v.max()) - math.log10(v.min()) > 2.9
