"""Load test: N concurrent browser sessions, each moving sliders for S seconds.

    python benchmarks/load_test.py [--sessions 10] [--seconds 30] [--rounds 1] [--url URL --pid PID]

Starts ``tire2d serve`` on a free port unless --url is given (then --pid, the server's process
id, is needed for its memory). One headless Chromium, one browser context per session. Each
session presses slider handles (released moves, so each press is one change) and, every few
presses, waits for the server to catch up. At the end every session must still answer a
typed change. Fails (exit 1) on any console error, page error, error message in the page,
or unresponsive session. Prints changes sent and updates seen, and the server's resident
memory before and after.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import random
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.support.browser import (  # noqa: E402
    CHROMIUM,
    CHROMIUM_ARGS,
    READY_JS,
    rss_kib,
    running_server,
)

SLIDERS = ("EI", "GA", "K_rT", "P", "theta_L", "EA", "K_theta", "R")
MODELS_JS = """const doc = Bokeh.documents[0];
  const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
  const byClass = (c) => models.find(m => m.css_classes && m.css_classes.includes(c));"""
#: the update counter the server writes into the results card (Bokeh model, client side)
UPDATE_JS = f"""() => {{ {MODELS_JS}
  const t = document.createElement('textarea'); t.innerHTML = byClass('results-card').text;
  const m = /data-q='update'[^>]*>(\\d+)</.exec(t.value);
  return m ? Number(m[1]) : -1; }}"""
#: a slider's position in its range, 0..1
POSITION_JS = f"""(cls) => {{ {MODELS_JS}
  const s = byClass(cls); return (s.value - s.start) / (s.end - s.start); }}"""


async def _session(browser, url: str, seconds: float, seed: int) -> dict:
    rng = random.Random(seed)
    ctx = await browser.new_context(viewport={"width": 1420, "height": 1000})
    page = await ctx.new_page()
    page.set_default_timeout(60_000)
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(f"pageerror: {e}"))
    page.on("requestfailed", lambda r: errors.append(f"request failed: {r.url} ({r.failure})"))
    page.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
    presses = 0
    stage = "loading"
    try:
        await page.goto(url)
        await page.wait_for_function(READY_JS, timeout=120_000)
        first = await page.evaluate(UPDATE_JS)
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            name = rng.choice(SLIDERS)
            stage = f"slider {name}"
            handle = page.locator(f".slider-{name} .noUi-handle")
            await handle.focus()
            seen = await page.evaluate(UPDATE_JS)
            pos = await page.evaluate(POSITION_JS, f"slider-{name}")
            key = "ArrowLeft" if pos > 0.5 else "ArrowRight"  # never press against an end
            for _ in range(rng.randint(1, 4)):
                await handle.press(key)
                presses += 1
            # let the server catch up now and then (a user looks at the result)
            await page.wait_for_function(f"() => ({UPDATE_JS})() > {seen}", timeout=60_000)
        # still responsive: a typed value shows up
        stage = "final typed change"
        before = await page.evaluate(UPDATE_JS)
        box = page.locator(".input-b input")
        await box.fill(str(150 + seed))
        await box.press("Enter")
        await page.wait_for_function(f"() => ({UPDATE_JS})() > {before}", timeout=60_000)
        updates = await page.evaluate(UPDATE_JS) - first
        status = await page.locator(".status").evaluate_all(
            "els => els.filter(e => e.checkVisibility()).map(e => (e.shadowRoot || e).textContent)"
        )
        # a failure of the app is an error; a model message (invalid combination, no
        # convergence, outside the model's assumptions) is the app working, reported apart
        notes = [s.strip() for s in status if s.strip()]
        errors += [f"status: {s}" for s in notes if "Unexpected" in s or "Traceback" in s]
        return {
            "presses": presses,
            "updates": updates,
            "errors": errors,
            "messages": [s for s in notes if "Unexpected" not in s],
        }
    except Exception as e:
        errors.append(f"{stage}: {type(e).__name__}: {e}")
        return {"presses": presses, "updates": 0, "errors": errors, "messages": []}
    finally:
        await ctx.close()


async def _run(url: str, sessions: int, seconds: float) -> list[dict]:
    from playwright.async_api import async_playwright

    async with async_playwright() as pw:
        browser = await pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            return await asyncio.gather(
                *(_session(browser, url, seconds, k) for k in range(sessions))
            )
        finally:
            await browser.close()


def run(url: str, pid: int | None, sessions: int, seconds: float) -> dict:
    mem0 = rss_kib(pid) if pid else 0
    t0 = time.monotonic()
    results = asyncio.run(_run(url, sessions, seconds))
    wall = time.monotonic() - t0
    mem1 = rss_kib(pid) if pid else 0
    return {
        "results": results,
        "wall_s": wall,
        "rss_before_kib": mem0,
        "rss_after_kib": mem1,
        "errors": [e for r in results for e in r["errors"]],
    }


def report(r: dict, sessions: int, seconds: float) -> None:
    presses = sum(x["presses"] for x in r["results"])
    updates = sum(x["updates"] for x in r["results"])
    print(
        f"load test: {sessions} concurrent sessions x {seconds:g} s of slider moves "
        f"(wall {r['wall_s']:.1f} s)"
    )
    print(
        f"  slider changes sent: {presses}; page updates seen: {updates} "
        f"(fast changes are merged; the latest wins)"
    )
    for k, x in enumerate(r["results"]):
        print(
            f"  session {k + 1}: {x['presses']} changes, {x['updates']} updates, "
            f"{len(x['errors'])} errors"
        )
    if r["rss_before_kib"]:
        print(
            f"  server memory (RSS): before {r['rss_before_kib'] / 1024:.1f} MiB, after "
            f"{r['rss_after_kib'] / 1024:.1f} MiB "
            f"({(r['rss_after_kib'] - r['rss_before_kib']) / 1024:+.1f} MiB)"
        )
    messages = [m for x in r["results"] for m in x["messages"]]
    if messages:
        print(
            f"  model messages shown at the end (not errors): {len(messages)}, e.g. "
            f"{messages[0][:160]}"
        )
    print(f"  errors: {len(r['errors'])}")
    for e in r["errors"][:20]:
        print(f"    {e}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sessions", type=int, default=10)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--url", help="a running dashboard (default: start one)")
    ap.add_argument(
        "--rounds",
        type=int,
        default=1,
        help="repeat the run against the same server (memory should level off)",
    )
    ap.add_argument(
        "--idle",
        type=float,
        default=40.0,
        help="seconds to wait after the run before measuring memory again",
    )
    ap.add_argument("--pid", type=int, help="process id of the server at --url (for memory)")
    args = ap.parse_args()
    log = Path(tempfile.mkdtemp(prefix="tire2d-load-")) / "server.log"
    if args.url:
        ctx = contextlib.nullcontext((args.url, None))
    else:
        ctx = running_server(log_path=log)
    with ctx as (url, proc):
        pid = proc.pid if proc is not None else args.pid
        errors: list[str] = []
        for k in range(args.rounds):
            if args.rounds > 1:
                print(f"round {k + 1} of {args.rounds}")
            r = run(url, pid, args.sessions, args.seconds)
            report(r, args.sessions, args.seconds)
            errors += r["errors"]
            if pid and args.idle > 0:  # closed sessions are discarded after ~15-30 s
                time.sleep(args.idle)
                print(
                    f"  server memory (RSS) {args.idle:g} s after the sessions closed: "
                    f"{rss_kib(pid) / 1024:.1f} MiB"
                )
        r["errors"] = errors
    text = log.read_text(errors="replace") if log.exists() else ""
    # Bokeh logs an AssertionError when a browser's last range patch arrives after its
    # websocket closed (test teardown); only tracebacks through tire2d's code count
    app_errors = [
        block for block in text.split("Traceback")[1:] if "/app/" in block or "tire2d_core" in block
    ]
    if app_errors:
        print(
            f"  server log ({log}) has {len(app_errors)} tracebacks from tire2d:\n"
            + app_errors[0][-3000:]
        )
        r["errors"].append("server log has tracebacks from tire2d")
    return 1 if r["errors"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
