"""tire2d's browser dashboard (Panel): a thin view over :mod:`tire2d_core`.

``tire2d serve`` (see :func:`app.serve.server.serve`) or ``panel serve app/main.py`` starts it.
"""

from __future__ import annotations

__all__ = ["create_app"]


def create_app():
    """A new dashboard for one browser session."""
    from .dashboard import Dashboard

    return Dashboard()
