"""The design in the page's URL: read from the link when a session opens, written back after
every released change (the same keys and format as always: SI values, ``m=converged``).

:func:`apply_query` sets a :class:`~app.state.DesignState` from a link's query and returns the
problems found (the page lists them); :func:`design_query` is the query of the current design;
:func:`push_url` puts it into the browser's address bar.
"""

from __future__ import annotations

import logging
import math
from typing import Any

import panel as pn

from tire2d_core.dynamics.mass import mass_preset, mass_specs
from tire2d_core.errors import ConvergenceError
from tire2d_core.model.params import (
    DEFLECTION_SPEC,
    LOAD_SPEC,
    PRESETS,
    THETA_L_MAX_DEG,
    TireParams,
    parameter_specs,
)

from ..design import m_choices
from ..plots.design import MAGNIFICATIONS
from ..state import (
    CONVERGED,
    DEFAULT_PRESET,
    DEFAULTS,
    PRESCRIBED_INPUTS,
    SIDEWALL_LAWS,
    THETA_L_MIN_DEG,
    DesignState,
)
from ..units import UNIT_SYSTEMS

__all__ = [
    "MAX_QUERY_CHARS",
    "MAX_URL_NOTICES",
    "session_query",
    "apply_query",
    "design_query",
    "push_url",
]

log = logging.getLogger("tire2d.app")

#: Longest URL query the page reads [characters of names and values]: a full design is about
#: 400; a longer link is refused whole (``tire2d serve`` refuses it before the page, HTTP 414).
MAX_QUERY_CHARS = 2000
#: URL arguments Bokeh adds itself when the page is embedded (``server_document``, its
#: autoload.js): ``bokeh-autoload-element``, ``bokeh-app-path``, ``bokeh-absolute-url`` (Bokeh
#: reserves the ``bokeh-`` prefix: ``server_document`` drops the user's own arguments that
#: have it) and ``resources=none``. The page ignores them without a notice.
BOKEH_ARGUMENT_PREFIX = "bokeh-"
BOKEH_ARGUMENTS = frozenset({"resources"})
#: Most URL problems listed one by one (one per parameter the page reads); the rest are counted.
MAX_URL_NOTICES = 30  # more than the 23 keys the page reads, each with its own message


def session_query() -> dict[str, str]:
    """The query of the session's URL (its last value of each key, as text)."""
    args = pn.state.session_args or {}
    out = {}
    for k, v in args.items():
        if v:
            raw = v[-1]
            out[k] = raw.decode("utf-8", "replace") if isinstance(raw, bytes) else str(raw)
    return out


# Panel's pn.state.location.sync(state, ...) does not fit here, so the query is read from
# the session's arguments and written with location.update_query: sync applies the query
# only once the browser has connected (the first page would show the default design, then
# solve again), it reports a failed update as one batch without saying which value was bad
# and cannot replace it by its default, it knows nothing of unknown keys or of checks
# across values (F_p <= P*b) or of the preset being the base of the other values, and its
# JSON serialization would change the links' format (no m=converged, EA=10000000.0).
def apply_query(st: DesignState, query: dict[str, str]) -> list[str]:
    """Set the state from URL values; return the problems found (reported in the page)."""
    notices: list[str] = []
    query = {
        k: v
        for k, v in query.items()
        if not (k.startswith(BOKEH_ARGUMENT_PREFIX) or k in BOKEH_ARGUMENTS)
    }
    if not query:
        return notices
    size = sum(len(k) + len(v) + 2 for k, v in query.items())
    if size > MAX_QUERY_CHARS:
        return [
            f"URL: the link's query is {size} characters, more than the {MAX_QUERY_CHARS} "
            "this page reads; it was ignored and the default design is shown"
        ]
    specs = {s.name: s for s in parameter_specs()}
    preset_key = query.get("preset")
    if preset_key is not None:
        if preset_key in PRESETS:
            st.preset = preset_key  # loads its values: the base of the others
        else:
            notices.append(
                f"preset={preset_key!r} is not a preset "
                f"({', '.join(PRESETS)}); using {DEFAULT_PRESET}"
            )
    base = PRESETS[st.preset].to_dict()
    values = st.si_values()
    options: dict[str, Any] = {}
    known = set(specs) | {"theta_L_deg", "m", "corrected", "law", "mag", "preset", "mode"}
    known |= {"prescribe", "load", "deflection", "units", *DesignState.MASS_PARAMETERS}
    for key, text in query.items():
        if key not in known:
            notices.append(f"unknown URL parameter {key!r} ignored")
            continue
        if key in specs:
            spec = specs[key]
            try:
                v = float(text)
            except ValueError:
                v = float("nan")
            if not math.isfinite(v) or not spec.minimum <= v <= spec.maximum:
                notices.append(
                    f"{key}={text!r} is not a number in {spec.range_text()}; "
                    f"using the default {base[key]:g} {spec.unit}"
                )
                v = base[key]
            values[key] = v
    try:
        TireParams(**values)
    except ValueError as e:
        notices.append(f"{e}; using the preset's values instead")
        values = base
    if "theta_L_deg" in query:
        try:
            t = float(query["theta_L_deg"])
        except ValueError:
            t = float("nan")
        if math.isfinite(t) and THETA_L_MIN_DEG <= t <= THETA_L_MAX_DEG:
            options["theta_L_deg"] = t
        else:
            notices.append(
                f"theta_L_deg={query['theta_L_deg']!r} is not in "
                f"[{THETA_L_MIN_DEG:g}, {THETA_L_MAX_DEG:g}] deg; using "
                f"{DEFAULTS['theta_L_deg']:g}"
            )
    if "m" in query:
        text = query["m"]
        if text in ("converged", "none", "None", ""):
            options["m"] = CONVERGED
        elif text.isdigit() and int(text) in m_choices():
            options["m"] = int(text)
        else:
            notices.append(
                f"m={text!r} is not 'converged' or one of {m_choices()}; using converged"
            )
    if "corrected" in query:
        text = query["corrected"].lower()
        if text in ("1", "true", "yes", "on"):
            options["corrected"] = True
        elif text in ("0", "false", "no", "off"):
            options["corrected"] = False
        else:
            notices.append(f"corrected={query['corrected']!r} is not true/false; using true")
    if "law" in query:
        if query["law"] in SIDEWALL_LAWS.values():
            options["sidewall_law"] = query["law"]
        else:
            notices.append(
                f"law={query['law']!r} is not one of "
                f"{', '.join(SIDEWALL_LAWS.values())}; using bilinear"
            )
    if "mag" in query:
        try:
            mag = int(float(query["mag"]))
        except ValueError:
            mag = -1
        if mag in MAGNIFICATIONS:
            options["mag"] = mag
        else:
            notices.append(f"mag={query['mag']!r} is not one of {MAGNIFICATIONS}; using 1")
    if "units" in query:
        if query["units"] in UNIT_SYSTEMS.values():
            options["units"] = query["units"]
        else:
            notices.append(f"units={query['units']!r} is not si or us; using si")
    prescribed = _prescribed_query(query, notices)
    mass = _mass_query(query, st.preset, notices)
    st.param.update(**values, **options, **prescribed, **mass)
    if st.prescribe != "theta_L" and _can_check_now(st):
        try:
            st.current_design()
        except (ValueError, ConvergenceError) as e:  # out of reach, or not solvable here
            notices.append(f"{e}; prescribing θ_L instead")
            st.prescribe = "theta_L"
    if len(notices) > MAX_URL_NOTICES:
        rest = len(notices) - MAX_URL_NOTICES
        notices = [*notices[:MAX_URL_NOTICES], f"… and {rest} more problems in the link"]
    return ["URL: " + n for n in notices]


def _can_check_now(st: DesignState) -> bool:
    """Whether the prescribed load or deflection can be checked while the page is built: not
    in a server session when its root find is not memoized (that can take seconds, and the
    event loop would wait: issue 22). The Design tab then computes it in its worker and, if
    it is out of reach, says so with the reachable range."""
    doc = pn.state.curdoc
    if doc is None or doc.session_context is None:
        return True
    try:
        return st.design_request().design(cached_only=True) is not None
    except ValueError:
        return True  # an invalid input: said at once


def _prescribed_query(query: dict[str, str], notices: list[str]) -> dict[str, Any]:
    """``prescribe=theta_L|load|deflection`` and the ``load`` [N] / ``deflection`` [m]."""
    out: dict[str, Any] = {}
    for key in ("load", "deflection"):
        if key in query:
            try:
                v = float(query[key])
            except ValueError:
                v = float("nan")
            if math.isfinite(v) and v > 0:
                out[key] = v
            else:
                unit_si = LOAD_SPEC.unit if key == "load" else DEFLECTION_SPEC.unit
                notices.append(
                    f"{key}={query[key]!r} is not a positive number of {unit_si}; using "
                    f"{DEFAULTS[key]:g} {unit_si}"
                )
    if "prescribe" in query:
        if query["prescribe"] in PRESCRIBED_INPUTS.values():
            out["prescribe"] = query["prescribe"]
        else:
            notices.append(
                f"prescribe={query['prescribe']!r} is not one of "
                f"{', '.join(PRESCRIBED_INPUTS.values())}; using theta_L"
            )
    return out


def _mass_query(query: dict[str, str], preset_key: str, notices: list[str]) -> dict[str, float]:
    """``rho_A`` [kg/m] and ``rho_I`` [kg·m], each in its spec's range (else the preset's)."""
    out = {}
    base = mass_preset(preset_key).to_dict()
    for spec in mass_specs():
        if spec.name not in query:
            continue
        text = query[spec.name]
        try:
            v = float(text)
        except ValueError:
            v = float("nan")
        if math.isfinite(v) and spec.minimum <= v <= spec.maximum:
            out[spec.name] = v
        else:
            notices.append(
                f"{spec.name}={text!r} is not a number in {spec.range_text()}; "
                f"using the preset's {base[spec.name]:g} {spec.unit}"
            )
    return out


def design_query(st: DesignState) -> dict[str, str]:
    """The URL query of the current design (SI values, as in the JSON download)."""
    q = {"preset": st.preset}
    q.update({k: f"{v:.12g}" for k, v in st.si_values().items()})
    q["theta_L_deg"] = f"{st.theta_L_deg:.12g}"
    q["m"] = str(st.m)
    q["corrected"] = "true" if st.corrected else "false"
    q["law"] = st.sidewall_law
    q["mag"] = str(st.mag)
    q["prescribe"] = st.prescribe
    if st.prescribe != "theta_L":
        q[st.prescribe] = f"{getattr(st, st.prescribe):.12g}"
    q["units"] = st.units
    base = mass_preset(st.preset).to_dict()
    for name, v in st.mass_values().items():
        if v != base[name]:  # the belt mass only when it is not the preset's (issue 23)
            q[name] = f"{v:.12g}"
    return q


def push_url(st: DesignState) -> None:
    loc = pn.state.location
    if loc is None:
        return
    try:
        loc.update_query(**design_query(st))
    except Exception:  # the URL is a convenience; never break an update over it
        log.debug("could not update the URL", exc_info=True)
