"""Print the tables of docs/fe.md: nonlinear FE vs the analytical P*-corrected and linear
solutions at equal deflection, for the three thesis presets at θ_L = 5, 10, 15, 20°.

    python benchmarks/fe_comparison.py [--elements N]
"""

from __future__ import annotations

import argparse

from tire2d_core import preset
from tire2d_core.fe import DEFAULT_ELEMENTS
from tire2d_core.fe.compare import compare_with_analytical


def _pct(a: float, b: float) -> str:
    return f"{100.0 * (b / a - 1.0):+.1f} %"


def _reissner(r) -> str:
    if r.load_fe_reissner != r.load_fe_reissner:  # nan
        return "no solution (unstable)"
    return f"{r.load_fe_reissner:.1f} ({_pct(r.load_fe, r.load_fe_reissner)})"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument(
        "--elements", type=int, default=DEFAULT_ELEMENTS, help="elements on the half ring"
    )
    args = ap.parse_args()
    for name in ("non-pneumatic", "thesis-0bar", "thesis-2bar"):
        rows = compare_with_analytical(preset(name), n_elements=args.elements, with_reissner=True)
        print(
            f"\n**{name}** (FE: {args.elements} elements on the half ring; differences are "
            "analytical relative to FE)\n"
        )
        print(
            "| θ_L (corr.) | D [mm] | F FE [N] | F P*-corr. [N] | F linear [N] "
            "| counter FE [mm] | counter P*-corr. [mm] | counter linear [mm] "
            "| contact length FE / corr. [mm] | F FE, Reissner law [N] |"
        )
        print("|---|---|---|---|---|---|---|---|---|---|")
        for r in rows:
            print(
                f"| {r.theta_L_deg:g}° | {r.deflection * 1e3:.2f} | {r.load_fe:.1f} "
                f"| {r.load_corrected:.1f} ({_pct(r.load_fe, r.load_corrected)}) "
                f"| {r.load_linear:.1f} ({_pct(r.load_fe, r.load_linear)}) "
                f"| {r.counter_fe * 1e3:.4g} "
                f"| {r.counter_corrected * 1e3:.4g} "
                f"({_pct(r.counter_fe, r.counter_corrected)}) "
                f"| {r.counter_linear * 1e3:.4g} ({_pct(r.counter_fe, r.counter_linear)}) "
                f"| {r.length_fe * 1e3:.1f} / {r.length_corrected * 1e3:.1f} "
                f"| {_reissner(r)} |"
            )


if __name__ == "__main__":
    main()
