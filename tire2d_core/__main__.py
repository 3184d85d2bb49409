"""``python -m tire2d_core`` is the ``tire2d`` command."""

from .cli import main

raise SystemExit(main())
