"""app.serve.memory: a burst of closed sessions releases memory once, after the last of them, and
``tire2d serve`` runs with the allocator whose free pages can be given back."""

from __future__ import annotations

import asyncio
import os
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from tornado.ioloop import IOLoop

import app.serve.memory as memory
from tests.support.browser import free_port, server_command, start_server, stop_server


class ManualLoop:
    """What :func:`memory.release_soon` uses of tornado's IOLoop, on a clock the test moves."""

    def __init__(self) -> None:
        self.now = 0.0
        self.timers: list[tuple[float, Callable[[], None]]] = []

    def call_later(self, delay: float, fn: Callable[[], None]) -> tuple:
        handle = (self.now + delay, fn)
        self.timers.append(handle)
        return handle

    def remove_timeout(self, handle: tuple) -> None:
        self.timers.remove(handle)

    def advance(self, seconds: float) -> None:
        """Move the clock on, running each timer that falls due at its time."""
        end = self.now + seconds
        while due := sorted((h for h in self.timers if h[0] <= end), key=lambda h: h[0]):
            self.timers.remove(due[0])
            self.now = due[0][0]
            due[0][1]()
        self.now = end


def test_a_burst_of_closed_sessions_releases_once_after_the_last(monkeypatch):
    loop = ManualLoop()
    monkeypatch.setattr(IOLoop, "current", staticmethod(lambda *args, **kw: loop))
    monkeypatch.setattr(memory, "_pending", [])
    runs: list[float] = []
    monkeypatch.setattr(memory, "release", lambda: runs.append(loop.now) or True)
    quiet = memory.QUIET_S
    for _ in range(3):
        memory.release_soon(None)
        loop.advance(0.9 * quiet)  # within QUIET_S: each call pushes the release back
    last = 1.8 * quiet
    assert runs == []
    loop.advance(quiet)
    assert runs == [pytest.approx(last + quiet, rel=1e-12)]
    assert loop.timers == []  # nothing else scheduled: one release for the burst
    memory.release_soon(None)  # a later closed session: a release of its own
    loop.advance(quiet)
    assert len(runs) == 2 and loop.timers == []


def test_the_release_is_scheduled_on_tornados_loop(monkeypatch):
    """The same burst on tornado's own loop, in one tick (no timer can run between the
    calls). No wait on the clock: a marker set after the last call, for later than its
    release, tells when every release the calls scheduled has run."""
    monkeypatch.setattr(memory, "QUIET_S", 0.05)
    monkeypatch.setattr(memory, "_pending", [])
    runs: list[float] = []
    monkeypatch.setattr(memory, "release", lambda: runs.append(loop.time()) or True)

    async def main() -> float:
        done = asyncio.Event()
        for _ in range(3):
            last = loop.time()
            memory.release_soon(None)
        loop.call_later(2 * memory.QUIET_S, done.set)
        await done.wait()
        return last

    # in a thread of its own: the suite's browser tests may leave a loop running in this one
    loop = asyncio.new_event_loop()
    result: list[float] = []
    worker = threading.Thread(target=lambda: result.append(loop.run_until_complete(main())))
    worker.start()
    worker.join(timeout=30)
    loop.close()
    last = result[0]
    assert len(runs) == 1
    # asyncio runs a timer up to one tick of its clock early
    assert runs[0] >= last + memory.QUIET_S - time.get_clock_info("monotonic").resolution


def test_release_collects_and_trims():
    assert isinstance(memory.release(), bool)


def _require_jemalloc() -> str:
    """jemalloc's library, or skip (fail with TIRE2D_REQUIRE_JEMALLOC=1, as scripts/test)."""
    library = memory._jemalloc()
    if library is None:
        if os.environ.get("TIRE2D_REQUIRE_JEMALLOC") == "1":
            pytest.fail("no libjemalloc on this machine (TIRE2D_REQUIRE_JEMALLOC=1)")
        pytest.skip("no libjemalloc on this machine (Debian: libjemalloc2)")
    return library


PURGE = """
import json
import app.serve.memory as memory
blocks = [bytearray(2000) for _ in range(50_000)]  # about 100 MiB
live = memory.jemalloc_stats()["allocated"]
del blocks
rss = memory.status_kib("VmRSS")[0]
purged = memory.release()
print(json.dumps([live, memory.jemalloc_stats(), rss, memory.status_kib("VmRSS")[0],
                  purged, memory.memory_line()]))
"""


@pytest.mark.skipif(sys.platform != "linux", reason="jemalloc is preloaded on Linux only")
def test_release_returns_jemallocs_free_pages_at_once_and_says_what_it_holds():
    """Without a background thread and with jemalloc's default 10 s decay, freed pages stay
    resident until the release purges every arena; the figures are jemalloc's own."""
    import json
    import subprocess

    env = {**os.environ, "LD_PRELOAD": _require_jemalloc(), "PYTHONMALLOC": "malloc"}
    env.pop("MALLOC_CONF", None)
    out = subprocess.run(
        [sys.executable, "-c", PURGE], env=env, capture_output=True, text=True, check=True
    )
    live, stats, rss_freed, rss_released, purged, line = json.loads(out.stdout)
    assert live > 95 * 2**20 and stats["allocated"] < 20 * 2**20  # the blocks, then gone
    assert stats["allocated"] <= stats["active"] <= stats["resident"]
    assert purged is True and rss_freed - rss_released > 80 * 1024  # [KiB]: given back
    assert line.startswith("RSS ") and "anonymous" in line and "jemalloc: live blocks" in line
    assert memory.jemalloc_stats() is None or "LD_PRELOAD" in os.environ  # this process: none
    assert ("jemalloc" in memory.memory_line()) == (memory.jemalloc_stats() is not None)


def _served(env: dict[str, str]) -> tuple[dict[str, str], bool]:
    """The environment of a running ``tire2d serve`` process and whether jemalloc is mapped
    into it, read from /proc."""
    port = free_port()
    proc = start_server(server_command(port), port, env=env)
    try:
        environ = Path(f"/proc/{proc.pid}/environ").read_bytes().split(b"\0")
        pairs = dict(e.decode().split("=", 1) for e in environ if b"=" in e)
        return pairs, "libjemalloc" in Path(f"/proc/{proc.pid}/maps").read_text()
    finally:
        stop_server(proc)


def _served_allocator(env: dict[str, str]) -> str:
    """PYTHONMALLOC of a running ``tire2d serve`` process, read from /proc."""
    return _served(env)[0].get("PYTHONMALLOC", "")


@pytest.mark.skipif(sys.platform != "linux", reason="the restart is for glibc's malloc_trim")
@pytest.mark.skipif("PYTHONMALLOC" in os.environ, reason="the test needs it unset to start with")
def test_serve_restarts_itself_with_the_allocator_that_returns_pages():
    assert _served_allocator({}) == "malloc"  # same process id: start_server's pid is it
    assert _served_allocator({"PYTHONMALLOC": "pymalloc"}) == "pymalloc"  # asked for: kept


@pytest.mark.skipif(sys.platform != "linux", reason="the restart is for glibc's malloc_trim")
@pytest.mark.skipif("PYTHONMALLOC" in os.environ, reason="the test needs it unset to start with")
@pytest.mark.skipif("LD_PRELOAD" in os.environ, reason="the test needs it unset to start with")
def test_serve_preloads_jemalloc_where_the_machine_has_it():
    """scripts/test installs Debian's libjemalloc2 (TIRE2D_REQUIRE_JEMALLOC=1: missing fails)."""
    _require_jemalloc()
    env, mapped = _served({})
    assert mapped and env["LD_PRELOAD"] == memory._jemalloc()
    assert env["MALLOC_CONF"] == memory.JEMALLOC_CONF
    assert memory.JEMALLOC_CONF.startswith("background_thread:true")
    env, mapped = _served({"MALLOC_CONF": "narenas:1"})  # the user's settings are kept
    assert mapped and env["MALLOC_CONF"] == "narenas:1"
    env, mapped = _served({"LD_PRELOAD": ""})  # set, even empty: the user's choice
    assert not mapped and env["LD_PRELOAD"] == "" and env["PYTHONMALLOC"] == "malloc"
    env, mapped = _served({"PYTHONMALLOC": "pymalloc"})  # no restart at all
    assert not mapped and "LD_PRELOAD" not in env


def test_a_program_calling_the_cli_in_process_is_never_restarted(monkeypatch):
    def no_exec(*args):
        raise AssertionError(f"would restart this process: {args}")

    monkeypatch.delenv("PYTHONMALLOC", raising=False)
    monkeypatch.setattr(os, "execv", no_exec)
    memory.use_returning_allocator()  # this process is pytest, not `tire2d serve`
    assert "PYTHONMALLOC" not in os.environ


def test_what_is_frozen_for_a_class_is_collected_at_the_next_release():
    import gc
    import weakref

    class Node:
        pass

    node = Node()
    node.cycle = node  # garbage only the cycle collector can free
    gone = weakref.ref(node)
    try:
        memory.freeze_sessions()  # a session opening: what exists is not scanned again
        del node
        gc.collect()
        assert gone() is not None  # frozen: the class's collections leave it
        memory.release()
        assert gone() is None  # the release after the class unfreezes, then collects
        assert gc.get_freeze_count() > 0  # and freezes what survived
    finally:
        gc.unfreeze()
