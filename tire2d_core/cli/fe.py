"""``tire2d fe``: the finite-element reference model at a prescribed deflection."""

from __future__ import annotations

import argparse
import json
import math

from ..errors import UsageError
from ..fe.beam import BEAM_LAWS
from ..fe.solve import DEFAULT_ELEMENTS, fe_solve, max_deflection
from ..model.params import TireParams
from .options import add_param_options, params_from_args
from .output import print_table

__all__ = ["register", "add_fe_options", "deflection_m"]


def add_fe_options(p: argparse.ArgumentParser) -> None:
    """``--linear``, ``--elements`` and ``--beam-law`` of the FE commands."""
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


def deflection_m(params: TireParams, value_mm: float) -> float:
    """``--deflection-mm`` in metres, checked against 0 < D ≤ R/4."""
    top = max_deflection(params) * 1e3
    if not math.isfinite(value_mm) or not 0.0 < value_mm <= top:
        raise UsageError(
            f"--deflection-mm = {value_mm:g} is out of range; allowed range "
            f"(0, {top:.6g}] mm (0 < D ≤ R/4 for R = {params.R * 1e3:g} mm)"
        )
    return value_mm * 1e-3


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``fe`` to the ``tire2d`` parser."""
    p = commands.add_parser(
        "fe", help="finite-element (geometrically nonlinear) solution at a prescribed deflection"
    )
    add_param_options(p)
    add_fe_options(p)
    p.add_argument(
        "--deflection-mm",
        type=float,
        required=True,
        metavar="D",
        help="ground displacement from the inflated tire [mm], 0 < D ≤ R/4",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object (SI units)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    params = params_from_args(args)
    D = deflection_m(params, args.deflection_mm)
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
