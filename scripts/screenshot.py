"""Make docs/screenshot.png of the running dashboard (for the README's first screen), or with
``--modes`` docs/modes.png of its Modes tab (the README's dynamics section).

python scripts/screenshot.py                 # starts `tire2d serve` on a free port
python scripts/screenshot.py --url http://localhost:5006/ --out docs/screenshot.png
python scripts/screenshot.py --modes         # docs/modes.png
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from tests.support.browser import launch_chromium, running_server, wait_for_dashboard  # noqa: E402


def show_modes(page) -> None:
    """The Modes tab: the sidewall carrying the hoop force (the standing wave marked), the
    loaded modes in, one of them drawn at its full amplitude (the animation paused)."""
    page.get_by_text("Modes", exact=True).click()
    page.locator(".modes-tab").wait_for()
    page.wait_for_function(
        """() => Bokeh.documents[0].get_model_by_name('modes_loaded_symmetric').data.f.length""",
        timeout=120_000,
    )
    page.get_by_text("the sidewall (standing wave)", exact=True).click()
    page.locator(".modes-caption").filter(has_text="stands still").wait_for(timeout=60_000)
    page.wait_for_function("() => (window.__tire2d_mode_frames || 0) > 0")
    page.locator(".modes-play button").click()  # paused: the mode is drawn at its amplitude
    select = page.locator(".modes-mode select")
    for words in ("free: n = 2, extensional", "loaded 4:"):
        label = next(t for t in select.locator("option").all_inner_texts() if t.startswith(words))
        select.select_option(label=label)
        page.wait_for_timeout(500)


def shoot(
    url: str, out: Path, width: int, height: int, full_page: bool, demo: bool, modes: bool
) -> None:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": width, "height": height}, device_scale_factor=1)
        page.goto(url)
        wait_for_dashboard(page)
        if modes:
            show_modes(page)
        elif demo:  # two pinned pressures around the thesis's 2 bar design
            for value, pin in (("1.5", True), ("2.5", True), ("2", False)):
                box = page.locator(".input-P input")
                box.fill(value)
                box.press("Enter")
                page.locator(".results-card").filter(
                    has_text=f"P = {float(value):.2f} bar"
                ).wait_for()
                if pin:
                    n = page.locator("[class*=pin-label-]").count()
                    page.locator(".pin-button button").click()
                    page.locator(f".pin-label-{n + 1}").wait_for()
        page.mouse.move(2, 2)  # no hover tooltip, no focused box in the picture
        page.mouse.click(2, 2)
        page.wait_for_timeout(1500)  # let Bokeh finish laying out the canvases
        out.parent.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(out), full_page=full_page)
        browser.close()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--url", help="a running dashboard (default: start one)")
    ap.add_argument("--out", type=Path, help="default docs/screenshot.png (docs/modes.png)")
    ap.add_argument("--modes", action="store_true", help="the Modes tab (docs/modes.png)")
    ap.add_argument("--width", type=int, default=1420)
    ap.add_argument("--height", type=int, default=1180)
    ap.add_argument("--viewport-only", action="store_true", help="not the whole page")
    ap.add_argument(
        "--no-demo",
        action="store_true",
        help="the default design only (no pinned comparison designs)",
    )
    args = ap.parse_args()
    if args.out is None:
        args.out = REPO / "docs" / ("modes.png" if args.modes else "screenshot.png")
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    with ctx as (url, _proc):
        shoot(
            url,
            args.out,
            args.width,
            args.height,
            not args.viewport_only,
            not args.no_demo,
            args.modes,
        )
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
