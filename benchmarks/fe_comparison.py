"""Print the comparison tables of docs/fe.md and the README: the analytical P*-corrected
solution against the nonlinear FE with the entered sidewall springs and with the membrane
sidewall of thesis 2.1 (two sidewalls, the default, and one), at equal deflection, for the
three thesis presets at θ_L = 5, 10, 15, 20°; and the vertical stiffness of each.

    python benchmarks/fe_comparison.py [--elements N] [--readme]

Percentages are each model's value relative to the analytical P*-corrected one.  The
vertical stiffness is the secant ΔF/ΔD between the 5° and 20° deflections (docs/fe.md gives
the slopes of the three intervals as a range).
"""

from __future__ import annotations

import argparse
import math

from tire2d_core import preset
from tire2d_core.fe import DEFAULT_ELEMENTS
from tire2d_core.fe.compare import ComparisonRow, compare_with_analytical

PRESETS = ("thesis-2bar", "thesis-0bar", "non-pneumatic")
NO_MEMBRANE = "— (P = 0)"


def _pct(value: float, ref: float) -> str:
    return f"{100.0 * (value / ref - 1.0):+.1f} %".replace("-", "−")


def _load(value: float, ref: float) -> str:
    if math.isnan(value):
        return NO_MEMBRANE
    return f"{value:.0f} ({_pct(value, ref)})"


def _mm(value: float) -> str:
    return NO_MEMBRANE if math.isnan(value) else f"{value * 1e3:.3g}"


def _slopes(rows: list[ComparisonRow], attr: str) -> list[float]:
    """ΔF/ΔD [N/mm] of the three intervals and the 5°–20° secant (last)."""
    F = [getattr(r, attr) for r in rows]
    D = [r.deflection * 1e3 for r in rows]
    out = [(F[i + 1] - F[i]) / (D[i + 1] - D[i]) for i in range(len(F) - 1)]
    return [*out, (F[-1] - F[0]) / (D[-1] - D[0])]


MODELS = (
    ("analytical, P\\*-corrected", "load_corrected", "counter_corrected"),
    ("FE, springs as entered", "load_fe", "counter_fe"),
    ("FE, membrane sidewall (2)", "load_membrane", "counter_membrane"),
    ("FE, membrane sidewall (1)", "load_membrane_1", "counter_membrane_1"),
    ("analytical, linear", "load_linear", "counter_linear"),
)


def _stiffness(rows: list[ComparisonRow], attr: str, full: bool) -> str:
    s = _slopes(rows, attr)
    if math.isnan(s[-1]):
        return NO_MEMBRANE
    if not full:
        return f"{s[-1]:.0f}"
    return f"{s[-1]:.0f} ({min(s[:-1]):.0f}–{max(s[:-1]):.0f})"


def docs_tables(results: dict[str, list[ComparisonRow]], elements: int) -> None:
    for name, rows in results.items():
        print(f"\n**{name}** (FE: {elements} elements on the half ring)\n")
        head = " | ".join(f"{r.theta_L_deg:g}°" for r in rows)
        print(f"| | {head} |")
        print("|---" * (len(rows) + 1) + "|")
        print("| D [mm] | " + " | ".join(f"{r.deflection * 1e3:.2f}" for r in rows) + " |")
        for label, load, _ in MODELS:
            cells = [_load(getattr(r, load), r.load_corrected) for r in rows]
            if load == "load_corrected":
                cells = [f"{r.load_corrected:.0f}" for r in rows]
            print(f"| F {label} [N] | " + " | ".join(cells) + " |")
        cells = []
        for r in rows:
            if math.isnan(r.load_fe_reissner):
                cells.append("no solution (unstable)")
            else:
                cells.append(_load(r.load_fe_reissner, r.load_corrected))
        print("| F FE, springs, Reissner law [N] | " + " | ".join(cells) + " |")
        for label, _, counter in MODELS:
            cells = [_mm(getattr(r, counter)) for r in rows]
            print(f"| counter-deflection {label} [mm] | " + " | ".join(cells) + " |")
        cells = [
            f"{r.length_corrected * 1e3:.0f} / {r.length_fe * 1e3:.0f} / "
            + ("—" if math.isnan(r.length_membrane) else f"{r.length_membrane * 1e3:.0f}")
            for r in rows
        ]
        print(
            "| contact length analytical / FE springs / FE membrane (2) [mm] | "
            + " | ".join(cells)
            + " |"
        )
    print(
        "\n**Vertical stiffness** ΔF/ΔD [N/mm], secant from the 5° to the 20° deflection "
        "(in brackets the range of the 5–10°, 10–15°, 15–20° slopes)\n"
    )
    print("| model | " + " | ".join(results) + " |")
    print("|---" * (len(results) + 1) + "|")
    for label, load, _ in MODELS:
        cells = [_stiffness(rows, load, True) for rows in results.values()]
        print(f"| {label} | " + " | ".join(cells) + " |")


def readme_table(results: dict[str, list[ComparisonRow]]) -> None:
    angles = " | ".join(f"F at {r.theta_L_deg:g}°" for r in next(iter(results.values())))
    print(f"| tire, model | {angles} | counter-deflection [mm] | stiffness [N/mm] |")
    print("|---" * 7 + "|")
    for name, rows in results.items():
        for label, load, counter in MODELS[:4]:
            if math.isnan(getattr(rows[0], load)):
                continue
            if load == "load_corrected":
                cells = [f"{r.load_corrected:.0f} N" for r in rows]
            else:
                cells = [_load(getattr(r, load), r.load_corrected) for r in rows]
            c = " / ".join(_mm(getattr(r, counter)) for r in rows)
            print(
                f"| {name}, {label} | " + " | ".join(cells) + f" | {c} | "
                f"{_stiffness(rows, load, False)} |"
            )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--elements", type=int, default=DEFAULT_ELEMENTS, help="elements on the half ring"
    )
    ap.add_argument("--readme", action="store_true", help="also print the README's summary")
    args = ap.parse_args()
    results = {
        name: compare_with_analytical(preset(name), n_elements=args.elements, with_reissner=True)
        for name in PRESETS
    }
    docs_tables(results, args.elements)
    if args.readme:
        print()
        readme_table(results)


if __name__ == "__main__":
    main()
