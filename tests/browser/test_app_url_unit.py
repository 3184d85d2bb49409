"""The page's link reproduces the page: for random designs within the ParamSpec ranges and
every URL option (m, the spellings of ``corrected``, mag, prescribe with its value, units,
mode), ``Dashboard(query=...)`` reads the link exactly, and ``Dashboard(query=d.query())``
shows the same design again. Not marked ``browser`` (no server, no Chromium)."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from app.dashboard import Dashboard
from app.design import cached_solve, m_choices
from app.page.present import PRESENT
from app.plots.design import MAGNIFICATIONS
from app.state import CONVERGED, DEFAULT_PRESET, PRESCRIBED_INPUTS, SIDEWALL_LAWS
from app.units import UNIT_SYSTEMS
from tire2d_core.errors import ConvergenceError
from tire2d_core.model.params import PRESETS, THETA_L_MAX_DEG, TireParams, parameter_specs
from tire2d_core.model.solver import theta_L_for

SPECS = {s.name: s for s in parameter_specs()}
#: significant digits of the link's values (app.page.url.design_query): the designs drawn
#: have no more, so the page's link carries them exactly (and its solutions are cached)
DIGITS = 12
#: the options a round trip keeps besides the ten inputs and θ_L
OPTIONS = ("preset", "m", "corrected", "sidewall_law", "mag", "prescribe", "units")


def _value(name: str) -> st.SearchStrategy[float]:
    """A value in the parameter's range (log-uniform where its slider is logarithmic), of
    :data:`DIGITS` significant digits."""
    s = SPECS[name]
    if s.log:
        low = math.log10(max(s.minimum, s.log_floor))
        values = st.floats(low, math.log10(s.maximum)).map(lambda e: 10.0**e)
    else:
        values = st.floats(s.minimum, s.maximum)
    values = values.map(lambda v: min(max(_rounded(v), s.minimum), s.maximum))
    return st.one_of(st.just(0.0), values) if s.log and s.minimum == 0.0 else values


def _rounded(v: float) -> float:
    return float(f"{v:.{DIGITS}g}")


def _spelled(draw, text: str) -> str:
    return "".join(c.upper() if draw(st.booleans()) else c for c in text)


@st.composite
def links(draw) -> tuple[dict[str, str], dict, str]:
    """``(query, expected state, expected mode)``: a valid design on a preset's values, some
    inputs replaced, with every option written in one of the ways the page reads."""
    query: dict[str, str] = {}
    preset = draw(st.sampled_from([None, *PRESETS]))
    if preset is not None:
        query["preset"] = preset
    values = PRESETS[preset or DEFAULT_PRESET].to_dict()
    given_names = draw(st.sets(st.sampled_from([n for n in SPECS if n != "F_p"])))
    values.update({n: draw(_value(n)) for n in sorted(given_names)})
    # F_p <= P·b (the sidewall cannot pull harder than the air pushes); always in the link
    values["F_p"] = min(_rounded(draw(st.floats(0.0, 1.0)) * values["P"] * values["b"]), 1e6)
    if values["F_p"] > values["P"] * values["b"]:  # rounded up past it
        values["F_p"] = 0.0
    if values["K_rT"] == values["K_theta"] == 0.0:  # no sidewall support: refused
        values["K_rT"] = 1e5
        given_names.add("K_rT")
    query.update({n: repr(values[n]) for n in (*sorted(given_names), "F_p")})

    theta = _rounded(draw(st.floats(1.0, THETA_L_MAX_DEG - 1.0)))
    query["theta_L_deg"] = repr(theta)
    m = draw(st.sampled_from([CONVERGED, *m_choices()]))
    if m == CONVERGED:
        query["m"] = draw(st.sampled_from(["converged", "none", "None", ""]))
    else:
        query["m"] = str(m)
    corrected = draw(st.booleans())
    words = ("1", "true", "yes", "on") if corrected else ("0", "false", "no", "off")
    query["corrected"] = _spelled(draw, draw(st.sampled_from(words)))
    law = draw(st.sampled_from(list(SIDEWALL_LAWS.values())))
    query["law"] = law
    mag = draw(st.sampled_from(MAGNIFICATIONS))
    query["mag"] = draw(st.sampled_from([str(mag), f"{mag}.0"]))
    units = draw(st.sampled_from(list(UNIT_SYSTEMS.values())))
    query["units"] = units
    expected = {
        **values,
        "theta_L_deg": theta,
        "preset": preset or DEFAULT_PRESET,
        "m": m,
        "corrected": corrected,
        "sidewall_law": law,
        "mag": mag,
        "units": units,
    }
    prescribe = draw(st.sampled_from(list(PRESCRIBED_INPUTS.values())))
    if prescribe != "theta_L":
        # a load or deflection the design reaches: its own at another angle
        at = draw(st.floats(1.0, THETA_L_MAX_DEG - 1.0))
        try:
            sol = cached_solve(
                TireParams(**{n: values[n] for n in SPECS}),
                at,
                None if m == CONVERGED else m,
                corrected,
                law,
            )
        except ConvergenceError:
            assume(False)
        target = _rounded(float(getattr(sol, prescribe)))
        assume(target > 0)
        # and reaches at one θ_L only: where the load is not monotone in θ_L the page
        # rightly says so (a URL notice) and takes θ_L instead
        try:
            theta_L_for(
                sol.params,
                **{prescribe: target},
                m=None if m == CONVERGED else m,
                corrected=corrected,
                sidewall_law=law,
            )
        except (ValueError, ConvergenceError):
            assume(False)
        query["prescribe"] = prescribe
        query[prescribe] = repr(target)
        expected[prescribe] = target
    elif draw(st.booleans()):
        query["prescribe"] = prescribe
    expected["prescribe"] = prescribe
    mode = draw(st.sampled_from([None, PRESENT, "normal", ""]))
    if mode is not None:
        query["mode"] = mode
    return query, expected, PRESENT if mode == PRESENT else ""


def _state(d: Dashboard) -> dict:
    s = d.state
    out = {**s.si_values(), "theta_L_deg": s.theta_L_deg}
    out.update({k: getattr(s, k) for k in OPTIONS})
    if s.prescribe != "theta_L":
        out[s.prescribe] = getattr(s, s.prescribe)
    return out


def _url_notices(d: Dashboard) -> str:
    text = d.design.status.object or ""
    return text if "URL:" in text else ""


@pytest.mark.slow  # two dashboards an example: about a second each
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(link=links())
def test_the_link_reproduces_the_design(link):
    query, expected, mode = link
    d = Dashboard(query=query)
    assert _url_notices(d) == ""
    assert _state(d) == expected  # read exactly
    assert d.mode == mode

    again = Dashboard(query=d.query())
    assert _url_notices(again) == ""
    assert again.query() == d.query()  # the same link, character for character
    assert again.mode == d.mode
    assert _state(again) == _state(d)


def test_a_prescribed_value_the_series_cannot_solve_is_a_notice_not_a_traceback():
    """The round trip's first CI run drew this link: with m = 4 the root find's bracket meets
    an angle where the finite series loses accuracy (a ConvergenceError, not a ValueError),
    which escaped the page's construction. It is a notice, and θ_L is prescribed instead."""
    query = {
        "preset": "thesis-0bar",
        "EI": "39.2605608179",
        "GA": "961.771356883",
        "K_rC": "1296299.15677",
        "K_theta": "0.0",
        "P": "120.0",
        "R": "1.0",
        "b": "1.0",
        "F_p": "75.6737513525",
        "theta_L_deg": "11.4232433607",
        "m": "4",
        "corrected": "off",
        "prescribe": "deflection",
        "deflection": "0.00156527642458",
    }
    d = Dashboard(query=query)
    notices = _url_notices(d)
    assert "loses accuracy in float64" in notices and "prescribing θ_L instead" in notices
    assert d.state.prescribe == "theta_L" and d.state.theta_L_deg == 11.4232433607
