"""A held slider in headless Chromium: do the plots and numbers follow the hand?

    python benchmarks/bench_drag.py [--url URL] [--moves 30] [--rate 10] [--drags 3]

Starts ``tire2d serve`` on a free port unless --url is given. Holds the pressure slider's
handle and moves it ``--rate`` times a second (``--moves`` moves per drag, each to a new
value), then releases it. The page records when the slider's value changed (each move) and
when the results card changed, and which pressure it shows; the latency of an update is the
time from the first move to the value it shows until it shows. Prints the updates per second
that reached the page while the hand moved, their median and 90th-percentile latency, and the
time from release to the final plots (the card with the released value and the load curve
redrawn after the release). Targets: >= 5 updates/s, median <= 100 ms, release <= 150 ms.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.support.browser import launch_chromium, running_server, wait_for_dashboard  # noqa: E402

INSTALL_JS = """() => {
  const doc = Bokeh.documents[0];
  const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
  const byClass = (c) => models.find(m => m.css_classes && m.css_classes.includes(c));
  const card = byClass('results-card'), slider = byClass('slider-P');
  const curve = doc.get_model_by_name('curve_source');
  const b = window.__drag = {moves: [], cards: [], curves: [], up: 0};
  const pText = (html) => { const m = /P = ([0-9.]+) bar/.exec(html); return m ? m[1] : ''; };
  slider.properties.value.change.connect(() => {
    b.moves.push([performance.now(), Number(slider.value).toFixed(2)]); });
  card.properties.text.change.connect(() => {
    b.cards.push([performance.now(), pText(card.text)]); });
  curve.properties.data.change.connect(() => { b.curves.push(performance.now()); });
  document.addEventListener('pointerup', () => { b.up = performance.now(); }, true);
  return true;
}"""


def _percentile(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * (len(xs) - 1)))] if xs else float("nan")


def drag(page, moves: int, rate: float, direction: int) -> dict:
    page.evaluate("() => { const b = window.__drag; b.moves = []; b.cards = []; b.curves = []; }")
    handle = page.locator(".slider-P .noUi-handle")
    box = handle.bounding_box()
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    t0 = time.monotonic()
    for k in range(1, moves + 1):
        page.mouse.move(x + direction * 4 * k, y)
        delay = t0 + k / rate - time.monotonic()
        if delay > 0:
            time.sleep(delay)
    page.mouse.up()
    # the release lands: the card shows the released value and the curve was redrawn after it
    page.wait_for_function(
        """() => { const b = window.__drag; if (!b.up || !b.moves.length) return false;
          const last = b.moves[b.moves.length - 1][1];
          const c = b.cards.filter(c => c[0] >= b.up && c[1] === last);
          return c.length > 0 && b.curves.some(t => t >= b.up); }""",
        timeout=60_000,
    )
    b = page.evaluate("() => window.__drag")
    first_move = {}
    for t, v in b["moves"]:
        first_move.setdefault(v, t)
    during = [(t, v) for t, v in b["cards"] if t < b["up"]]
    lat = [t - first_move[v] for t, v in during if v in first_move and t >= first_move[v]]
    span = (b["up"] - b["moves"][0][0]) / 1e3 if b["moves"] else float("nan")
    last = b["moves"][-1][1]
    card_done = min(t for t, v in b["cards"] if t >= b["up"] and v == last)
    curve_done = min(t for t in b["curves"] if t >= b["up"])
    return {
        "updates_per_s": len(during) / span if span > 0 else float("nan"),
        "latencies": lat,
        "release_ms": max(card_done, curve_done) - b["up"],
        "moves": len(b["moves"]),
    }


def run(url: str, moves: int, rate: float, drags: int) -> dict:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": 1420, "height": 1000})
        page.goto(url)
        wait_for_dashboard(page)
        page.evaluate(INSTALL_JS)
        results = [drag(page, moves, rate, 1 if k % 2 == 0 else -1) for k in range(drags)]
        browser.close()
    lat = [x for r in results for x in r["latencies"]]
    return {
        "updates_per_s": statistics.median(r["updates_per_s"] for r in results),
        "median_ms": statistics.median(lat) if lat else float("nan"),
        "p90_ms": _percentile(lat, 0.9),
        "release_ms": statistics.median(r["release_ms"] for r in results),
        "n_updates": len(lat),
        "moves": sum(r["moves"] for r in results),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", help="a running dashboard (default: start one)")
    ap.add_argument("--moves", type=int, default=30, help="moves per drag")
    ap.add_argument("--rate", type=float, default=10.0, help="moves per second")
    ap.add_argument("--drags", type=int, default=3)
    args = ap.parse_args()
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    with ctx as (url, _proc):
        r = run(url, args.moves, args.rate, args.drags)
    print(
        f"held pressure slider, {args.rate:g} moves/s, {args.drags} drags x {args.moves} moves "
        f"({r['moves']} slider values seen by the page)"
    )
    print(f"  updates reaching the page while held: {r['updates_per_s']:.1f} per second")
    print(
        f"  move -> new numbers: median {r['median_ms']:.0f} ms, p90 {r['p90_ms']:.0f} ms "
        f"(n = {r['n_updates']})"
    )
    print(f"  release -> final plots: median {r['release_ms']:.0f} ms")
    ok = r["updates_per_s"] >= 5 and r["median_ms"] <= 100 and r["release_ms"] <= 150
    print(f"  targets (>= 5/s, <= 100 ms, <= 150 ms): {'met' if ok else 'NOT met'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
