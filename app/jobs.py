"""Background jobs of one dashboard session: one helper for the FE check, the fit and the
sensitivity study.

A :class:`Job` runs ``work(ctx)`` in a worker thread and hands its :class:`Outcome` to
``on_done`` on the next tick of the session's event loop (``doc.add_next_tick_callback``,
Bokeh's thread-safe entry point), so the worker never touches the page and the sliders stay
live. Every start takes a new generation: whatever an older run still delivers (progress or
its result) is dropped, so the latest request wins. :meth:`Job.cancel` sets the run's cancel
event (the core's long computations then raise :class:`~tire2d_core.errors.Cancelled`);
:meth:`Job.drop` also forgets the run. When the session is destroyed (the page was closed) the
running job is cancelled and nothing more is delivered.

Start runs from the page's callbacks, not while the session is being built: Bokeh takes a
document's pending callbacks into its server session once, when it creates it, and a result
posted from a worker thread at that moment can be lost (the page waits for it for ever).

Without a server session (tests, scripts) ``work`` runs inline, unless the job is made with
``threaded=True``; its deliveries then run directly in the worker thread.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any, Generic, TypeVar

import panel as pn
from panel.io.state import set_curdoc

from tire2d_core.errors import Cancelled, ConvergenceError

__all__ = ["Job", "JobContext", "Outcome", "Cancelled", "EXPECTED_ERRORS", "COMPUTING"]

log = logging.getLogger(__name__)

T = TypeVar("T")

#: what a page says (as text) while a job computes what it will show
COMPUTING = "computing…"

#: Errors a study reports as a message; anything else is logged with its traceback too.
EXPECTED_ERRORS: tuple[type[BaseException], ...] = (Cancelled, ValueError, ConvergenceError)


@dataclass(frozen=True)
class Outcome(Generic[T]):
    """What a run produced: its ``value``, or the ``error`` it raised; ``seconds`` it took."""

    value: T | None = None
    error: BaseException | None = None
    seconds: float = 0.0

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def cancelled(self) -> bool:
        return isinstance(self.error, Cancelled)


class JobContext:
    """Handed to ``work``: the run's cancel event and a way to post progress to the page."""

    def __init__(self, job: Job, generation: int, cancel: threading.Event) -> None:
        self._job = job
        self.generation = generation
        self.cancel = cancel

    @property
    def cancelled(self) -> bool:
        return self.cancel.is_set()

    def post(self, fn: Callable[..., Any], *args: Any) -> None:
        """Call ``fn(*args)`` on the event loop, if this run is still the current one and
        still running when it gets there."""
        self._job._post(self.generation, partial(fn, *args), final=False)


def _session_doc():
    doc = pn.state.curdoc
    return doc if doc is not None and doc.session_context is not None else None


class Job:
    """One background computation at a time (see the module's docstring)."""

    def __init__(self, name: str, what: str = "", *, threaded: bool = False) -> None:
        self.name = name  # of the worker thread
        self.what = what or name  # in log messages: "unexpected error in <what>"
        self.threaded = threaded
        self.thread: threading.Thread | None = None
        self._lock = threading.Lock()
        self._generation = 0
        self._cancel: threading.Event | None = None
        self._running = False
        self._closed = False
        self._doc = None
        if _session_doc() is not None:
            pn.state.on_session_destroyed(self._session_destroyed)

    @property
    def running(self) -> bool:
        """A run was started and has not delivered its outcome (nor been dropped)."""
        return self._running

    def start(
        self,
        work: Callable[[JobContext], T],
        on_done: Callable[[Outcome[T]], None],
    ) -> None:
        """Run ``work(ctx)``; ``on_done(outcome)`` gets what it returned or raised. A run
        still going is dropped first (its cancel event is set)."""
        self.drop()
        with self._lock:
            self._generation += 1
            generation = self._generation
        cancel = self._cancel = threading.Event()
        self._running = True
        ctx = JobContext(self, generation, cancel)
        doc = _session_doc()
        if doc is None and not self.threaded:
            self._doc = None
            self._run(ctx, work, on_done)
            return
        self._doc = doc
        self.thread = threading.Thread(
            target=self._run, args=(ctx, work, on_done), name=self.name, daemon=True
        )
        self.thread.start()

    def cancel(self) -> None:
        """Ask the running work to stop; it still delivers its outcome (``cancelled``)."""
        if self._cancel is not None:
            self._cancel.set()

    def drop(self) -> None:
        """Cancel the running work and ignore anything it still delivers."""
        if not self._running:
            return
        self.cancel()
        with self._lock:
            self._generation += 1
        self._running = False
        self._cancel = None

    def join(self, timeout: float | None = None) -> None:
        """Wait for the worker thread (if any) to end."""
        if self.thread is not None:
            self.thread.join(timeout)

    # ------------------------------------------------------------------------------ worker
    def _run(self, ctx: JobContext, work, on_done) -> None:
        t0 = time.perf_counter()
        try:
            outcome = Outcome(value=work(ctx), seconds=time.perf_counter() - t0)
        except Exception as e:
            if not isinstance(e, EXPECTED_ERRORS):  # never a traceback in the page, but logged
                log.exception("unexpected error in %s", self.what)
            outcome = Outcome(error=e, seconds=time.perf_counter() - t0)
        self._post(ctx.generation, partial(on_done, outcome), final=True)

    def _post(self, generation: int, fn: Callable[[], Any], *, final: bool) -> None:
        call = partial(self._deliver, generation, fn, final)
        doc = self._doc
        if doc is None:
            call()
            return
        if self._closed:
            return
        try:
            doc.add_next_tick_callback(partial(_with_curdoc, doc, call))  # thread-safe
        except Exception:  # the session has gone meanwhile
            log.debug("%s: session closed before the result arrived", self.what, exc_info=True)

    def _deliver(self, generation: int, fn: Callable[[], Any], final: bool) -> None:
        if generation != self._generation or not self._running:
            return  # a newer run started, or this one was dropped
        if final:
            self._running = False
            self._cancel = None
        fn()

    def _session_destroyed(self, session_context) -> None:
        self._closed = True  # the page was closed: stop the worker, deliver nothing
        self.cancel()


def _with_curdoc(doc, fn: Callable[[], Any]) -> None:
    with set_curdoc(doc):
        fn()
