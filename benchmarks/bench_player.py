"""Play θ_L: frame time of the dashboard's player.

    python benchmarks/bench_player.py [--frames 80] [--browser] [--seconds 10]

In-process (default): a Dashboard in a Bokeh document; each frame is the player's step (state
change, solve, redraw of every plot and number inside one hold) plus building the PATCH-DOC
message the server would send. Prints the median and 90th percentile frame time and the frame
rate they allow. Target: >= 5 frames/s, i.e. a median frame <= 200 ms.

--browser also serves the dashboard, plays at 20 frames/s in headless Chromium for --seconds
and counts the frames the page applied (the θ_L marker's source changing): the frame rate a
user sees, paced by the browser.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from bokeh.document import Document  # noqa: E402
from bokeh.protocol import Protocol  # noqa: E402

from app.dashboard import Dashboard  # noqa: E402
from app.design import cached_curve, cached_solve  # noqa: E402
from app.page.player import FRAMES_DEG  # noqa: E402


def in_process(frames: int) -> list[float]:
    dash = Dashboard(query={})
    doc = Document()
    doc.add_root(dash.__panel__().get_root(doc))
    events: list = []
    doc.callbacks.on_change(events.append)
    protocol = Protocol()
    cached_solve.cache_clear()  # every frame solves (a repeated angle would come from a cache)
    dash.player.play()
    times = []
    for _ in range(frames + 5):
        events.clear()
        t0 = time.perf_counter()
        dash.player.step()
        protocol.create("PATCH-DOC", [e for e in events if hasattr(e, "to_serializable")])
        times.append((time.perf_counter() - t0) * 1e3)
        if len(times) % len(FRAMES_DEG) == 0:
            cached_solve.cache_clear()
    assert cached_curve.cache_info().currsize >= 1
    return times[5:]  # the first frames warm up


BROWSER_JS = """() => {
  const s = Bokeh.documents[0].get_model_by_name('point_source');
  window.__frames = [];
  s.properties.data.change.connect(() => window.__frames.push(performance.now()));
}"""


def in_browser(seconds: float) -> tuple[int, float]:
    from playwright.sync_api import sync_playwright

    from tests.support.browser import launch_chromium, running_server, wait_for_dashboard

    with running_server() as (url, _proc), sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": 1420, "height": 1000})
        page.goto(url)
        wait_for_dashboard(page)
        page.locator(".play-speed select").select_option(label="20 frames/s (fast)")
        page.evaluate(BROWSER_JS)
        page.locator(".play-button button").click()
        t0 = time.monotonic()
        while time.monotonic() - t0 < seconds:
            page.wait_for_timeout(250)
        stamps = page.evaluate("() => window.__frames")
        page.locator(".play-button button").click()
        browser.close()
    if len(stamps) < 2:
        return len(stamps), float("nan")
    return len(stamps), 1e3 * (len(stamps) - 1) / (stamps[-1] - stamps[0])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=80)
    ap.add_argument("--browser", action="store_true")
    ap.add_argument("--seconds", type=float, default=10.0)
    args = ap.parse_args(argv)
    times = sorted(in_process(args.frames))
    median = statistics.median(times)
    p90 = times[int(0.9 * (len(times) - 1))]
    print(f"in-process frame (step + solve + redraw + PATCH-DOC), {len(times)} frames:")
    print(f"  median {median:.1f} ms, p90 {p90:.1f} ms, min {times[0]:.1f} ms")
    print(f"  -> {1e3 / median:.1f} frames/s at the median (target >= 5)")
    if args.browser:
        n, fps = in_browser(args.seconds)
        print(f"in Chromium, playing at 20 frames/s for {args.seconds:g} s: {n} frames applied,")
        print(f"  {fps:.1f} frames/s (target >= 5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
