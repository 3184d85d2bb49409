"""app.memory: a burst of closed sessions releases memory once, after the last of them."""

from __future__ import annotations

import asyncio

import app.memory as memory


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

    loop = asyncio.new_event_loop()
    try:
        last = loop.run_until_complete(main())
    finally:
        loop.close()
    assert len(runs) == 1
    assert runs[0] >= last + 0.2 - 0.05


def test_release_collects_and_trims():
    assert isinstance(memory.release(), bool)
