"""``tire2d fit``: fit stiffnesses to measured data — load–deflection (a CSV file), and
optionally an inflation and a torsion test (the thesis's four tests)."""

from __future__ import annotations

import argparse
import json
import math
from collections.abc import Sequence
from pathlib import Path

from ..errors import UsageError
from ..model.params import PRESETS, parameter_specs
from ..studies.fit_unknowns import STIFFNESS_NAMES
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
        "--inflation",
        metavar="FILE.csv",
        help="inflation test, header pressure_bar, expansion_mm (belt radius growth from 0 bar)",
    )
    p.add_argument(
        "--torsion",
        metavar="FILE.csv",
        help="torsion test, header pressure_bar, rotation_deg, torque_Nm",
    )
    p.add_argument(
        "--sw-mm",
        type=float,
        default=90.0,
        metavar="MM",
        help="sidewall cord length between its ends, for the F_p that --k-theta-linear "
        "implies, F_p = C*P*SW (2.1.21) (default 90, the thesis's reference sidewall)",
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
    # here: the fit imports scipy.optimize and the solver (commands.py)
    from ..studies.fit import fit
    from ..studies.measurements import read_inflation, read_measurements, read_torsion

    start = params_from_args(args)
    bounds = _parse_bounds(args.bound)
    data = read_measurements(Path(args.data))
    inflation = read_inflation(Path(args.inflation)) if args.inflation else None
    torsion = read_torsion(Path(args.torsion)) if args.torsion else None
    if not (math.isfinite(args.sw_mm) and args.sw_mm > 0):
        raise UsageError(f"--sw-mm {args.sw_mm:g}: allowed range SW > 0 mm")
    result = fit(
        data,
        args.free,
        start=start,
        bounds=bounds,
        per_pressure=args.per_pressure,
        k_theta_linear_in_pressure=args.k_theta_linear,
        inflation=inflation,
        torsion=torsion,
        SW=args.sw_mm * 1e-3,
        max_nfev=args.max_nfev,
        **model_kwargs(args),
    )
    if args.json:
        print(json.dumps(result.to_dict(), allow_nan=False))
        return 0 if result.success else 1
    specs = {s.name: s for s in parameter_specs()}
    tests = "".join(
        f", {len(d)} {kind} points"
        for kind, d in (("inflation", inflation), ("torsion", torsion))
        if d is not None
    )
    print(
        f"fit of {len(data)} points at "
        f"{', '.join(f'{P * 1e-5:g}' for P in data.pressures)} bar{tests}: {result.message}"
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
        + (
            f", expansion {result.rms_expansion_m * 1e3:.4g} mm"
            if math.isfinite(result.rms_expansion_m)
            else ""
        )
        + (
            f", torque {result.rms_torque_Nm:.4g} N·m"
            if math.isfinite(result.rms_torque_Nm)
            else ""
        )
        + f"; {result.nfev} model evaluations"
    )
    for P, F_p, (lo, hi) in result.implied_F_p:
        print(
            f"  F_p implied by C at {P * 1e-5:g} bar (C·P·SW, 2.1.21, SW = {args.sw_mm:g} mm): "
            f"{F_p:.5g} N/m   95 % CI [{lo:.5g}, {hi:.5g}]"
        )
    for w in result.warnings:
        print(f"warning: {w}")
    for n in result.notes:
        print(f"note: {n}")
    return 0 if result.success else 1
