"""The ``tire2d fe`` and ``tire2d fe-curve`` commands (finite-element reference model)."""

from __future__ import annotations

import argparse
import json
import math

from ..cli import UsageError, add_param_options, params_from_args, print_columns, print_table
from .beam import BEAM_LAWS
from .solve import DEFAULT_ELEMENTS, max_deflection

__all__ = ["add_fe_parsers", "FE_HANDLERS"]


def add_fe_parsers(sub) -> None:
    """Add the ``fe`` and ``fe-curve`` subcommands to the ``tire2d`` parser."""
    pf = sub.add_parser(
        "fe", help="finite-element (geometrically nonlinear) solution at a prescribed deflection"
    )
    add_param_options(pf)
    _add_fe_options(pf)
    pf.add_argument(
        "--deflection-mm",
        type=float,
        required=True,
        metavar="D",
        help="ground displacement from the inflated tire [mm], 0 < D ≤ R/4",
    )
    pf.add_argument("--json", action="store_true", help="print one JSON object (SI units)")

    pc = sub.add_parser(
        "fe-curve", help="finite-element load and counter-deflection over increasing deflections"
    )
    add_param_options(pc)
    _add_fe_options(pc)
    pc.add_argument(
        "--deflection-mm",
        type=float,
        nargs="+",
        default=None,
        metavar="D",
        help="deflections [mm] (default: --points equal steps up to the "
        "analytical deflection at θ_L = 20°)",
    )
    pc.add_argument(
        "--points",
        type=int,
        default=20,
        metavar="N",
        help="number of default deflections (default 20)",
    )
    fmt = pc.add_mutually_exclusive_group()
    fmt.add_argument("--csv", action="store_true", help="print CSV (SI units; the default)")
    fmt.add_argument("--json", action="store_true", help="print JSON (SI units)")


def _add_fe_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--linear",
        action="store_true",
        help="geometric nonlinearity off (small displacements about the inflated "
        "ring, the thesis's linear model)",
    )
    p.add_argument(
        "--elements",
        type=int,
        default=DEFAULT_ELEMENTS,
        metavar="N",
        help=f"elements on the half ring (default {DEFAULT_ELEMENTS})",
    )
    p.add_argument(
        "--beam-law",
        choices=BEAM_LAWS,
        default="centre-line",
        help="finite-strain law of the belt (default centre-line; docs/fe.md)",
    )


def _deflection_m(params, value_mm: float) -> float:
    top = max_deflection(params) * 1e3
    if not math.isfinite(value_mm) or not 0.0 < value_mm <= top:
        raise UsageError(
            f"--deflection-mm = {value_mm:g} is out of range; allowed range "
            f"(0, {top:.6g}] mm (0 < D ≤ R/4 for R = {params.R * 1e3:g} mm)"
        )
    return value_mm * 1e-3


def _cmd_fe(args: argparse.Namespace) -> int:
    from .solve import fe_solve

    params = params_from_args(args)
    D = _deflection_m(params, args.deflection_mm)
    sol = fe_solve(params, D, linear=args.linear, n_elements=args.elements, beam_law=args.beam_law)
    out = sol.scalars()
    if args.json:
        out["params"] = params.to_dict()
        print(json.dumps(out, allow_nan=False))
        return 0
    rows = [
        ("model", "FE, " + ("linear" if sol.linear else "geometrically nonlinear"), ""),
        ("deflection D", f"{sol.deflection * 1e3:.4f}", "mm"),
        ("load F", f"{sol.load * 1e-3:.5f}", "kN"),
        ("counter-deflection", f"{sol.counter_deflection * 1e3:.5f}", "mm"),
        ("contact length", f"{sol.contact_length * 1e3:.3f}", "mm"),
        ("contact edge θ_L", f"{sol.theta_L_deg:.4f}", "deg"),
        ("peak contact pressure", f"{out['peak_contact_pressure_Pa'] * 1e-5:.4f}", "bar"),
        ("elements (half ring)", f"{sol.n_elements}", ""),
    ]
    print_table(rows)
    return 0


def _cmd_fe_curve(args: argparse.Namespace) -> int:
    from .solve import fe_load_curve

    params = params_from_args(args)
    Ds = None
    if args.deflection_mm is not None:
        Ds = [_deflection_m(params, d) for d in args.deflection_mm]
    elif not 1 <= args.points <= 1000:
        raise UsageError(f"--points = {args.points} is out of range; allowed 1…1000")
    curve = fe_load_curve(
        params,
        Ds,
        linear=args.linear,
        n_elements=args.elements,
        beam_law=args.beam_law,
        n_points=args.points,
    )
    columns = {
        "deflection_m": curve.deflection,
        "load_N": curve.load,
        "counter_deflection_m": curve.counter_deflection,
        "contact_length_m": curve.contact_length,
        "theta_L_deg": curve.theta_L_deg,
    }
    print_columns(columns, as_json=args.json)
    return 0


FE_HANDLERS = {"fe": _cmd_fe, "fe-curve": _cmd_fe_curve}
