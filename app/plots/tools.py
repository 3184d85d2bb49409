"""The tools of every figure of the page, in one place.

Pan, wheel zoom, reset and save (the PNG for reports); a figure adds a hover tool only where
it says something. No box zoom: the wheel zooms as well, and its tool, overlay annotation and
handles were about a tenth of a session's Bokeh models (issue 24).
"""

from __future__ import annotations

from collections.abc import Iterable

from bokeh.model import Model
from bokeh.models import (
    AllIndices,
    AllLabels,
    Axis,
    BasicTicker,
    BasicTickFormatter,
    CDSView,
    ColumnDataSource,
    FixedTicker,
    LinearScale,
    Plot,
    UnionRenderers,
)

__all__ = ["TOOLS", "share_stateless"]

#: ``tools=`` of :func:`bokeh.plotting.figure` for the page's figures
TOOLS = "pan,wheel_zoom,reset,save"


def share_stateless(figures: Iterable[object]) -> int:
    """One of each stateless helper model for all of ``figures`` instead of one per user:
    the renderers' views' filter (every row shown), the sources' selection policy, the axes'
    label policy, and the figures' linear scales and the axes' basic and fixed tickers and
    basic tick formatters (one per set of property values). Bokeh makes one per view, source, figure
    and axis, and each is a model that every page sends and indexes (issue 24); none of them
    holds anything of its own: BokehJS clones a figure's scales for its frame
    (``CartesianFrame._get_scales``), and tickers and basic formatters compute from their
    arguments only. So a shared ticker or formatter is replaced, never changed in place
    (``app.page.present.projector_style``). Returns how many models the figures no longer
    refer to."""
    shared = {CDSView: AllIndices(), ColumnDataSource: UnionRenderers(), Axis: AllLabels()}
    attrs = {CDSView: "filter", ColumnDataSource: "selection_policy", Axis: "major_label_policy"}
    kinds = {CDSView: AllIndices, ColumnDataSource: UnionRenderers, Axis: AllLabels}
    by_value: dict[tuple, Model] = {}  # (type, its properties) -> the one shared

    def one_of(model: Model) -> Model:
        values = model.properties_with_values(include_defaults=False)
        key = (type(model), tuple(sorted((k, repr(v)) for k, v in values.items())))
        return by_value.setdefault(key, model)

    dropped = set()

    def share(owner: Model, attr: str, *kinds: type) -> None:
        old = getattr(owner, attr)
        if type(old) in kinds:
            new = one_of(old)
            if new is not old:
                dropped.add(old.id)
                setattr(owner, attr, new)

    for fig in figures:
        for model in fig.references():
            for cls, one in shared.items():
                if isinstance(model, cls):
                    old = getattr(model, attrs[cls])
                    if type(old) is kinds[cls] and old is not one:
                        dropped.add(old.id)
                        setattr(model, attrs[cls], one)
            if isinstance(model, Plot):
                share(model, "x_scale", LinearScale)
                share(model, "y_scale", LinearScale)
            if isinstance(model, Axis):
                share(model, "ticker", BasicTicker, FixedTicker)
                share(model, "formatter", BasicTickFormatter)
    return len(dropped)
