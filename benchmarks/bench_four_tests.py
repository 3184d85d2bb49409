"""Four-test fit timing: prints medians (not a test; these machines are shared and noisy).

    python benchmarks/bench_four_tests.py [--repeat N]

The issue's case: load–deflection with counter-deflection at 2 pressures (1, 2 bar) × 6
points, an inflation test of 6 pressures and a torsion test of 8 points (4 rotations at each
load pressure), 1 % noise, the data of docs/examples/four_tests.py; 4 free unknowns (EA, GA
and K_θ = C·P + D), started from the thesis's 2 bar set with K_r^T at its true value. Target
≤ 5 s. Also the worked example's 5 unknowns (EA, GA, K_r^T, C, D). One core, solver caches
cleared before each run.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

from tire2d_core import preset  # noqa: E402
from tire2d_core.model.solver import clear_caches  # noqa: E402
from tire2d_core.studies.fit import fit  # noqa: E402
from tire2d_core.studies.measurements import (  # noqa: E402
    read_inflation,
    read_measurements,
    read_torsion,
)

EXAMPLE = Path(__file__).resolve().parent.parent / "docs" / "examples" / "four_tests"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    except (AttributeError, OSError):
        pass
    load = read_measurements(EXAMPLE / "load.csv")
    inflation = read_inflation(EXAMPLE / "inflation.csv")
    torsion = read_torsion(EXAMPLE / "torsion.csv")
    assert (len(load), len(inflation), len(torsion)) == (12, 6, 8)
    start = preset("thesis-2bar")
    cases = [
        ("4 unknowns (EA, GA, C, D)", ["EA", "GA"], start.replace(K_rT=1.4e5)),
        ("5 unknowns (EA, GA, K_rT, C, D), docs/fit.md", ["EA", "GA", "K_rT"], start),
    ]
    fit(load, ["GA"], start=start, inflation=inflation, torsion=torsion)  # warm-up
    print(f"four-test fit, median of {args.repeat} runs, caches cleared (target ≤ 5 s)")
    for title, free, s in cases:
        wall, cpu, nfev = [], [], 0
        for _ in range(args.repeat):
            clear_caches()
            t0, c0 = time.perf_counter(), time.process_time()
            r = fit(
                load,
                free,
                start=s,
                k_theta_linear_in_pressure=True,
                inflation=inflation,
                torsion=torsion,
            )
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            nfev = r.nfev
        print(
            f"  {title}: {statistics.median(wall):.2f} s wall (runs {min(wall):.2f}–"
            f"{max(wall):.2f}), {statistics.median(cpu):.2f} s CPU, {nfev} model evaluations"
        )
    print(f"  load average {os.getloadavg()[0]:.1f} ({sys.platform})")


if __name__ == "__main__":
    main()
