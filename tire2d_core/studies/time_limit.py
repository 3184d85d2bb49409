"""A time limit on one computation in the current thread (a sweep's per-design limit).

:func:`call_with_time_limit` runs ``fn()``; if it is still running after the limit, a timer
thread raises an exception inside the thread that runs it (``PyThreadState_SetAsyncExc``),
which works in any thread — the main thread of a pool process as well as a Dask worker's
task thread, where a ``SIGALRM`` could not be used. The exception is a ``BaseException``, so
no ``except Exception`` in the solver swallows it. It is delivered between two Python bytecodes:
a computation blocked inside one long C call (a sleep, a read) is stopped only when that call
returns — the solver's loops are Python loops calling short NumPy/SciPy routines.
"""

from __future__ import annotations

import ctypes
import threading
from collections.abc import Callable
from typing import TypeVar

from ..errors import Tire2dError

__all__ = ["call_with_time_limit", "TimeLimitExceeded"]

T = TypeVar("T")


class TimeLimitExceeded(Tire2dError, RuntimeError):
    """A computation ran past its time limit and was stopped."""


class _TimeUp(BaseException):
    """Raised inside the thread whose computation ran out of time (never escapes)."""


def _raise_in(thread_id: int) -> None:
    ctypes.pythonapi.PyThreadState_SetAsyncExc(ctypes.c_ulong(thread_id), ctypes.py_object(_TimeUp))


def _settle() -> None:
    """A few bytecodes: an exception already sent to this thread is raised here, if at all."""
    for _ in range(100):
        pass


def call_with_time_limit(fn: Callable[[], T], seconds: float | None) -> T:
    """``fn()``, or :class:`TimeLimitExceeded` once it has run ``seconds`` [s] (None: no limit)."""
    if seconds is None:
        return fn()
    thread_id = threading.get_ident()
    lock = threading.Lock()
    state = {"running": True, "fired": False}

    def fire() -> None:
        with lock:
            if state["running"]:
                state["fired"] = True
                _raise_in(thread_id)

    timer = threading.Timer(seconds, fire)
    timer.daemon = True
    timer.start()
    try:
        try:
            return fn()
        finally:
            with lock:
                state["running"] = False
            timer.cancel()
            if state["fired"]:
                _settle()
    except _TimeUp:
        raise TimeLimitExceeded(f"stopped after {seconds:g} s (the time limit)") from None
