"""The tools of every figure of the page, in one place.

Pan, wheel zoom, reset and save (the PNG for reports); a figure adds a hover tool only where
it says something. No box zoom: the wheel zooms as well, and its tool, overlay annotation and
handles were about a tenth of a session's Bokeh models (issue 24).
"""

from __future__ import annotations

from collections.abc import Iterable

from bokeh.models import AllIndices, AllLabels, Axis, CDSView, ColumnDataSource, UnionRenderers

__all__ = ["TOOLS", "share_stateless"]

#: ``tools=`` of :func:`bokeh.plotting.figure` for the page's figures
TOOLS = "pan,wheel_zoom,reset,save"


def share_stateless(figures: Iterable[object]) -> int:
    """One of each stateless helper model for all of ``figures`` instead of one per user:
    the renderers' views' filter (every row shown), the sources' selection policy and the
    axes' label policy. Bokeh makes one per view, source and axis, and each is a model that
    every page sends and indexes (issue 24); none of them holds anything of its own.
    Returns how many models the figures no longer refer to."""
    shared = {CDSView: AllIndices(), ColumnDataSource: UnionRenderers(), Axis: AllLabels()}
    attrs = {CDSView: "filter", ColumnDataSource: "selection_policy", Axis: "major_label_policy"}
    kinds = {CDSView: AllIndices, ColumnDataSource: UnionRenderers, Axis: AllLabels}
    dropped = set()
    for fig in figures:
        for model in fig.references():
            for cls, one in shared.items():
                if isinstance(model, cls):
                    old = getattr(model, attrs[cls])
                    if type(old) is kinds[cls] and old is not one:
                        dropped.add(old.id)
                        setattr(model, attrs[cls], one)
    return len(dropped)
