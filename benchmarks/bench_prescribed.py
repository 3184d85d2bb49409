"""Prescribed load or deflection vs prescribed θ_L: prints medians (not a test).

    python benchmarks/bench_prescribed.py [--repeat N]

With every solver cache cleared before each repetition, on one core: ``solve(p, θ_L)``;
``solve(p, load=F)`` and ``solve(p, deflection=D)`` (bracketing curves over 0.5°–30°, then
Brent's method); and the dashboard's case, the load with the default 40-angle curve already
computed (the page draws it anyway). For each preset, with the ratio to the θ_L solve.
Medians of this process's CPU time (what one core spends; less sensitive than wall time to
the other jobs on a shared machine).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

from tire2d_core import load_curve, preset, solve  # noqa: E402
from tire2d_core.model.solver import clear_caches  # noqa: E402


def _median_ms(fn, repeat: int, setup=None) -> float:
    times = []
    for _ in range(repeat):
        clear_caches()
        if setup is not None:
            setup()
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return statistics.median(times) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    print(f"{'preset':<15}{'θ_L':>9}{'load':>10}{'defl.':>10}{'load, curve cached':>21}  [ms CPU]")
    for name in ("thesis-2bar", "thesis-0bar", "non-pneumatic"):
        p = preset(name)
        ref = solve(p, 9.37)
        F, D = float(ref.load), float(ref.deflection)
        t = _median_ms(lambda: solve(p, 9.37), args.repeat)  # noqa: B023
        tF = _median_ms(lambda: solve(p, load=F), args.repeat)  # noqa: B023
        tD = _median_ms(lambda: solve(p, deflection=D), args.repeat)  # noqa: B023
        tW = _median_ms(
            lambda: solve(p, load=F),  # noqa: B023
            args.repeat,
            setup=lambda: load_curve(p),  # noqa: B023
        )
        print(
            f"{name:<15}{t:>9.1f}{tF:>10.1f}{tD:>10.1f}{tW:>21.1f}"
            f"   ratios {tF / t:.0f}× {tD / t:.0f}× {tW / t:.0f}×"
        )


if __name__ == "__main__":
    main()
