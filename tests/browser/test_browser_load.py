"""A short version of benchmarks/load_test.py: 3 concurrent sessions moving sliders for 5 s,
no errors, every session still responsive at the end."""

from __future__ import annotations

import importlib.util
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

pytestmark = [pytest.mark.browser, pytest.mark.timeout(240)]

LOAD_TEST = Path(__file__).resolve().parents[2] / "benchmarks" / "load_test.py"


def _load_module():
    spec = importlib.util.spec_from_file_location("tire2d_load_test", LOAD_TEST)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_concurrent_sessions_moving_sliders(server):
    load_test = _load_module()
    # its own event loop in a thread: the sync Playwright fixtures own this thread's loop
    with ThreadPoolExecutor(1) as pool:
        r = pool.submit(load_test.run, server, None, 3, 5.0).result(timeout=200)
    assert r["errors"] == []
    for session in r["results"]:
        assert session["presses"] > 0
        assert session["updates"] > 0
