"""The per-design time limit of a sweep: a design that hangs becomes an error row and the sweep
goes on (in this process and in a worker thread, as on Dask); the limit is checked, reaches
the command line, and is not part of a sweep's identity (a rerun with another limit resumes)."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

import tire2d_core.studies.sweep_outputs as so
from tire2d_core import preset
from tire2d_core.cli import main
from tire2d_core.errors import InputError
from tire2d_core.studies.sweep import PARAM_NAMES, DesignTable, SweepSettings, run_sweep
from tire2d_core.studies.time_limit import TimeLimitExceeded, call_with_time_limit

pytestmark = pytest.mark.timeout(300)

FAST = dict(deflections_m=(0.01, 0.02), load_N=2000.0, curve_deg=(1.0, 4.0, 8.0, 12.0, 16.0, 20.0))
HANGS_GA = 1234.0  # the design with this GA never finishes (monkeypatched below)


@pytest.fixture
def hanging(monkeypatch):
    """The load curve of the design with GA = HANGS_GA loops for ever (a Python loop, as a
    solver iteration that never converges would)."""
    real = so.load_curve

    def load_curve(params, *a, **kw):
        if params.GA == HANGS_GA:
            while True:
                pass
        return real(params, *a, **kw)

    monkeypatch.setattr(so, "load_curve", load_curve)


def designs() -> DesignTable:
    p = preset("thesis-2bar")
    return DesignTable.from_params([p, p.replace(GA=HANGS_GA), p.replace(EI=9.0)])


def test_a_hanging_design_is_an_error_row_and_the_sweep_goes_on(tmp_path, hanging):
    out = tmp_path / "o.parquet"
    t0 = time.monotonic()
    report = run_sweep(
        designs(), out, SweepSettings(**FAST, design_timeout_s=1.0), jobs=1, progress=False
    )
    assert time.monotonic() - t0 < 120  # the limit, not for ever (generous: shared machine)
    t = pq.read_table(out).to_pydict()
    assert t["status"] == ["ok", "error", "ok"]
    assert t["error"][1].startswith("timed out: the design was stopped after 1 s")
    assert all(math.isnan(t[c][1]) for c in SweepSettings(**FAST).load_columns())
    assert report.n_errors == 1
    # the other designs are exactly what a sweep without the hanging one gives
    ok = tmp_path / "ok.parquet"
    p = preset("thesis-2bar")
    run_sweep(
        DesignTable.from_params([p, p.replace(EI=9.0)]),
        ok,
        SweepSettings(**FAST),
        jobs=1,
        progress=False,
    )
    ref = pq.read_table(ok).to_pydict()
    for c in SweepSettings(**FAST).load_columns():
        assert [t[c][0], t[c][2]] == ref[c]


def test_the_limit_works_in_a_worker_thread(hanging):
    """Dask runs tasks in worker threads, where no signal can be used."""
    p = preset("thesis-2bar")
    block = np.array([[getattr(q, n) for n in PARAM_NAMES] for q in (p.replace(GA=HANGS_GA), p)])
    rows: dict = {}
    worker = threading.Thread(
        target=lambda: rows.update(
            so.evaluate_rows(block, PARAM_NAMES, SweepSettings(**FAST, design_timeout_s=0.5))
        )
    )
    worker.start()
    worker.join(timeout=120)
    assert not worker.is_alive()
    assert rows["status"] == ["error", "ok"]
    assert "stopped after 0.5 s" in rows["error"][0]


def test_call_with_time_limit():
    assert call_with_time_limit(lambda: 42, 5.0) == 42
    assert call_with_time_limit(lambda: 43, None) == 43
    with pytest.raises(TimeLimitExceeded, match="stopped after 0.2 s"):
        call_with_time_limit(lambda: [None for _ in iter(int, 1)], 0.2)
    # a finished call leaves nothing behind: no late exception after its limit has passed
    call_with_time_limit(lambda: None, 0.05)
    end = time.monotonic() + 0.3
    while time.monotonic() < end:
        pass
    # an error of the computation itself is not a time-out
    with pytest.raises(ZeroDivisionError):
        call_with_time_limit(lambda: 1 / 0, 5.0)


@pytest.mark.parametrize("bad", [0.0, -1.0, math.inf, math.nan, True, "60"])
def test_bad_limits_are_refused(bad):
    with pytest.raises(InputError, match="design timeout"):
        SweepSettings(design_timeout_s=bad)


def test_the_limit_is_not_part_of_the_sweep_identity(tmp_path):
    s1, s2 = SweepSettings(**FAST), SweepSettings(**FAST, design_timeout_s=5.0)
    assert s1.to_dict() == s2.to_dict()
    assert SweepSettings.from_dict(s2.to_dict()) == s1  # the default limit
    out = tmp_path / "o.parquet"
    run_sweep(_two(), out, s1, jobs=1, progress=False)
    again = run_sweep(_two(), out, s2, jobs=1, progress=False)
    assert len(again.computed_chunks) == 0 and again.skipped_chunks == again.n_chunks


def _two() -> DesignTable:
    p = preset("thesis-2bar")
    return DesignTable.from_params([p, p.replace(EI=9.0)])


def test_cli_design_timeout(tmp_path, capsys, hanging):
    csv = tmp_path / "d.csv"
    csv.write_text(f"GA\n800\n{HANGS_GA}\n")
    out = tmp_path / "o.parquet"
    args = ["sweep", "--designs", str(csv), "--out", str(out), "--jobs", "1", "--no-progress"]
    args += ["--curve-deg", "1", "4", "8", "12", "16", "20"]
    assert main([*args, "--design-timeout", "1"]) == 0
    assert pq.read_table(out).column("status").to_pylist() == ["ok", "error"]
    capsys.readouterr()
    code = main([*args, "--design-timeout", "-1", "--restart"])
    err = capsys.readouterr().err
    assert code == 2 and "--design-timeout -1" in err and len(err.strip().splitlines()) == 1


def test_cli_design_timeout_0_is_no_limit(tmp_path, capsys, monkeypatch):
    """--design-timeout 0 means no limit (None in the settings, not a 0 s limit that would
    stop every design), and the sweep runs as without the option."""
    import tire2d_core.studies.sweep as sweep_module

    seen = []
    real = sweep_module.run_sweep

    def run_sweep_spy(designs, out, settings, **kw):
        seen.append(settings.design_timeout_s)
        return real(designs, out, settings, **kw)

    monkeypatch.setattr(sweep_module, "run_sweep", run_sweep_spy)
    csv = tmp_path / "d.csv"
    csv.write_text("GA\n800\n1100\n")
    out = tmp_path / "o.parquet"
    args = ["sweep", "--designs", str(csv), "--out", str(out), "--jobs", "1", "--no-progress"]
    args += ["--curve-deg", "1", "4", "8", "12", "16", "20"]
    assert main([*args, "--design-timeout", "0"]) == 0, capsys.readouterr().err
    assert pq.read_table(out).column("status").to_pylist() == ["ok", "ok"]
    assert main([*args, "--restart"]) == 0
    assert seen == [None, so.DEFAULT_DESIGN_TIMEOUT_S]
