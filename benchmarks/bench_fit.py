"""Fit timing: prints medians (not a test; these machines are shared and noisy).

    python benchmarks/bench_fit.py [--repeat N]

The issue's case: 3 free parameters (EI, GA, K_rT), 3 pressures (1, 2, 3 bar) × 10
load–deflection points with counter-deflections, 1 % noise, started from the thesis's 2 bar
set; one core, solver caches cleared before each run. Target ≤ 10 s. Also the same with
K_θ = C·P + D and a per-pressure F_p (7 unknowns), for scale.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from tire2d_core import preset  # noqa: E402
from tire2d_core.model.solver import clear_caches  # noqa: E402
from tire2d_core.studies.fit import fit, synthetic_measurements  # noqa: E402


def _run(data, repeat: int, **kwargs) -> tuple[float, float, int, object]:
    wall, cpu, nfev, result = [], [], 0, None
    for _ in range(repeat):
        clear_caches()
        t0, c0 = time.perf_counter(), time.process_time()
        result = fit(data, **kwargs)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        nfev = result.nfev
    return statistics.median(wall), statistics.median(cpu), nfev, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    except (AttributeError, OSError):
        pass
    start = preset("thesis-2bar")
    true = start.replace(EI=9.0, GA=1100.0, K_rT=1.4e5)
    data = synthetic_measurements(
        true,
        [1e5, 2e5, 3e5],
        np.linspace(4e-3, 40e-3, 10),
        noise=0.01,
        counter_deflection=True,
        seed=1,
    )
    cases = [
        ("3 free (EI, GA, K_rT), 3 pressures × 10 points", dict(free=["EI", "GA", "K_rT"])),
        (
            "7 unknowns (EI, GA, K_rT, F_p per pressure, K_θ = C·P + D)",
            dict(
                free=["EI", "GA", "K_rT", "F_p"],
                per_pressure=["F_p"],
                k_theta_linear_in_pressure=True,
            ),
        ),
    ]
    fit(data, free=["GA"], start=start)  # warm-up: imports, code paths
    print(
        f"fit benchmark, median of {args.repeat} runs, caches cleared (target ≤ 10 s for "
        "the first case)"
    )
    for title, kwargs in cases:
        wall, cpu, nfev, r = _run(data, args.repeat, start=start, **kwargs)
        print(
            f"  {title}: {wall:.2f} s wall, {cpu:.2f} s CPU, {nfev} model evaluations "
            f"({wall / nfev * 1e3:.0f} ms each), RMS load {r.rms_load_N:.1f} N"
        )


if __name__ == "__main__":
    main()
