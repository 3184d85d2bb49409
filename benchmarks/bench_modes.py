"""Modal-analysis timings (issue 23): free modes, loaded modes, the Campbell diagram; and the
place for the Modes tab's browser figures (not a test; prints medians).

    python benchmarks/bench_modes.py [--repeat N] [--elements N] [--browser-n N]
        [--animation-s S] [--url URL | --no-browser]

Measured in one run, on one core: ``free_modes`` for n ≤ 10 (target ≤ 2 ms; median of many
calls), ``loaded_modes`` of each preset at the analytical deflection for θ_L = 10° with the
FE check's mesh (360 elements) and its sidewall laws (springs; for the inflated preset also
the membrane, the check's default at P > 0) — target ≤ 2 s of CPU, medians of ``--repeat``
runs — and ``campbell`` over 0…250 km/h for n ≤ 10; then the Modes tab in headless
Chromium (:func:`browser_measurements`): its update after a sidebar change (target ≤ 250 ms
median) and the mode animation's frame rate (target ≥ 20 frames/s).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # tests.support

from tire2d_core import preset, solve  # noqa: E402
from tire2d_core.dynamics import campbell, free_modes, loaded_modes, mass_preset  # noqa: E402
from tire2d_core.fe import DEFAULT_ELEMENTS  # noqa: E402

PRESET_NAMES = ("thesis-2bar", "thesis-0bar", "non-pneumatic")


def _median(fn, repeat: int) -> tuple[float, float]:
    """Median wall and CPU time of ``fn()`` [s] over ``repeat`` calls."""
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu)


def free_timings(repeat: int) -> None:
    print(f"{'free modes, n ≤ 10':<34} {'wall':>10} {'cpu':>10}   (target ≤ 2 ms)")
    for name in PRESET_NAMES:
        p, m = preset(name), mass_preset(name)
        free_modes(p, m.rho_A, m.rho_I)  # warm-up
        w, c = _median(lambda p=p, m=m: free_modes(p, m.rho_A, m.rho_I, n_max=10), repeat)
        print(f"{name:<34} {w * 1e3:>7.3f} ms {c * 1e3:>7.3f} ms")


def loaded_timings(repeat: int, elements: int) -> None:
    print(
        f"\n{'loaded modes (θ_L = 10° deflection)':<34} {'wall':>10} {'cpu':>10}   "
        f"(target ≤ 2 s cpu; {elements} elements, 20 modes)"
    )
    cases = [(name, "mean") for name in PRESET_NAMES]
    cases.insert(1, ("thesis-2bar", "membrane"))
    for name, law in cases:
        p, m = preset(name), mass_preset(name)
        D = solve(p, 10.0, n_theta=3).deflection
        w, c = _median(
            lambda p=p, m=m, D=D, law=law: loaded_modes(
                p, m.rho_A, m.rho_I, deflection=D, n_elements=elements, sidewall=law
            ),
            repeat,
        )
        label = name if law == "mean" else f"{name}, membrane"
        print(f"{label:<34} {w:>8.3f} s {c:>8.3f} s")


def campbell_timings(repeat: int) -> None:
    print(f"\n{'Campbell 0…250 km/h, n ≤ 10':<34} {'wall':>10} {'cpu':>10}")
    for name in PRESET_NAMES:
        p, m = preset(name), mass_preset(name)
        w, c = _median(lambda p=p, m=m: campbell(p, m.rho_A, m.rho_I), repeat)
        print(f"{name:<34} {w * 1e3:>7.1f} ms {c * 1e3:>7.1f} ms")


# ----------------------------------------------------------------- browser measurements
#: in the page: when the Enter key went down in a box, and when the free modes' figure source
#: got new data after it (the Modes tab's update reaching the browser)
_INSTALL_JS = """() => {
  const doc = Bokeh.documents[0];
  const src = doc.get_model_by_name('modes_free_flexural');
  window.__bench = {t0: 0, t1: 0};
  src.properties.data.change.connect(() => { window.__bench.t1 = performance.now(); });
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') { window.__bench.t0 = performance.now(); window.__bench.t1 = 0; }
  }, true);
  return true;
}"""
_DONE_JS = """() => { const b = window.__bench;
  return b.t0 && b.t1 > b.t0 ? b.t1 - b.t0 : false; }"""
_FRAMES_JS = "() => window.__tire2d_mode_frames || 0"


def _browser_run(url: str, n: int, seconds: float) -> tuple[list[float], float, int]:
    """(update times [ms], animation frames/s, messages the page sent while animating)."""
    from playwright.sync_api import sync_playwright

    from tests.support.browser import launch_chromium, wait_for_dashboard

    times: list[float] = []
    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": 1420, "height": 1000})
        sent: list[float] = []
        page.on("websocket", lambda ws: ws.on("framesent", lambda _: sent.append(1.0)))
        page.goto(url)
        wait_for_dashboard(page)
        page.get_by_text("Modes", exact=True).click()
        page.locator(".modes-tab").wait_for()
        page.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('modes_loaded_symmetric').data.f.length",
            timeout=120_000,
        )
        page.evaluate(_INSTALL_JS)
        box = page.locator(".input-EI input")  # a sidebar box [N·m²]
        for i in range(n + 2):
            box.fill(f"{6.0 + 0.25 * (i + 1):g}")
            box.press("Enter")
            ms = page.wait_for_function(_DONE_JS, polling="raf", timeout=30_000).json_value()
            if i >= 2:  # the first two warm up the session
                times.append(float(ms))
        # the animation, once the last change's loaded modes have arrived
        page.wait_for_timeout(3000)
        page.wait_for_function(f"() => ({_FRAMES_JS})() > 0")
        n_sent, f0, t0 = len(sent), page.evaluate(_FRAMES_JS), time.perf_counter()
        page.wait_for_timeout(seconds * 1e3)
        f1, t1 = page.evaluate(_FRAMES_JS), time.perf_counter()
        browser.close()
    return sorted(times), (f1 - f0) / (t1 - t0), len(sent) - n_sent


def browser_measurements(args: argparse.Namespace) -> list[tuple[str, str]]:
    """The Modes tab in headless Chromium (a ``tire2d serve`` of this tree, or ``--url``):
    the time from the Enter key in a sidebar box (EI, a new value each time) to the new
    free-mode frequencies in the page's figure source, median of ``--browser-n`` changes
    (target ≤ 250 ms); then the mode animation's frames per second over
    ``--animation-s`` seconds (target ≥ 20) and the messages the page sent meanwhile (0:
    the animation is the browser's alone)."""
    import contextlib

    from tests.support.browser import running_server

    if args.no_browser:
        return [("Modes tab in Chromium", "skipped (--no-browser)")]
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    with ctx as (url, _proc):
        t, fps, sent = _browser_run(url, args.browser_n, args.animation_s)
    med = statistics.median(t)
    return [
        (
            f"Modes tab update after a sidebar change (Enter in EI -> new free modes in the "
            f"page), Chromium, n = {len(t)}",
            f"median {med:.0f} ms, p90 {t[int(0.9 * (len(t) - 1))]:.0f} ms, min {t[0]:.0f} "
            f"ms, max {t[-1]:.0f} ms; target median <= 250 ms: "
            f"{'met' if med <= 250 else 'NOT met'}",
        ),
        (
            f"mode animation over {args.animation_s:g} s, headless Chromium",
            f"{fps:.1f} frames/s, {sent} messages sent to the server; target >= 20 frames/s: "
            f"{'met' if fps >= 20 else 'NOT met'}",
        ),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="runs of each loaded case")
    parser.add_argument("--elements", type=int, default=DEFAULT_ELEMENTS)
    parser.add_argument(
        "--url", help="a running dashboard for the browser part (default: start one)"
    )
    parser.add_argument("--browser-n", type=int, default=15, help="sidebar changes timed")
    parser.add_argument("--animation-s", type=float, default=5.0, help="animation seconds counted")
    parser.add_argument("--no-browser", action="store_true", help="skip the Chromium part")
    args = parser.parse_args()
    cores = os.sched_getaffinity(0) if hasattr(os, "sched_getaffinity") else None
    try:
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    except (AttributeError, OSError):
        pass
    free_timings(max(200, 40 * args.repeat))
    loaded_timings(args.repeat, args.elements)
    campbell_timings(max(3, args.repeat))
    print()
    if cores is not None:  # the server and Chromium run as a user's would, on every core
        os.sched_setaffinity(0, cores)
    for quantity, figure in browser_measurements(args):
        print(f"{quantity}: {figure}")
    print(f"(medians; load average {os.getloadavg()[0]:.2f})")


if __name__ == "__main__":
    main()
