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
"""

from __future__ import annotations

import argparse
import logging
import os
from collections.abc import Sequence

__all__ = ["register", "serve", "websocket_origins", "num_procs", "ORIGIN_ENV", "PROCS_ENV"]

#: comma-separated websocket origins used when none are given on the command line
ORIGIN_ENV = "TIRE2D_ALLOW_WEBSOCKET_ORIGIN"
#: number of server processes used when --num-procs is not given (default 1)
PROCS_ENV = "TIRE2D_NUM_PROCS"
TITLE = "tire2d — 2-D tire model"
#: Largest websocket message: an upload in the Design space tab arrives base64-encoded in one
#: message (files up to app.design_space.MAX_UPLOAD_BYTES, 100 MB; Bokeh's default is 20 MB)
WEBSOCKET_MAX_MESSAGE_BYTES = 160 * 2**20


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


def num_procs(value: int | None = None) -> int:
    """Server processes: ``value``, else $TIRE2D_NUM_PROCS, else 1 (0: one per core).
    Raises ``InputError`` naming the bad value."""
    from tire2d_core.errors import InputError

    source = "--num-procs"
    if value is None:
        text = os.environ.get(PROCS_ENV, "").strip()
        if not text:
            return 1
        source = f"${PROCS_ENV}"
        try:
            value = int(text)
        except ValueError:
            raise InputError(f"{source} = {text!r} is not a whole number of processes") from None
    if value < 0:
        raise InputError(f"{source} = {value}: give a number of processes >= 1 (0: one per core)")
    if value != 1 and not hasattr(os, "fork"):
        raise InputError(f"{source} = {value}: several processes need fork (not on Windows)")
    return value


def _session():
    import time

    from .dashboard import Dashboard

    t0 = time.perf_counter()
    dash = Dashboard()
    logging.getLogger("tire2d.app").info(
        "session built in %.1f ms (process %d)", (time.perf_counter() - t0) * 1e3, os.getpid()
    )
    return dash


def serve(
    port: int = 5006,
    address: str | None = None,
    allow_websocket_origin: Sequence[str] | None = None,
    show: bool = False,
    procs: int | None = None,
) -> int:
    """Serve the dashboard at http://ADDRESS:PORT/ until interrupted; returns the exit code.
    ``procs``: server processes (see :func:`num_procs`)."""
    import panel as pn

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(message)s")
    logging.getLogger("tornado.access").setLevel(logging.WARNING)
    origins = websocket_origins(port, allow_websocket_origin)
    try:
        n_procs = num_procs(procs)
    except ValueError as e:
        print(f"tire2d serve: error: {e}", flush=True)
        return 2
    # the upload widgets' script is loaded with the page: their tabs are built later
    pn.extension("filedropper", notifications=False)
    print(
        f"tire2d dashboard: http://{address or 'localhost'}:{port}/  "
        f"(liveness: /liveness; websocket origins: {', '.join(origins)}"
        + (f"; {n_procs or 'one per core'} processes" if n_procs != 1 else "")
        + ")",
        flush=True,
    )
    try:
        pn.serve(
            {"/": _session},
            port=port,
            address=address,
            websocket_origin=origins,
            show=show,
            title=TITLE,
            liveness=True,
            verbose=False,
            threaded=False,
            websocket_max_message_size=WEBSOCKET_MAX_MESSAGE_BYTES,
            num_procs=n_procs,
        )
    except KeyboardInterrupt:
        pass
    except OSError as e:
        print(f"tire2d serve: error: {e}", flush=True)
        return 1
    return 0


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
        "--num-procs",
        type=int,
        default=None,
        metavar="N",
        help=f"server processes sharing the port (default: ${PROCS_ENV}, else 1; 0: one "
        "per core). A page's websocket may land on another process, which then builds the "
        "session again from the page's URL: see docs/deploy.md",
    )
    p.add_argument("--show", action="store_true", help="open a browser")
    p.set_defaults(run=_run)


def _run(args: argparse.Namespace) -> int:
    return serve(
        port=args.port,
        address=args.address,
        allow_websocket_origin=args.allow_websocket_origin,
        show=args.show,
        procs=args.num_procs,
    )
