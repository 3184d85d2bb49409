"""FE timings: a 20-point geometrically nonlinear FE load curve per preset, against the
analytical load curve over the same deflections (not a test; prints medians).

    python benchmarks/bench_fe.py [--repeat N] [--elements N]

Both are measured in the same run, on one core, with the solver caches cleared: the FE curve
(fe_load_curve, default 20 deflections up to the analytical D at θ_L = 20°, continuation) and
the analytical load_curve at 20 angles 1°…20°; for the inflated preset also the FE curve with
the membrane sidewall of thesis 2.1 (issue 13; two sidewalls, the default).  Targets from the
issues: FE curve ≤ 10 s, with the membrane sidewall too.
"""

from __future__ import annotations

import argparse
import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from bench_solver import _median_ms  # noqa: E402  (same folder: caches cleared per run)

from tire2d_core import load_curve, preset  # noqa: E402
from tire2d_core.fe import DEFAULT_ELEMENTS, default_deflections, fe_load_curve  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--elements", type=int, default=DEFAULT_ELEMENTS)
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    except (AttributeError, OSError):
        pass
    angles = np.linspace(1.0, 20.0, 20)
    print(
        f"{'preset, sidewall':<24} {'FE 20 pts wall':>15} {'FE cpu':>9} {'analytical 20':>14} "
        f"{'ratio an./FE':>13}"
    )
    warm = preset("thesis-2bar")
    fe_load_curve(warm, default_deflections(warm, 20), n_elements=args.elements)
    cases = [(name, "springs") for name in ("thesis-2bar", "thesis-0bar", "non-pneumatic")]
    cases.insert(1, ("thesis-2bar", "membrane"))
    for name, sidewall in cases:
        p = preset(name)
        Ds = default_deflections(p, 20)
        fe_w, fe_c = _median_ms(
            lambda p=p, Ds=Ds, sw=sidewall: fe_load_curve(
                p, Ds, n_elements=args.elements, sidewall=sw
            ),
            args.repeat,
        )
        an_w, _ = _median_ms(lambda p=p: load_curve(p, angles), max(5, args.repeat))
        label = name if sidewall == "springs" else f"{name}, membrane"
        print(
            f"{label:<24} {fe_w * 1e-3:>13.3f} s {fe_c * 1e-3:>7.3f} s {an_w:>11.2f} ms "
            f"{an_w / fe_w:>13.2e}"
        )
    print(
        f"({args.elements} elements on the half ring; medians of {args.repeat} runs; "
        f"load average {os.getloadavg()[0]:.2f})"
    )


if __name__ == "__main__":
    main()
