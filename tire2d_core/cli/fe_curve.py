"""``tire2d fe-curve``: finite-element load and counter-deflection over deflections."""

from __future__ import annotations

import argparse

from ..errors import UsageError
from .fe import add_fe_options, deflection_m, fe_kwargs
from .options import add_param_options, params_from_args
from .output import print_columns

__all__ = ["register"]


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``fe-curve`` to the ``tire2d`` parser."""
    p = commands.add_parser(
        "fe-curve", help="finite-element load and counter-deflection over increasing deflections"
    )
    add_param_options(p)
    add_fe_options(p)
    p.add_argument(
        "--deflection-mm",
        type=float,
        nargs="+",
        default=None,
        metavar="D",
        help="deflections [mm] (default: --points equal steps up to the "
        "analytical deflection at θ_L = 20°)",
    )
    p.add_argument(
        "--points",
        type=int,
        default=20,
        metavar="N",
        help="number of default deflections (default 20)",
    )
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("--csv", action="store_true", help="print CSV (SI units; the default)")
    fmt.add_argument("--json", action="store_true", help="print JSON (SI units)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..fe.solve import fe_load_curve  # here: the FE solver imports scipy (commands.py)

    params = params_from_args(args)
    Ds = None
    if args.deflection_mm is not None:
        Ds = [deflection_m(params, d) for d in args.deflection_mm]
    elif not 1 <= args.points <= 1000:
        raise UsageError(f"--points = {args.points} is out of range; allowed 1…1000")
    curve = fe_load_curve(params, Ds, n_points=args.points, **fe_kwargs(args, params))
    columns = {
        "deflection_m": curve.deflection,
        "load_N": curve.load,
        "counter_deflection_m": curve.counter_deflection,
        "contact_length_m": curve.contact_length,
        "theta_L_deg": curve.theta_L_deg,
    }
    print_columns(columns, as_json=args.json)
    return 0
