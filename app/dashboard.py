"""The tire2d dashboard: a thin Panel view over ``tire2d_core``.

All physics lives in the core; this module turns widget values (engineering units, SI or US:
:mod:`app.units`) into a :class:`tire2d_core.TireParams` (SI), asks the core for a solution
and a load curve, and pushes the results into Bokeh sources inside one ``pn.io.hold()`` (one
message per update). Switching the units changes only what is shown: the state stays SI.
"""

from __future__ import annotations

import csv
import io
import json
import logging
import math
import time
from functools import partial
from typing import Any

import numpy as np
import panel as pn
from bokeh.models import ImportedStyleSheet
from panel.io.resources import CDN_DIST, LOCAL_DIST

from tire2d_core.errors import ConvergenceError
from tire2d_core.model.params import (
    DEFLECTION_SPEC,
    LOAD_SPEC,
    PRESETS,
    THETA_L_MAX_DEG,
    THETA_L_SPEC,
    TireParams,
    parameter_specs,
)
from tire2d_core.model.results import REGION_CODES

from .design import Design, cached_curve, cached_solve, m_choices, reachable_range
from .page.accessibility import describe_figures, install_page_access, readable_code
from .page.controls import ParamControl, round_sig
from .page.player import ThetaPlayer
from .page.present import (
    PRESENT,
    collapsible,
    fit_narrow_screens,
    mode_from_query,
    projector_grid,
    projector_style,
)
from .page.report import report_filename, report_html
from .page.teaching import teaching_markdown
from .plots.design import MAGNIFICATIONS, MAX_PINS, PIN_COLORS, REGION_STYLE, Plots
from .state import (
    CONVERGED,
    DEFAULT_PRESET,
    DEFAULTS,
    PRESCRIBED_INPUTS,
    SIDEWALL_LAWS,
    THETA_L_MIN_DEG,
    DesignState,
)
from .tabs.design_space import DesignSpace
from .tabs.fe_check import FECheck
from .tabs.fit import FitTab
from .tabs.sensitivity import SensitivityTab
from .tabs.sidewall import SidewallTab
from .text import TextAlert, literal
from .units import UNIT_SYSTEMS, csv_suffix, error_text, spec_unit, unit

__all__ = [
    "Dashboard",
    "Design",
    "DesignState",
    "THETA_L_MIN_DEG",
    "THETA_L_MAX_DEG",
    "DEFAULTS",
    "cached_solve",
    "cached_curve",
    "diff_text",
]

log = logging.getLogger("tire2d.app")

SIDEBAR_WIDTH = 330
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
MAX_URL_NOTICES = 30  # more than the 21 keys the page reads, each with its own message
#: a held slider redraws at most once per LIVE_INTERVAL_S [s], the first time LIVE_DELAY_S [s]
#: after the hand moved (a click or key press, whose release follows at once, then costs one
#: redraw, not two), and its load curves at most once per LIVE_CURVE_INTERVAL_S [s]
LIVE_INTERVAL_S = 0.06
LIVE_DELAY_S = 0.02
LIVE_CURVE_INTERVAL_S = 0.3
#: the tabs after "Design": studies that start from the design in the sidebar, by title
STUDY_TABS: dict[str, type] = {
    "Sensitivity": SensitivityTab,
    "Fit to data": FitTab,
    "Design space": DesignSpace,
    "Sidewall": SidewallTab,
}


def _fmt(x: float, digits: int = 4) -> str:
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


def _json_safe(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    if isinstance(x, np.generic):
        return _json_safe(x.item())
    return x


def diff_text(pin: Design, current: Design, units: str = "si") -> str:
    """What differs between a pinned design and the current one, in display units."""
    parts = []
    for spec in parameter_specs():
        a, b = getattr(pin.params, spec.name), getattr(current.params, spec.name)
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-300):
            u = spec_unit(spec, units)
            parts.append(
                f"{spec.symbol} = {_fmt(u.to_display(a), 3)} "
                f"(now {_fmt(u.to_display(b), 3)}) {u.label}"
            )
    if pin.m != current.m:
        parts.append(f"m = {'conv.' if pin.m is None else pin.m}")
    if pin.corrected != current.corrected:
        parts.append("P* corr. " + ("on" if pin.corrected else "off"))
    if pin.sidewall_law != current.sidewall_law:
        parts.append(pin.sidewall_law)
    if not parts:
        return "same as current"
    if len(parts) > 3:
        parts = parts[:3] + [f"+{len(parts) - 3} more"]
    return ", ".join(parts)


class Dashboard(pn.viewable.Viewer):
    """The whole page. ``Dashboard(query={...})`` or, in a server session, the URL's query.

    The design lives in :attr:`state` (a :class:`~app.state.DesignState`): set a parameter,
    e.g. ``dash.state.EI = 12.0``, and the page redraws (in a server session on the next tick,
    one solve for any number of changes). After each redraw :attr:`last_result` holds the
    design, solution and load curve shown. Tabs see only the state, never the dashboard."""

    def __init__(self, query: dict[str, str] | None = None, **params: Any) -> None:
        super().__init__(**params)
        self._specs = parameter_specs()
        self.state = DesignState()
        self.pins: list[Design] = []
        self.last_result: tuple[Design, Any, Any] | None = None
        self._dirty = False
        self._scheduled = False
        self._full = False  # a pending redraw must be a full one (not only a held slider's)
        self._scheduled_live = False  # the pending redraw waits on a held slider's timer
        self._live_at = -math.inf  # when the last held slider's redraw began [monotonic s]
        self._curve_key: tuple | None = None  # what the load curves shown were computed for
        self._curve_at = -math.inf
        self.update_count = 0
        self.last_update_ms = float("nan")

        doc = pn.state.curdoc
        in_server = doc is not None and doc.session_context is not None
        if in_server:
            self._local_dist_url(doc)
        self.plots = Plots()
        describe_figures(self.plots)
        query = self._session_query() if query is None else query
        #: "present" (projector mode, ``?mode=present``) or "" (the normal layout)
        self.mode, mode_notices = mode_from_query(query)
        if self.mode == PRESENT:
            projector_style(self.plots)
        notices = ["URL: " + n for n in mode_notices] + self._apply_query(query)
        self.plots.set_units(self.state.units)
        self._build_widgets()
        self.state.param.watch(self._on_state, list(DesignState.DESIGN_PARAMETERS))
        self.state.param.watch(self._on_preset, "preset")
        self.state.param.watch(self._on_prescribe, "prescribe")
        self.state.param.watch(self._on_units, "units")
        self.refresh(notices=notices)
        if in_server:
            pn.state.onload(self.local_stylesheets)
            install_page_access(doc, self.slider_names())

    # ------------------------------------------------------------------------------ widgets
    def _build_widgets(self) -> None:
        w = SIDEBAR_WIDTH - 20
        st = self.state
        self.preset_select = pn.widgets.Select.from_param(
            st.param.preset, width=w, css_classes=["preset-select"]
        )
        self.reset_button = pn.widgets.Button(
            label="Reset to preset",
            color="default",
            width=w // 2 - 5,
            css_classes=["reset-button"],
            description="Back to the selected preset, θ_L = 10°, converged series.",
        )
        self.reset_button.on_click(self.reset)
        self.units_select = pn.widgets.RadioButtonGroup.from_param(
            st.param.units, width=w, css_classes=["units-select"], color="default"
        )
        self.controls = {
            spec.name: ParamControl(spec, st, unit=spec_unit(spec, st.units), width=w)
            for spec in self._specs
        }
        self.theta_control = ParamControl(
            THETA_L_SPEC,
            st,
            "theta_L_deg",
            from_state=math.radians,
            to_state=lambda rad: round_sig(math.degrees(rad), 10),
            minimum=math.radians(THETA_L_MIN_DEG),
            unit=unit("rad", st.units),
            width=w,
        )
        #: the controls of the prescribed input made so far, by :attr:`DesignState.prescribe`
        #: key: the load's and the deflection's are made when first chosen
        self.prescribed_controls = {"theta_L": self.theta_control}
        self._prescribed_box = pn.Column(self.theta_control.panel, margin=0)
        self.prescribe_select = pn.widgets.RadioButtonGroup.from_param(
            st.param.prescribe, width=w, css_classes=["prescribe-select"], color="default"
        )
        self.reach_note = pn.pane.HTML(
            "", width=w, margin=(0, 5), css_classes=["reach-note"], visible=False
        )
        self._show_prescribed()
        self.player = ThetaPlayer(st, width=w)
        self.player.pace_by(self.plots.point)  # the θ_L marker moves with every frame
        self.mag_select = pn.widgets.Select.from_param(
            st.param.mag, width=w, css_classes=["mag-select"]
        )
        self.m_select = pn.widgets.Select.from_param(st.param.m, width=w, css_classes=["m-select"])
        self.corrected_box = pn.widgets.Checkbox.from_param(
            st.param.corrected, css_classes=["corrected-box"]
        )
        self.law_select = pn.widgets.Select.from_param(
            st.param.sidewall_law, width=w, css_classes=["law-select"]
        )

        self.status = TextAlert(
            "", alert_type="info", visible=False, width=1060, css_classes=["status"], margin=(5, 10)
        )
        self.card = pn.pane.HTML("", width=460, css_classes=["results-card"], margin=(5, 10))

        self.pin_button = pn.widgets.Button(
            label="Pin this design",
            color="primary",
            width=w // 2 - 5,
            css_classes=["pin-button"],
            description=f"Keep the current design's curves for comparison (up to {MAX_PINS}).",
        )
        self.pin_button.on_click(self.pin)
        self.pin_button.on_click(lambda event: self.player.stop())
        self.pins_column = pn.Column(margin=0, css_classes=["pins"])
        self.download_fields = pn.widgets.FileDownload(
            callback=self.fields_csv,
            filename="tire2d_fields.csv",
            label="Fields CSV",
            color="default",
            width=150,
            css_classes=["download-fields"],
            embed=False,
        )
        self.download_curve = pn.widgets.FileDownload(
            callback=self.curve_csv,
            filename="tire2d_load_curve.csv",
            label="Load curve CSV",
            color="default",
            width=150,
            css_classes=["download-curve"],
            embed=False,
        )
        self.downloads_head = pn.pane.HTML(self._downloads_head(), margin=(0, 5))
        self.teaching_text = pn.pane.Markdown(
            teaching_markdown(st.units), width=1040, css_classes=["teaching"]
        )
        self.download_json = pn.widgets.FileDownload(
            callback=self.design_json,
            filename="tire2d_design.json",
            label="Parameters + results JSON",
            color="default",
            width=200,
            css_classes=["download-json"],
            embed=False,
        )
        self.download_report = pn.widgets.FileDownload(
            callback=self.report,
            filename=report_filename(),
            label="Report (HTML: plots, results, parameters)",
            color="default",
            width=310,
            css_classes=["download-report"],
            embed=False,
            description="One self-contained HTML file of this design: the plots, the results "
            "table, the parameters and the model options; opens offline.",
        )
        self.fe_check = FECheck(st, self.plots)
        #: the study tabs built so far (a tab is built when first opened, or asked for by
        #: :meth:`tab`): a session that never opens one never pays for its widgets and figures
        self.studies: dict[str, Any] = {}
        #: what the tabs hold: one column per study, empty until the study is built
        self._study_slots = {title: pn.Column(margin=0) for title in STUDY_TABS}

    # ------------------------------------------------------------------------------ layout
    def __panel__(self):
        if getattr(self, "_layout", None) is not None:
            return self._layout
        w = SIDEBAR_WIDTH - 20
        head = lambda text: pn.pane.HTML(  # noqa: E731
            f"<div style='font-weight:600;font-size:13px;margin-top:6px;color:#333'>{text}</div>",
            margin=(2, 5),
            width=w,
        )
        stiff = [
            self.controls[n].panel for n in ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p")
        ]
        rest = [self.controls[n].panel for n in ("P", "R", "b")]
        sidebar = pn.Column(
            self.preset_select,
            pn.Row(self.reset_button, self.pin_button, margin=0),
            head("Units"),
            self.units_select,
            head("Prescribed input (θ_L, or the deflection or load you know)"),
            self.prescribe_select,
            self._prescribed_box,
            self.reach_note,
            self.player,
            head("Belt and sidewall stiffnesses"),
            *stiff,
            head("Pressure and size"),
            *rest,
            head("Model and display"),
            self.m_select,
            self.corrected_box,
            self.law_select,
            self.mag_select,
            width=SIDEBAR_WIDTH,
            styles={"background": "#f6f7f9", "border-radius": "6px"},
            margin=(5, 5),
            css_classes=["sidebar"],
        )
        header = pn.pane.HTML(
            "<div style='font-size:22px;font-weight:700'>tire2d — analytical 2-D tire model"
            "</div><div style='color:#444;font-size:13px'>A tire pressed on flat ground: the "
            "belt as a stretchable, bendable, shearable ring on sidewall springs, solved "
            "exactly (after T. R. Lewis's thesis). Change any input; everything redraws.</div>",
            width=1060,
            margin=(5, 10),
        )
        figs = self.plots.figures()
        bokeh = lambda fig: pn.pane.Bokeh(fig, margin=(5, 10))  # noqa: E731
        pins_box = pn.Column(
            pn.pane.HTML("<b>Pinned designs</b> (dashed on the load curves)", margin=(0, 5)),
            self.pins_column,
            margin=(5, 10),
            width=460,
        )
        downloads = pn.Column(
            self.downloads_head,
            pn.Row(self.download_fields, self.download_curve, margin=0),
            self.download_json,
            self.download_report,
            margin=(5, 10),
            width=460,
        )
        teaching = pn.Card(
            self.teaching_text,
            title="About the model: inputs, regions, P* — read me first",
            collapsed=True,
            width=1060,
            margin=(5, 10),
            css_classes=["teaching-card"],
        )
        if self.mode == PRESENT:  # the four main plots first, on one 1280 x 720 screen
            design_tab = pn.Column(
                self.status,
                projector_grid(figs),
                pn.Row(pn.Column(self.card, pins_box, downloads), bokeh(figs["curve_c"])),
                self.fe_check,
                teaching,
                margin=0,
            )
        else:
            design_tab = pn.Column(
                self.status,
                pn.Row(bokeh(figs["shape"]), pn.Column(self.card, pins_box, downloads)),
                pn.Row(bokeh(figs["pressure"]), bokeh(figs["fields"])),
                pn.Row(bokeh(figs["curve_D"]), bokeh(figs["curve_c"])),
                self.fe_check,
                teaching,
                margin=0,
            )
        self.tabs = pn.Tabs(
            ("Design", design_tab),
            *self._study_slots.items(),
            dynamic=False,
            margin=0,
            css_classes=["main-tabs"],
        )
        self.tabs.param.watch(self._on_tab, "active")
        self.tabs.param.watch(lambda event: self.player.stop(), "active")
        self._on_tab()
        toggle = collapsible(sidebar, closed=self.mode == PRESENT)
        header.width -= toggle.width + 20  # the button sits before it
        if self.mode == PRESENT:
            header.object = "<div style='font-size:18px;font-weight:700'>tire2d</div>"
            header.width = 100
        self._layout = pn.Row(
            sidebar,
            pn.Column(pn.Row(toggle, header, margin=0), self.tabs, margin=0),
            margin=0,
            css_classes=["page"],
        )
        fit_narrow_screens(self._layout, keep=[sidebar])
        readable_code(self._layout)
        return self._layout

    def slider_names(self) -> dict[str, str]:
        """Accessible name of each sidebar slider, by its CSS class."""
        return {
            f"slider-{ctl.spec.name}": f"{ctl.spec.label} ({ctl.spec.symbol})"
            for ctl in (*self.controls.values(), self.theta_control)
        }

    def tab(self, title: str) -> Any:
        """The study tab called ``title`` ("Sensitivity", "Fit to data", "Design space",
        "Sidewall"),
        built now if it has not been opened yet."""
        study = self.studies.get(title)
        if study is None:
            study = STUDY_TABS[title](self.state)
            study.shown = False  # _on_tab shows it: it then catches up with the sidebar
            self.studies[title] = study
            view = pn.panel(study)
            fit_narrow_screens(view)  # before it is shown, as the page's own parts (tablets)
            self._study_slots[title].objects = [view]
        return study

    def tab_index(self, title: str) -> int:
        """Position of the tab called ``title`` in :attr:`tabs`."""
        return ["Design", *STUDY_TABS].index(title)

    def _on_tab(self, event=None) -> None:
        """Build the selected study tab on its first opening; tell every built one whether
        it is shown (the one selected catches up)."""
        active = self.tabs.active
        if active > 0:
            self.tab(list(STUDY_TABS)[active - 1])
        order = sorted(self.studies.items(), key=lambda kv: self.tab_index(kv[0]) == active)
        for title, study in order:  # the hidden ones first, then the one shown
            study.shown = self.tab_index(title) == active

    @staticmethod
    def _local_dist_url(doc) -> None:
        """Tell Panel where this server keeps its stylesheets before any component is built.

        Panel points a component's stylesheets at its CDN and rewrites them to the server's
        copies with the document's ``dist_url``, which it sets only when it renders the page;
        a component model made before that and outside the page's roots at render time keeps
        the CDN address (seen under many concurrent session starts: the browser then asks the
        CDN, unreachable offline). Setting the same value first makes every model local."""
        rel = pn.state.rel_path
        doc._template_variables.setdefault("dist_url", f"{rel}/{LOCAL_DIST}" if rel else LOCAL_DIST)

    @staticmethod
    def local_stylesheets() -> None:
        """Safety net: Panel occasionally renders a page whose component stylesheets point to
        its CDN (seen under many concurrent session starts); the server has them locally, so
        point them there (an offline browser would otherwise show the page unstyled)."""
        doc = pn.state.curdoc
        if doc is None:
            return
        dist = doc._template_variables.get("dist_url", LOCAL_DIST)
        if dist.startswith(("http:", "https:")):
            dist = LOCAL_DIST
        bad = {
            s
            for root in doc.roots
            for s in root.select({"type": ImportedStyleSheet})
            if str(s.url).startswith(CDN_DIST)
        }
        if not bad:
            return
        log.warning(
            "session page referenced %d stylesheets on the CDN; served locally now", len(bad)
        )
        with pn.io.hold():
            for sheet in bad:
                sheet.url = str(sheet.url).replace(CDN_DIST, dist)

    # ------------------------------------------------------------------------------ URL
    @staticmethod
    def _session_query() -> dict[str, str]:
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
    def _apply_query(self, query: dict[str, str]) -> list[str]:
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
        specs = {s.name: s for s in self._specs}
        st = self.state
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
        known |= {"prescribe", "load", "deflection", "units"}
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
        prescribed = self._prescribed_query(query, notices)
        st.param.update(**values, **options, **prescribed)
        if st.prescribe != "theta_L":
            try:
                st.current_design()
            except ValueError as e:
                notices.append(f"{e}; prescribing θ_L instead")
                st.prescribe = "theta_L"
        if len(notices) > MAX_URL_NOTICES:
            rest = len(notices) - MAX_URL_NOTICES
            notices = [*notices[:MAX_URL_NOTICES], f"… and {rest} more problems in the link"]
        return ["URL: " + n for n in notices]

    @staticmethod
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

    def query(self) -> dict[str, str]:
        """The URL query of the current design (SI values, as in the JSON download)."""
        st = self.state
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
        return q

    def _push_url(self) -> None:
        loc = pn.state.location
        if loc is None:
            return
        try:
            loc.update_query(**self.query())
        except Exception:  # the URL is a convenience; never break an update over it
            log.debug("could not update the URL", exc_info=True)

    # ------------------------------------------------------------------------------ events
    def _on_state(self, *events) -> None:
        self._request_refresh(live=self._dragging())

    def _on_preset(self, event) -> None:
        self._request_refresh()  # the preset's values have been loaded (DesignState)

    def _on_prescribe(self, event) -> None:
        """Another prescribed input: it starts at the value the design shown has (the design
        does not move), and its control replaces the previous one."""
        self._show_prescribed()
        name = "theta_L_deg" if event.new == "theta_L" else event.new
        if self.last_result is not None:
            sol = self.last_result[1]
            value = sol.theta_L_deg if event.new == "theta_L" else getattr(sol, event.new)
            if float(value) != getattr(self.state, name):
                setattr(self.state, name, float(value))  # redraws (DESIGN_PARAMETERS)
                return
        self._request_refresh()

    def _show_prescribed(self) -> None:
        key = self.state.prescribe
        if key not in self.prescribed_controls:
            spec, si_unit = (LOAD_SPEC, "N") if key == "load" else (DEFLECTION_SPEC, "m")
            ctl = ParamControl(
                spec,
                self.state,
                key,
                unit=unit(si_unit, self.state.units),
                width=SIDEBAR_WIDTH - 20,
            )
            self.prescribed_controls[key] = ctl
            self._prescribed_box.append(ctl.panel)
        for key, ctl in self.prescribed_controls.items():
            ctl.panel.visible = key == self.state.prescribe
        self.reach_note.visible = self.state.prescribe != "theta_L"

    def _on_units(self, event) -> None:
        """Every number in the other units; the state (SI) and so the design do not change."""
        units = event.new
        for spec in self._specs:
            self.controls[spec.name].set_unit(spec_unit(spec, units))
        self.theta_control.set_unit(unit("rad", units))
        for key, si_unit in (("load", "N"), ("deflection", "m")):
            if key in self.prescribed_controls:
                self.prescribed_controls[key].set_unit(unit(si_unit, units))
        self.plots.set_units(units)
        self.teaching_text.object = teaching_markdown(units)
        self.downloads_head.object = self._downloads_head()
        self._request_refresh()

    def _downloads_head(self) -> str:
        csv_units = "m, N, Pa" if self.state.units == "si" else "in, lbf, psi"
        return f"<b>Downloads</b> (CSV in {csv_units}; JSON in SI units)"

    def reset(self, event=None) -> None:
        """Back to the selected preset, θ_L = 10°, converged series (the Reset button)."""
        self.state.reset()

    def pin(self, event=None) -> None:
        """Pin the design shown (the "Pin this design" button)."""
        if self.last_result is None:
            return
        design = self.last_result[0]
        if len(self.pins) >= MAX_PINS:
            self._show("warning", f"At most {MAX_PINS} pinned designs; remove one first.")
            return
        if design in self.pins:
            self._show("warning", "This design is already pinned.")
            return
        self.pins.append(design)
        self._request_refresh()

    def remove_pin(self, index: int) -> None:
        """Remove pin ``index`` (0-based; its ✕ button)."""
        if 0 <= index < len(self.pins):
            del self.pins[index]
        self._request_refresh()

    def apply_params(self, params: TireParams) -> None:
        """Put a whole parameter set into the sidebar (e.g. fitted values) and redraw."""
        self.state.apply_params(params)

    def current_design(self) -> Design:
        """The design the widgets describe; raises ValueError naming a bad input."""
        return self.state.current_design()

    # ------------------------------------------------------------------------------ update
    def _show(self, kind: str, text: str) -> None:
        self.status.alert_type = kind
        self.status.object = text
        self.status.visible = bool(text)

    def _dragging(self) -> bool:
        """Whether the change being handled comes from a slider still held."""
        return any(ctl.dragging for ctl in (*self.controls.values(), self.theta_control))

    def _request_refresh(self, live: bool = False) -> None:
        """Redraw soon. In a server session the work runs on the next tick of the event loop,
        so widget events that arrive meanwhile (fast key presses, several programmatic
        changes) collapse into one solve and one message: the latest state wins.

        ``live``: the change comes from a held slider. Its redraw waits until
        :data:`LIVE_INTERVAL_S` after the previous live one began (at least
        :data:`LIVE_DELAY_S`), so a held slider costs at most one solve per interval however
        fast the browser reports the hand, and one pending redraw at most: changes never
        queue, the newest wins. A release or any other change makes it a full redraw."""
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None:
            self.refresh(live=live)
            return
        self._dirty = True
        if not live:
            self._full = True
        if self._scheduled:
            if not live and self._scheduled_live:  # a release: now, not when the timer fires
                self._scheduled_live = False
                pn.state.execute(self._run_scheduled, schedule=True)
            return
        self._scheduled = True
        self._scheduled_live = live
        if live:
            wait = max(LIVE_DELAY_S, self._live_at + LIVE_INTERVAL_S - time.monotonic())
            doc.add_timeout_callback(self._run_scheduled, int(wait * 1e3))
        else:
            pn.state.execute(self._run_scheduled, schedule=True)

    def _run_scheduled(self) -> None:
        self._scheduled = self._scheduled_live = False
        if self._dirty:
            self._dirty = False
            live, self._full = not self._full, False
            if live:
                self._live_at = time.monotonic()
            self.refresh(live=live)

    def refresh(self, notices: list[str] | None = None, live: bool = False) -> None:
        """Solve the current design and redraw everything in one message (now).

        ``live`` (a held slider): the deformed shape, the numbers and the other plots of the
        solution follow; the load curves follow too if they are those of the last curve
        (θ_L moved: only the marker moves), else at most every :data:`LIVE_CURVE_INTERVAL_S`
        (a curve costs about ten solves); the release redraws everything. The study tabs
        and the downloads follow the released design only."""
        t0 = time.perf_counter()
        try:
            design = self.current_design()
            sol = cached_solve(
                design.params, design.theta_L_deg, design.m, design.corrected, design.sidewall_law
            )
            key = (design.params, design.m, design.corrected, design.sidewall_law)
            with_curves = (
                not live
                or key == self._curve_key
                or time.monotonic() - self._curve_at >= LIVE_CURVE_INTERVAL_S
            )
            curve, pin_curves = None, []
            if with_curves:
                curve = cached_curve(*key)
                pin_curves = [
                    (
                        cached_curve(p.params, p.m, p.corrected, p.sidewall_law),
                        f"pin {k + 1}: {diff_text(p, design, self.state.units)}",
                    )
                    for k, p in enumerate(self.pins)
                ]
            compute_ms = (time.perf_counter() - t0) * 1e3
        except (ValueError, ConvergenceError) as e:
            kind = "Invalid input" if isinstance(e, ValueError) else "The solver did not converge"
            self._error(f"{kind}: {error_text(e, self.state.units)}", notices)
            return
        except Exception as e:  # never a traceback in the page
            log.exception("unexpected error while solving")
            self._error(f"Unexpected error while solving ({type(e).__name__}: {e})", notices)
            return
        card = self._card_html(design, sol, update=self.update_count + 1, compute_ms=compute_ms)
        if live:  # the numbers first, in a message of their own; the plots on the next tick
            with pn.io.hold():
                self._flush_controls()
                self.card.object = card
            pn.state.execute(
                partial(self._draw, design, sol, curve, pin_curves, with_curves, notices, live),
                schedule=True,
            )
        else:
            self._draw(design, sol, curve, pin_curves, with_curves, notices, live, card)
        self.update_count += 1
        if with_curves:
            self.last_result = (design, sol, curve)
            self._curve_key, self._curve_at = key, time.monotonic()
        if not live:
            self.state.set_last_design(design)  # tells the tabs (DesignState.on_design)
        self.last_update_ms = (time.perf_counter() - t0) * 1e3

    def _draw(self, design, sol, curve, pin_curves, with_curves, notices, live, card=None) -> None:
        """The plots (and ``card``, when given) of one solved design, in one message."""
        with pn.io.hold():
            self._flush_controls()
            self.plots.update_solution(sol, self.state.mag)
            if with_curves:
                self.plots.update_curves(curve, sol, pin_curves)
            if card is not None:
                self.card.object = card
            self._update_pins_list(design)
            self._update_reach_note(design, sol)
            cautions = [
                f"Outside the model's assumptions: {w}" for w in getattr(sol, "warnings", ())
            ]
            if notices or cautions:
                self._show("warning", "\n".join([*(notices or []), *cautions]))
            else:
                self._show("info", "")
            if not live:  # the address follows the released value
                self._push_url()
            if with_curves:
                self.fe_check.design_changed(design.params)

    def _flush_controls(self) -> None:
        for ctl in (*self.controls.values(), *self.prescribed_controls.values()):
            ctl.flush()

    def _update_reach_note(self, design: Design, sol) -> None:
        """Under a prescribed load or deflection: the θ_L found and the range reachable."""
        quantity = self.state.prescribe
        if quantity == "theta_L":
            return
        spec = LOAD_SPEC if quantity == "load" else DEFLECTION_SPEC
        u = unit(spec.unit, self.state.units)
        lo, hi = reachable_range(
            design.params, quantity, design.m, design.corrected, design.sidewall_law
        )
        self.reach_note.object = (
            f"<div style='font-size:12px;color:#444'>θ_L = <span data-q='reach_theta'>"
            f"{sol.theta_L_deg:.4f}</span>° gives {spec.symbol} = "
            f"{_fmt(u.to_display(getattr(sol, quantity)))} {u.label}. Reachable for this "
            f"design (θ_L 0.5°–30°): {_fmt(u.to_display(lo))} – {_fmt(u.to_display(hi))} "
            f"{u.label}</div>"
        )

    def _error(self, text: str, notices: list[str] | None) -> None:
        # a frame of Play θ_L that cannot be drawn ends the play: its button says Play again
        # (the player would otherwise wait for a redraw that never comes)
        self.player.stop()
        msg = text
        if self.last_result is not None:
            msg += " — the plots and numbers still show the last valid design."
        if notices:
            msg = "\n".join([*notices, msg])
        with pn.io.hold():
            self._flush_controls()
            self._show("danger", msg)
            if self.last_result is not None:
                self.card.object = self._card_html(
                    self.last_result[0], self.last_result[1], stale=True, update=self.update_count
                )

    def _update_pins_list(self, current: Design) -> None:
        """Rows of the pinned designs. Rebuilt only when the pins change (new models re-lay
        out the page); otherwise only their labels' text is updated."""
        labels = [
            f"<span style='color:{PIN_COLORS[k]};font-weight:700'>— — pin {k + 1}</span>"
            f": {literal(diff_text(p, current, self.state.units))}"
            for k, p in enumerate(self.pins)
        ]
        if tuple(self.pins) == getattr(self, "_pins_shown", None):
            for pane, text in zip(self._pin_labels, labels, strict=True):
                if pane.object != text:
                    pane.object = text
            return
        self._pins_shown = tuple(self.pins)
        rows, self._pin_labels = [], []
        for k, text in enumerate(labels):
            btn = pn.widgets.Button(
                label="✕",
                width=34,
                height=30,
                margin=(0, 4),
                css_classes=[f"unpin-{k + 1}"],
                description=f"Remove pin {k + 1}",
            )
            btn.on_click(lambda event, k=k: self.remove_pin(k))
            label = pn.pane.HTML(text, width=400, margin=(4, 4), css_classes=[f"pin-label-{k + 1}"])
            self._pin_labels.append(label)
            rows.append(pn.Row(btn, label, margin=0))
        if not rows:
            rows = [
                pn.pane.HTML(
                    "<i style='color:#666'>None yet: “Pin this design”, then change "
                    "an input to compare.</i>",
                    margin=(0, 5),
                )
            ]
        self.pins_column.objects = rows

    # ------------------------------------------------------------------------------ card
    def _card_html(
        self,
        design: Design,
        sol,
        stale: bool = False,
        update: int = 0,
        compute_ms: float = float("nan"),
    ) -> str:
        p = design.params
        units = self.state.units
        L, F, P, ang = (unit(si, units) for si in ("m", "N", "Pa", "rad"))
        kinds = [k for k in sol.region_kinds]
        region_text = ", ".join(  # a colour swatch, the name in dark text (contrast)
            f"<span style='display:inline-block;width:9px;height:9px;margin-right:3px;"
            f"background:{REGION_STYLE[k][0]}'></span>{k}"
            for k in kinds
        )
        n_switch = len(sol.switch_angles)
        rows = [
            ("deflection", "Deflection D", sol.deflection, L),
            ("load", "Vertical load F", sol.load, F),
            ("load_structural", "Structural load F_s", sol.load_structural, F),
            ("p_star", "P* (N(θ_L) = 0)", sol.p_star, P),
            ("theta_s", "Bifurcation angle θ_S", sol.theta_s, ang),
            ("contact_length", "Contact length", sol.contact_length, L),
            ("counter_deflection", "Counter-deflection (top)", sol.counter_deflection, L),
            ("mean_pressure", "Mean contact pressure", sol.mean_pressure, P),
            ("peak_pressure", "Peak contact pressure", sol.peak_pressure, P),
            ("N_edge", "Edge belt force N(θ_L)", sol.N_edge, F),
        ]
        body = "".join(
            f"<tr><td>{label}</td><td class='v' data-q='{key}'>{_fmt(u.to_display(value))}</td>"
            f"<td data-q='{key}_unit'>{u.label}</td></tr>"
            for key, label, value, u in rows
        )
        body += (
            f"<tr><td>Sidewall regions</td><td class='v' data-q='regions' colspan=2>"
            f"{region_text}{f' ({n_switch} switches)' if n_switch > 1 else ''}"
            f"</td></tr>"
        )
        stale_note = (
            "<div data-q='stale' style='color:#a00;font-weight:600'>Last valid design "
            "(the current inputs have an error)</div>"
            if stale
            else ""
        )
        return (
            "<style>table.res{border-collapse:collapse;font-size:13px;width:100%}"
            "table.res td{padding:2px 6px;border-bottom:1px solid #eee}"
            "table.res td.v{text-align:right;font-family:monospace;font-size:13px}</style>"
            f"<div style='font-weight:700;font-size:15px'>Results at θ_L = "
            f"<span data-q='theta_L'>{design.theta_L_deg:.2f}</span>°, "
            f"P = {_fmt(P.to_display(p.P), 3)} {P.label}</div>"
            f"<div style='color:#555;font-size:12px'>{design.model_text()}</div>{stale_note}"
            f"<table class='res'>{body}</table>"
            f"<span data-q='update' style='display:none'>{update}</span>"
            f"<span data-q='compute_ms' style='display:none'>{compute_ms:.1f}</span>"
            # the solved numbers exactly [SI], whatever the units shown (tests compare them)
            f"<span data-q='exact_si' style='display:none'>{float(sol.theta_L)!r} "
            f"{float(sol.deflection)!r} {float(sol.load)!r}</span>"
        )

    # ------------------------------------------------------------------------------ downloads
    def fields_csv(self) -> io.StringIO:
        """The fields of the design shown, as the "Fields CSV" download."""
        if self.last_result is None:
            return io.StringIO("")
        _design, sol, _curve = self.last_result
        f = sol.fields
        names = {v: k for k, v in REGION_CODES.items()}
        cols = {
            "theta_rad": f.theta,
            "theta_deg": np.degrees(f.theta),
            **self._csv_columns(
                [
                    ("u_r", "m", f.u_r),
                    ("u_theta", "m", f.u_theta),
                    ("phi", "rad", f.phi),
                    ("N", "N", f.N),
                    ("V", "N", f.V),
                    ("M", "N·m", f.M),
                    ("pressure", "Pa", f.pressure),
                    ("x", "m", f.x),
                    ("y", "m", f.y),
                    ("curvature", "1/m", f.curvature),
                ]
            ),
        }
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow([*cols, "region"])
        for i in range(len(f.theta)):
            w.writerow([f"{cols[c][i]:.10g}" for c in cols] + [names.get(int(f.region[i]), "?")])
        out.seek(0)
        return out

    def curve_csv(self) -> io.StringIO:
        """The load curve of the design shown, as the "Load curve CSV" download."""
        if self.last_result is None:
            return io.StringIO("")
        c = self.last_result[2]
        cols = {
            "theta_L_deg": c.theta_L_deg,
            **self._csv_columns(
                [
                    ("deflection", "m", c.deflection),
                    ("load", "N", c.load),
                    ("load_structural", "N", c.load_structural),
                    ("counter_deflection", "m", c.counter_deflection),
                    ("p_star", "Pa", c.p_star),
                ]
            ),
            "theta_s_deg": np.degrees(c.theta_s),
            **self._csv_columns([("contact_length", "m", c.contact_length)]),
        }
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow(cols)
        for i in range(len(c.theta_L)):
            w.writerow([f"{cols[k][i]:.10g}" for k in cols])
        out.seek(0)
        return out

    #: column suffix of each SI unit in the CSV downloads in SI units (as they have always been)
    _SI_SUFFIX = {"m": "m", "N": "N", "Pa": "Pa", "N·m": "Nm", "1/m": "1_per_m", "rad": "rad"}

    def _csv_columns(self, columns: list[tuple[str, str, np.ndarray]]) -> dict[str, np.ndarray]:
        """CSV columns ``name_unit`` in the units shown: SI base units (m, N, Pa) or US (in,
        lbf, psi, lbf·in, 1/in); angles stay in rad and deg."""
        out = {}
        for name, si, data in columns:
            if self.state.units == "si" or si == "rad":
                out[f"{name}_{self._SI_SUFFIX[si]}"] = data
            else:
                u = unit(si, self.state.units)
                out[f"{name}_{csv_suffix(u)}"] = u.to_display(data)
        return out

    def design_dict(self) -> dict[str, Any]:
        if self.last_result is None:
            return {}
        design, sol, _ = self.last_result
        return _json_safe(
            {
                "tire2d": "dashboard design",
                "units": "SI",
                "params": design.params.to_dict(),
                "theta_L_deg": design.theta_L_deg,
                "m": design.m,
                "corrected": design.corrected,
                "sidewall_law": design.sidewall_law,
                "results": sol.scalars(),
            }
        )

    def design_json(self) -> io.StringIO:
        """The "Parameters + results JSON" download."""
        return io.StringIO(json.dumps(self.design_dict(), indent=2, allow_nan=False))

    def report(self) -> io.StringIO:
        """The "Report" download: one self-contained HTML file (app/page/report.py)."""
        if self.last_result is None:
            return io.StringIO("")
        design, sol, curve = self.last_result
        pins = [
            (
                cached_curve(p.params, p.m, p.corrected, p.sidewall_law),
                f"pin {k + 1}: {diff_text(p, design, self.state.units)}",
            )
            for k, p in enumerate(self.pins)
        ]
        self.download_report.filename = report_filename()
        return io.StringIO(
            report_html(
                design,
                sol,
                curve,
                self.state.preset,
                mag=self.state.mag,
                pins=pins,
                units=self.state.units,
            )
        )
