"""``tire2d fe``: the finite-element reference model at a prescribed deflection."""

from __future__ import annotations

import argparse
import json
import math

from ..errors import UsageError
from ..fe.beam import BEAM_LAWS
from ..fe.membrane import (
    DEFAULT_SIDEWALLS,
    L_REFERENCE,
    SIDEWALL_LAWS,
    W_REFERENCE,
    check_membrane_geometry,
)
from ..fe.mesh import DEFAULT_ELEMENTS
from ..model.params import TireParams
from .options import add_param_options, params_from_args
from .output import print_table

__all__ = ["register", "add_fe_options", "deflection_m", "fe_kwargs"]


def add_fe_options(p: argparse.ArgumentParser) -> None:
    """``--linear``, ``--elements``, ``--beam-law`` and the sidewall law of the FE commands
    (read back by :func:`fe_kwargs`)."""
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
    p.add_argument(
        "--sidewall",
        choices=SIDEWALL_LAWS,
        default="springs",
        help="radial sidewall law: the entered springs (default) or the inflated "
        "inextensible membrane of thesis 2.1 (needs P > 0; docs/fe.md)",
    )
    p.add_argument(
        "--sidewall-L-mm",
        type=float,
        default=L_REFERENCE * 1e3,
        metavar="L",
        help=f"membrane: chord of the inflated sidewall [mm] (default {L_REFERENCE * 1e3:g}, "
        "the thesis's reference sidewall)",
    )
    p.add_argument(
        "--sidewall-W-mm",
        type=float,
        default=W_REFERENCE * 1e3,
        metavar="W",
        help=f"membrane: sagitta (bulge) of the inflated sidewall [mm], 0 < W < L/2 "
        f"(default {W_REFERENCE * 1e3:g})",
    )
    p.add_argument(
        "--sidewalls",
        type=int,
        default=DEFAULT_SIDEWALLS,
        metavar="N",
        help=f"membrane: sidewalls the 2-D model lumps, 1 or 2 (default {DEFAULT_SIDEWALLS}: "
        "a tire has two)",
    )


def fe_kwargs(args: argparse.Namespace, params: TireParams) -> dict[str, object]:
    """Keyword arguments of :func:`fe_solve` / :func:`fe_load_curve` from the options; the
    sidewall geometry checked in mm under the option names."""
    kw: dict[str, object] = {
        "linear": args.linear,
        "n_elements": args.elements,
        "beam_law": args.beam_law,
        "sidewall": args.sidewall,
    }
    if args.sidewall == "membrane":
        L, W = check_membrane_geometry(
            args.sidewall_L_mm * 1e-3,
            args.sidewall_W_mm * 1e-3,
            params.R,
            names=("--sidewall-L-mm", "--sidewall-W-mm"),
            scale=1e3,
            unit="mm",
        )
        if args.sidewalls not in (1, 2):
            raise UsageError(f"--sidewalls = {args.sidewalls} is out of range; allowed 1 or 2")
        kw.update(sidewall_L=L, sidewall_W=W, sidewalls=args.sidewalls)
    return kw


def deflection_m(params: TireParams, value_mm: float) -> float:
    """``--deflection-mm`` in metres, checked against 0 < D ≤ R/4."""
    from ..fe.solve import max_deflection  # here: the FE solver imports scipy (commands.py)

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
    from ..fe.solve import fe_solve  # here: the FE solver imports scipy (commands.py)

    params = params_from_args(args)
    D = deflection_m(params, args.deflection_mm)
    sol = fe_solve(params, D, **fe_kwargs(args, params))
    out = sol.scalars()
    if args.json:
        out["params"] = params.to_dict()
        print(json.dumps(out, allow_nan=False))
        return 0
    rows = [
        ("model", "FE, " + ("linear" if sol.linear else "geometrically nonlinear"), ""),
        ("sidewall", sol.sidewall.text(), ""),
        ("sidewall pull F_p", f"{sol.sidewall.F_p:.6g}", "N/m"),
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
