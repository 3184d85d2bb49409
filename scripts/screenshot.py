"""Make docs/screenshot.png of the running dashboard (for the README's first screen).

python scripts/screenshot.py                 # starts `tire2d serve` on a free port
python scripts/screenshot.py --url http://localhost:5006/ --out docs/screenshot.png
"""

from __future__ import annotations

import argparse
import contextlib
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from tests.support.browser import launch_chromium, running_server, wait_for_dashboard  # noqa: E402


def shoot(url: str, out: Path, width: int, height: int, full_page: bool, demo: bool) -> None:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = launch_chromium(pw)
        page = browser.new_page(viewport={"width": width, "height": height}, device_scale_factor=1)
        page.goto(url)
        wait_for_dashboard(page)
        if demo:  # two pinned pressures around the thesis's 2 bar design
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
    ap.add_argument("--out", type=Path, default=REPO / "docs" / "screenshot.png")
    ap.add_argument("--width", type=int, default=1420)
    ap.add_argument("--height", type=int, default=1180)
    ap.add_argument("--viewport-only", action="store_true", help="not the whole page")
    ap.add_argument(
        "--no-demo",
        action="store_true",
        help="the default design only (no pinned comparison designs)",
    )
    args = ap.parse_args()
    ctx = contextlib.nullcontext((args.url, None)) if args.url else running_server()
    with ctx as (url, _proc):
        shoot(url, args.out, args.width, args.height, not args.viewport_only, not args.no_demo)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
