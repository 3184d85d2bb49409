"""Solver timings: prints medians (not a test; these machines are shared and noisy).

    python benchmarks/bench_solver.py [--repeat N]

Measures, on one core, with every solver cache cleared before each repetition:
one solve (θ_L = 10°, thesis-2bar, defaults: converged, P* corrected, bilinear law, 361
field points); a 40-angle load–deflection curve (0.5°–20°); the same for the other
presets; and a repeated (cached) solve.  Targets from the issue: ≤ 2 ms and ≤ 20 ms.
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


def _median_ms(fn, repeat: int) -> tuple[float, float]:
    """Median wall time and median CPU time of this process [ms] (CPU time is what one core
    spends on it, less sensitive to other load on a shared machine)."""
    wall, cpu = [], []
    for _ in range(repeat):
        clear_caches()
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall) * 1e3, statistics.median(cpu) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=31)
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    except (AttributeError, OSError):
        pass
    p = preset("thesis-2bar")
    t_end = time.perf_counter() + 1.0  # warm-up: code paths, caches, CPU clock
    while time.perf_counter() < t_end:
        clear_caches()
        solve(p, 10.0)
        load_curve(p)
    rows = []
    med, best = _median_ms(lambda: solve(p, 10.0), args.repeat)
    rows.append(("solve thesis-2bar θ_L=10° (uncached)", med, best, 2.0))
    med_c, best_c = _median_ms(lambda: load_curve(p), max(5, args.repeat // 3))
    rows.append(("load_curve thesis-2bar 40 angles (uncached)", med_c, best_c, 20.0))
    for name in ("thesis-0bar", "non-pneumatic"):
        q = preset(name)
        m1, b1 = _median_ms(lambda q=q: solve(q, 10.0), max(5, args.repeat // 3))
        rows.append((f"solve {name} θ_L=10° (uncached)", m1, b1, None))
        m2, b2 = _median_ms(lambda q=q: load_curve(q), 5)
        rows.append((f"load_curve {name} 40 angles (uncached)", m2, b2, None))
    m3, b3 = _median_ms(lambda: solve(p, 10.0, m=12), max(5, args.repeat // 3))
    rows.append(("solve thesis-2bar θ_L=10° m=12 series (uncached)", m3, b3, None))
    clear_caches()
    solve(p, 10.0)
    t = []
    for _ in range(1000):
        t0 = time.perf_counter()
        solve(p, 10.0)
        t.append(time.perf_counter() - t0)
    rows.append(
        (
            "solve thesis-2bar θ_L=10° (cached)",
            statistics.median(t) * 1e3,
            statistics.median(t) * 1e3,
            None,
        )
    )
    width = max(len(r[0]) for r in rows)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"load average while measuring: {load:.2f} (2 cores)")
    print(f"{'case':<{width}}  wall median [ms]  CPU median [ms]  target [ms]")
    for name, m, b, target in rows:
        tgt = f"{target:g}" if target else "-"
        print(f"{name:<{width}}  {m:16.3f}  {b:15.3f}  {tgt:>11}")
    print(f"ratio curve/solve (medians, same run): {med_c / med:.1f}")


if __name__ == "__main__":
    main()
