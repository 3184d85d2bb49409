"""The ``tire2d`` command: a parser made of the commands' own ``register`` functions.

Every command is a module here with ``register(commands)``, which adds its subparser and sets
``run`` (a function of the parsed arguments returning the exit code). Commands of layers
above the core (the dashboard's ``serve``) register the same way through the entry-point
group ``tire2d.commands``, so the core never imports them.

Every invocation builds the whole parser, so a command module imports at its top only what
its options need (the parameter specs, the sidewall package, numpy) and imports its heavy
machinery (the solver, the fit, the FE: scipy) inside ``run``. ``tire2d sidewall`` and
``import tire2d_core.cli`` then never import scipy (issue 14: the command in under 1 s;
tests/test_cli_startup.py).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from importlib.metadata import entry_points

from ..errors import Tire2dError
from . import curve, fe, fe_curve, fit, modes, sidewall, solve, sweep
from .output import one_line

__all__ = ["main", "build_parser", "PLUGIN_GROUP"]

#: Entry-point group of commands from other packages: ``NAME = "module:register"``.
PLUGIN_GROUP = "tire2d.commands"

_BUILT_IN: tuple[Callable[[argparse._SubParsersAction], None], ...] = (
    solve.register,
    curve.register,
    fit.register,
    sweep.register,
    fe.register,
    fe_curve.register,
    sidewall.register,
    modes.register,
)


def _plugins() -> list[Callable[[argparse._SubParsersAction], None]]:
    return [ep.load() for ep in sorted(entry_points(group=PLUGIN_GROUP), key=lambda e: e.name)]


def _parser() -> tuple[argparse.ArgumentParser, argparse._SubParsersAction]:
    parser = argparse.ArgumentParser(
        prog="tire2d",
        description="Analytical 2-D tire model (Lewis thesis): solve, sweep, or serve the "
        "dashboard.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    for register in (*_BUILT_IN, *_plugins()):
        register(commands)
    return parser, commands


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``tire2d`` command."""
    return _parser()[0]


#: Commands that come from other packages, and what to do when one is missing.
_PLUGIN_HINTS = {
    "serve": "the dashboard is not installed (its command joins through the entry point "
    f"group {PLUGIN_GROUP}): run `pip install .` in the checkout, or `panel serve app/main.py`",
}


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``tire2d`` console script; returns the exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser, commands = _parser()
    command = argv[0] if argv else None
    if command in _PLUGIN_HINTS and command not in commands.choices:
        print(f"tire2d {command}: error: {_PLUGIN_HINTS[command]}", file=sys.stderr)
        return 2
    args = parser.parse_args(argv)
    try:
        return args.run(args)
    except (Tire2dError, ValueError) as e:
        print(f"tire2d {args.command}: error: {one_line(e)}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `tire2d curve --csv | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
