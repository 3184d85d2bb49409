"""``tire2d solve``: one loaded tire at a contact half-angle, a load or a deflection, as a
table or JSON."""

from __future__ import annotations

import argparse
import json
import math
import sys

from ..model.inverse import THETA_L_RANGE_DEG
from ..model.params import THETA_L_MAX_DEG
from .options import add_model_options, add_param_options, model_kwargs, params_from_args
from .output import one_line, print_table

__all__ = ["register"]


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``solve`` to the ``tire2d`` parser."""
    p = commands.add_parser(
        "solve", help="solve one loaded tire for a contact half-angle, a load or a deflection"
    )
    add_param_options(p)
    add_model_options(p)
    given = p.add_mutually_exclusive_group(required=True)
    given.add_argument(
        "--theta-L-deg",
        type=float,
        metavar="X",
        help=f"contact half-angle θ_L [deg], 0 < X ≤ {THETA_L_MAX_DEG:g}",
    )
    lo, hi = THETA_L_RANGE_DEG
    given.add_argument(
        "--load-kN",
        type=float,
        metavar="F",
        help=f"prescribed vertical load F [kN] (the θ_L in [{lo:g}, {hi:g}] deg that gives it)",
    )
    given.add_argument(
        "--deflection-mm",
        type=float,
        metavar="D",
        help="prescribed deflection D from the inflated tire [mm] (found like --load-kN)",
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="print one JSON object (SI units; non-finite numbers as null)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..model.solver import solve  # here: the solver imports scipy (commands.py)

    params = params_from_args(args)
    if args.load_kN is not None:
        given = {"load": args.load_kN * 1e3}
    elif args.deflection_mm is not None:
        given = {"deflection": args.deflection_mm * 1e-3}
    else:
        given = {"theta_L_deg": args.theta_L_deg}
    sol = solve(params, **given, n_theta=73, **model_kwargs(args))
    for w in sol.warnings:
        print(f"warning: {one_line(w)}", file=sys.stderr)
    if args.json:
        print(json.dumps(sol.to_dict(), allow_nan=False))
        return 0
    v = sol.validity
    rows = [
        ("θ_L", f"{sol.theta_L_deg:.4f}", "deg"),
        ("θ_S", f"{sol.theta_s_deg:.4f}", "deg"),
        ("deflection D", f"{sol.deflection * 1e3:.4f}", "mm"),
        ("load F", f"{sol.load * 1e-3:.5f}", "kN"),
        ("structural load F_s", f"{sol.load_structural * 1e-3:.5f}", "kN"),
        ("P*", f"{sol.p_star * 1e-5:.5f}", "bar"),
        ("counter-deflection", f"{sol.counter_deflection * 1e3:.5f}", "mm"),
        ("contact length", f"{sol.contact_length * 1e3:.3f}", "mm"),
        ("mean contact pressure", f"{sol.mean_pressure * 1e-5:.4f}", "bar"),
        ("peak contact pressure", f"{sol.peak_pressure * 1e-5:.4f}", "bar"),
        ("N(θ_L)", f"{sol.N_edge * 1e-3:.4f}", "kN"),
        ("regions", ", ".join(sol.region_kinds), ""),
        ("inflation strain u_r0/R", _pct(v.inflation_strain), "%"),
        ("largest belt strain |N|/EA", _pct(v.belt_strain), "%"),
        ("largest rotation |φ|", _deg(v.rotation), "deg"),
        ("largest shear |V|/GA", _deg(v.shear_angle), "deg"),
        ("D/R", _pct(v.deflection_ratio), "%"),
        ("smallest contact pressure", f"{v.min_contact_pressure * 1e-5:.4f}", "bar"),
        ("θ_S found", "yes" if v.theta_s_found else "no", ""),
        ("outside the model's assumptions", f"{len(sol.assumption_warnings)} warning(s)", ""),
    ]
    print_table(rows)
    return 0


def _pct(x: float) -> str:
    return f"{100.0 * x:.4g}"


def _deg(x: float) -> str:
    return f"{math.degrees(x):.4g}"
