"""``tire2d curve``: load vs deflection and counter-deflection over θ_L, as CSV or JSON."""

from __future__ import annotations

import argparse
import math

from ..model.validity import validity_columns
from .options import add_model_options, add_param_options, model_kwargs, params_from_args
from .output import print_columns

__all__ = ["register"]


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``curve`` to the ``tire2d`` parser."""
    p = commands.add_parser("curve", help="load vs deflection and counter-deflection over θ_L")
    add_param_options(p)
    add_model_options(p)
    p.add_argument(
        "--theta-L-deg",
        type=float,
        nargs="+",
        default=None,
        metavar="X",
        help="contact half-angles [deg] (default: 40 angles, 0.5°–20°)",
    )
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument(
        "--csv",
        action="store_true",
        help="print CSV (SI units; each angle's validity figures and assumption warnings too)",
    )
    fmt.add_argument("--json", action="store_true", help="print JSON (SI units)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..model.solver import load_curve  # here: the solver imports scipy (commands.py)

    params = params_from_args(args)
    curve = load_curve(params, args.theta_L_deg, **model_kwargs(args))
    columns = {
        "theta_L_deg": curve.theta_L_deg,
        "deflection_m": curve.deflection,
        "load_N": curve.load,
        "load_structural_N": curve.load_structural,
        "counter_deflection_m": curve.counter_deflection,
        "p_star_Pa": curve.p_star,
        "theta_s_deg": curve.theta_s * 180.0 / math.pi,
        "contact_length_m": curve.contact_length,
        **validity_columns(curve.validity),
        "warnings": ["; ".join(w) for w in curve.assumption_warnings],
    }
    print_columns(columns, as_json=args.json)
    return 0
