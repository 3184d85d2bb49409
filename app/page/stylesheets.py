"""The page's stylesheets come from this server, never from Panel's CDN (a classroom may be
offline): :func:`use_local_dist` before any component is built, :func:`local_stylesheets`
once the page is loaded, as a safety net."""

from __future__ import annotations

import logging

import panel as pn
from bokeh.models import ImportedStyleSheet
from panel.io.resources import CDN_DIST, LOCAL_DIST

__all__ = ["use_local_dist", "local_stylesheets"]

log = logging.getLogger("tire2d.app")


def use_local_dist(doc) -> None:
    """Tell Panel where this server keeps its stylesheets before any component is built.

    Panel points a component's stylesheets at its CDN and rewrites them to the server's
    copies with the document's ``dist_url``, which it sets only when it renders the page;
    a component model made before that and outside the page's roots at render time keeps
    the CDN address (seen under many concurrent session starts: the browser then asks the
    CDN, unreachable offline). Setting the same value first makes every model local."""
    rel = pn.state.rel_path
    doc._template_variables.setdefault("dist_url", f"{rel}/{LOCAL_DIST}" if rel else LOCAL_DIST)
    # The session's Location, made now rather than after the page's models (where Panel
    # makes it): making it sets the document's stylesheet address again and empties Panel's
    # cache of stylesheet models, so that the first update of every pane afterwards would
    # send new stylesheet models and re-index the whole document (about 40 ms a pane for a
    # session, issue 24). Made before any model, it leaves nothing to replace.
    pn.state.location  # noqa: B018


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
    # the document's own index of its models: walking the roots (Model.select) costs about
    # as much as serializing them, once per session (issue 24)
    bad = {
        s
        for s in doc.models
        if isinstance(s, ImportedStyleSheet) and str(s.url).startswith(CDN_DIST)
    }
    if not bad:
        return
    log.warning("session page referenced %d stylesheets on the CDN; served locally now", len(bad))
    with pn.io.hold():
        for sheet in bad:
            sheet.url = str(sheet.url).replace(CDN_DIST, dist)
