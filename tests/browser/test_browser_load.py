"""The load test of the issue, run by benchmarks/load_test.py: 10 concurrent browser sessions
each moving sliders for 30 s, no errors, every session still responsive at the end, and the
server's memory before and after reported (printed with ``-s``)."""

from __future__ import annotations

import importlib.util
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

pytestmark = [pytest.mark.browser, pytest.mark.slow, pytest.mark.timeout(600)]

LOAD_TEST = Path(__file__).resolve().parents[2] / "benchmarks" / "load_test.py"


def _load_module():
    spec = importlib.util.spec_from_file_location("tire2d_load_test", LOAD_TEST)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_concurrent_sessions_moving_sliders():
    from tests.support.browser import running_server

    load_test = _load_module()
    with running_server() as (url, proc), ThreadPoolExecutor(1) as pool:
        # its own event loop in a thread: the sync Playwright fixtures own this thread's loop
        r = pool.submit(load_test.run, url, proc.pid, 10, 30.0).result(timeout=540)
    print(
        f"load test: {len(r['results'])} sessions x 30 s, server memory (RSS) "
        f"{r['rss_before_kib'] / 1024:.1f} -> {r['rss_after_kib'] / 1024:.1f} MiB"
    )
    assert r["rss_before_kib"] > 0 and r["rss_after_kib"] > 0
    assert r["errors"] == []
    assert len(r["results"]) == 10
    for session in r["results"]:
        assert session["presses"] > 0
        assert session["updates"] > 0
