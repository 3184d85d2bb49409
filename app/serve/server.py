"""``tire2d serve``: start the dashboard with Panel's server (liveness at /liveness).

``--num-procs N`` (or ``$TIRE2D_NUM_PROCS``) forks N server processes that share the
listening socket (Bokeh's multi-process mode; Linux/macOS). The kernel hands each new
connection to any of them, so a page's websocket often lands on another process than the one
that answered its ``GET``: that process builds the session afresh from the session token,
which carries the page's URL arguments, so the page works and shows the design of its URL —
at the cost of building it twice (the unused first copy is dropped after Bokeh's
unused-session lifetime). Tested with 2 processes (tests/browser/test_browser_procs.py).

The command joins the core's ``tire2d`` parser through the entry point ``serve`` of the group
``tire2d.commands`` (pyproject.toml): the app depends on the core's CLI, never the reverse.

``--prebuild N`` (or ``$TIRE2D_PREBUILD``, default 30) keeps N pages' figures and sidebars
built ahead in each process, made while it is idle (:mod:`app.serve.pool`, docs/deploy.md).

Limits of a shared server (docs/security.md): at most ``--max-sessions`` sessions (else a new
visitor gets a plain-text "server busy" page, HTTP 503) and a URL query of at most
:data:`app.page.url.MAX_QUERY_CHARS` characters (else HTTP 414, plain text).
"""

from __future__ import annotations

import argparse
import logging
import os
import signal
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING

from tire2d_core.errors import UsageError

from .options import whole_number
from .pool import DEFAULT_PREBUILD, PREBUILD_ENV, Pool, prebuild_size

if TYPE_CHECKING:
    import asyncio  # imported in the stop itself: `tire2d sidewall` loads this module too

__all__ = [
    "register",
    "serve",
    "websocket_origins",
    "session_limit",
    "refusal",
    "ORIGIN_ENV",
    "MAX_SESSIONS_ENV",
    "DEFAULT_MAX_SESSIONS",
    "num_procs",
    "PROCS_ENV",
    "skip_document_validation",
]

#: comma-separated websocket origins used when none are given on the command line
ORIGIN_ENV = "TIRE2D_ALLOW_WEBSOCKET_ORIGIN"
#: most concurrent sessions when --max-sessions is not given
MAX_SESSIONS_ENV = "TIRE2D_MAX_SESSIONS"
#: A class of about 30 with two tabs each (docs/security.md: why 60).
DEFAULT_MAX_SESSIONS = 60
#: Seconds a refused visitor is asked to wait (Retry-After): about the time Bokeh takes to
#: discard the session of a closed page (unused for 15 s, checked every 17 s).
RETRY_AFTER_S = 30
#: number of server processes used when --num-procs is not given (default 1)
PROCS_ENV = "TIRE2D_NUM_PROCS"
TITLE = "tire2d — 2-D tire model"
#: Largest websocket message: an upload in the Design space tab arrives base64-encoded in one
#: message (files up to app.tabs.design_space.MAX_UPLOAD_BYTES, 100 MB; Bokeh's default is 20 MB)
WEBSOCKET_MAX_MESSAGE_BYTES = 160 * 2**20
#: Longest wait for the browsers to answer the websocket close on SIGTERM [s]; the whole stop
#: stays well inside the 10 s a container engine waits before it kills (docker/podman stop)
CLOSE_WAIT_S = 3.0


def websocket_origins(port: int, allow_websocket_origin: Sequence[str] | None = None) -> list[str]:
    """Origins allowed to open the websocket: the arguments, else $TIRE2D_ALLOW_WEBSOCKET_ORIGIN
    (comma-separated), else localhost:PORT and 127.0.0.1:PORT."""
    if allow_websocket_origin:
        origins = [o.strip() for item in allow_websocket_origin for o in item.split(",")]
    else:
        env = os.environ.get(ORIGIN_ENV, "")
        origins = [o.strip() for o in env.split(",")]
    origins = [o for o in origins if o]
    return origins or [f"localhost:{port}", f"127.0.0.1:{port}"]


def session_limit(value: int | None = None) -> int:
    """The session cap: ``value``, else $TIRE2D_MAX_SESSIONS, else
    :data:`DEFAULT_MAX_SESSIONS`; UsageError unless a whole number ≥ 1."""
    source = "--max-sessions"
    if value is None:
        text = os.environ.get(MAX_SESSIONS_ENV, "").strip()
        if not text:
            return DEFAULT_MAX_SESSIONS
        source = MAX_SESSIONS_ENV
        try:
            value = int(text)
        except ValueError:
            raise UsageError(f"{source}={text!r} is not a whole number of sessions") from None
    if value < 1:
        raise UsageError(f"{source}={value} must be at least 1 session")
    return value


def refusal(query_chars: int, sessions: int, limit: int) -> tuple[int, str] | None:
    """``(HTTP status, plain text)`` for a page request that must be refused, else None:
    a URL query over :data:`app.page.url.MAX_QUERY_CHARS` characters, or ``limit`` sessions
    already open."""
    from ..page.url import MAX_QUERY_CHARS  # here: `tire2d` loads this module for any command

    if query_chars > MAX_QUERY_CHARS:
        return 414, (
            f"tire2d: this link's query is {query_chars} characters; the dashboard reads at "
            f"most {MAX_QUERY_CHARS}. Open the page without it (/) and set the design there.\n"
        )
    if sessions >= limit:
        return 503, (
            f"tire2d: the server is busy ({sessions} of {limit} sessions in use). "
            "Please try again in a minute.\n"
        )
    return None


def _install_limits(limit: int) -> None:
    """Put the limits in front of the page handler of every app this process serves.

    Bokeh builds each app's routes from ``bokeh.server.urls.per_app_patterns`` (Panel puts
    its own page handler there too); the page handler is replaced by a subclass that answers
    :func:`refusal`'s status and text instead of making a session."""
    import panel.io.server  # noqa: F401  (installs Panel's handlers first)
    from bokeh.server import urls
    from bokeh.server.views.doc_handler import DocHandler

    (index, route, base), *_ = (
        (i, p[0], p[1]) for i, p in enumerate(urls.per_app_patterns) if issubclass(p[1], DocHandler)
    )

    class LimitedDocHandler(getattr(base, "_tire2d_base", base)):
        _tire2d_base = getattr(base, "_tire2d_base", base)

        async def get(self, *args, **kwargs):
            refused = refusal(
                len(self.request.query), len(self.application_context.sessions), limit
            )
            if refused is None:
                return await super().get(*args, **kwargs)
            status, text = refused
            self.set_status(status)
            self.set_header("Content-Type", "text/plain; charset=utf-8")
            self.set_header("Cache-Control", "no-store")
            if status == 503:
                self.set_header("Retry-After", str(RETRY_AFTER_S))
            self.finish(text)

    urls.per_app_patterns[index] = (route, LimitedDocHandler)


def num_procs(value: int | None = None) -> int:
    """Server processes: ``value``, else $TIRE2D_NUM_PROCS, else 1 (0: one per core).
    Raises ``UsageError`` naming the bad value."""
    value, source = whole_number(value, "--num-procs", PROCS_ENV, 1, "processes")
    if value < 0:
        raise UsageError(f"{source} = {value}: give a number of processes >= 1 (0: one per core)")
    if value != 1 and not hasattr(os, "fork"):
        raise UsageError(f"{source} = {value}: several processes need fork (not on Windows)")
    return value


def skip_document_validation() -> bool:
    """Bokeh checks every new session's document (unknown references, empty layouts): about
    90 ms of a session's server time for a page that is the same each time. The suite checks
    the page's document instead, with every tab built (tests/browser/
    test_app_document_unit.py); ``BOKEH_VALIDATE_DOC=true`` turns the check back on. True if
    it is now skipped."""
    from bokeh.settings import settings

    if os.environ.get("BOKEH_VALIDATE_DOC") is None:
        settings.perform_document_validation.set_value(False)
    return not settings.perform_document_validation()


def _session(pool: Pool | None = None):
    import time

    import panel as pn

    from ..dashboard import Dashboard
    from .memory import freeze_sessions, release_soon

    freeze_sessions()
    t0 = time.perf_counter()
    parts = pool.take() if pool is not None else None
    dash = Dashboard(parts=parts)
    pn.state.on_session_destroyed(release_soon)
    logging.getLogger("tire2d.app").info(
        "session built in %.1f ms (process %d)%s",
        (time.perf_counter() - t0) * 1e3,
        os.getpid(),
        "" if pool is None else " from a prebuilt set" if parts is not None else ", pool empty",
    )
    return dash


def _build_parts():
    """One :class:`app.dashboard.Parts`, made outside any session's document."""
    import panel as pn

    from ..dashboard import Parts

    if pn.state.curdoc is not None:  # never on a session's document: the set is for another
        raise RuntimeError("a prebuilt set must not be made inside a session")
    return Parts()


def serve(
    port: int = 5006,
    address: str | None = None,
    allow_websocket_origin: Sequence[str] | None = None,
    show: bool = False,
    max_sessions: int | None = None,
    procs: int | None = None,
    prebuild: int | None = None,
) -> int:
    """Serve the dashboard at http://ADDRESS:PORT/ until Ctrl-C or SIGTERM (sessions closed
    first); returns the exit code. ``max_sessions``: the session cap of each process (default:
    see :func:`session_limit`); ``procs``: server processes (see :func:`num_procs`);
    ``prebuild``: pages' parts kept ready in each process (see :mod:`app.serve.pool`)."""
    import panel as pn

    from .memory import allocator

    limit = session_limit(max_sessions)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(message)s")
    logging.getLogger("tornado.access").setLevel(logging.WARNING)
    origins = websocket_origins(port, allow_websocket_origin)
    try:
        n_procs = num_procs(procs)
        n_ready = prebuild_size(prebuild)
    except ValueError as e:
        print(f"tire2d serve: error: {e}", file=sys.stderr, flush=True)
        return 2
    # the upload widgets' script is loaded with the page: their tabs are built later. No
    # browser info: nothing reads it, and each page's browser sent its 7 fields back as 7
    # messages for the server to apply (issue 24)
    pn.extension("filedropper", notifications=False, browser_info=False)
    skip_document_validation()
    _install_limits(limit)
    print(
        f"tire2d dashboard: http://{address or 'localhost'}:{port}/  "
        f"(liveness: /liveness; websocket origins: {', '.join(origins)}; "
        f"at most {limit} sessions"
        + (f" per process; {n_procs or 'one per core'} processes" if n_procs != 1 else "")
        + f"; {n_ready or 'no'} pages prebuilt; allocator: {allocator()}"
        + ")",
        flush=True,
    )
    try:
        pool = Pool(n_ready, _build_parts) if n_ready else None

        def session():  # a plain function: Panel calls only those per session (a partial
            return _session(pool)  # would be shown as a pane)

        server = pn.serve(
            {"/": session},
            port=port,
            address=address,
            websocket_origin=origins,
            show=show,
            title=TITLE,
            liveness=True,
            verbose=False,
            threaded=False,
            start=False,
            websocket_max_message_size=WEBSOCKET_MAX_MESSAGE_BYTES,
            num_procs=n_procs,
        )
        _stop_on_sigterm(server)
        if pool is not None:  # after the fork of --num-procs: each process fills its own
            pool.start(server.io_loop)
        server.start()
        server.io_loop.start()  # until Ctrl-C (Panel's SIGINT handler) or SIGTERM
    except KeyboardInterrupt:
        pass
    except OSError as e:
        print(f"tire2d serve: error: {e}", file=sys.stderr, flush=True)
        return 1
    return 0


def _stop_on_sigterm(server) -> None:
    """On SIGTERM, close every session and stop the IOLoop, so that ``serve`` returns 0.

    Python's default for SIGTERM is to die, and as PID 1 of a container (where the kernel
    ignores signals without a handler) not even that: ``docker stop`` then waits for its kill.
    """
    loop = server.io_loop.asyncio_loop
    stopping: list[asyncio.Task] = []  # the stop in progress; a second SIGTERM changes nothing

    def on_sigterm() -> None:
        if not stopping:
            stopping.append(loop.create_task(_close_and_stop(server)))

    loop.add_signal_handler(signal.SIGTERM, on_sigterm)


async def _close_and_stop(server) -> None:
    """Stop listening, close each browser's websocket (1001 "going away"), destroy the sessions
    (their on_session_destroyed hooks run: background jobs are dropped), stop the server and
    its IOLoop.

    Bokeh's ``Server.stop`` does none of the closing (a TODO in bokeh.server.tornado), so this
    uses its connection set and its session cleanup, as its own cleanup job does; the versions
    are locked (requirements-image.txt) and tests/browser/test_browser_container.py checks it.
    """
    import asyncio

    tornado_app = server._tornado
    print(
        f"tire2d serve: SIGTERM: closing {len(tornado_app._clients)} websocket connection(s)",
        flush=True,
    )
    server.unlisten()
    for connection in list(tornado_app._clients):
        connection._socket.close(1001, "server shutting down")
    deadline = server.io_loop.time() + CLOSE_WAIT_S
    while tornado_app._clients and server.io_loop.time() < deadline:
        await asyncio.sleep(0.02)
    closed = 0
    for context in tornado_app.applications.values():
        sessions = list(context.sessions)
        for session in sessions:
            session.request_expiration()
        await context._cleanup_sessions(0)
        closed += sum(s.destroyed for s in sessions)
    server.stop()
    print(f"tire2d serve: closed {closed} session(s); stopped", flush=True)
    server.io_loop.stop()


def register(commands: argparse._SubParsersAction) -> None:
    """Add ``serve`` to the ``tire2d`` parser (see :mod:`tire2d_core.cli.commands`)."""
    p = commands.add_parser("serve", help="start the dashboard (http://localhost:5006)")
    p.add_argument("--port", type=int, default=5006)
    p.add_argument("--address", default=None, help="address to listen on (default: all interfaces)")
    p.add_argument(
        "--allow-websocket-origin",
        action="append",
        default=None,
        metavar="HOST[:PORT]",
        help="allowed websocket origin; repeatable (default: localhost:PORT, or "
        f"the {ORIGIN_ENV} environment variable, comma-separated)",
    )
    p.add_argument(
        "--max-sessions",
        type=int,
        default=None,
        metavar="N",
        help="most concurrent sessions; a visitor beyond them gets a 'server busy' page "
        f"(default: the {MAX_SESSIONS_ENV} environment variable, else {DEFAULT_MAX_SESSIONS})",
    )
    p.add_argument(
        "--num-procs",
        type=int,
        default=None,
        metavar="N",
        help=f"server processes sharing the port (default: ${PROCS_ENV}, else 1; 0: one "
        "per core). A page's websocket may land on another process, which then builds the "
        "session again from the page's URL: see docs/deploy.md",
    )
    p.add_argument(
        "--prebuild",
        type=int,
        default=None,
        metavar="N",
        help="pages' figures and controls built ahead while the server is idle, for a class "
        f"opening at once (default: ${PREBUILD_ENV}, else {DEFAULT_PREBUILD}; 0: none). "
        "See docs/deploy.md for the memory it takes",
    )
    p.add_argument("--show", action="store_true", help="open a browser")
    p.set_defaults(run=_run)


def _run(args: argparse.Namespace) -> int:
    from .memory import use_returning_allocator

    use_returning_allocator()
    return serve(
        port=args.port,
        address=args.address,
        allow_websocket_origin=args.allow_websocket_origin,
        show=args.show,
        max_sessions=args.max_sessions,
        procs=args.num_procs,
        prebuild=args.prebuild,
    )
