"""The server never waits on one session (issue 22): with a solver made slow on purpose
(:mod:`tests.support.slow_server`), one page computing a slow design leaves /liveness and a
second page's slider answering, and that page's own newer request wins over its slow one.
The same holds while that page opens and uses each study tab on a design whose θ_L (a
prescribed load) takes long to find; each tab shows its result once it is found.

No timing is asserted: "answered while the slow page still says computing…" is the
condition (the old tree, which solved on the event loop, answered only after the slow
solve had ended)."""

from __future__ import annotations

import math
import sys
import time
import urllib.request
from collections.abc import Callable
from dataclasses import dataclass

import pytest

from app.tabs.design import COMPUTING_TEXT
from tests.browser.conftest import SMALL_SWEEP_SETTINGS_KW, App
from tests.support.browser import free_port, start_server, stop_server
from tests.support.slow_server import SLOW_GA, SLOW_ROOT_GA, SLOW_ROOT_S, SLOW_S
from tire2d_core import preset, solve
from tire2d_core.model.solver import theta_L_for
from tire2d_core.sidewall import L_REFERENCE, W_REFERENCE, sidewall_summary
from tire2d_core.studies.sweep import SweepSettings
from tire2d_core.studies.sweep_outputs import evaluate_design

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

COMPUTING = COMPUTING_TEXT.split(" ")[0]  # "computing…"
SETTINGS = SweepSettings(**SMALL_SWEEP_SETTINGS_KW)  # of the small_sweep fixture's file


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


# ---------------------------------------------------------------------------------- study tabs
def _shadow_text(a: App, css: str, visible_only: bool = True) -> str:
    return a.page.locator(css).evaluate_all(
        """(els, vis) => els.filter(e => !vis || e.checkVisibility())
                        .map(e => (e.shadowRoot || e).textContent).join(' ')""",
        visible_only,
    )


def _design_computing(a: App) -> bool:
    """The Design tab's status says computing… (also while another tab is shown)."""
    return COMPUTING in _shadow_text(a, ".status", visible_only=False)


def _sens_open(a: App, tmp_path, sweep) -> None:
    a.page.get_by_text("Sensitivity", exact=True).click()
    a.page.locator(".sens-busy-text").filter(has_text=COMPUTING).wait_for()


def _sens_busy(a: App) -> bool:
    return COMPUTING in _shadow_text(a, ".sens-busy-text")


def _sens_done(a: App, load: float) -> None:
    a.page.wait_for_function(
        """() => { const l = Array.from(Bokeh.documents[0]
            .get_model_by_name('sens_sweep_source').data.label);
            return l.length === 5 && l.every(x => x.startsWith('GA ×')); }""",
        timeout=(SLOW_ROOT_S + 90) * 1e3,
    )
    assert not _sens_busy(a)
    # the tornado is at the base design's D: that of the θ_L the prescribed load needs
    q = preset("thesis-2bar").replace(GA=SLOW_ROOT_GA)
    d = solve(q, theta_L_for(q, load=load)).deflection
    assert f"tornado at D = {d * 1e3:.4g} mm" in _shadow_text(a, ".sens-caption")


def _sidewall_open(a: App, tmp_path, sweep) -> None:
    a.page.get_by_text("Sidewall", exact=True).click()
    a.page.locator(".sw-numbers [data-q=K_rT]").wait_for()  # at once: it needs no solve


def _sidewall_done(a: App, load: float) -> None:
    ref = sidewall_summary(2e5, L_REFERENCE, W_REFERENCE, 0.0)  # the sidebar's P, 2 bar
    shown = float(a.page.locator(".sw-numbers [data-q=K_rT]").inner_text())
    assert math.isclose(shown, ref.K_rT * 1e-3, rel_tol=1e-4)  # kPa, 5 digits shown


def _modes_open(a: App, tmp_path, sweep) -> None:
    a.page.get_by_text("Modes", exact=True).click()
    a.page.locator(".modes-tab").wait_for()
    a.page.wait_for_function(  # the free modes at once: they need only the inputs
        """() => { const m = Bokeh.documents[0].get_model_by_name('modes_free_flexural');
            return m !== null && m.data.f.length > 0; }"""
    )


def _modes_busy(a: App) -> bool:
    return COMPUTING in _shadow_text(a, ".modes-loaded-note")


def _modes_done(a: App, load: float) -> None:
    a.page.wait_for_function(
        """() => Bokeh.documents[0].get_model_by_name('modes_loaded_symmetric')
            .data.f.length > 0""",
        timeout=(SLOW_ROOT_S + 150) * 1e3,
    )
    note = _shadow_text(a, ".modes-loaded-note")
    assert "loaded: F =" in note and COMPUTING not in note, note


def _fit_open(a: App, tmp_path, sweep) -> None:
    a.page.get_by_text("Fit to data", exact=True).click()
    a.page.locator(".fit-example button").click()
    a.page.locator(".fit-data-summary").filter(has_text="30 points").wait_for()
    a.page.locator(".fit-run button").click()
    a.page.locator("progress.fit-progress").wait_for()


def _fit_busy(a: App) -> bool:
    """The fit runs (its progress bar shows), or the design's θ_L is still being found."""
    running = a.page.locator("progress.fit-progress").evaluate_all(
        "els => els.some(e => e.checkVisibility())"
    )
    return running or _design_computing(a)


def _fit_done(a: App, load: float) -> None:
    a.page.locator(".fit-result").filter(has_text="RMS residual").wait_for(timeout=120_000)
    assert "done:" in _shadow_text(a, ".fit-progress-text")


def _ds_open(a: App, tmp_path, sweep) -> None:
    a.page.get_by_text("Design space", exact=True).click()
    a.page.locator(".ds-upload input[type=file]").set_input_files(str(sweep[0]))
    a.page.wait_for_function("""() => { const s = Bokeh.documents[0]
        .get_model_by_name('ds_points'); return s && s.data.x && s.data.x.length === 12; }""")


def _ds_done(a: App, load: float) -> None:
    # the marker: the sidebar's inputs with the sweep's settings (it needs no θ_L)
    a.page.wait_for_function(
        """() => Bokeh.documents[0].get_model_by_name('ds_current').data.y.length === 1""",
        timeout=60_000,
    )
    expect, _ = evaluate_design(preset("thesis-2bar").replace(GA=SLOW_ROOT_GA), SETTINGS)
    assert a.source("ds_current", "y") == [pytest.approx(expect["load_N_at_D_0.01m"] * 1e-3)]


@dataclass(frozen=True)
class Study:
    title: str
    open: Callable  # (page, tmp_path, sweep): open the tab and start what it computes
    busy: Callable  # (page) -> whether the slow computation is still going on
    done: Callable  # (page, load): wait for the tab's result and check it


STUDIES = {
    "sensitivity": Study("Sensitivity", _sens_open, _sens_busy, _sens_done),
    "sidewall": Study("Sidewall", _sidewall_open, _design_computing, _sidewall_done),
    "modes": Study("Modes", _modes_open, _modes_busy, _modes_done),
    "fit": Study("Fit to data", _fit_open, _fit_busy, _fit_done),
    "design space": Study("Design space", _ds_open, _design_computing, _ds_done),
}


@pytest.mark.parametrize("which", list(STUDIES))
def test_a_study_tab_on_a_slow_design_does_not_hold_other_pages(
    browser, slow_server, which, tmp_path, small_sweep
):
    """A link prescribing a load whose θ_L takes long to find (SLOW_ROOT_GA): the page is
    built, the study tab opened and used, and a second page's slider answers, all while the
    root find runs; the tab shows its result once it is done (each case its own load, so the
    root find is not memoized by an earlier one)."""
    base, _ = slow_server
    study = STUDIES[which]
    k = list(STUDIES).index(which)
    load = 3000.0 + 100.0 * k
    b = _page(browser, base).open()
    a = _page(browser, base)
    try:
        a.page.goto(f"{base}/?GA={SLOW_ROOT_GA}&prescribe=load&load={load:g}")
        a.wait_status(COMPUTING)
        study.open(a, tmp_path, small_sweep)
        assert study.busy(a)
        load0 = b.card("load")
        P = (2.25, 2.75, 3.0, 1.5, 1.75)[k]  # [bar], exact in binary: P·1e5 is the page's SI value
        b.type_value("P", f"{P:g}")
        b.wait_card_change("load", load0, timeout=15_000)
        assert study.busy(a)  # the second page answered while the slow page computes
        want = solve(preset("thesis-2bar").replace(P=P * 1e5), 10.0)
        assert _exact_load(b) == repr(float(want.load))
        if which == "sensitivity":
            a.page.screenshot(path=str(tmp_path / f"{which}_computing.png"), full_page=True)
        study.done(a, load)
        # the Design tab drew the design of the prescribed load too
        a.page.locator(".results-card [data-q=exact_si]").wait_for(
            state="attached", timeout=(SLOW_ROOT_S + 60) * 1e3
        )
        q = preset("thesis-2bar").replace(GA=SLOW_ROOT_GA)
        assert _exact_load(a) == repr(float(solve(q, theta_L_for(q, load=load)).load))
        if which == "sensitivity":
            a.page.screenshot(path=str(tmp_path / f"{which}_done.png"), full_page=True)
        assert a.errors == [] and b.errors == []
    finally:
        a.page.context.close()
        b.page.context.close()
