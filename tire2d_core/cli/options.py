"""Options and helpers shared by the ``tire2d`` commands: the design (preset, ``--params``,
``--set``), the model options, and reading JSON files.

Values in ``--params FILE.json`` and ``--set NAME=VALUE`` are SI, under the names of
:class:`tire2d_core.TireParams`.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..errors import UsageError
from ..model.params import PRESETS, TireParams, parameter_specs, preset

__all__ = [
    "add_param_options",
    "add_model_options",
    "model_kwargs",
    "params_from_args",
    "read_json_object",
]


def add_param_options(p: argparse.ArgumentParser) -> None:
    """``--preset``, ``--params FILE.json`` and ``--set NAME=VALUE`` (the design, SI)."""
    names = ", ".join(s.name for s in parameter_specs())
    p.add_argument(
        "--preset",
        default="thesis-2bar",
        choices=sorted(PRESETS),
        help="base parameter set (default: thesis-2bar)",
    )
    p.add_argument(
        "--params", metavar="FILE.json", help="JSON object of SI values overriding the preset"
    )
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=f"override one SI value; names: {names}",
    )


def add_model_options(p: argparse.ArgumentParser) -> None:
    """``--linear``, ``--three-region`` and ``--m`` (read back by :func:`model_kwargs`)."""
    p.add_argument(
        "--linear",
        action="store_true",
        help="report the linear solution at P (no P* correction, section 2.6)",
    )
    p.add_argument(
        "--three-region",
        action="store_true",
        help="use the thesis's three-region sidewall law instead of the true "
        "bilinear law (model notes §5)",
    )
    p.add_argument(
        "--m",
        type=int,
        default=None,
        metavar="M",
        help="use the thesis's finite series with M+1 pressure terms "
        "(default: the converged solution)",
    )


def model_kwargs(args: argparse.Namespace) -> dict[str, object]:
    """The keyword arguments of :func:`tire2d_core.solve` given by :func:`add_model_options`."""
    return {
        "corrected": not args.linear,
        "sidewall_law": "three-region" if args.three_region else "bilinear",
        "m": args.m,
    }


def read_json_object(flag: str, path: Path, what: str = "a JSON object") -> dict:
    """The JSON object in ``path`` (given with ``flag``); UsageError naming the problem."""
    try:
        data = json.loads(path.read_text())
    except OSError as e:
        raise UsageError(f"{flag} {path}: cannot read ({e.strerror})") from None
    except json.JSONDecodeError as e:
        raise UsageError(f"{flag} {path}: not valid JSON ({e.msg} at line {e.lineno})") from None
    if not isinstance(data, dict):
        raise UsageError(f"{flag} {path}: expected {what}")
    return data


def _parse_value(name: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--set {name}={text}: value must be a number (SI units)") from None
    return value


def params_from_args(args: argparse.Namespace) -> TireParams:
    """Preset, then ``--params`` file, then ``--set`` overrides; validated."""
    base = preset(args.preset)
    values: dict[str, float] = {}
    known = {s.name for s in parameter_specs()}
    if args.params:
        path = Path(args.params)
        data = read_json_object("--params", path, "a JSON object of SI values by name")
        for k, v in data.items():
            if k not in known:
                raise UsageError(
                    f"--params {path}: unknown parameter {k!r}; known: {', '.join(sorted(known))}"
                )
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise UsageError(f"--params {path}: {k} must be a number (SI units), got {v!r}")
            values[k] = float(v)
    for item in args.overrides:
        if "=" not in item:
            raise UsageError(f"--set {item}: expected NAME=VALUE")
        name, text = item.split("=", 1)
        name = name.strip()
        if name not in known:
            raise UsageError(
                f"--set {item}: unknown parameter {name!r}; known: {', '.join(sorted(known))}"
            )
        values[name] = _parse_value(name, text.strip())
    try:
        return base.replace(**values)
    except ValueError as e:
        raise UsageError(str(e)) from None
