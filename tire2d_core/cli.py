"""Command-line interface: ``tire2d solve``, ``curve``, ``fit``, ``sweep``, ``fe``, ``fe-curve``,
``serve``.

Values in ``--params FILE.json`` and ``--set NAME=VALUE`` are SI, under the names of
:class:`tire2d_core.TireParams`. Bad input exits with code 2 and a one-line message.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from .errors import ConvergenceError
from .model.params import PRESETS, TireParams, parameter_specs, preset

__all__ = [
    "main",
    "build_parser",
    "params_from_args",
    "add_param_options",
    "print_table",
    "print_columns",
]


class UsageError(Exception):
    """Bad command-line input: printed as one line, exit code 2."""


def add_param_options(p: argparse.ArgumentParser) -> None:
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


def _add_model_options(p: argparse.ArgumentParser) -> None:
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


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``tire2d`` command."""
    parser = argparse.ArgumentParser(
        prog="tire2d",
        description="Analytical 2-D tire model (Lewis thesis): solve, sweep, or serve the "
        "dashboard.",
    )
    sub = parser.add_subparsers(dest="command", required=True)

    ps = sub.add_parser("solve", help="solve one loaded tire for a contact half-angle")
    add_param_options(ps)
    _add_model_options(ps)
    ps.add_argument(
        "--theta-L-deg",
        type=float,
        required=True,
        metavar="X",
        help="contact half-angle θ_L [deg], 0 < X ≤ 30",
    )
    ps.add_argument("--json", action="store_true", help="print one JSON object (SI units)")

    pc = sub.add_parser("curve", help="load vs deflection and counter-deflection over θ_L")
    add_param_options(pc)
    _add_model_options(pc)
    pc.add_argument(
        "--theta-L-deg",
        type=float,
        nargs="+",
        default=None,
        metavar="X",
        help="contact half-angles [deg] (default: 40 angles, 0.5°–20°)",
    )
    fmt = pc.add_mutually_exclusive_group()
    fmt.add_argument("--csv", action="store_true", help="print CSV (SI units)")
    fmt.add_argument("--json", action="store_true", help="print JSON (SI units)")

    _add_fit_parser(sub)
    from .fe.cli import add_fe_parsers
    from .sweep_cli import add_sweep_parser

    add_fe_parsers(sub)
    add_sweep_parser(sub, _add_model_options)

    pv = sub.add_parser("serve", help="start the dashboard (http://localhost:5006)")
    pv.add_argument("--port", type=int, default=5006)
    pv.add_argument(
        "--address", default=None, help="address to listen on (default: all interfaces)"
    )
    pv.add_argument(
        "--allow-websocket-origin",
        action="append",
        default=None,
        metavar="HOST[:PORT]",
        help="allowed websocket origin; repeatable (default: localhost:PORT, or "
        "the TIRE2D_ALLOW_WEBSOCKET_ORIGIN environment variable, "
        "comma-separated)",
    )
    pv.add_argument("--show", action="store_true", help="open a browser")
    return parser


def _add_fit_parser(sub) -> None:
    from .studies.fit import STIFFNESS_NAMES

    pf = sub.add_parser("fit", help="fit stiffnesses to measured load-deflection data (CSV)")
    pf.add_argument(
        "data",
        metavar="DATA.csv",
        help="header pressure_bar, deflection_mm, load_kN[, counter_deflection_mm]",
    )
    pf.add_argument(
        "--free",
        nargs="+",
        required=True,
        metavar="NAME",
        help=f"parameters to fit, from {', '.join(STIFFNESS_NAMES)}",
    )
    pf.add_argument(
        "--per-pressure",
        nargs="+",
        default=[],
        metavar="NAME",
        help="free parameters fitted with one value per pressure (e.g. F_p)",
    )
    pf.add_argument(
        "--k-theta-linear",
        action="store_true",
        help="fit K_theta = C*P + D (2.1.20): C and D free instead of K_theta",
    )
    pf.add_argument(
        "--bound",
        action="append",
        default=[],
        metavar="NAME=LO:HI",
        help="bounds of a free parameter, SI (default: its allowed range)",
    )
    pf.add_argument(
        "--start",
        dest="preset",
        default="thesis-2bar",
        choices=sorted(PRESETS),
        help="start design and fixed values (default: thesis-2bar)",
    )
    pf.add_argument(
        "--params", metavar="FILE.json", help="JSON object of SI values overriding the start preset"
    )
    pf.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="override one SI start value",
    )
    _add_model_options(pf)
    pf.add_argument(
        "--max-nfev",
        type=int,
        default=100,
        metavar="N",
        help="most residual evaluations of least squares, Jacobians not counted (default 100)",
    )
    pf.add_argument("--json", action="store_true", help="print one JSON object (SI units)")


def _parse_value(name: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f"--set {name}={text}: value must be a number (SI units)") from None
    return value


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


def _model_kwargs(args: argparse.Namespace) -> dict[str, object]:
    return {
        "corrected": not args.linear,
        "sidewall_law": "three-region" if args.three_region else "bilinear",
        "m": args.m,
    }


def _json_default(x: object) -> object:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    raise TypeError(type(x).__name__)


def _cmd_solve(args: argparse.Namespace) -> int:
    from .model.solver import solve

    params = params_from_args(args)
    sol = solve(params, args.theta_L_deg, n_theta=73, **_model_kwargs(args))
    out = sol.scalars()
    if args.json:
        out["params"] = params.to_dict()
        print(json.dumps(out, default=_json_default, allow_nan=False))
    else:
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
        ]
        print_table(rows)
    return 0


def _cmd_curve(args: argparse.Namespace) -> int:
    from .model.solver import load_curve

    params = params_from_args(args)
    curve = load_curve(params, args.theta_L_deg, **_model_kwargs(args))
    columns = {
        "theta_L_deg": curve.theta_L_deg,
        "deflection_m": curve.deflection,
        "load_N": curve.load,
        "load_structural_N": curve.load_structural,
        "counter_deflection_m": curve.counter_deflection,
        "p_star_Pa": curve.p_star,
        "theta_s_deg": curve.theta_s * 180.0 / math.pi,
        "contact_length_m": curve.contact_length,
    }
    print_columns(columns, as_json=args.json)
    return 0


def print_table(rows: Sequence[tuple[str, str, str]]) -> None:
    """Print ``(quantity, value, unit)`` rows as an aligned table."""
    width = max(len(r[0]) for r in rows)
    for name, value, unit in rows:
        print(f"{name:<{width}}  {value} {unit}".rstrip())


def print_columns(columns: dict[str, Sequence[float]], as_json: bool) -> None:
    """Print equal-length columns as CSV (a header, 10 significant digits) or one JSON object
    of lists (non-finite values as null)."""
    if as_json:
        print(
            json.dumps(
                {k: [float(x) for x in v] for k, v in columns.items()}, default=_json_default
            )
        )
        return
    writer = csv.writer(sys.stdout, lineterminator="\n")
    writer.writerow(columns)
    for row in zip(*columns.values(), strict=True):
        writer.writerow([f"{x:.10g}" for x in row])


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


def _cmd_fit(args: argparse.Namespace) -> int:
    from .studies.fit import fit
    from .studies.measurements import read_measurements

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
        **_model_kwargs(args),
    )
    if args.json:
        print(json.dumps(result.to_dict(), allow_nan=False))
    else:
        specs = {s.name: s for s in parameter_specs()}
        print(
            f"fit of {len(data)} points at "
            f"{', '.join(f'{P * 1e-5:g}' for P in data.pressures)} bar: {result.message}"
        )
        for label in result.free:
            spec = specs.get(label.split("@")[0])
            scale, unit = (
                (spec.display_scale, spec.display_unit) if spec else (1.0, result.unit(label))
            )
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


def _cmd_sweep(args: argparse.Namespace) -> int:
    from .sweep_cli import run

    return run(args)


def _cmd_serve(args: argparse.Namespace) -> int:
    from app.server import serve  # the core imports the app only here

    return serve(
        port=args.port,
        address=args.address,
        allow_websocket_origin=args.allow_websocket_origin,
        show=args.show,
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``tire2d`` console script; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handlers = {
        "solve": _cmd_solve,
        "curve": _cmd_curve,
        "fit": _cmd_fit,
        "sweep": _cmd_sweep,
        "serve": _cmd_serve,
    }
    from .fe.cli import FE_HANDLERS

    handlers.update(FE_HANDLERS)
    try:
        return handlers[args.command](args)
    except (UsageError, ValueError) as e:
        print(f"tire2d {args.command}: error: {e}", file=sys.stderr)
        return 2
    except ConvergenceError as e:
        print(f"tire2d {args.command}: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `tire2d curve --csv | head`
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
