"""The tools of every figure of the page, in one place.

Pan, wheel zoom, reset and save (the PNG for reports); a figure adds a hover tool only where
it says something. No box zoom: the wheel zooms as well, and its tool, overlay annotation and
handles were about a tenth of a session's Bokeh models (issue 24).
"""

from __future__ import annotations

__all__ = ["TOOLS"]

#: ``tools=`` of :func:`bokeh.plotting.figure` for the page's figures
TOOLS = "pan,wheel_zoom,reset,save"
