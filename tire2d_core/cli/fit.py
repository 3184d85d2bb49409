"""``tire2d fit``: fit stiffnesses to measured load–deflection data (a CSV file)."""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Sequence
from pathlib import Path

from ..errors import UsageError
from ..model.params import PRESETS, parameter_specs
from ..studies.fit import STIFFNESS_NAMES, fit
from ..studies.measurements import read_measurements
from .options import add_model_options, model_kwargs, params_from_args

__all__ = ["register"]


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``fit`` to the ``tire2d`` parser."""
    p = commands.add_parser("fit", help="fit stiffnesses to measured load-deflection data (CSV)")
    p.add_argument(
        "data",
        metavar="DATA.csv",
        help="header pressure_bar, deflection_mm, load_kN[, counter_deflection_mm]",
    )
    p.add_argument(
        "--free",
        nargs="+",
        required=True,
        metavar="NAME",
        help=f"parameters to fit, from {', '.join(STIFFNESS_NAMES)}",
    )
    p.add_argument(
        "--per-pressure",
        nargs="+",
        default=[],
        metavar="NAME",
        help="free parameters fitted with one value per pressure (e.g. F_p)",
    )
    p.add_argument(
        "--k-theta-linear",
        action="store_true",
        help="fit K_theta = C*P + D (2.1.20): C and D free instead of K_theta",
    )
    p.add_argument(
        "--bound",
        action="append",
        default=[],
        metavar="NAME=LO:HI",
        help="bounds of a free parameter, SI (default: its allowed range)",
    )
    p.add_argument(
        "--start",
        dest="preset",
        default="thesis-2bar",
        choices=sorted(PRESETS),
        help="start design and fixed values (default: thesis-2bar)",
    )
    p.add_argument(
        "--params", metavar="FILE.json", help="JSON object of SI values overriding the start preset"
    )
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override one SI start value",
    )
    add_model_options(p)
    p.add_argument(
        "--max-nfev",
        type=int,
        default=100,
        metavar="N",
        help="most residual evaluations of least squares, Jacobians not counted (default 100)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.set_defaults(run=run)


def _parse_bounds(items: Sequence[str]) -> dict[str, tuple[float, float]]:
    out = {}
    for item in items:
        name, sep, rng = item.partition("=")
        lo, sep2, hi = rng.partition(":")
        try:
            if not (sep and sep2):
                raise ValueError
            out[name.strip()] = (float(lo), float(hi))
        except ValueError:
            raise UsageError(
                f"--bound {item}: expected NAME=LO:HI in SI units, e.g. EI=1:100"
            ) from None
    return out


def run(args: argparse.Namespace) -> int:
    start = params_from_args(args)
    bounds = _parse_bounds(args.bound)
    data = read_measurements(Path(args.data))
    result = fit(
        data,
        args.free,
        start=start,
        bounds=bounds,
        per_pressure=args.per_pressure,
        k_theta_linear_in_pressure=args.k_theta_linear,
        max_nfev=args.max_nfev,
        **model_kwargs(args),
    )
    if args.json:
        print(json.dumps(result.to_dict(), allow_nan=False))
        return 0 if result.success else 1
    specs = {s.name: s for s in parameter_specs()}
    print(
        f"fit of {len(data)} points at "
        f"{', '.join(f'{P * 1e-5:g}' for P in data.pressures)} bar: {result.message}"
    )
    for label in result.free:
        spec = specs.get(label.split("@")[0])
        scale, unit = (spec.display_scale, spec.display_unit) if spec else (1.0, result.unit(label))
        v, se = result.values[label] * scale, result.stderr[label] * scale
        lo, hi = (x * scale for x in result.ci95[label])
        print(f"  {label:<16} {v:.5g} ± {se:.3g} {unit}   95 % CI [{lo:.5g}, {hi:.5g}]")
    print(
        f"  RMS load residual {result.rms_load_N * 1e-3:.4g} kN"
        + (
            f", counter-deflection {result.rms_counter_deflection_m * 1e3:.4g} mm"
            if math.isfinite(result.rms_counter_deflection_m)
            else ""
        )
        + f"; {result.nfev} model evaluations"
    )
    for w in result.warnings:
        print(f"warning: {w}")
    for n in result.notes:
        print(f"note: {n}")
    return 0 if result.success else 1
