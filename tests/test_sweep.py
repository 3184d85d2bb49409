"""Sweeps run locally: CSV and spec input, the output file, resuming, refusing a different
sweep, and the ``tire2d sweep`` command's errors. (Dask clusters: test_sweep_dask.py.)"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from tire2d_core import preset
from tire2d_core.cli import main
from tire2d_core.errors import SpecError, SweepError
from tire2d_core.studies.sweep import (
    PARAM_NAMES,
    DesignTable,
    SweepSettings,
    compute_chunk,
    parts_dir_for,
    read_sweep_metadata,
    run_sweep,
)

pytestmark = pytest.mark.timeout(300)

FAST = SweepSettings(
    deflections_m=(0.01, 0.02), load_N=2000.0, curve_deg=(1.0, 4.0, 8.0, 12.0, 16.0, 20.0)
)
SPEC = {
    "method": "lhs",
    "n": 12,
    "seed": 2,
    "ranges": {"EI": {"min": 2.0, "max": 30.0}, "P": {"min": 1e5, "max": 3e5}},
}


def table(path) -> dict[str, list]:
    return pq.read_table(path).to_pydict()


def same_rows(a: dict[str, list], b: dict[str, list]) -> bool:
    """Row-for-row equality, NaN equal to NaN."""
    if list(a) != list(b):
        return False
    for k in a:
        x, y = a[k], b[k]
        if len(x) != len(y):
            return False
        if any(
            not (u == v or (isinstance(u, float) and math.isnan(u) and math.isnan(v)))
            for u, v in zip(x, y, strict=True)
        ):
            return False
    return True


def test_spec_sweep_output_schema_and_order(tmp_path):
    designs = DesignTable.from_spec(SPEC)
    out = tmp_path / "s.parquet"
    rep = run_sweep(designs, out, FAST, chunk_size=5, jobs=1, progress=False)
    assert rep.n_chunks == 3 and rep.computed_chunks == (0, 1, 2) and rep.skipped_chunks == 0
    assert not parts_dir_for(out).exists()  # removed after the output is written
    t = table(out)
    assert list(t) == [
        "design",
        *PARAM_NAMES,
        *FAST.load_columns(),
        *FAST.reference_columns(),
        "max_deflection_m",
        "max_load_N",
        "inflation_strain",
        "belt_strain_max",
        "rotation_max_rad",
        "shear_angle_max_rad",
        "deflection_ratio_max",
        "min_contact_pressure_Pa",
        "first_warned_theta_L_deg",
        "status",
        "error",
        "warnings",
        "assumption_warnings",
    ]
    assert t["design"] == list(range(12))
    assert np.array_equal(np.array([t[n] for n in PARAM_NAMES]).T, designs.values)
    assert set(t["status"]) == {"ok"}
    # each row is what the chunk computation gives for that design alone
    alone = compute_chunk(FAST, designs.values[7:8])
    for k, v in alone.items():
        assert t[k][7] == v[0] or (math.isnan(v[0]) and math.isnan(t[k][7]))
    meta = read_sweep_metadata(out)
    assert meta["settings"] == FAST.to_dict()
    assert meta["source"]["spec"]["n"] == 12 and meta["n_designs"] == 12
    assert meta["units"]["EI"] == "N·m²"


def test_csv_designs_base_carry_and_bad_rows(tmp_path):
    csv = tmp_path / "d.csv"
    csv.write_text("name,EI,P,F_p\nsoft,3,2e5,0\nstiff,30,2e5,0\nbad,6,1e5,1e5\nempty,,2e5,0\n")
    designs = DesignTable.from_csv(csv, base="thesis-0bar", carry=["name"])
    out = tmp_path / "o.parquet"
    run_sweep(designs, out, FAST, jobs=1, progress=False)
    t = table(out)
    assert t["name"] == ["soft", "stiff", "bad", "empty"]
    assert t["EI"][:2] == [3.0, 30.0]
    assert t["GA"] == [preset("thesis-0bar").GA] * 4  # absent columns from --base
    assert t["status"] == ["ok", "ok", "error", "error"]
    assert "F_p = 100000 N/m is out of range" in t["error"][2]
    assert "EI = nan is not a finite number" in t["error"][3]
    assert t["load_N_at_D_0.01m"][1] > t["load_N_at_D_0.01m"][0]  # stiffer belt, more load


@pytest.mark.parametrize(
    "text,kw,needle",
    [
        ("Ea,P\n1e7,2e5\n", {}, "unknown column(s) ['Ea']; parameter columns are EA, EI"),
        ("id,EI\n1,2\n", {}, "use --carry NAME"),
        ("EI,P\n6,2e5\n7,high\n", {}, "column P, data row 2: 'high' is not a number"),
        ("EI,P\n", {}, "no designs"),
        ("id\nx\n", {"carry": ["id"]}, "no parameter columns"),
        ("EI,EI\n1,2\n", {}, "duplicate column"),
        ("EI\n1\n", {"carry": ["name"]}, "no column 'name' to carry"),
        ("EI,status\n1,x\n", {"carry": ["status"]}, "cannot be carried"),
        ("EI\n1\n", {"base": "truck"}, "base = 'truck' is not a preset"),
    ],
)
def test_bad_csv_files(tmp_path, text, kw, needle):
    f = tmp_path / "d.csv"
    f.write_text(text)
    with pytest.raises(SpecError) as e:
        DesignTable.from_csv(f, **kw)
    assert needle in str(e.value)


def test_missing_csv(tmp_path):
    with pytest.raises(SpecError, match="no such file"):
        DesignTable.from_csv(tmp_path / "none.csv")


def test_rerun_of_a_finished_sweep_computes_nothing_and_a_different_one_is_refused(tmp_path):
    designs = DesignTable.from_spec(SPEC)
    out = tmp_path / "s.parquet"
    run_sweep(designs, out, FAST, chunk_size=6, jobs=1, progress=False)
    before = out.stat().st_mtime_ns
    rep = run_sweep(designs, out, FAST, chunk_size=6, jobs=1, progress=False)
    assert rep.computed_chunks == () and rep.skipped_chunks == 2
    assert out.stat().st_mtime_ns == before
    other = SweepSettings(deflections_m=(0.01,), load_N=2000.0, curve_deg=FAST.curve_deg)
    with pytest.raises(SweepError, match="holds results of a different sweep"):
        run_sweep(designs, out, other, chunk_size=6, jobs=1, progress=False)
    with pytest.raises(SweepError, match="different sweep"):
        run_sweep(DesignTable.from_spec({**SPEC, "seed": 3}), out, FAST, jobs=1, progress=False)
    rep = run_sweep(designs, out, other, chunk_size=6, jobs=1, progress=False, restart=True)
    assert rep.computed_chunks == (0, 1)
    assert "load_N_at_D_0.02m" not in table(out)
    junk = tmp_path / "junk.parquet"
    junk.write_text("not parquet")
    with pytest.raises(SweepError, match="is not a tire2d sweep output"):
        run_sweep(designs, junk, FAST, jobs=1, progress=False)


def test_resume_skips_finished_chunks_and_recomputes_damaged_ones(tmp_path):
    designs = DesignTable.from_spec(SPEC)
    ref = tmp_path / "ref.parquet"
    run_sweep(designs, ref, FAST, chunk_size=3, jobs=1, progress=False)
    out = tmp_path / "s.parquet"
    run_sweep(designs, out, FAST, chunk_size=3, jobs=1, progress=False, keep_parts=True)
    parts = parts_dir_for(out)
    out.unlink()
    (parts / "chunk-000001.parquet").unlink()  # never finished
    (parts / "chunk-000002.parquet").write_bytes(b"half a file")  # damaged
    (parts / ".chunk-000003.parquet.tmp-1-abc").write_bytes(b"x")  # a killed write
    kept = (parts / "chunk-000000.parquet").stat().st_mtime_ns
    rep = run_sweep(designs, out, FAST, chunk_size=3, jobs=1, progress=False, keep_parts=True)
    assert (parts / "chunk-000000.parquet").stat().st_mtime_ns == kept  # not rewritten
    assert not list(parts.glob(".*.tmp-*"))
    assert sorted(rep.computed_chunks) == [1, 2] and rep.skipped_chunks == 2
    assert same_rows(table(out), table(ref))


def test_chunk_size_must_match_to_resume(tmp_path):
    designs = DesignTable.from_spec(SPEC)
    out = tmp_path / "s.parquet"
    run_sweep(designs, out, FAST, chunk_size=3, jobs=1, progress=False, keep_parts=True)
    out.unlink()
    with pytest.raises(SweepError, match="started with --chunk-size 3"):
        run_sweep(designs, out, FAST, chunk_size=4, jobs=1, progress=False)


def _sweep_cmd(out: Path, n: int, chunk: int) -> list[str]:
    return [
        sys.executable,
        "-m",
        "tire2d_core",
        "sweep",
        "--n",
        str(n),
        "--seed",
        "4",
        "--range",
        "EI=2:30",
        "--range",
        "P=1e5:3e5",
        "--deflection-mm",
        "10",
        "20",
        "--load-kN",
        "2",
        "--curve-deg",
        "1",
        "4",
        "8",
        "12",
        "16",
        "20",
        "--chunk-size",
        str(chunk),
        "--jobs",
        "1",
        "--out",
        str(out),
    ]


# ``tire2d sweep`` with a pause at a fixed point: after its PAUSE_AFTER-th chunk is written it
# says "paused" on stdout and waits on its stdin, which the test closes once it has sent its
# signal (SIGKILL, or SIGINT), so what is on disk when the signal comes does not depend on how
# fast the machine is.  Not signal.pause(): a SIGINT arriving between the write and the pause
# (the sweep descheduled there on a loaded machine) was handled first and the pause then
# waited for ever; the read ends when stdin closes, and a SIGINT delivered at any moment
# before raises KeyboardInterrupt there.  SIGINT is set to Python's handler first, as in a
# terminal: a shell without job control starts a background command (``cmd &``) with SIGINT
# ignored, its children inherit that, and Python keeps an ignored SIGINT ignored, so a test
# suite started that way saw the sweep finish with 0 (two of two runs beside two CPU-bound
# processes, which were started so; reproduced in 9 s with ``env --ignore-signal=INT``).
_PAUSING_SWEEP = """
import os, signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)
from tire2d_core.cli import main
from tire2d_core.studies import sweep_store

write_chunk = sweep_store.ChunkStore.write_chunk
count = [0]

def write_then_pause(self, k, table):
    write_chunk(self, k, table)
    count[0] += 1
    if count[0] == PAUSE_AFTER:
        os.write(1, b"paused\\n")
        os.read(0, 1)
        time.sleep(5)  # a SIGINT not yet handled when the read ended interrupts this

sweep_store.ChunkStore.write_chunk = write_then_pause
raise SystemExit(main(sys.argv[1:]))
"""


def _paused_sweep(out: Path, n: int, chunk: int, pause_after: int) -> subprocess.Popen:
    """The sweep of :func:`_sweep_cmd`, returned once it has paused after ``pause_after``
    chunks (waiting on its stdout, not on time)."""
    code = _PAUSING_SWEEP.replace("PAUSE_AFTER", str(pause_after))
    proc = subprocess.Popen(
        [sys.executable, "-c", code, *_sweep_cmd(out, n, chunk)[3:]],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    for line in proc.stdout:
        if line.strip() == "paused":
            return proc
    proc.wait(timeout=60)
    raise AssertionError(f"the sweep ended before pausing: {proc.stderr.read()}")


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["SIGKILL", "SIGINT"])
def test_interrupted_run_resumes_computing_only_the_missing_chunks(tmp_path, sig):
    """A real ``tire2d sweep`` process stopped mid-sweep (killed, or Ctrl-C) after its third
    chunk; the same command then computes only the chunks that were not finished."""
    out = tmp_path / "s.parquet"
    parts = parts_dir_for(out)
    n, chunk = 40, 2
    proc = _paused_sweep(out, n, chunk, pause_after=3)
    try:
        proc.send_signal(sig)
    finally:
        _, err = proc.communicate(timeout=60)  # closes its stdin: the wait ends
    if sig == signal.SIGINT:
        assert proc.returncode == 130
        assert "interrupted; finished chunks are kept" in err and "Traceback" not in err
    else:
        assert proc.returncode == -signal.SIGKILL
    assert not out.exists()
    kept = {p.name: p.stat().st_mtime_ns for p in parts.glob("chunk-*.parquet")}
    assert sorted(kept) == [f"chunk-{k:06d}.parquet" for k in (0, 1, 2)]
    assert not list(parts.glob(".*.tmp-*"))  # written by rename: no partial chunk
    again = subprocess.run(
        [*_sweep_cmd(out, n, chunk), "--keep-parts"], capture_output=True, text=True, timeout=240
    )
    assert again.returncode == 0, again.stderr
    assert f"computed {n // chunk - 3} of {n // chunk} chunks (3 already done)" in again.stdout
    assert {name: (parts / name).stat().st_mtime_ns for name in kept} == kept  # not rewritten
    assert f"resuming, 3 of {n // chunk} chunks already done" in again.stderr
    t = table(out)
    assert t["design"] == list(range(n))
    fresh = tmp_path / "fresh.parquet"
    assert main(_sweep_cmd(fresh, n, chunk)[3:] + ["--no-progress"]) == 0
    assert same_rows(t, table(fresh))


def test_cli_csv_sweep(tmp_path, capsys):
    csv = tmp_path / "d.csv"
    csv.write_text("id,EI,GA\nA,6,800\nB,12,800\n")
    out = tmp_path / "o.parquet"
    code = main(
        [
            "sweep",
            "--designs",
            str(csv),
            "--carry",
            "id",
            "--out",
            str(out),
            "--deflection-mm",
            "15",
            "--load-kN",
            "3",
            "--no-progress",
            "--jobs",
            "1",
        ]
    )
    captured = capsys.readouterr()
    assert code == 0, captured.err
    assert "wrote" in captured.out and "2 designs (0 with errors, " in captured.out
    t = table(out)
    assert t["id"] == ["A", "B"] and "load_N_at_D_0.015m" in t
    assert "stiffness_N_per_m_at_F_3000N" in t


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--n", "5"], "ranges: give at least one parameter range"),
        (["--n", "5", "--range", "EI=5:1"], "min = 5 must be less than max = 1"),
        (["--n", "5", "--range", "EI=0.01:1"], "outside the allowed range of EI"),
        (["--n", "5", "--range", "EI=1"], "expected NAME=MIN:MAX"),
        (["--n", "5", "--range", "EI=a:2"], "min 'a' must be a number"),
        (["--n", "5", "--range", "K_rC=0:1e5:log"], "a log scale needs min > 0"),
        (
            ["--method", "grid", "--n", "10", "--range", "EI=1:5", "--range", "P=1e5:2e5"],
            "grid: n = 10 is not L**2",
        ),
        ([], "no designs: give --designs FILE.csv"),
        (["--designs", "x.csv", "--n", "4"], "give either --designs FILE.csv or a sampling spec"),
        (["--n", "4", "--range", "EI=1:5", "--carry", "id"], "--carry copies columns"),
        (
            ["--n", "4", "--range", "EI=1:5", "--deflection-mm", "-3"],
            "deflections must be positive",
        ),
        (["--n", "4", "--range", "EI=1:5", "--load-kN", "0"], "reference load must be positive"),
        (["--n", "4", "--range", "EI=1:5", "--curve-deg", "1", "2"], "at least 4 angles"),
        (["--n", "4", "--range", "EI=1:5", "--chunk-size", "0"], "--chunk-size 0: must be at"),
        (["--designs", "/nonexistent.csv"], "no such file"),
        (["--spec", "/nonexistent.json"], "--spec /nonexistent.json: cannot read"),
    ],
)
def test_cli_bad_input_exit_2_one_line(tmp_path, capsys, args, needle):
    code = main(["sweep", *args, "--out", str(tmp_path / "o.parquet")])
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


@pytest.mark.parametrize("kind", ["missing", "file"])
def test_cli_out_in_a_directory_that_is_not_there(tmp_path, capsys, kind):
    """--out in a directory that does not exist (or is a file): one line naming the path and
    the fix, exit 2, nothing written."""
    parent = tmp_path / "no" / "such"
    if kind == "file":
        parent = tmp_path / "a-file"
        parent.write_text("")
    out = parent / "o.parquet"
    code = main(["sweep", "--n", "4", "--range", "EI=1:5", "--out", str(out), "--jobs", "1"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    what = "does not exist" if kind == "missing" else "is not a directory"
    assert f"output {out}: {parent} {what}; create the directory first" in err, err
    assert not (tmp_path / "no").exists()


def test_cli_spec_file_and_flags_override(tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(
        json.dumps(
            {
                "method": "grid",
                "n": 4,
                "base": "non-pneumatic",
                "ranges": {"EI": {"min": 100, "max": 200}, "GA": {"min": 2000, "max": 5000}},
            }
        )
    )
    out = tmp_path / "o.parquet"
    code = main(
        [
            "sweep",
            "--spec",
            str(spec),
            "--range",
            "GA=3000:4000:linear",
            "--out",
            str(out),
            "--no-progress",
            "--jobs",
            "1",
            "--curve-deg",
            "2",
            "6",
            "10",
            "14",
            "--deflection-mm",
            "10",
        ]
    )
    assert code == 0, capsys.readouterr().err
    t = table(out)
    assert sorted(set(t["GA"])) == [3000.0, 4000.0]
    assert set(t["R"]) == {preset("non-pneumatic").R}
    spec.write_text("{bad json")
    assert main(["sweep", "--spec", str(spec), "--out", str(out)]) == 2
    assert "not valid JSON" in capsys.readouterr().err


def test_two_runs_into_the_same_output_cannot_interleave(tmp_path):
    from tire2d_core.studies.sweep_store import ChunkStore

    designs = DesignTable.from_spec(SPEC)
    out = tmp_path / "s.parquet"
    from tire2d_core.studies.sweep import sweep_hash

    ident = {"sweep_hash": sweep_hash(designs, FAST), "n_designs": 12, "chunk_size": 4}
    holder = ChunkStore(out, ident)
    holder.open(restart=False)
    try:
        with pytest.raises(SweepError, match="another process is running this sweep"):
            run_sweep(designs, out, FAST, chunk_size=4, jobs=1, progress=False)
    finally:
        holder.close()
    run_sweep(designs, out, FAST, chunk_size=4, jobs=1, progress=False)
    assert table(out)["design"] == list(range(12))


def test_local_process_pool_matches_serial(tmp_path):
    designs = DesignTable.from_spec(SPEC)
    a, b = tmp_path / "a.parquet", tmp_path / "b.parquet"
    run_sweep(designs, a, FAST, chunk_size=3, jobs=1, progress=False)
    rep = run_sweep(designs, b, FAST, chunk_size=3, jobs=2, progress=False)
    assert rep.executor == "processes:2"
    assert same_rows(table(a), table(b))


def test_local_pool_survives_a_killed_worker_process(tmp_path, monkeypatch):
    """SIGKILL one of the pool's processes mid-sweep: the pool is replaced, the chunks it held
    are computed again, and the output equals the serial run.

    The kill happens at a fixed point: the sweep's writer (in the parent, which also submits
    the chunks) is held after writing its first chunk, so at most 2 × jobs = 4 of the 12
    chunks have been submitted and the death of a worker must break the pool exactly once."""
    import threading

    import psutil

    from tire2d_core.studies import sweep_store

    designs = DesignTable.from_spec({**SPEC, "n": 24})
    ref, out = tmp_path / "ref.parquet", tmp_path / "pool.parquet"
    run_sweep(designs, ref, SweepSettings(), chunk_size=2, jobs=1, progress=False)
    first_written, killed = threading.Event(), threading.Event()
    write_chunk = sweep_store.ChunkStore.write_chunk

    def write_then_hold(self, k, table):
        write_chunk(self, k, table)
        if not first_written.is_set():
            first_written.set()
            assert killed.wait(timeout=120)

    monkeypatch.setattr(sweep_store.ChunkStore, "write_chunk", write_then_hold)
    result: dict = {}

    def sweep() -> None:
        try:
            result["rep"] = run_sweep(
                designs, out, SweepSettings(), chunk_size=2, jobs=2, progress=False
            )
        except BaseException as e:  # shown by the assertion below
            result["error"] = e

    worker = threading.Thread(target=sweep)
    worker.start()
    try:
        assert first_written.wait(timeout=120), result
        children = [
            c for c in psutil.Process().children() if "spawn_main" in " ".join(c.cmdline())
        ]  # the pool's workers, not its tracker
        assert len(children) == 2
        assert len(list(parts_dir_for(out).glob("chunk-*.parquet"))) == 1
        os.kill(children[0].pid, signal.SIGKILL)
    finally:
        killed.set()
    worker.join(timeout=180)
    assert not worker.is_alive()
    assert "error" not in result, result
    rep = result["rep"]
    assert rep.executor == "processes:2" and rep.pool_restarts == 1
    assert sorted(rep.computed_chunks) == list(range(12))  # each chunk written once
    assert same_rows(table(out), table(ref))
