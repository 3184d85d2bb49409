"""Dashboard latency in headless Chromium: time from a slider change (a key press on a slider
handle, i.e. a released move) to the updated plots and numbers on screen.

    python benchmarks/bench_dashboard.py [--url URL] [--n 40] [--prescribe load] [--units us]
    python benchmarks/bench_dashboard.py --against OLD_URL [--rounds 3] [--n 20]

Starts ``tire2d serve`` on a free port unless --url is given. Each change is a new design (no
cache hits). Prints the median, the 90th percentile and the server's compute share.
Target: median <= 250 ms. ``--prescribe load`` (or ``deflection``) times the page with a
prescribed load: its slider replaces θ_L's, and every change solves for θ_L.
``--against OLD_URL`` (e.g. an older tree's ``tire2d serve``) alternates rounds of --n
changes on this tree's server and on that one and prints both medians and their ratio.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.support.browser import launch_chromium, running_server, wait_for_dashboard  # noqa: E402

#: sliders cycled through; each step is 1 slider step up (a new design every time)
SLIDERS = ("EI", "GA", "K_rT", "P", "theta_L", "EA", "K_theta", "b")

INSTALL_JS = """() => {
  const doc = Bokeh.documents[0];
  const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
  const card = models.find(m => m.css_classes && m.css_classes.includes('results-card'));
  const shape = doc.get_model_by_name('shape_source');
  const curve = doc.get_model_by_name('curve_source');
  window.__bench = {card: 0, shape: 0, curve: 0, t0: 0};
  card.properties.text.change.connect(() => { window.__bench.card = performance.now(); });
  shape.properties.data.change.connect(() => { window.__bench.shape = performance.now(); });
  curve.properties.data.change.connect(() => { window.__bench.curve = performance.now(); });
  document.addEventListener('keydown', () => { window.__bench.t0 = performance.now(); }, true);
  return true;
}"""

#: done when the card and the shape have changed after the key press (and the curve too,
#: unless only θ_L moved); returns the elapsed time at the first animation frame after that
DONE_JS = """(needCurve) => {
  const b = window.__bench;
  if (!(b.t0 && b.card > b.t0 && b.shape > b.t0 && (!needCurve || b.curve > b.t0))) return false;
  return performance.now() - b.t0;
}"""


def run(url: str, n: int, prescribe: str = "theta_L") -> dict[str, float]:
    from playwright.sync_api import sync_playwright

    sliders = tuple(prescribe if s == "theta_L" else s for s in SLIDERS)
    times, computes = [], []
    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": 1420, "height": 1000})
        page.goto(url)
        wait_for_dashboard(page)
        page.evaluate(INSTALL_JS)
        for i in range(n + 2):
            name = sliders[i % len(sliders)]
            handle = page.locator(f".slider-{name} .noUi-handle")
            handle.focus()
            page.evaluate("() => { window.__bench.t0 = 0; }")
            handle.press("ArrowRight")
            ms = page.wait_for_function(
                DONE_JS, arg=name != prescribe, polling="raf", timeout=30_000
            ).json_value()
            if i >= 2:  # the first two warm up the session
                times.append(float(ms))
                computes.append(
                    float(page.locator(".results-card [data-q=compute_ms]").text_content())
                )
        browser.close()
    times.sort()
    return {
        "n": len(times),
        "median_ms": statistics.median(times),
        "p90_ms": times[int(0.9 * (len(times) - 1))],
        "min_ms": times[0],
        "max_ms": times[-1],
        "server_compute_median_ms": statistics.median(computes),
    }


def compare(args: argparse.Namespace) -> int:
    """Alternate rounds on this tree's server (--url or a new one) and on --against."""
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    query = f"?prescribe={args.prescribe}&units={args.units}"
    new, old = [], []
    with ctx as (url, _proc):
        for k in range(args.rounds):
            for times, base in ((new, url), (old, args.against)):
                r = run(base.rstrip("/") + "/" + query, args.n, args.prescribe)
                times.append(r["median_ms"])
                print(
                    f"  round {k + 1} {'new' if times is new else 'old'}: {r['median_ms']:.0f} ms"
                )
    m_new, m_old = statistics.median(new), statistics.median(old)
    print(
        f"slider change -> updated plots and numbers, median of {args.rounds} round medians "
        f"(n = {args.n} each): this tree {m_new:.0f} ms, {args.against} {m_old:.0f} ms, "
        f"ratio new/old {m_new / m_old:.2f}"
    )
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", help="a running dashboard (default: start one)")
    ap.add_argument("--n", type=int, default=40, help="number of slider changes timed")
    ap.add_argument("--prescribe", choices=("theta_L", "load", "deflection"), default="theta_L")
    ap.add_argument("--units", choices=("si", "us"), default="si")
    ap.add_argument("--against", metavar="OLD_URL", help="compare with another dashboard")
    ap.add_argument("--rounds", type=int, default=3, help="alternating rounds (--against)")
    args = ap.parse_args()
    if args.against:
        return compare(args)
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    query = f"?prescribe={args.prescribe}&units={args.units}"
    with ctx as (url, _proc):
        r = run(url.rstrip("/") + "/" + query, args.n, args.prescribe)
    print(
        f"slider change -> updated plots and numbers, headless Chromium, n = {r['n']}, "
        f"prescribed {args.prescribe}, units {args.units}"
    )
    print(
        f"  median {r['median_ms']:.0f} ms   p90 {r['p90_ms']:.0f} ms   "
        f"min {r['min_ms']:.0f} ms   max {r['max_ms']:.0f} ms"
    )
    print(f"  server solve + load curve (median): {r['server_compute_median_ms']:.0f} ms")
    print(f"  target median <= 250 ms: {'met' if r['median_ms'] <= 250 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
