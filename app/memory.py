"""Give a closed session's memory back to the operating system.

A closed session's objects are freed (``app.present``'s ``_forget_when_closed`` breaks the
one cycle that kept them), but the process's resident memory stays near its peak: Python's
small-object allocator and glibc's ``malloc`` keep the freed pages for reuse. After the
last of a burst of closed sessions (:data:`QUIET_S` without another), :func:`release`
collects garbage and asks glibc to return its free pages (``malloc_trim``). Where there is
no glibc (macOS, musl) only the collection runs. Measured by ``benchmarks/classroom.py``
(memory before, at peak and after the sessions close).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
from collections.abc import Callable

__all__ = ["release", "release_soon", "QUIET_S"]

#: seconds without another closed session before the memory is released
QUIET_S = 2.0


def _malloc_trim() -> Callable[[int], int] | None:
    name = ctypes.util.find_library("c")
    try:
        return ctypes.CDLL(name).malloc_trim if name else None
    except (OSError, AttributeError):
        return None


_TRIM = _malloc_trim()
_pending: list = []  # the scheduled release's handle, at most one


def release() -> bool:
    """Collect garbage, then return glibc's free heap pages; True if any were returned."""
    gc.collect()
    return bool(_TRIM(0)) if _TRIM is not None else False


def release_soon(session_context) -> None:
    """Release the memory :data:`QUIET_S` after the last call (an ``on_session_destroyed``
    hook: each closed session pushes the release back, so a burst pays for one)."""
    from tornado.ioloop import IOLoop

    loop = IOLoop.current()
    if _pending:
        loop.remove_timeout(_pending.pop())

    def run() -> None:
        _pending.clear()
        release()

    _pending.append(loop.call_later(QUIET_S, run))
