"""Sweeps on a Dask cluster (2 worker processes): the same rows as a serial run, and a worker
that dies mid-sweep loses and duplicates nothing."""

from __future__ import annotations

import logging
import os
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from tire2d_core.studies.sweep import DesignTable, SweepSettings, run_sweep

distributed = pytest.importorskip("distributed")

pytestmark = pytest.mark.timeout(240)

SPEC = {
    "method": "lhs",
    "n": 16,
    "seed": 11,
    "ranges": {
        "EI": {"min": 2.0, "max": 40.0},
        "GA": {"min": 300.0, "max": 5000.0},
        "P": {"min": 0.0, "max": 3e5},
        "F_p": {"min": 0.0, "max": 2e4},
    },
}


def rows(path: Path) -> list[tuple]:
    t = pq.read_table(path).to_pydict()
    return list(zip(*t.values(), strict=True))


def same(a: list[tuple], b: list[tuple]) -> bool:
    def norm(row):
        return tuple("nan" if isinstance(v, float) and v != v else v for v in row)

    return [norm(r) for r in a] == [norm(r) for r in b]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    """The reference: the sweep run in this process, the real default settings."""
    out = tmp_path_factory.mktemp("serial") / "serial.parquet"
    run_sweep(
        DesignTable.from_spec(SPEC), out, SweepSettings(), chunk_size=4, jobs=1, progress=False
    )
    return rows(out)


def test_two_worker_local_cluster_matches_serial_row_for_row(tmp_path, serial):
    out = tmp_path / "dask.parquet"
    rep = run_sweep(
        DesignTable.from_spec(SPEC), out, SweepSettings(), chunk_size=4, workers=2, progress=False
    )
    assert rep.executor.startswith("dask:tcp://")
    assert sorted(rep.computed_chunks) == [0, 1, 2, 3]
    got = rows(out)
    assert [r[0] for r in got] == list(range(16))
    status = pq.read_table(out).column_names.index("status")
    assert {r[status] for r in got} == {"ok", "error"}  # F_p > P·b designs are errors
    assert same(got, serial)


class _KillOnce(distributed.WorkerPlugin):
    """Kills its worker process (os._exit) when the task of one chunk starts executing there,
    the first time only (a marker file records the pid it killed)."""

    def __init__(self, marker: str, chunk: int) -> None:
        self.marker, self.chunk = marker, chunk

    def transition(self, key, start, finish, **kwargs):
        if (
            finish == "executing"
            and str(key).endswith(f"-chunk-{self.chunk:06d}")
            and not os.path.exists(self.marker)
        ):
            with open(self.marker, "w") as f:
                f.write(str(os.getpid()))
            os._exit(1)


def test_worker_killed_mid_sweep_leaves_complete_unduplicated_output(tmp_path, serial):
    marker = tmp_path / "killed"
    out = tmp_path / "dask.parquet"
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        pids_before = set(client.run(os.getpid).values())
        client.register_plugin(_KillOnce(str(marker), chunk=2))
        rep = run_sweep(
            DesignTable.from_spec(SPEC),
            out,
            SweepSettings(),
            chunk_size=4,
            scheduler=cluster.scheduler_address,
            progress=False,
        )
        client.wait_for_workers(2, timeout=60)
        pids_after = set(client.run(os.getpid).values())
    killed = int(marker.read_text())
    assert killed in pids_before and killed not in pids_after  # a worker really died
    assert sorted(rep.computed_chunks) == [0, 1, 2, 3]  # each chunk written once
    got = rows(out)
    assert [r[0] for r in got] == list(range(16))  # nothing lost or doubled
    assert same(got, serial)


def test_cli_workers_option_runs_on_a_local_cluster(tmp_path, serial):
    """``tire2d sweep --workers 2``: the command a user runs, same rows as the serial run."""
    import subprocess
    import sys

    ranges = [f"{k}={v['min']:g}:{v['max']:g}" for k, v in SPEC["ranges"].items()]
    cmd = [
        sys.executable,
        "-m",
        "tire2d_core",
        "sweep",
        "--n",
        str(SPEC["n"]),
        "--seed",
        str(SPEC["seed"]),
        *[a for r in ranges for a in ("--range", r)],
        "--chunk-size",
        "4",
        "--workers",
        "2",
        "--no-progress",
        "--out",
        str(tmp_path / "cli.parquet"),
        "--deflection-mm",
        "10",
        "20",
        "--load-kN",
        "1",
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr
    assert "[dask:tcp://" in done.stdout and "16 designs" in done.stdout
    assert same(rows(tmp_path / "cli.parquet"), serial)


class _KillAlways(distributed.WorkerPlugin):
    """Kills its worker whenever one chunk starts executing: the chunk can never finish."""

    def __init__(self, chunk: int) -> None:
        self.chunk = chunk

    def transition(self, key, start, finish, **kwargs):
        if finish == "executing" and str(key).endswith(f"-chunk-{self.chunk:06d}"):
            os._exit(1)


def test_chunk_that_keeps_killing_workers_stops_the_sweep_with_a_message_then_resumes(
    tmp_path, serial
):
    import dask

    from tire2d_core.errors import SweepError
    from tire2d_core.studies.sweep import parts_dir_for

    out = tmp_path / "dask.parquet"
    designs = DesignTable.from_spec(SPEC)
    # worker-saturation 1.0: a worker holds only the task it runs, so the one killing its
    # workers is the only task on them when they die (with the default 1.1 a queued second
    # chunk could die with them twice and be the one reported)
    with (
        dask.config.set(
            {
                "distributed.scheduler.allowed-failures": 1,
                "distributed.scheduler.worker-saturation": 1.0,
            }
        ),
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.CRITICAL,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        client.register_plugin(_KillAlways(chunk=3))
        with pytest.raises(SweepError, match="chunk 3 failed on the cluster .*KilledWorker"):
            run_sweep(designs, out, SweepSettings(), chunk_size=4, client=client, progress=False)
    kept = sorted(p.name for p in parts_dir_for(out).glob("chunk-*.parquet"))
    assert "chunk-000003.parquet" not in kept and not out.exists()
    rep = run_sweep(designs, out, SweepSettings(), chunk_size=4, jobs=1, progress=False)
    assert 3 in rep.computed_chunks and rep.skipped_chunks == len(kept)
    assert same(rows(out), serial)
