"""Give a closed session's memory back to the operating system.

A closed session's objects are freed (no Panel browser callback keeps them: the page's
JavaScript callbacks are Bokeh ``CustomJS``, not entries of Panel's ``Callback.registry``),
but the process's resident memory stays near its peak unless the allocator returns the freed
pages:

* Python's own small-object allocator (pymalloc) returns a 1 MiB arena only when every
  object in it is gone; a few long-lived objects made during a session keep arenas alive.
  Measured (15 sessions opened and closed, 4 times, one server): 135 → 165 → 182 → 192 →
  198 MiB, still growing.
* With ``PYTHONMALLOC=malloc`` every object comes from glibc's ``malloc``, and
  ``malloc_trim`` gives back every free page: 137 → 139 → 140 → 140 → 140 MiB. It costs
  12–20 % more CPU to build a session (``benchmarks/bench_session.py``: 593 against 490 ms).

So ``tire2d serve`` runs with ``PYTHONMALLOC=malloc`` on Linux (:func:`use_returning_allocator`;
set ``PYTHONMALLOC=pymalloc`` to keep Python's own), and after the last of a burst of closed
sessions (:data:`QUIET_S` without another) :func:`release` collects garbage and calls
``malloc_trim``. Where there is no glibc only the collection runs. Measured by
``benchmarks/classroom.py`` (memory before, at peak and after the sessions close).

Even so, a class's freed memory is not all returned, and the objects are not the reason:
traced by ``tracemalloc`` (a server with a pool of 30, one class of 30 sessions), Python's
live allocations were 132.69 MiB before the class and 132.98 MiB after it, while resident
memory stayed 17-18 % above: glibc's heap keeps every page that still holds one live block
among freed ones. Where the machine has jemalloc (Debian's ``libjemalloc2``; the image
installs it) the restart also preloads it, with :data:`JEMALLOC_CONF`:
it keeps blocks of one size together and returns freed pages from a background thread.
Measured, four classes alternately: 196 MiB before and 218 MiB after (+11 %) against glibc's
222 and 261 MiB (+17 to +18 %); ``LD_PRELOAD`` set (even empty) keeps the choice. With
jemalloc :func:`release` purges every arena at once (its background thread would within a
second), and :func:`release_soon` logs :func:`memory_line`: resident memory split into
anonymous and mapped files' pages, with jemalloc's live blocks and the pages holding them.
After a class of 30 with slider changes (``benchmarks/classroom.py --classes 2``) those say
why the process stays about 13 % above: live blocks 149.0 → 151.2 MiB, the pages holding
them 152.3 → 169.8 MiB (free room in pages that still hold a live block), files' pages
36.3 → 41.9 MiB (code touched once); after a second class the same within 1 MiB.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
import logging
import os
import sys
from collections.abc import Callable
from pathlib import Path

__all__ = [
    "allocator",
    "freeze_sessions",
    "jemalloc_stats",
    "memory_line",
    "status_kib",
    "release",
    "release_soon",
    "use_returning_allocator",
    "JEMALLOC_CONF",
    "QUIET_S",
]

#: seconds without another closed session before the memory is released
QUIET_S = 2.0
#: jemalloc's settings: a background thread returns freed pages within about a second
JEMALLOC_CONF = "background_thread:true,dirty_decay_ms:1000,muzzy_decay_ms:0"


def _malloc_trim() -> Callable[[int], int] | None:
    name = ctypes.util.find_library("c")
    try:
        return ctypes.CDLL(name).malloc_trim if name else None
    except (OSError, AttributeError):
        return None


_TRIM = _malloc_trim()


def _mallctl() -> Callable[..., int] | None:
    """jemalloc's ``mallctl`` where it is loaded (preloaded, its symbols are the process's),
    else None."""
    try:
        return ctypes.CDLL(None).mallctl
    except (OSError, AttributeError):
        return None


_MALLCTL = _mallctl()
_ARENAS_ALL = 4096  # jemalloc's MALLCTL_ARENAS_ALL: "arena.4096.purge" purges every arena
#: jemalloc's figures :func:`jemalloc_stats` reads (``stats.*``, bytes)
JEMALLOC_STATS = ("allocated", "active", "metadata", "resident")


def jemalloc_stats() -> dict[str, int] | None:
    """jemalloc's own figures [bytes], None where it is not loaded: ``allocated`` (the live
    blocks), ``active`` (the pages that hold them: the difference is the free room in pages
    still holding a live block), ``metadata`` and ``resident`` (with the free pages not yet
    returned)."""
    if _MALLCTL is None:
        return None
    epoch = ctypes.c_uint64(1)  # refreshes the figures
    _MALLCTL(b"epoch", None, None, ctypes.byref(epoch), ctypes.c_size_t(8))
    out = {}
    for name in JEMALLOC_STATS:
        value, size = ctypes.c_size_t(0), ctypes.c_size_t(ctypes.sizeof(ctypes.c_size_t))
        rc = _MALLCTL(f"stats.{name}".encode(), ctypes.byref(value), ctypes.byref(size), None, 0)
        if rc:
            return None
        out[name] = value.value
    return out


def status_kib(*keys: str) -> list[int]:
    """Fields of /proc/self/status [KiB] (0 where it has none)."""
    found = dict.fromkeys(keys, 0)
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            key, _, value = line.partition(":")
            if key in found:
                found[key] = int(value.split()[0])
    except OSError:
        pass
    return [found[k] for k in keys]


def memory_line() -> str:
    """The process's resident memory, split into anonymous pages and mapped files' pages
    (code touched once stays), with jemalloc's live blocks and the pages holding them where
    it is loaded: what :func:`release_soon` logs after a class."""
    rss, anon, files = (k / 1024 for k in status_kib("VmRSS", "RssAnon", "RssFile"))
    line = f"RSS {rss:.1f} MiB (anonymous {anon:.1f}, files {files:.1f})"
    stats = jemalloc_stats()
    if stats is not None:
        line += (
            f"; jemalloc: live blocks {stats['allocated'] / 2**20:.1f} MiB, in pages of "
            f"{stats['active'] / 2**20:.1f} MiB, metadata {stats['metadata'] / 2**20:.1f} MiB"
        )
    return line


_pending: list = []  # the scheduled release's handle, at most one


def release() -> bool:
    """Collect garbage, then return the allocator's free pages (glibc's ``malloc_trim``, or
    jemalloc's purge of every arena); True if any were returned (jemalloc: if it purged).

    What survives is then frozen (:func:`gc.freeze`): the imports, the caches and the
    prebuilt pages are not scanned again by the collections a class's sessions cause
    (before: 4 full collections of 1.2 million objects, 120 ms of each of 30 sessions,
    issue 24). The next release unfreezes first, so a closed session's cycles are still
    collected, at the latest then."""
    gc.unfreeze()
    gc.collect()
    gc.freeze()
    if _MALLCTL is not None:  # jemalloc: every arena's free pages now, not within a second
        return _MALLCTL(b"arena.%d.purge" % _ARENAS_ALL, None, None, None, 0) == 0
    return bool(_TRIM(0)) if _TRIM is not None else False


def freeze_sessions() -> None:
    """Freeze what exists now (:func:`gc.freeze`), at each session's start: the sessions
    already open are not scanned again by the collections the next ones cause, until
    :func:`release` (which unfreezes first) after they close."""
    gc.freeze()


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
        logging.getLogger("tire2d.app").info(
            "memory released after closed sessions: %s (process %d)", memory_line(), os.getpid()
        )

    _pending.append(loop.call_later(QUIET_S, run))


def _is_the_serve_command() -> bool:
    """This process was started as ``tire2d serve`` (the console script or ``python -m
    tire2d_core``), not a program that calls the CLI's ``main([...])`` in-process."""
    prog = Path(sys.argv[0])
    return (prog.name == "tire2d" or prog.parent.name == "tire2d_core") and "serve" in sys.argv


def _jemalloc() -> str | None:
    """jemalloc's shared library as the dynamic linker knows it (``libjemalloc.so.2``), or
    None where the machine has none (ldconfig's cache, not loaded here)."""
    return ctypes.util.find_library("jemalloc")


def allocator() -> str:
    """What this process allocates with: "jemalloc" (loaded), "malloc" (glibc's, for
    ``PYTHONMALLOC=malloc``) or "pymalloc" (Python's own)."""
    maps = Path("/proc/self/maps")
    if maps.exists() and "libjemalloc" in maps.read_text():
        return "jemalloc"
    return "malloc" if os.environ.get("PYTHONMALLOC") == "malloc" else "pymalloc"


def use_returning_allocator() -> None:
    """On Linux, unless ``PYTHONMALLOC`` is set: restart this command (same process id,
    same arguments) with ``PYTHONMALLOC=malloc``, whose free pages :func:`release` can give
    back, and with jemalloc preloaded where the machine has it and ``LD_PRELOAD`` is not
    set. Only when the process is the ``tire2d serve`` command itself (a script calling
    the CLI in-process is never restarted). Call it before the server starts; it does not
    return when it restarts."""
    if sys.platform != "linux" or _TRIM is None or "PYTHONMALLOC" in os.environ:
        return
    if not _is_the_serve_command():
        return
    os.environ["PYTHONMALLOC"] = "malloc"
    library = _jemalloc() if "LD_PRELOAD" not in os.environ else None
    if library:
        os.environ["LD_PRELOAD"] = library
        os.environ.setdefault("MALLOC_CONF", JEMALLOC_CONF)
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(sys.executable, [sys.executable, *sys.orig_argv[1:]])
