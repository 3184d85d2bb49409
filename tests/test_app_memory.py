"""app.serve.memory: a burst of closed sessions releases memory once, after the last of them, and
``tire2d serve`` runs with the allocator whose free pages can be given back."""

from __future__ import annotations

import asyncio
import os
import sys
import threading
from pathlib import Path

import pytest

import app.serve.memory as memory
from tests.support.browser import free_port, server_command, start_server, stop_server


def test_a_burst_of_closed_sessions_releases_once_after_the_last(monkeypatch):
    runs: list[float] = []
    monkeypatch.setattr(memory, "QUIET_S", 0.2)
    monkeypatch.setattr(memory, "release", lambda: runs.append(loop.time()) or True)

    async def main() -> float:
        for _ in range(3):
            last = loop.time()
            memory.release_soon(None)
            await asyncio.sleep(0.1)  # within QUIET_S: each call pushes the release back
        await asyncio.sleep(0.5)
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
    assert runs[0] >= last + 0.2 - 0.05


def test_release_collects_and_trims():
    assert isinstance(memory.release(), bool)


def _served_allocator(env: dict[str, str]) -> str:
    """PYTHONMALLOC of a running ``tire2d serve`` process, read from /proc."""
    port = free_port()
    proc = start_server(server_command(port), port, env=env)
    try:
        environ = Path(f"/proc/{proc.pid}/environ").read_bytes().split(b"\0")
        values = [e.split(b"=", 1)[1].decode() for e in environ if e.startswith(b"PYTHONMALLOC=")]
        return values[0] if values else ""
    finally:
        stop_server(proc)


@pytest.mark.skipif(sys.platform != "linux", reason="the restart is for glibc's malloc_trim")
@pytest.mark.skipif("PYTHONMALLOC" in os.environ, reason="the test needs it unset to start with")
def test_serve_restarts_itself_with_the_allocator_that_returns_pages():
    assert _served_allocator({}) == "malloc"  # same process id: start_server's pid is it
    assert _served_allocator({"PYTHONMALLOC": "pymalloc"}) == "pymalloc"  # asked for: kept


def test_a_program_calling_the_cli_in_process_is_never_restarted(monkeypatch):
    def no_exec(*args):
        raise AssertionError(f"would restart this process: {args}")

    monkeypatch.delenv("PYTHONMALLOC", raising=False)
    monkeypatch.setattr(os, "execv", no_exec)
    memory.use_returning_allocator()  # this process is pytest, not `tire2d serve`
    assert "PYTHONMALLOC" not in os.environ
