"""Command-line interface: ``tire2d solve``, ``curve``, ``fit``, ``sweep``, ``fe``,
``fe-curve`` (and ``serve`` from the dashboard package).

One module per command, each with ``register(commands)``; the shared options are in
:mod:`.options`, the printing in :mod:`.output`. Values in ``--params FILE.json`` and
``--set NAME=VALUE`` are SI, under the names of :class:`tire2d_core.TireParams`. Bad input
exits with code 2 and a one-line message.
"""

from __future__ import annotations

from .commands import build_parser, main

__all__ = ["main", "build_parser"]
