"""Sweep throughput: designs per second serially and on a 2-worker Dask cluster (not a test).

    python benchmarks/bench_sweep.py [--n 120] [--repeat 3] [--chunk-size 10]

Each design is one 20-point load–deflection curve and the outputs read off it (the default
:class:`tire2d_core.studies.sweep.SweepSettings`), over a Latin hypercube of the seven stiffnesses,
the pressure and the size (every design distinct, so no solver cache helps). Serial runs in
this process (``jobs=1``; its designs per CPU second are printed too, being less sensitive
to other load on a shared machine); the cluster is a ``LocalCluster`` of 2 worker processes with one
thread each, started once before timing (its start-up is printed separately). Each run writes
its Parquet output (chunks, assembly) like a real sweep. Repetitions alternate serial and
cluster so machine load affects both alike; medians and their ratio come from this one run.
"""

from __future__ import annotations

import argparse
import logging
import os
import statistics
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

from tire2d_core.studies.sweep import DesignTable, SweepSettings, run_sweep  # noqa: E402

SPEC = {
    "method": "lhs",
    "seed": 1,
    "base": "thesis-2bar",
    "ranges": {
        "EA": {"min": 2e6, "max": 5e7},
        "EI": {"min": 2.0, "max": 60.0},
        "GA": {"min": 300.0, "max": 1e4},
        "K_theta": {"min": 1e4, "max": 5e5},
        "K_rT": {"min": 2e4, "max": 5e5},
        "K_rC": {"min": 0.0, "max": 1e5, "scale": "linear"},
        "F_p": {"min": 0.0, "max": 5e3},
        "P": {"min": 1.2e5, "max": 3e5},
        "R": {"min": 0.25, "max": 0.4},
        "b": {"min": 0.12, "max": 0.25},
    },
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=120, help="designs per sweep")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--chunk-size", type=int, default=10)
    args = parser.parse_args()
    from distributed import Client, LocalCluster

    settings = SweepSettings()
    assert len(settings.curve_deg) == 20
    t0 = time.perf_counter()
    cluster = LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    startup = time.perf_counter() - t0
    rates: dict[str, list[float]] = {"serial": [], "dask 2 workers": []}
    cpu_rates: list[float] = []
    errors = 0
    with tempfile.TemporaryDirectory() as tmp:
        # warm-up: imports and code paths in this process and on both workers
        warm = DesignTable.from_spec({**SPEC, "n": 8, "seed": 99})
        run_sweep(warm, Path(tmp) / "w1.parquet", settings, chunk_size=4, jobs=1, progress=False)
        run_sweep(
            warm, Path(tmp) / "w2.parquet", settings, chunk_size=4, client=client, progress=False
        )
        for r in range(args.repeat):
            designs = DesignTable.from_spec({**SPEC, "n": args.n, "seed": 1 + r})
            for name, kw in (("serial", {"jobs": 1}), ("dask 2 workers", {"client": client})):
                c0 = time.process_time()
                rep = run_sweep(
                    designs,
                    Path(tmp) / f"{name[0]}{r}.parquet",
                    settings,
                    chunk_size=args.chunk_size,
                    progress=False,
                    **kw,
                )
                rates[name].append(rep.n_designs / rep.elapsed_s)
                if name == "serial":
                    cpu_rates.append(rep.n_designs / (time.process_time() - c0))
                errors = rep.n_errors
    client.close()
    cluster.close()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(
        f"{args.n} designs per sweep, 20-point curves, chunks of {args.chunk_size}, "
        f"{args.repeat} repetitions; {errors} designs with errors in the last sweep"
    )
    print(
        f"load average after measuring: {load:.2f} ({os.cpu_count()} cores); "
        f"cluster start-up {startup:.1f} s (not in the rates)"
    )
    print(f"{'case':<16}  median [designs/s]  runs")
    for name, values in rates.items():
        runs = ", ".join(f"{v:.1f}" for v in values)
        print(f"{name:<16}  {statistics.median(values):18.1f}  {runs}")
    print(
        f"serial per CPU second (less sensitive to other load): "
        f"{statistics.median(cpu_rates):.1f} designs/s"
    )
    ratio = statistics.median(rates["dask 2 workers"]) / statistics.median(rates["serial"])
    print(f"ratio dask 2 workers / serial (medians, same run): {ratio:.2f}")


if __name__ == "__main__":
    main()
