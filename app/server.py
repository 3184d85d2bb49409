"""``tire2d serve``: start the dashboard with Panel's server (liveness at /liveness).

The command joins the core's ``tire2d`` parser through the entry point ``serve`` of the group
``tire2d.commands`` (pyproject.toml): the app depends on the core's CLI, never the reverse.
"""

from __future__ import annotations

import argparse
import logging
import os
from collections.abc import Sequence

__all__ = ["register", "serve", "websocket_origins", "ORIGIN_ENV"]

#: comma-separated websocket origins used when none are given on the command line
ORIGIN_ENV = "TIRE2D_ALLOW_WEBSOCKET_ORIGIN"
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


def _session():
    from .dashboard import Dashboard

    return Dashboard()


def serve(
    port: int = 5006,
    address: str | None = None,
    allow_websocket_origin: Sequence[str] | None = None,
    show: bool = False,
) -> int:
    """Serve the dashboard at http://ADDRESS:PORT/ until interrupted; returns the exit code."""
    import panel as pn

    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(message)s")
    logging.getLogger("tornado.access").setLevel(logging.WARNING)
    origins = websocket_origins(port, allow_websocket_origin)
    # the upload widgets' script is loaded with the page: their tabs are built later
    pn.extension("filedropper", notifications=False)
    print(
        f"tire2d dashboard: http://{address or 'localhost'}:{port}/  "
        f"(liveness: /liveness; websocket origins: {', '.join(origins)})",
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
    p.add_argument("--show", action="store_true", help="open a browser")
    p.set_defaults(run=_run)


def _run(args: argparse.Namespace) -> int:
    return serve(
        port=args.port,
        address=args.address,
        allow_websocket_origin=args.allow_websocket_origin,
        show=args.show,
    )
