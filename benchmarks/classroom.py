"""A classroom: N sessions opened at the same moment on one server, then slider changes.

    python benchmarks/classroom.py [--sessions 30] [--browsers 3] [--changes 4] [--tree DIR]
                                   [--prebuild N] [--classes N]

Starts ``tire2d serve`` (from ``--tree``, default this tree) pinned to one CPU with taskset
(``--server-cpu``, default 0) and runs every client pinned to another (``--client-cpu``,
default 1), so the clients' own work does not take the server's CPU. Most sessions are light
websocket clients (``bokeh.client``: the server builds and sends the same session as for a
browser; the client checks that the document it receives holds the results, without building
its Bokeh models); ``--browsers`` of them are headless Chromium
pages. All start at the same moment. Prints:

* the server's session build time (median and max, from its log; the new tree logs it) and
  the server's CPU time per session until every session had opened, and for the whole run
  with the changes (from /proc: any tree); with a prebuild pool (``--prebuild N``, passed to
  ``tire2d serve``), how many sessions took a prebuilt set (the pool fills while the server
  is idle after the warm-up; its refilling after the class is in the whole run's CPU);
* the time until every session shows results (a light client: the document holds the
  solved design; a browser: the plots hold data), and for each kind of client the first,
  median and last;
* after all have opened, ``--changes`` slider changes (key presses on a slider handle) per
  browser, all browsers at once with 0.3–1 s to look at each result, while every session
  stays open: latency from the key press to the new numbers in that page (p50, p90, max;
  end to end, so the browser's share is in it);
* errors (browser console errors, failed requests, page errors, client exceptions);
* the server's resident memory at its start, before the sessions (after one warm-up session
  opened and closed, so the process's imports and per-process caches are in it; without it
  "before" is taken at the start: ``--no-warmup``), at the peak, and after they closed
  (``--idle`` s later: Bokeh discards a closed session after 15–30 s; with a pool, once the
  server says it is full again, at most 180 s more); with ``--classes N``,
  N classes one after another against the same server and the memory after each (whether
  it levels off or keeps growing); and the server's own account at each release after
  closed sessions (its log): resident memory split into anonymous pages and mapped files'
  pages, and with jemalloc its live blocks and the pages that hold them.

Targets (issue 11, at the README's solver speed): all showing results <= 10 s, changes
p90 <= 300 ms, no errors, memory after within 10 % of before. Scale the figures by
``benchmarks/bench_solver.py``'s solve time over 1.7 ms on a shared machine.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import random
import re
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.support.browser import (  # noqa: E402
    CHROMIUM,
    CHROMIUM_ARGS,
    READY_JS,
    free_port,
    rss_kib,
    start_server,
    stop_server,
)

REPO = Path(__file__).resolve().parent.parent
SLIDERS = ("EI", "GA", "K_rT", "P", "EA", "K_theta", "R", "b")
UPDATE_JS = """() => { const doc = Bokeh.documents[0];
  const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
  const card = models.find(m => m.css_classes && m.css_classes.includes('results-card'));
  const t = document.createElement('textarea'); t.innerHTML = card.text;
  const m = /data-q='update'[^>]*>(\\d+)</.exec(t.value); return m ? Number(m[1]) : -1; }"""


def cpu_s(pid: int) -> float:
    """User + system CPU time of a process [s] (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def cpu_busy_s(cpu: int) -> float:
    """Time one CPU has spent on anything but idling and waiting for I/O [s] (/proc/stat)."""
    for line in Path("/proc/stat").read_text().splitlines():
        if line.startswith(f"cpu{cpu} "):
            ticks = [int(x) for x in line.split()[1:]]
            return (sum(ticks) - ticks[3] - ticks[4]) / os.sysconf("SC_CLK_TCK")
    return float("nan")


def busy_between(busy: list[tuple[float, float, float]], t0: float, t1: float) -> tuple:
    """The server's and the clients' CPU busy fractions between t0 and t1 [s] (samples)."""
    inside = [b for b in busy if t0 <= b[0] <= t1]
    if len(inside) < 2 or inside[-1][0] <= inside[0][0]:
        return float("nan"), float("nan")
    (ta, sa, ca), (tb, sb, cb) = inside[0], inside[-1]
    return (sb - sa) / (tb - ta), (cb - ca) / (tb - ta)


def _pct(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, round(q * (len(xs) - 1)))] if xs else float("nan")


class Run:
    """Shared clock and barriers of one classroom run."""

    def __init__(self, url: str, n: int, changes: int, pid: int) -> None:
        self.url = url
        self.changes = changes
        self.start = threading.Event()
        self.t0 = 0.0
        #: the server's CPU time [s] when every session had opened (before the changes)
        self.opened_cpu_s = float("nan")
        self.opened = threading.Barrier(n, action=lambda: self._opened(pid))
        self.finished = threading.Barrier(n)

    def _opened(self, pid: int) -> None:
        self.opened_cpu_s = cpu_s(pid)


def _import_panel_models() -> None:
    """Every Bokeh model class of Panel, so that a client can read the session's document."""
    import importlib
    import pkgutil

    import panel.models

    for mod in pkgutil.iter_modules(panel.models.__path__):
        importlib.import_module(f"panel.models.{mod.name}")


#: how long a light client waits for its results after the document arrives [s]
LIGHT_RESULTS_TIMEOUT_S = 120.0


def light_session(run: Run) -> dict:
    """One websocket client: opens a session, holds it while the browsers make their changes.

    It asks for the session's document as a browser does (Bokeh's PULL-DOC request) and
    checks that it holds the solved design's numbers, without building the Bokeh models
    from it: that is the browser's work, and on the clients' one CPU 27 Python clients
    building 500 models each would make the clients, not the server, what is timed. If the
    results are not in it (the design is not memoized: the page starts its solve off the
    event loop once it is shown, ``pn.state.onload``), it then says what a browser says
    once it has rendered the page (Bokeh's ``document_ready`` event) and waits for the
    change the server pushes with the results. It makes no changes itself: Panel's server
    does not act on widget changes sent from a ``bokeh.client`` document (tried: the patch
    arrives, no redraw follows), so the slider latencies come from the browsers."""
    from bokeh.client.session import ClientSession
    from bokeh.client.util import websocket_url_for_server_url
    from bokeh.document import Document
    from bokeh.document.events import MessageSentEvent
    from bokeh.events import DocumentReady

    out: dict = {"kind": "light", "ready_s": float("nan"), "latencies": [], "errors": []}
    session = None
    shown = threading.Event()

    def pushed(message) -> None:  # the server's changes (no local document to apply them to)
        if "Deflection D" in json.dumps(message.content, default=str):
            shown.set()

    run.start.wait()
    try:
        session = ClientSession(
            websocket_url=websocket_url_for_server_url(run.url), max_message_size=160 * 2**20
        )
        session._handle_patch = pushed
        session.connect()
        session.check_connection_errors()
        conn = session._connection  # the request/reply of ClientConnection.pull_doc
        reply = conn._send_message_wait_for_reply(conn._protocol.create("PULL-DOC-REQ"))
        if reply is None or reply.header["msgtype"] != "PULL-DOC-REPLY":
            raise RuntimeError(f"no document: {reply and reply.header['msgtype']}")
        if "Deflection D" not in json.dumps(reply.content):
            ready = MessageSentEvent(Document(), "bokeh_event", DocumentReady())
            conn._send_message_wait_for_reply(conn._protocol.create("PATCH-DOC", [ready]))
            deadline = time.monotonic() + LIGHT_RESULTS_TIMEOUT_S
            conn._loop_until(lambda: shown.is_set() or time.monotonic() > deadline)
            if not shown.is_set():
                raise RuntimeError(f"no results {LIGHT_RESULTS_TIMEOUT_S:g} s after the page")
        out["ready_s"] = time.monotonic() - run.t0
    except Exception as e:
        out["errors"].append(f"light client open: {type(e).__name__}: {e}")
    run.opened.wait()
    run.finished.wait()  # held open while the browsers make their changes
    if session is not None:
        session.close()
    return out


def _page_steps(page, run: Run) -> dict:
    """When a page's requests were answered, relative to the start [s]: its HTML ('html',
    the server builds the session before it answers), its last other HTTP response
    ('statics'), its websocket opened ('ws'), the first and the largest frame the server sent
    on it ('first frame', 'doc': the document; its size in 'doc MB'), its load event
    ('loaded'). Filled in as they happen."""
    steps: dict = {}

    def now() -> float:
        return time.monotonic() - run.t0

    def response(r) -> None:
        if r.request.resource_type == "document":
            steps.setdefault("html", now())
        else:
            steps["statics"] = now()

    def frame(payload) -> None:
        t, size = now(), len(payload)
        steps.setdefault("first frame", t)
        if size > steps.get("doc MB", 0) * 1e6:
            steps["doc"], steps["doc MB"] = t, size / 1e6

    def websocket(ws) -> None:
        steps.setdefault("ws", now())
        ws.on("framereceived", frame)

    page.on("response", response)
    page.on("websocket", websocket)
    return steps


async def _browser_session(browser, run: Run, seed: int) -> dict:
    rng = random.Random(seed)
    out: dict = {"kind": "browser", "ready_s": float("nan"), "latencies": [], "errors": []}
    ctx = await browser.new_context(viewport={"width": 1420, "height": 1000})
    page = await ctx.new_page()
    steps = out["steps"] = _page_steps(page, run)
    page.on("pageerror", lambda e: out["errors"].append(f"pageerror: {e}"))
    page.on("requestfailed", lambda r: out["errors"].append(f"request failed: {r.url}"))
    page.on(
        "console",
        lambda m: out["errors"].append(f"console: {m.text}") if m.type == "error" else None,
    )
    try:
        await page.goto(run.url, timeout=300_000)
        steps["loaded"] = time.monotonic() - run.t0
        await page.wait_for_function(READY_JS, timeout=300_000)
        out["ready_s"] = time.monotonic() - run.t0
    except Exception as e:
        out["errors"].append(f"browser open: {type(e).__name__}: {e}")
    await asyncio.get_running_loop().run_in_executor(None, run.opened.wait)
    try:
        if not out["errors"]:
            for _ in range(run.changes):
                handle = page.locator(f".slider-{rng.choice(SLIDERS)} .noUi-handle")
                await handle.focus()
                seen = await page.evaluate(UPDATE_JS)
                t = time.monotonic()
                await handle.press(rng.choice(("ArrowLeft", "ArrowRight")))
                await page.wait_for_function(f"() => ({UPDATE_JS})() > {seen}", timeout=120_000)
                out["latencies"].append(time.monotonic() - t)
                await asyncio.sleep(rng.uniform(0.3, 1.0))
    except Exception as e:
        out["errors"].append(f"browser change: {type(e).__name__}: {e}")
    finally:
        await asyncio.get_running_loop().run_in_executor(None, run.finished.wait)
        await ctx.close()
    return out


def browser_sessions(run: Run, n: int, results: list) -> None:
    from playwright.async_api import async_playwright

    async def main() -> None:
        async with async_playwright() as pw:
            browser = await pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
            try:
                await asyncio.get_running_loop().run_in_executor(None, run.start.wait)
                results.extend(
                    await asyncio.gather(
                        *(_browser_session(browser, run, 1000 + k) for k in range(n))
                    )
                )
            finally:
                await browser.close()

    asyncio.run(main())


def _pool_fills(log: Path) -> int:
    """How often the server has said its prebuild pool is full (first filling or again)."""
    return log.read_text().count("prebuild pool full") if log.exists() else 0


def classroom(
    url: str,
    pid: int,
    sessions: int,
    browsers: int,
    changes: int,
    idle: float,
    warmup: bool,
    log: Path,
):
    _import_panel_models()
    from tornado.httpclient import HTTPRequest

    # a class opening at once waits for the server longer than tornado's 20 s default
    HTTPRequest._DEFAULTS.update(connect_timeout=600.0, request_timeout=600.0)
    run = Run(url, sessions, changes, pid)
    peak = [rss_kib(pid)]
    sampling = threading.Event()

    busy: list[tuple[float, float, float]] = []  # (s since the start, server, clients' CPU)
    client_cpu = next(iter(os.sched_getaffinity(0)))

    def sample() -> None:
        while not sampling.is_set():
            peak[0] = max(peak[0], rss_kib(pid))
            if run.start.is_set():
                busy.append((time.monotonic() - run.t0, cpu_s(pid), cpu_busy_s(client_cpu)))
            time.sleep(0.1)

    rss_start = rss_kib(pid)
    if warmup:  # one session opened and closed first: the process's imports and caches loaded
        from bokeh.client import pull_session

        pull_session(url=url, max_message_size=160 * 2**20).close()
        time.sleep(idle)
    rss0, cpu0 = rss_kib(pid), cpu_s(pid)
    peak[0] = rss0
    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    results: list[dict] = []
    light = [
        threading.Thread(target=lambda k=k: results.append(light_session(run)), daemon=True)
        for k in range(sessions - browsers)
    ]
    pages = threading.Thread(target=browser_sessions, args=(run, browsers, results), daemon=True)
    for t in (*light, pages):
        t.start()
    time.sleep(3.0 if browsers else 0.5)  # Chromium started, every client waiting
    fills = _pool_fills(log)  # before the class took any set
    run.t0 = time.monotonic()
    wall0 = time.time()
    run.start.set()
    for t in (*light, pages):
        t.join()
    opened_cpu = cpu_s(pid) - cpu0  # includes the changes; the open part is reported apart
    sampling.set()
    closed = time.monotonic()
    time.sleep(idle)
    # with a pool: the memory once it is full again (its refill after a slow class can take
    # longer than --idle, and it returns the class's garbage only at its end)
    while fills and _pool_fills(log) == fills and time.monotonic() - closed < idle + 180:
        time.sleep(1.0)
    settled_s = time.monotonic() - closed
    return {
        "results": results,
        "rss_start": rss_start,
        "rss_before": rss0,
        "rss_peak": peak[0],
        "busy": busy,
        "rss_after": rss_kib(pid),
        "after_s": settled_s,
        "server_cpu_s": opened_cpu,
        "open_cpu_s": run.opened_cpu_s - cpu0,
        "wall0": wall0,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sessions", type=int, default=30)
    ap.add_argument("--browsers", type=int, default=5, help="of the sessions, Chromium pages")
    ap.add_argument("--changes", type=int, default=4, help="slider changes per session")
    ap.add_argument("--tree", type=Path, default=REPO, help="source tree of the server")
    ap.add_argument("--server-cpu", type=int, default=0)
    ap.add_argument("--client-cpu", type=int, default=1)
    ap.add_argument("--idle", type=float, default=45.0, help="s after closing, for memory")
    ap.add_argument(
        "--prebuild",
        type=int,
        default=None,
        metavar="N",
        help="the server's --prebuild (pages built ahead; default: the server's own)",
    )
    ap.add_argument(
        "--classes",
        type=int,
        default=1,
        metavar="N",
        help="N classes one after another on the same server (memory after each; the other "
        "figures are the first class's)",
    )
    ap.add_argument(
        "--no-warmup",
        action="store_true",
        help="take 'before' at the server's start, not after one session opened and closed",
    )
    args = ap.parse_args()
    if args.browsers > args.sessions:
        ap.error("--browsers cannot exceed --sessions")
    tree = args.tree.resolve()
    port = free_port()
    log = Path(tempfile.mkdtemp(prefix="tire2d-classroom-")) / "server.log"
    # -P: the tree comes from PYTHONPATH only, not from the working directory (this tree)
    cmd = ["taskset", "-c", str(args.server_cpu), sys.executable, "-P", "-m", "tire2d_core"]
    cmd += ["serve"]
    cmd += ["--port", str(port), "--address", "127.0.0.1"]
    if args.prebuild is not None:
        cmd += ["--prebuild", str(args.prebuild)]
    env = {"PYTHONPATH": str(tree), "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}
    env.update({k: os.environ[k] for k in ("PYTHONMALLOC",) if k in os.environ})
    # empty: the server's own default pool (start_server's is the tests' 2 sets)
    env["TIRE2D_PREBUILD"] = os.environ.get("TIRE2D_PREBUILD", "")
    proc = start_server(cmd, port, env=env, log_path=log)
    os.sched_setaffinity(0, {args.client_cpu})  # the clients (and Chromium) on the other CPU
    try:
        classes = [
            classroom(
                f"http://127.0.0.1:{port}/",
                proc.pid,
                args.sessions,
                args.browsers,
                args.changes,
                args.idle,
                not args.no_warmup and k == 0,
                log,
            )
            for k in range(args.classes)
        ]
        r = classes[0]
    finally:
        stop_server(proc)
    res = r["results"]
    built = re.findall(
        r"^(\S+ \S+) tire2d.app session built in ([0-9.]+) ms", log.read_text(), re.M
    )
    builds = [float(ms) for _, ms in built]
    built_at = [
        time.mktime(time.strptime(stamp.split(",")[0], "%Y-%m-%d %H:%M:%S"))
        + int(stamp.split(",")[1]) / 1e3
        - r["wall0"]
        for stamp, _ in built
    ]
    ready = [x["ready_s"] for x in res]
    errors = [e for x in res for e in x["errors"]]
    print(
        f"classroom: {args.sessions} sessions at once ({args.browsers} Chromium pages, "
        f"{args.sessions - args.browsers} websocket clients), server from {tree}"
    )
    print(
        f"  server on CPU {args.server_cpu}, clients on CPU {args.client_cpu}; "
        f"load average {os.getloadavg()[0]:.2f}"
    )
    if builds:
        print(
            f"  server session build: median {statistics.median(builds):.0f} ms, "
            f"max {max(builds):.0f} ms ({len(builds)} sessions; the last built "
            f"{max(built_at):.1f} s after the start)"
        )
    else:
        print("  server session build: not logged by this tree")
    print(
        f"  server CPU until every session had opened: {r['open_cpu_s']:.1f} s "
        f"({r['open_cpu_s'] / args.sessions * 1e3:.0f} ms per session)"
    )
    pooled = len(re.findall(r"session built in .* from a prebuilt set", log.read_text()))
    if "pages prebuilt" in log.read_text():
        print(f"  sessions from a prebuilt set: {pooled} (the warm-up's included)")
    print(
        f"  server CPU for the whole run: {r['server_cpu_s']:.1f} s "
        f"({r['server_cpu_s'] / args.sessions * 1e3:.0f} ms per session, its changes included)"
    )
    done = [x for x in ready if x == x]
    all_ready = max(done) if len(done) == len(ready) else float("nan")
    print(
        f"  every session showing results after {all_ready:.1f} s "
        f"(median {statistics.median(done) if done else float('nan'):.1f} s; "
        f"{len(done)} of {len(ready)} opened)"
    )
    for kind in ("light", "browser"):
        shown = sorted(
            x["ready_s"] for x in res if x["kind"] == kind and x["ready_s"] == x["ready_s"]
        )
        if shown:
            print(
                f"    {kind} sessions: first {shown[0]:.1f} s, median "
                f"{statistics.median(shown):.1f} s, last {shown[-1]:.1f} s"
            )
    light_last = max((x["ready_s"] for x in res if x["kind"] == "light"), default=0.0)
    pages_last = max((x["ready_s"] for x in res if x["kind"] == "browser"), default=0.0)
    if pages_last > light_last:
        server, clients = busy_between(r["busy"], light_last, pages_last)
        print(
            f"    from the last light session shown to the last page shown "
            f"({light_last:.1f}-{pages_last:.1f} s): server CPU busy {server:.0%}, "
            f"clients' CPU busy {clients:.0%}"
        )
    for k, x in enumerate(x for x in res if x["kind"] == "browser"):
        steps = sorted((t, name) for name, t in x.get("steps", {}).items() if name != "doc MB")
        print(
            f"    browser {k + 1}: "
            + ", ".join(f"{name} {t:.1f} s" for t, name in steps)
            + f", shown {x['ready_s']:.1f} s"
            + f" (document {x.get('steps', {}).get('doc MB', 0):.2f} MB)"
        )
    for kind in ("light", "browser"):
        lat = [t * 1e3 for x in res if x["kind"] == kind for t in x["latencies"]]
        if lat:
            print(
                f"  slider change -> new numbers and curve ({kind}, n = {len(lat)}): "
                f"p50 {_pct(lat, 0.5):.0f} ms, p90 {_pct(lat, 0.9):.0f} ms, max {max(lat):.0f} ms"
            )
    mib = 1 / 1024
    print(
        f"  server memory (RSS): at start {r['rss_start'] * mib:.1f} MiB; before "
        f"{r['rss_before'] * mib:.1f} MiB"
        + ("" if args.no_warmup else " (after one warm-up session, opened and closed)")
        + f", peak "
        f"{r['rss_peak'] * mib:.1f} MiB, {r['after_s']:.0f} s after closing "
        f"{r['rss_after'] * mib:.1f} MiB ({(r['rss_after'] / r['rss_before'] - 1) * 100:+.0f} %)"
    )
    if len(classes) > 1:
        after = [c["rss_after"] for c in classes]
        print(
            "  memory after each class: "
            + ", ".join(f"{a * mib:.1f}" for a in after)
            + " MiB ("
            + ", ".join(f"{(a / r['rss_before'] - 1) * 100:+.1f} %" for a in after)
            + " of before the first); errors in the later classes: "
            + str(sum(len(e) for c in classes[1:] for x in c["results"] for e in [x["errors"]]))
        )
    released = re.findall(
        r"^(\S+ \S+) tire2d.app memory released after closed sessions: (.*) \(process",
        log.read_text(),
        re.M,
    )
    if released:  # the server's own account: anonymous and files' pages, jemalloc's figures
        print("  the server's memory at each release (the warm-up's first, then the classes'):")
        for stamp, line in released:
            print(f"    {stamp.split()[1]}  {line}")
    print(f"  errors: {len(errors)}")
    for e in errors[:15]:
        print(f"    {e[:300]}")
    return 1 if errors else 0


if __name__ == "__main__":
    raise SystemExit(main())
