"""Server time of one slider change, and the sessions one server process can carry.

    python benchmarks/bench_session_cost.py [--changes 40] [--every-s 3] [--busy 0.5]

Times :meth:`app.tabs.design.DesignTab.refresh` in this process (the solve, the load curve and
the update of every Bokeh model: the work the server's single event loop does for a slider
change; sending the message is not included), for ``--changes`` distinct EI values. With one
change every ``--every-s`` seconds per session and the loop kept ``--busy`` of the time busy,
the loop carries ``busy * every_s / median`` sessions: the basis of ``tire2d serve
--max-sessions``'s default (docs/security.md). Prints the median, the spread and the load
average, which on a shared machine inflates the times.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from app.dashboard import Dashboard  # noqa: E402
from app.serve.server import DEFAULT_MAX_SESSIONS  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--changes", type=int, default=40)
    ap.add_argument("--every-s", type=float, default=3.0, help="seconds between changes")
    ap.add_argument("--busy", type=float, default=0.5, help="fraction of the loop to use")
    args = ap.parse_args()
    dash = Dashboard(query={})
    dash.__panel__().get_root()  # the Bokeh models exist, as in a session
    times = []
    for k in range(args.changes):
        dash.state.EI = 5.0 + 0.37 * k  # a new design each time: no cached solve
        times.append(dash.design.last_update_ms)
    med = statistics.median(times)
    q1, _, q3 = statistics.quantiles(times, n=4)
    sessions = args.busy * args.every_s * 1e3 / med
    print(
        f"slider change, server side: median {med:.1f} ms (quartiles {q1:.1f}-{q3:.1f} ms, "
        f"{args.changes} changes); load average {os.getloadavg()[0]:.1f}"
    )
    print(
        f"one change per {args.every_s:g} s per session, loop {args.busy:.0%} busy: "
        f"about {sessions:.0f} sessions (default cap {DEFAULT_MAX_SESSIONS})"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
