"""Sidewall timings: ``tire2d sidewall --pressure-bar 2 --json`` as a command, and the
Sidewall tab's redraw in headless Chromium after a change of its inputs. Prints medians
(not a test; these machines are shared and noisy).

    python benchmarks/bench_sidewall.py [--n 20] [--url URL]
    git worktree add /tmp/old main   # the tree to compare the start with
    python benchmarks/bench_sidewall.py --compare /tmp/old [--n 20]   # command starts only

Targets: the command ≤ 1 s; the tab's update ≤ 250 ms after an input change (time from the
Enter key in the sagitta box, each time a new value, to the changed load curve and numbers
on screen). Also the server-side computation of one update, in process.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.support.browser import launch_chromium, running_server, wait_for_dashboard  # noqa: E402

INSTALL_JS = """() => {
  const doc = Bokeh.documents[0];
  const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
  const numbers = models.find(m => m.css_classes && m.css_classes.includes('sw-numbers'));
  const curve = doc.get_model_by_name('sidewall_curve_source');
  window.__bench = {numbers: 0, curve: 0, t0: 0};
  numbers.properties.text.change.connect(() => { window.__bench.numbers = performance.now(); });
  curve.properties.data.change.connect(() => { window.__bench.curve = performance.now(); });
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') window.__bench.t0 = performance.now(); }, true);
  return true;
}"""

DONE_JS = """() => { const b = window.__bench;
  if (!(b.t0 && b.numbers > b.t0 && b.curve > b.t0)) return false;
  return performance.now() - b.t0; }"""


def bench_command(n: int) -> tuple[float, float]:
    """Median wall and CPU (user + system, the child's) of the command [s]."""
    cmd = [sys.executable, "-m", "tire2d_core", "sidewall", "--pressure-bar", "2", "--json"]
    subprocess.run(cmd, check=True, capture_output=True)  # warm the file cache
    wall, cpu = [], []
    for _ in range(n):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        wall.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(wall), statistics.median(cpu)


def _timed(cmd: list[str], tree: Path) -> tuple[float, float]:
    """Wall and CPU (user + system, the child's) of one run of ``cmd`` in ``tree`` [s]."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, cwd=tree, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


def compare_trees(old: Path, new: Path, n: int) -> None:
    """The command and ``import tire2d_core`` in two trees, alternately (the order swapped
    every round): medians of wall and CPU, and new / old."""
    cmds = {
        "tire2d sidewall --pressure-bar 2 --json": [
            sys.executable,
            "-m",
            "tire2d_core",
            "sidewall",
            "--pressure-bar",
            "2",
            "--json",
        ],
        "python -c 'import tire2d_core'": [sys.executable, "-c", "import tire2d_core"],
    }
    for label, cmd in cmds.items():
        times: dict[Path, list[tuple[float, float]]] = {old: [], new: []}
        for tree in (old, new):
            _timed(cmd, tree)  # warm the file cache
        for i in range(n):
            for tree in (old, new) if i % 2 == 0 else (new, old):
                times[tree].append(_timed(cmd, tree))
        med = {t: [statistics.median(x[j] for x in times[t]) for j in (0, 1)] for t in times}
        print(f"{label}: median of {n}, old {old} vs new {new}")
        for j, what in enumerate(("wall", "CPU")):
            print(
                f"  {what:4}  old {med[old][j]:.3f} s   new {med[new][j]:.3f} s   "
                f"new/old {med[new][j] / med[old][j]:.2f}"
            )
    print(f"  load average {os.getloadavg()[0]:.1f}")


def bench_compute(n: int) -> float:
    """Median server-side update of the tab (inputs → summary → Bokeh sources) [ms]."""
    from app.dashboard import Dashboard

    dash = Dashboard(query={})
    dash.__panel__()
    dash.tabs.active = dash.tab_index("Sidewall")
    tab = dash.tab("Sidewall")
    times = []
    for i in range(n):
        t0 = time.perf_counter()
        tab.W_input.value = 15.0 + 0.25 * i
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def bench_browser(url: str, n: int) -> list[float]:
    from playwright.sync_api import sync_playwright

    times = []
    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": 1420, "height": 1000})
        page.goto(url)
        wait_for_dashboard(page)
        page.get_by_text("Sidewall", exact=True).click()
        page.locator(".sidewall-tab").wait_for()
        page.wait_for_function(
            "() => Bokeh.documents[0].get_model_by_name('sidewall_curve_source').data.F.length > 0"
        )
        page.evaluate(INSTALL_JS)
        box = page.locator(".sw-W input")
        for i in range(n + 2):
            box.fill(f"{15.0 + 0.5 * i:g}")
            page.evaluate("() => { window.__bench.t0 = 0; }")
            box.press("Enter")
            ms = page.wait_for_function(DONE_JS, polling="raf", timeout=30_000).json_value()
            if i >= 2:  # the first two warm up the session
                times.append(float(ms))
        browser.close()
    return sorted(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", help="a running dashboard (default: start one)")
    ap.add_argument("--n", type=int, default=20, help="number of runs / input changes timed")
    ap.add_argument(
        "--compare",
        type=Path,
        metavar="OLD_TREE",
        help="compare the command's "
        "start with another source tree (alternately; nothing else is timed)",
    )
    args = ap.parse_args()
    if args.compare:
        compare_trees(args.compare.resolve(), Path(__file__).resolve().parent.parent, args.n)
        return 0
    wall, cpu = bench_command(max(5, args.n // 2))
    print(f"tire2d sidewall --pressure-bar 2 --json: median {wall:.2f} s wall, {cpu:.2f} s CPU")
    print(f"  target <= 1 s: {'met' if wall <= 1.0 else 'NOT met'} (wall)")
    print(f"Sidewall tab, server-side update (median of {args.n}): {bench_compute(args.n):.1f} ms")
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    with ctx as (url, _proc):
        t = bench_browser(url, args.n)
    print(f"Sidewall tab, input change -> updated curve and numbers, Chromium, n = {len(t)}")
    print(
        f"  median {statistics.median(t):.0f} ms   p90 {t[int(0.9 * (len(t) - 1))]:.0f} ms   "
        f"min {t[0]:.0f} ms   max {t[-1]:.0f} ms"
    )
    print(f"  target median <= 250 ms: {'met' if statistics.median(t) <= 250 else 'NOT met'}")
    print(f"  load average {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
