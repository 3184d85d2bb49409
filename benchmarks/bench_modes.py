"""Modal-analysis timings (issue 23): free modes, loaded modes, the Campbell diagram; and the
place for the Modes tab's browser figures (not a test; prints medians).

    python benchmarks/bench_modes.py [--repeat N] [--elements N]

Measured in one run, on one core: ``free_modes`` for n ≤ 10 (target ≤ 2 ms; median of many
calls), ``loaded_modes`` of each preset at the analytical deflection for θ_L = 10° with the
FE check's mesh (360 elements) and its sidewall laws (springs; for the inflated preset also
the membrane, the check's default at P > 0) — target ≤ 2 s of CPU, medians of ``--repeat``
runs — and ``campbell`` over 0…250 km/h for n ≤ 10.  The Modes tab's browser figures (update
≤ 250 ms median after a sidebar change, animation ≥ 20 frames/s in headless Chromium) belong
in :func:`browser_measurements` below.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

from tire2d_core import preset, solve  # noqa: E402
from tire2d_core.dynamics import campbell, free_modes, loaded_modes, mass_preset  # noqa: E402
from tire2d_core.fe import DEFAULT_ELEMENTS  # noqa: E402

PRESET_NAMES = ("thesis-2bar", "thesis-0bar", "non-pneumatic")


def _median(fn, repeat: int) -> tuple[float, float]:
    """Median wall and CPU time of ``fn()`` [s] over ``repeat`` calls."""
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu)


def free_timings(repeat: int) -> None:
    print(f"{'free modes, n ≤ 10':<34} {'wall':>10} {'cpu':>10}   (target ≤ 2 ms)")
    for name in PRESET_NAMES:
        p, m = preset(name), mass_preset(name)
        free_modes(p, m.rho_A, m.rho_I)  # warm-up
        w, c = _median(lambda p=p, m=m: free_modes(p, m.rho_A, m.rho_I, n_max=10), repeat)
        print(f"{name:<34} {w * 1e3:>7.3f} ms {c * 1e3:>7.3f} ms")


def loaded_timings(repeat: int, elements: int) -> None:
    print(
        f"\n{'loaded modes (θ_L = 10° deflection)':<34} {'wall':>10} {'cpu':>10}   "
        f"(target ≤ 2 s cpu; {elements} elements, 20 modes)"
    )
    cases = [(name, "mean") for name in PRESET_NAMES]
    cases.insert(1, ("thesis-2bar", "membrane"))
    for name, law in cases:
        p, m = preset(name), mass_preset(name)
        D = solve(p, 10.0, n_theta=3).deflection
        w, c = _median(
            lambda p=p, m=m, D=D, law=law: loaded_modes(
                p, m.rho_A, m.rho_I, deflection=D, n_elements=elements, sidewall=law
            ),
            repeat,
        )
        label = name if law == "mean" else f"{name}, membrane"
        print(f"{label:<34} {w:>8.3f} s {c:>8.3f} s")


def campbell_timings(repeat: int) -> None:
    print(f"\n{'Campbell 0…250 km/h, n ≤ 10':<34} {'wall':>10} {'cpu':>10}")
    for name in PRESET_NAMES:
        p, m = preset(name), mass_preset(name)
        w, c = _median(lambda p=p, m=m: campbell(p, m.rho_A, m.rho_I), repeat)
        print(f"{name:<34} {w * 1e3:>7.1f} ms {c * 1e3:>7.1f} ms")


# ----------------------------------------------------------------- browser measurements
# The Modes tab's figures go here (issue 23: the tab's update ≤ 250 ms median after a
# sidebar change; the mode animation ≥ 20 frames/s in headless Chromium). The tab's
# developer fills this function; it returns (quantity, figure) rows that main() prints.
def browser_measurements(args: argparse.Namespace) -> list[tuple[str, str]]:
    """The Modes tab's browser timings: not measured here yet (the tab is built on top of
    this API in a later change)."""
    return [("Modes tab update / animation", "not measured (the tab is not built yet)")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs of each loaded case")
    parser.add_argument("--elements", type=int, default=DEFAULT_ELEMENTS)
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    except (AttributeError, OSError):
        pass
    free_timings(max(200, 40 * args.repeat))
    loaded_timings(args.repeat, args.elements)
    campbell_timings(max(3, args.repeat))
    print()
    for quantity, figure in browser_measurements(args):
        print(f"{quantity}: {figure}")
    print(f"(medians; load average {os.getloadavg()[0]:.2f})")


if __name__ == "__main__":
    main()
