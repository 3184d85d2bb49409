"""Pages' parts built ahead of demand: ``tire2d serve --prebuild N`` (issue 24).

Most of a session's server time goes into parts that do not depend on its URL: the seven
figures with their sources and tools and the sidebar's widgets (:class:`app.dashboard.Parts`).
A :class:`Pool` keeps up to ``size`` such sets ready. It is refilled while the server is idle,
one set per tick of :data:`TICK_S` (each build is one short piece of work on the event loop),
and never within :data:`PAUSE_S` after a session was opened or after the event loop was busy (a
tick more than :data:`LATE_S` late): a class arriving together gets the server's whole CPU for
its pages, also while they are still being sent after the last one opened (before, with a pause
after the last opening only, a class's last session was built 8.5 s and 15.5 s into runs that
showed every page only at 20.9 s and 24.3 s: the pool rebuilt beside the sending). A new
session takes a ready set (:meth:`Pool.take`) and fills in its own design from its URL; when
none is ready it builds one itself, as without the pool. A set is made outside any document and
handed out once, so nothing of one session can reach another. Each time the pool is full again
its builds' garbage is collected and the free pages returned
(:func:`app.serve.memory.release`), as after a class's sessions close.
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable
from typing import Any

from tire2d_core.errors import UsageError

from .options import whole_number

__all__ = [
    "Pool",
    "prebuild_size",
    "PREBUILD_ENV",
    "DEFAULT_PREBUILD",
    "PAUSE_S",
    "TICK_S",
    "LATE_S",
]

log = logging.getLogger("tire2d.app")

#: ready sets when --prebuild is not given
PREBUILD_ENV = "TIRE2D_PREBUILD"
#: A class of about 30 (docs/deploy.md: the memory it takes)
DEFAULT_PREBUILD = 30
#: seconds after a session opened before the pool builds again
PAUSE_S = 3.0
#: seconds between two builds while the pool is not full
TICK_S = 0.25
#: a tick this much later than :data:`TICK_S` means the server was busy meanwhile
LATE_S = 0.25


def prebuild_size(value: int | None = None) -> int:
    """Ready sets: ``value``, else $TIRE2D_PREBUILD, else :data:`DEFAULT_PREBUILD`;
    UsageError unless a whole number ≥ 0 (0: no pool)."""
    value, source = whole_number(value, "--prebuild", PREBUILD_ENV, DEFAULT_PREBUILD, "sets")
    if value < 0:
        raise UsageError(f"{source} = {value}: give a number of sets >= 0 (0: none)")
    return value


def _released_rss_kib() -> int:
    """Resident memory [KiB] once the garbage is collected and free pages returned."""
    from .memory import release, status_kib

    release()
    return status_kib("VmRSS")[0]


class Pool:
    """Up to ``size`` sets made by ``build()``, ready for new sessions.

    ``clock``: monotonic seconds (tests give their own). :meth:`refill` builds at most one
    set and is meant to run every :data:`TICK_S` on the server's event loop (:meth:`start`);
    :meth:`take` hands a ready set out (or None: the caller builds its own)."""

    def __init__(
        self,
        size: int,
        build: Callable[[], Any],
        clock: Callable[[], float] = time.monotonic,
        pause_s: float = PAUSE_S,
    ) -> None:
        self.size = size
        self._build = build
        self._clock = clock
        self._pause_s = pause_s
        self._ready: list[Any] = []
        self._opened_at = -float("inf")
        self._ticked_at: float | None = None  # when the last tick ended
        self._rss_first = 0  # RSS with one set ready [KiB]
        self._filled = False  # filled once (the memory it takes is logged then)
        #: sets handed out and sessions that found none ready
        self.taken = 0
        self.missed = 0

    def __len__(self) -> int:
        return len(self._ready)

    def take(self) -> Any | None:
        """A ready set, never handed out before, or None when none is ready. Either way a
        session is opening: building pauses for :data:`PAUSE_S`."""
        self._opened_at = self._clock()
        if not self._ready:
            self.missed += 1
            return None
        self.taken += 1
        return self._ready.pop()

    def paused(self) -> bool:
        """Whether a session opened less than :data:`PAUSE_S` ago."""
        return self._clock() - self._opened_at < self._pause_s

    def refill(self) -> bool:
        """Build one set if the pool is not full and no session opened lately; True if built."""
        if len(self._ready) >= self.size or self.paused():
            return False
        t0 = time.perf_counter()
        parts = self._build()
        self._ready.append(parts)
        if self._filled:
            if len(self._ready) == self.size:  # full again after a class: its garbage goes too
                log.info(
                    "prebuild pool full again: %d sets ready; RSS %.1f MiB (process %d)",
                    self.size,
                    _released_rss_kib() / 1024,
                    os.getpid(),
                )
            return True
        if len(self._ready) == 1:  # the first set also loads what a process loads once
            self._rss_first = _released_rss_kib()
        if len(self._ready) == self.size:  # the first filling: what the sets take, said once
            self._filled = True
            rss = _released_rss_kib()
            log.info(
                "prebuild pool full: %d sets ready (the last built in %.0f ms); RSS %.1f MiB, "
                "%.2f MiB per set after the first (process %d)",
                self.size,
                (time.perf_counter() - t0) * 1e3,
                rss / 1024,
                (rss - self._rss_first) / max(self.size - 1, 1) / 1024,
                os.getpid(),
            )
        return True

    def start(self, io_loop: Any) -> Any:
        """Refill on ``io_loop`` (tornado's) every :data:`TICK_S`; returns the callback."""
        from tornado.ioloop import PeriodicCallback

        callback = PeriodicCallback(self._tick, TICK_S * 1e3)
        io_loop.add_callback(callback.start)  # started on the loop: it runs on that loop
        return callback

    def _tick(self) -> None:
        """One tick of :meth:`start`: no build if the loop was busy since the last tick
        ended (the pause starts again), else :meth:`refill`."""
        now = self._clock()
        if self._ticked_at is not None and now - self._ticked_at > TICK_S + LATE_S:
            self._opened_at = now  # busy serving pages: wait as after a session opened
        else:
            try:
                self.refill()
            except Exception:  # a failed build leaves the pool as it was: sessions build
                log.exception("prebuild pool: building a set failed")
        self._ticked_at = self._clock()
