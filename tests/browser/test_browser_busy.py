"""The server never waits on one session (issue 22): with a solver made slow on purpose
(:mod:`tests.support.slow_server`), one page computing a slow design leaves /liveness and a
second page's slider answering, and that page's own newer request wins over its slow one.

No timing is asserted: "answered while the slow page still says computing…" is the
condition (the old tree, which solved on the event loop, answered only after the slow
solve had ended)."""

from __future__ import annotations

import sys
import time
import urllib.request

import pytest

from app.tabs.design import COMPUTING_TEXT
from tests.browser.conftest import App
from tests.support.browser import free_port, start_server, stop_server
from tests.support.slow_server import SLOW_GA, SLOW_S
from tire2d_core import preset, solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

COMPUTING = COMPUTING_TEXT.split(" ")[0]  # "computing…"


@pytest.fixture(scope="module")
def slow_server(tmp_path_factory):
    port = free_port()
    log = tmp_path_factory.mktemp("slow") / "server.log"
    cmd = [sys.executable, "-m", "tests.support.slow_server", str(port)]
    proc = start_server(cmd, port, log_path=log)
    try:
        yield f"http://127.0.0.1:{port}", log
    finally:
        stop_server(proc)


def _page(browser, base: str) -> App:
    context = browser.new_context(viewport={"width": 1420, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(30_000)
    return App(page, base)


def _open_slow(a: App) -> None:
    """Open the slow design; wait until its page says it is computing."""
    a.page.goto(f"{a.base}/?GA={SLOW_GA}")
    a.wait_status(COMPUTING)


def _exact_load(a: App) -> str:
    """The card's load [N] exactly (a hidden span: repr of the float)."""
    return a.page.locator(".results-card [data-q=exact_si]").text_content().split()[2]


def _computing(a: App) -> bool:
    return COMPUTING in a.status()


def _wait_log(path, text: str, count: int, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    while path.read_text(errors="replace").count(text) < count:
        assert time.monotonic() < deadline, f"{text!r} not logged {count} times"
        time.sleep(0.1)


def test_a_slow_design_does_not_hold_other_pages(browser, slow_server):
    base, log = slow_server
    b = _page(browser, base).open()  # the second page, on the usual design
    a = _page(browser, base)
    try:
        _open_slow(a)
        with urllib.request.urlopen(f"{base}/liveness", timeout=10) as r:
            assert r.status == 200
        assert _computing(a)  # /liveness answered during the slow solve
        load0 = b.card("load")
        b.type_value("P", "2.5")
        b.wait_card_change("load", load0, timeout=15_000)
        assert _computing(a)  # the second page answered during the slow solve
        want = solve(preset("thesis-2bar").replace(P=2.5e5), 10.0)
        assert _exact_load(b) == repr(float(want.load))
        # the slow page gets its result in the end, with the core's numbers
        a.page.locator(".results-card [data-q=load]").wait_for(timeout=(SLOW_S + 60) * 1e3)
        slow = solve(preset("thesis-2bar").replace(GA=SLOW_GA), 10.0)
        assert _exact_load(a) == repr(float(slow.load))
        assert not _computing(a)
        assert a.errors == [] and b.errors == []
    finally:
        a.page.context.close()
        b.page.context.close()


def test_the_newest_request_wins_over_a_slow_one(browser, slow_server):
    base, log = slow_server
    done = log.read_text(errors="replace").count("to compute (off the event loop)")
    a = _page(browser, base)
    try:
        a.page.goto(f"{base}/?GA={SLOW_GA}&theta_L_deg=12")  # not memoized: slow again
        a.wait_status(COMPUTING)
        a.type_value("GA", "1.5")  # 1.5 kN: a usual design, while the slow one is computed
        want = solve(preset("thesis-2bar").replace(GA=1500.0), 12.0)
        a.page.locator(".results-card [data-q=exact_si]").filter(
            has_text=repr(float(want.load))
        ).wait_for(state="attached", timeout=30_000)
        assert not _computing(a)
        update = int(a.card("update"))
        # the slow worker ends (the server logs it) and its stale result is dropped
        _wait_log(log, "to compute (off the event loop)", done + 1, SLOW_S + 60)
        a.page.locator(".units-select button", has_text="US (in, lbf, psi)").click()
        a.page.locator(".results-card [data-q=update]").filter(has_text=str(update + 1)).wait_for(
            state="attached", timeout=30_000
        )
        assert _exact_load(a) == repr(float(want.load))  # not the slow one
        assert a.errors == []
    finally:
        a.page.context.close()


def test_a_link_with_an_unreachable_load_says_so_without_holding_the_loop(browser, slow_server):
    """The reach of a prescribed load is not checked while a served page is built (its root
    find is computed in the Design tab's worker): an unreachable one is said with the range."""
    base, _ = slow_server
    a = _page(browser, base)
    try:
        a.page.goto(f"{base}/?prescribe=load&load=5000000&EI=7.7")
        text = a.wait_status("out of reach", timeout=60_000)
        assert "Invalid input: load" in text and "θ_L from 0.5° to 30° gives" in text
        assert a.errors == []
    finally:
        a.page.context.close()
