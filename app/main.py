"""Entry point for ``panel serve app/main.py`` (``tire2d serve`` is the usual way)."""

from __future__ import annotations

import sys
from pathlib import Path

try:
    from app.dashboard import Dashboard
except ImportError:  # `panel serve app/main.py` from a checkout that is not installed
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    from app.dashboard import Dashboard

import panel as pn

pn.extension(notifications=False, browser_info=False)  # as app.serve.server: nothing reads it
Dashboard().servable(title="tire2d — 2-D tire model")
