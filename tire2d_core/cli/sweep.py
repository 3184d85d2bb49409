"""``tire2d sweep``: the command-line face of :mod:`tire2d_core.studies.sweep`.

Designs from ``--designs FILE.csv`` (SI columns named as the parameters; the rest from
``--base``) or from a sampling spec (``--spec SPEC.json`` and/or ``--method``, ``--n``,
``--seed``, ``--range``); output ``--out FILE.parquet``. Deflections and the reference load
are given in mm and kN here (the output's columns are SI). Bad input exits with code 2 and a
one-line message; an interrupted sweep (Ctrl-C) exits with 130 and resumes when rerun.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from ..errors import SweepError, UsageError
from ..model.params import PRESETS
from .options import add_model_options, model_kwargs, read_json_object

__all__ = ["register"]


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``sweep`` to the ``tire2d`` parser."""
    p = commands.add_parser(
        "sweep",
        help="many designs, one load–deflection curve each, to a Parquet file",
        description="Sweep a design space: designs from a CSV file or a sampling spec; one "
        "row per design, in input order, in a Parquet file. Rerunning the same "
        "command resumes an interrupted sweep.",
    )
    src = p.add_argument_group("designs (a CSV file, or a sampling spec)")
    src.add_argument(
        "--designs",
        metavar="FILE.csv",
        help="CSV of designs: columns named as the parameters, SI units",
    )
    src.add_argument(
        "--carry",
        action="append",
        default=[],
        metavar="COLUMN",
        help="copy this non-parameter CSV column (e.g. an ID) to the output; repeatable",
    )
    src.add_argument(
        "--spec",
        metavar="SPEC.json",
        help='sampling spec: {"method": "lhs"|"grid", "n": N, "seed": S, '
        '"ranges": {"EI": {"min": 1, "max": 50, "scale": "log"}, ...}}',
    )
    src.add_argument(
        "--method",
        choices=("lhs", "grid"),
        default=None,
        help="Latin hypercube (default) or full-factorial grid",
    )
    src.add_argument("--n", type=int, default=None, metavar="N", help="number of designs")
    src.add_argument(
        "--seed",
        type=int,
        default=None,
        metavar="S",
        help="seed of the Latin hypercube (default 0)",
    )
    src.add_argument(
        "--range",
        dest="ranges",
        action="append",
        default=[],
        metavar="NAME=MIN:MAX[:SCALE[:LEVELS]]",
        help="sample NAME (SI) between MIN and MAX; SCALE log or linear (default: "
        "the parameter's own); LEVELS for a grid; repeatable",
    )
    src.add_argument(
        "--base",
        default=None,
        choices=sorted(PRESETS),
        help="preset the parameters not given come from (default thesis-2bar)",
    )
    out = p.add_argument_group("outputs")
    out.add_argument("--out", required=True, metavar="FILE.parquet", help="output file")
    out.add_argument(
        "--deflection-mm",
        type=float,
        nargs="+",
        default=[10.0, 20.0],
        metavar="D",
        help="deflections at which the load is reported [mm] (default 10 20)",
    )
    out.add_argument(
        "--load-kN",
        type=float,
        default=1.0,
        metavar="F",
        help="reference load for the vertical stiffness, counter-deflection, "
        "contact length and P* [kN] (default 1)",
    )
    out.add_argument(
        "--curve-deg",
        type=float,
        nargs="+",
        default=None,
        metavar="A",
        help="contact half-angles of each design's curve [deg] (default: 20 "
        "angles 20·(k/20)^1.5, 0.22°–20°)",
    )
    add_model_options(p)
    run_g = p.add_argument_group("running")
    run_g.add_argument(
        "--chunk-size",
        type=int,
        default=None,
        metavar="K",
        help="designs per chunk (default 500): the unit of work and of resuming",
    )
    where = run_g.add_mutually_exclusive_group()
    where.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="N",
        help="local processes (default: all cores; 1 = this process)",
    )
    where.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="start a local Dask cluster with N worker processes",
    )
    where.add_argument(
        "--scheduler",
        default=None,
        metavar="tcp://HOST:PORT",
        help="run on an existing Dask cluster (its workers need tire2d)",
    )
    run_g.add_argument(
        "--restart",
        action="store_true",
        help="discard finished chunks and output of a previous sweep at --out",
    )
    run_g.add_argument(
        "--keep-parts",
        action="store_true",
        help="keep FILE.parquet.parts/ (the finished chunks) after writing",
    )
    run_g.add_argument(
        "--design-timeout",
        type=float,
        default=None,
        metavar="S",
        help="stop a design still computing after S seconds and record it as an error row "
        "(default 60; 0: no limit)",
    )
    run_g.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    p.set_defaults(run=run)


def _parse_range(item: str) -> tuple[str, dict[str, Any]]:
    if "=" not in item:
        raise UsageError(f"--range {item}: expected NAME=MIN:MAX[:SCALE[:LEVELS]]")
    name, text = (s.strip() for s in item.split("=", 1))
    parts = text.split(":")
    if not 2 <= len(parts) <= 4:
        raise UsageError(f"--range {item}: expected NAME=MIN:MAX[:SCALE[:LEVELS]]")
    entry: dict[str, Any] = {}
    for key, raw in zip(("min", "max"), parts[:2], strict=True):
        try:
            entry[key] = float(raw)
        except ValueError:
            raise UsageError(f"--range {item}: {key} {raw!r} must be a number (SI)") from None
    if len(parts) >= 3 and parts[2]:
        entry["scale"] = parts[2]
    if len(parts) == 4:
        try:
            entry["levels"] = int(parts[3])
        except ValueError:
            raise UsageError(f"--range {item}: LEVELS {parts[3]!r} must be an integer") from None
    return name, entry


def _spec_data(args: argparse.Namespace) -> dict[str, Any]:
    data: dict[str, Any] = read_json_object("--spec", Path(args.spec)) if args.spec else {}
    for key in ("method", "n", "seed", "base"):
        if getattr(args, key) is not None:
            data[key] = getattr(args, key)
    if args.ranges:
        ranges = dict(data.get("ranges") or {})
        for item in args.ranges:
            name, entry = _parse_range(item)
            ranges[name] = entry
        data["ranges"] = ranges
    return data


def run(args: argparse.Namespace) -> int:
    """Run ``tire2d sweep`` from parsed arguments; return the exit code."""
    # here, not at the top: pyarrow takes longer to import than `tire2d solve` takes to run
    from ..studies.sweep import DEFAULT_CHUNK_SIZE, DesignTable, SweepSettings, run_sweep

    spec_given = bool(
        args.spec or args.ranges or args.method or args.n is not None or args.seed is not None
    )
    if args.designs and spec_given:
        raise UsageError(
            "give either --designs FILE.csv or a sampling spec (--spec, --range, "
            "--method, --n, --seed), not both"
        )
    if not args.designs and not spec_given:
        raise UsageError(
            "no designs: give --designs FILE.csv, or --spec SPEC.json, or "
            "--n N with --range NAME=MIN:MAX"
        )
    if args.carry and not args.designs:
        raise UsageError("--carry copies columns of --designs FILE.csv; there is none")
    for flag, v in (
        ("--jobs", args.jobs),
        ("--workers", args.workers),
        ("--chunk-size", args.chunk_size),
    ):
        if v is not None and v < 1:
            raise UsageError(f"{flag} {v}: must be at least 1")
    if not all(math.isfinite(d) and d > 0 for d in args.deflection_mm):
        raise UsageError(
            f"--deflection-mm {' '.join(f'{d:g}' for d in args.deflection_mm)}: "
            "deflections must be positive [mm]"
        )
    timeout: dict[str, float | None] = {}
    if args.design_timeout is not None:
        if not (math.isfinite(args.design_timeout) and args.design_timeout >= 0):
            raise UsageError(
                f"--design-timeout {args.design_timeout:g}: give a number of seconds > 0 "
                "(0: no limit)"
            )
        timeout["design_timeout_s"] = args.design_timeout or None
    if not (math.isfinite(args.load_kN) and args.load_kN > 0):
        raise UsageError(f"--load-kN {args.load_kN:g}: the reference load must be positive [kN]")
    try:
        settings = SweepSettings(
            deflections_m=tuple(d * 1e-3 for d in args.deflection_mm),
            load_N=args.load_kN * 1e3,
            **({} if args.curve_deg is None else {"curve_deg": tuple(args.curve_deg)}),
            **model_kwargs(args),
            **timeout,
        )
    except ValueError as e:
        raise UsageError(str(e)) from None
    if args.designs:
        designs = DesignTable.from_csv(
            args.designs, base=args.base or "thesis-2bar", carry=args.carry
        )
    else:
        designs = DesignTable.from_spec(_spec_data(args))
    out = Path(args.out)
    try:
        report = run_sweep(
            designs,
            out,
            settings,
            chunk_size=args.chunk_size or DEFAULT_CHUNK_SIZE,
            jobs=args.jobs,
            workers=args.workers,
            scheduler=args.scheduler,
            restart=args.restart,
            keep_parts=args.keep_parts,
            progress=not args.no_progress,
        )
    except SweepError as e:
        raise UsageError(str(e)) from None
    except KeyboardInterrupt:
        print(
            f"\ntire2d sweep: interrupted; finished chunks are kept in {out}.parts — rerun "
            "the same command to resume",
            file=sys.stderr,
        )
        return 130
    rate = report.designs_per_s
    speed = f", {rate:.1f} designs/s" if rate == rate else ""
    print(
        f"wrote {out}: {report.n_designs} designs ({report.n_errors} with errors, "
        f"{report.n_warned} outside the model's assumptions); computed "
        f"{len(report.computed_chunks)} of {report.n_chunks} chunks ({report.skipped_chunks} "
        f"already done) in {report.elapsed_s:.1f} s{speed} [{report.executor}]"
        + (
            f"; worker processes died, pool replaced {report.pool_restarts}×"
            if report.pool_restarts
            else ""
        )
    )
    return 0
