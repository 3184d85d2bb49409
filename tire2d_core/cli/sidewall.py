"""``tire2d sidewall``: the 2-D model's sidewall parameters from the inflated sidewall's shape
(thesis 2.1): the bilinear fit of the membrane curve, K_θ = C·P + D, the fit's error and range."""

from __future__ import annotations

import argparse
import json
import math

from ..errors import UsageError
from ..sidewall import L_REFERENCE, W_REFERENCE, sidewall_summary
from .output import json_default, print_columns, print_table

__all__ = ["register"]

_MAX_PRESSURE_BAR = 10.0  # TireParams.P ≤ 1e6 Pa


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``sidewall`` to the ``tire2d`` parser."""
    p = commands.add_parser(
        "sidewall",
        help="sidewall stiffnesses K_rT, K_rC, F_p, K_theta from the inflated sidewall (2.1)",
        description="Fit the continuous bilinear spring (2.1.9) to the inextensible membrane "
        "sidewall's radial load (2.1.1-2.1.7, Fig. 2.2) and give K_theta = C*P + D with "
        "C = F_p/(P*SW) (2.1.20-2.1.21). These are the membrane values of thesis 2.1, not "
        "Table 3.1's effective ones (model notes §9).",
    )
    p.add_argument(
        "--pressure-bar",
        type=float,
        default=2.0,
        metavar="P",
        help="inflation pressure (default 2)",
    )
    p.add_argument(
        "--L-mm",
        type=float,
        default=L_REFERENCE * 1e3,
        metavar="MM",
        help="chord of the inflated sidewall, bead to belt (default 90, the thesis's reference)",
    )
    p.add_argument(
        "--W-mm",
        type=float,
        default=W_REFERENCE * 1e3,
        metavar="MM",
        help="sagitta (axial bulge) of the inflated sidewall (default 20, the reference)",
    )
    p.add_argument(
        "--D-kPa",
        type=float,
        default=0.0,
        metavar="KPA",
        help="structural part D of K_theta = C*P + D (default 0: the membrane part only)",
    )
    p.add_argument(
        "--SW-mm",
        type=float,
        default=None,
        metavar="MM",
        help="sidewall cord length between its ends for C = F_p/(P*SW) (default: the chord L)",
    )
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="one JSON object, SI units")
    out.add_argument(
        "--csv", action="store_true", help="the membrane curve and the bilinear fit, as CSV"
    )
    p.set_defaults(run=run)


def _checked(flag: str, value: float, lo: float, hi: float, unit: str, strict: bool) -> float:
    """``value`` if in range (``lo < value`` if ``strict``), else UsageError naming ``flag``."""
    ok = (lo < value if strict else lo <= value) and value <= hi  # also refuses nan
    if not ok:
        allowed = f"{lo:g} to {hi:g}" if math.isfinite(hi) else (">" if strict else ">=")
        if not math.isfinite(hi):
            allowed = f"{allowed} {lo:g}"
        raise UsageError(f"{flag} {value:g} is out of range; allowed range: {allowed} {unit}")
    return value


def run(args: argparse.Namespace) -> int:
    inf = math.inf
    P = _checked("--pressure-bar", args.pressure_bar, 0.0, _MAX_PRESSURE_BAR, "bar", False) * 1e5
    L = _checked("--L-mm", args.L_mm, 0.0, inf, "mm", True) * 1e-3
    W = _checked("--W-mm", args.W_mm, 0.0, inf, "mm", True) * 1e-3
    D = _checked("--D-kPa", args.D_kPa, 0.0, inf, "kPa", False) * 1e3
    SW = None if args.SW_mm is None else _checked("--SW-mm", args.SW_mm, 0.0, inf, "mm", True)
    s = sidewall_summary(P, L, W, D=D, SW=None if SW is None else SW * 1e-3)
    if args.json:
        print(json.dumps(s.to_dict(), default=json_default))
        return 0
    ch = s.characterization
    if args.csv:
        print_columns(
            {
                "displacement_mm": ch.displacement * 1e3,
                "membrane_load_N_per_m": ch.load,
                "bilinear_load_N_per_m": s.characterization.fit.load(ch.displacement),
                "normalized_load_mm": ch.normalized_load * 1e3,
            },
            as_json=False,
        )
        return 0
    lo, hi = s.fit_range
    slo, shi = s.shape_range
    rel = (
        f" ({100 * s.relative_rms_error:.3g} % / {100 * s.relative_max_error:.3g} % of the "
        "largest load)"
        if math.isfinite(s.relative_rms_error)
        else ""
    )
    print(
        f"sidewall L = {s.L * 1e3:g} mm, W = {s.W * 1e3:g} mm (arc radius "
        f"{s.R0 * 1e3:.4g} mm, angle {math.degrees(s.theta0):.4g}°, cord length "
        f"{s.arc_length * 1e3:.4g} mm) at P = {P * 1e-5:g} bar"
    )
    print_table(
        [
            ("K_rT  (bilinear fit, tension)", f"{s.K_rT * 1e-3:.5g}", "kPa"),
            ("K_rC  (bilinear fit, compression)", f"{s.K_rC * 1e-3:.5g}", "kPa"),
            ("F_p   (membrane load at u_r = u_r0)", f"{s.F_p * 1e-3:.5g}", "kN/m"),
            (f"C     (F_p/(P·SW), SW = {s.SW * 1e3:g} mm)", f"{s.C:.5g}", "-"),
            ("D     (structural, given)", f"{s.D * 1e-3:.5g}", "kPa"),
            ("K_theta (C·P + D)", f"{s.K_theta * 1e-3:.5g}", "kPa"),
        ]
    )
    print(
        f"fit error over {lo * 1e3:+.4g} … {hi * 1e3:+.4g} mm: RMS {s.rms_error * 1e-3:.4g} "
        f"kN/m, largest {s.max_error * 1e-3:.4g} kN/m{rel}"
    )
    zero = s.zero_load_displacement * 1e3
    print(
        f"valid: the membrane has a shape for {slo * 1e3:+.4g} < u_r − u_r0 < {shi * 1e3:+.4g} "
        f"mm (cords straight at the upper end), its load is 0 at {zero:+.4g} mm (a half "
        "circle); the fit holds over the range above; K_θ needs R·rotation ≪ SW"
    )
    print(
        "note: membrane values of thesis 2.1, for one sidewall membrane (2.1.7), as the thesis "
        "lumps it; Table 3.1's sidewall values are effective parameters of the corrected "
        "model (model notes §9); put into the model these give a stiffer tire"
    )
    for w in s.warnings:
        print(f"warning: {w}")
    return 0
