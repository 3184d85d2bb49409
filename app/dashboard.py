"""The tire2d dashboard: a thin Panel view over ``tire2d_core``, assembled here.

All physics lives in the core. :class:`Dashboard` puts the page together: the state
(:mod:`app.state`) set from the URL (:mod:`app.page.url`), the sidebar
(:mod:`app.page.sidebar`), the Design tab (:mod:`app.tabs.design`: the redraw, the results
card, the pins) with its downloads (:mod:`app.page.downloads`) and FE check, and the study
tabs of :data:`STUDY_TABS`, each built when first opened. Switching the units changes only
what is shown: the state stays SI.
"""

from __future__ import annotations

from typing import Any

import panel as pn

from .page.accessibility import describe_figures, install_page_access, readable_code
from .page.downloads import Downloads
from .page.help import PageHelp
from .page.present import (
    PRESENT,
    TOGGLE_HELP,
    collapsible,
    fit_narrow_screens,
    mode_from_query,
    projector_style,
)
from .page.sidebar import Sidebar
from .page.stylesheets import local_stylesheets, use_local_dist
from .page.url import apply_query, design_query, session_query
from .plots.design import Plots
from .state import DesignState
from .tabs.design import DesignTab
from .tabs.design_space import DesignSpace
from .tabs.fe_check import FECheck
from .tabs.fit import FitTab
from .tabs.modes import ModesTab
from .tabs.sensitivity import SensitivityTab
from .tabs.sidewall import SidewallTab

__all__ = ["Dashboard", "Parts", "STUDY_TABS"]

#: the tabs after "Design": studies that start from the design in the sidebar, by title
STUDY_TABS: dict[str, type] = {
    "Sensitivity": SensitivityTab,
    "Fit to data": FitTab,
    "Design space": DesignSpace,
    "Sidewall": SidewallTab,
    "Modes": ModesTab,
}


class Parts:
    """What a page is built from before its URL is read: the state at its defaults, the seven
    figures with their sources and tools, the sidebar's widgets (most of a session's build,
    issue 24). Made without a document: nothing here touches the session, so a set can be
    made while the server is idle (:mod:`app.serve.pool`) and handed to one new page."""

    def __init__(self) -> None:
        self.state = DesignState()
        self.plots = Plots()
        describe_figures(self.plots)
        self.sidebar = Sidebar(self.state)
        self.sidebar.__panel__()  # its layout too: the same for every page


class Dashboard(pn.viewable.Viewer):
    """The whole page. ``Dashboard(query={...})`` or, in a server session, the URL's query.

    The design lives in :attr:`state` (a :class:`~app.state.DesignState`): set a parameter,
    e.g. ``dash.state.EI = 12.0``, and the page redraws (in a server session on the next tick,
    one solve for any number of changes; a design that is not memoized is computed off the
    event loop, :meth:`DesignTab.wait <app.tabs.design.DesignTab.wait>` waits for it). The
    parts: :attr:`sidebar`, :attr:`design` (the
    Design tab; after each redraw its ``last_result`` holds the design, solution and load
    curve shown), :attr:`downloads`, :attr:`fe_check` and the study tabs (:meth:`tab`).
    Tabs see only the state, never the dashboard.

    ``parts``: the page's parts that do not depend on the URL, made beforehand
    (:class:`Parts`, never used by another page); made here when not given."""

    def __init__(
        self, query: dict[str, str] | None = None, parts: Parts | None = None, **params: Any
    ) -> None:
        super().__init__(**params)
        doc = pn.state.curdoc
        in_server = doc is not None and doc.session_context is not None
        if in_server:
            use_local_dist(doc)
        parts = Parts() if parts is None else parts
        self.state, self.plots, self.sidebar = parts.state, parts.plots, parts.sidebar
        query = session_query() if query is None else query
        #: "present" (projector mode, ``?mode=present``) or "" (the normal layout)
        self.mode, mode_notices = mode_from_query(query)
        if self.mode == PRESENT:
            projector_style(self.plots)
        notices = ["URL: " + n for n in mode_notices] + apply_query(self.state, query)
        self.plots.set_units(self.state.units)
        self.sidebar.follow_state()  # the URL's units and prescribed input
        self.player = self.sidebar.player
        self.player.pace_by(self.plots.point)  # the θ_L marker moves with every frame
        self.downloads = Downloads(
            self.state,
            lambda: self.design.last_result,
            lambda: self.design.pinned_curves(),
            lambda: self.studies["Modes"].shown_data() if "Modes" in self.studies else None,
        )
        self.fe_check = FECheck(self.state, self.plots)
        self.design = DesignTab(
            self.state, self.sidebar, self.plots, self.fe_check, self.downloads, mode=self.mode
        )
        #: the study tabs built so far (a tab is built when first opened, or asked for by
        #: :meth:`tab`): a session that never opens one never pays for its widgets and figures
        self.studies: dict[str, Any] = {}
        #: what the tabs hold: one column per study, empty until the study is built
        self._study_slots = {title: pn.Column(margin=0) for title in STUDY_TABS}
        #: the controls' help texts, one "?" each (:mod:`app.page.help`)
        self.help = PageHelp()
        self._update_help()
        # after the sidebar's own watchers: the texts in the new units, a new prescribed box
        self.state.param.watch(self._update_help, ["units", "prescribe"], precedence=1)
        self.design.refresh(notices=notices)
        if in_server:
            pn.state.onload(local_stylesheets)
            install_page_access(doc, self.sidebar.slider_names())
            self.help.install(doc)

    def __panel__(self):
        if getattr(self, "_layout", None) is not None:
            return self._layout
        sidebar = self.sidebar.__panel__()
        header = pn.pane.HTML(
            "<div style='font-size:22px;font-weight:700'>tire2d — analytical 2-D tire model"
            "</div><div style='color:#444;font-size:13px'>A tire pressed on flat ground: the "
            "belt as a stretchable, bendable, shearable ring on sidewall springs, solved "
            "exactly (after T. R. Lewis's thesis). Change any input; everything redraws.</div>",
            width=1060,
            margin=(5, 10),
        )
        self.tabs = pn.Tabs(
            ("Design", self.design.__panel__()),
            *self._study_slots.items(),
            dynamic=False,
            margin=0,
            css_classes=["main-tabs"],
        )
        self.tabs.param.watch(self._on_tab, "active")
        self.tabs.param.watch(lambda event: self.player.stop(), "active")
        self._on_tab()
        toggle = collapsible(self.sidebar.column, closed=self.mode == PRESENT)
        header.width -= toggle.width + 20  # the button sits before it
        if self.mode == PRESENT:
            header.object = "<div style='font-size:18px;font-weight:700'>tire2d</div>"
            header.width = 100
        self._layout = pn.Row(
            sidebar,
            pn.Column(pn.Row(pn.pane.Bokeh(toggle), header, margin=0), self.tabs, margin=0),
            self.help.model,
            margin=0,
            css_classes=["page"],
        )
        fit_narrow_screens(self._layout, keep=[sidebar])
        readable_code(self._layout)
        return self._layout

    def _update_help(self, event=None) -> None:
        self.help.set(
            {
                **self.sidebar.help_texts(),
                **TOGGLE_HELP,
                **self.downloads.HELP_TEXTS,
                **self.fe_check.HELP_TEXTS,
            }
        )

    def query(self) -> dict[str, str]:
        """The URL query of the page: the current design (SI values, as in the JSON download)
        and ``mode=present`` in projector mode (the address bar keeps the link's ``mode``:
        the page writes only the design into it)."""
        q = design_query(self.state)
        if self.mode == PRESENT:
            q["mode"] = PRESENT
        return q

    def tab(self, title: str) -> Any:
        """The study tab called ``title`` ("Sensitivity", "Fit to data", "Design space",
        "Sidewall", "Modes"), built now if it has not been opened yet."""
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
