"""Make tests/reference/box_regression.json: seeded random designs over the whole allowed box
and the solver's answers for them (the regression set of issue 22).

    PYTHONPATH=<tree> python tests/reference/make_box_regression.py [--out FILE]

The answers are those of whichever ``tire2d_core`` is first on the path: the committed file
was made with the tree *before* issue 22's solver change (the header says which commit), so
the regression test checks that the new formulation gives the same answers.

Designs (issue 22's sampling, ``box_designs``): each input of :class:`TireParams` uniform
over its ``ParamSpec`` range, in its logarithm when the spec is logarithmic (from
``log_floor`` when the minimum is 0); F_p a uniform fraction of P·b; θ_L uniform in
0.5°–20°; numpy PCG64 with seed 22.  Then ``ZERO_DESIGNS`` more from seed 2022 with an
exact zero where the box allows one and a log scale cannot reach it (K_rC = 0 as in the
thesis's sets, or K_θ = 0, whose system matrix is defective), and the two designs the
issue names.  For each design it records one solve (defaults: converged, P* corrected,
bilinear law), its fields at fixed angles, and, where the solve is fast enough for this
tree to finish in reasonable time, the thesis's three-region law, the m = 6 series and
the default 40-angle load curve (every fourth angle kept).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from tire2d_core import TireParams, fields_at, load_curve, parameter_specs, solve

SEED = 22
N_DESIGNS = 200
ZERO_SEED = 2022
ZERO_DESIGNS = 24
#: Designs named in issue 22 (the 25 s profile and the link that froze the server).
ISSUE_DESIGNS = [
    (
        dict(
            EA=1e5, EI=1.0, GA=10.0, K_theta=0.0, K_rT=1e5, K_rC=1.98e6, F_p=0.0,
            P=9.84e5, R=1.108, b=0.569,
        ),
        22.0,
    ),
    (
        dict(
            EA=204000.0, EI=22.4, GA=10.5, K_theta=1440000.0, K_rT=7740000.0,
            K_rC=443000.0, F_p=456.0, P=99300.0, R=1.33, b=0.196,
        ),
        16.9,
    ),
]  # fmt: skip
#: Fields recorded, at these angles [deg] (θ_L and θ_L/2 are added per design).
FIELD_NAMES = ("u_r", "u_theta", "phi", "N", "V", "M", "pressure")
FIELD_ANGLES_DEG = (0.0, 25.0, 45.0, 70.0, 90.0, 120.0, 150.0, 180.0)
SCALARS = (
    "deflection",
    "load",
    "load_structural",
    "p_star",
    "theta_s",
    "counter_deflection",
    "contact_length",
    "mean_pressure",
    "peak_pressure",
    "N_edge",
    "u_r0",
    "R_i",
)
CURVE = ("deflection", "load", "counter_deflection", "theta_s", "contact_length")
#: Extra solves (three-region, m = 6, load curve) only where one solve took less than this.
EXTRA_BELOW_S = 0.15


def box_designs(n: int, seed: int) -> list[tuple[dict[str, float], float]]:
    """``n`` random designs (SI values by name, θ_L [deg]) over the allowed box."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        values: dict[str, float] = {}
        for spec in parameter_specs():
            if spec.name == "F_p":
                continue
            u = rng.uniform()
            if spec.log:
                lo = spec.minimum if spec.minimum > 0.0 else spec.log_floor
                values[spec.name] = math.exp(
                    math.log(lo) + u * (math.log(spec.maximum) - math.log(lo))
                )
            else:
                values[spec.name] = spec.minimum + u * (spec.maximum - spec.minimum)
        values["F_p"] = rng.uniform() * values["P"] * values["b"]
        out.append((values, float(rng.uniform(0.5, 20.0))))
    return out


def all_designs() -> list[tuple[str, dict[str, float], float]]:
    """(label, values, θ_L [deg]) of every design of the set, in order."""
    designs = [(f"box-{i}", v, t) for i, (v, t) in enumerate(box_designs(N_DESIGNS, SEED))]
    for i, (v, t) in enumerate(box_designs(ZERO_DESIGNS, ZERO_SEED)):
        v = dict(v)
        v["K_rC" if i % 2 == 0 else "K_theta"] = 0.0
        designs.append((f"zero-{i}", v, t))
    designs += [(f"issue-{i}", v, t) for i, (v, t) in enumerate(ISSUE_DESIGNS)]
    return designs


def _number(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _attempt(fn):
    try:
        return fn(), None
    except (ValueError, RuntimeError) as exc:  # InputError / ConvergenceError
        return None, {"error": type(exc).__name__, "message": str(exc)}


def _solution_record(sol) -> dict:
    rec = {k: _number(getattr(sol, k)) for k in SCALARS}
    rec["switch_angles"] = [float(x) for x in sol.switch_angles]
    rec["region_kinds"] = [r.kind for r in sol.regions]
    angles = np.radians([*FIELD_ANGLES_DEG, sol.theta_L_deg / 2.0, sol.theta_L_deg])
    f = fields_at(sol, angles)
    rec["field_angles"] = [float(a) for a in angles]
    rec["fields"] = {n: [float(x) for x in getattr(f, n)] for n in FIELD_NAMES}
    return rec


def _design_record(label: str, values: dict[str, float], theta_deg: float) -> dict:
    p = TireParams(**values)
    rec: dict = {"label": label, "params": values, "theta_L_deg": theta_deg}
    t0 = time.process_time()
    sol, err = _attempt(lambda: solve(p, theta_deg))
    rec["solve_cpu_s"] = round(time.process_time() - t0, 4)
    rec["solve"] = _solution_record(sol) if sol is not None else err
    if rec["solve_cpu_s"] >= EXTRA_BELOW_S:
        return rec
    sol3, err = _attempt(lambda: solve(p, theta_deg, sidewall_law="three-region"))
    rec["three_region"] = _solution_record(sol3) if sol3 is not None else err
    sol6, err = _attempt(lambda: solve(p, theta_deg, m=6))
    rec["m6"] = _solution_record(sol6) if sol6 is not None else err
    curve, err = _attempt(lambda: load_curve(p))
    if curve is None:
        rec["curve"] = err
    else:
        keep = slice(0, None, 4)
        rec["curve"] = {"theta_L_deg": [float(x) for x in curve.theta_L_deg[keep]]}
        for k in CURVE:
            rec["curve"][k] = [_number(x) for x in getattr(curve, k)[keep]]
    return rec


def _commit() -> str:
    import tire2d_core

    root = Path(tire2d_core.__file__).resolve().parents[1]
    try:
        out = subprocess.run(
            ["git", "-C", str(root), "log", "-1", "--format=%h %s"],
            capture_output=True,
            text=True,
            check=True,
        )
        dirty = subprocess.run(
            ["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        return out.stdout.strip() + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).with_name("box_regression.json"))
    args = parser.parse_args()
    records = []
    for label, values, theta in all_designs():
        records.append(_design_record(label, values, theta))
        r = records[-1]
        print(f"{label}: {r['solve_cpu_s']:.3f} s", file=sys.stderr, flush=True)
    header = {
        "what": "issue 22 regression set: seeded random designs over the allowed box and the "
        "solver's answers (SI units; angles in rad except *_deg)",
        "made_by_commit": _commit(),
        "command": "PYTHONPATH=<tree at that commit> python tests/reference/make_box_regression.py",
        "sampling": f"box_designs({N_DESIGNS}, seed={SEED}) + {ZERO_DESIGNS} from seed "
        f"{ZERO_SEED} with K_rC = 0 (even) or K_theta = 0 (odd) + the issue's 2 designs",
        "numpy": np.__version__,
        "threads": os.environ.get("OPENBLAS_NUM_THREADS", "default"),
    }
    text = json.dumps({"header": header, "designs": records}, separators=(",", ":"))
    args.out.write_text(text + "\n")
    print(f"wrote {args.out} ({len(text) / 1e3:.0f} kB, {len(records)} designs)", file=sys.stderr)


if __name__ == "__main__":
    main()
