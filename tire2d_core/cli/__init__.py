"""Command-line interface: ``tire2d solve``, ``curve``, ``fit``, ``sweep``, ``fe``,
``fe-curve`` (and ``serve`` from the dashboard package).

One module per command, each with ``register(commands)``; the shared options are in
:mod:`.options`, the printing in :mod:`.output`. Values in ``--params FILE.json`` and
``--set NAME=VALUE`` are SI, under the names of :class:`tire2d_core.TireParams`. Bad input
exits with code 2 and a one-line message.
"""

from __future__ import annotations

import os

# One BLAS thread, set before numpy loads: the solver's matrices are small (expm of 6 x 6), and
# OpenBLAS's threads fighting over a busy machine's cores made a non-pneumatic solve take
# 500 ms instead of 3 ms. A value the user exported is kept. (Library users: README, Python.)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from .commands import build_parser, main  # noqa: E402

__all__ = ["main", "build_parser"]
