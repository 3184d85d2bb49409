"""Fixtures of the browser tests: one dashboard server per session (``tire2d serve`` on a free
port, as a subprocess), one headless Chromium, a fresh page per test that records console
errors.  Every wait is for a condition, never a fixed sleep."""

from __future__ import annotations

import os

import pytest

from tests.support.browser import (
    CHROMIUM,
    free_port,
    launch_chromium,
    server_command,
    start_server,
    stop_server,
    wait_for_dashboard,
)


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    """Base URL of a dashboard served for the whole test session."""
    port = free_port()
    log = tmp_path_factory.mktemp("server") / "server.log"
    proc = start_server(server_command(port), port, log_path=log)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        stop_server(proc)
        text = log.read_text(errors="replace") if log.exists() else ""
        if "Traceback" in text:  # shown with -rA / on failure; never silently swallowed
            print("server log had a traceback:\n" + text[-4000:])


@pytest.fixture(scope="session")
def browser():
    playwright_sync = pytest.importorskip("playwright.sync_api")
    if not os.path.exists(CHROMIUM):
        pytest.skip(f"browser tests need Chromium at {CHROMIUM} (apt-get install chromium)")
    with playwright_sync.sync_playwright() as pw:
        b = launch_chromium(pw)
        try:
            yield b
        finally:
            b.close()


class App:
    """A page with the dashboard and helpers to read its state."""

    def __init__(self, page, base: str):
        self.page = page
        self.base = base
        self.errors: list[str] = []
        page.on("console", self._console)
        page.on("pageerror", lambda e: self.errors.append(f"pageerror: {e}"))

    def _console(self, msg) -> None:
        if msg.type == "error":
            self.errors.append(f"console.error: {msg.text}")

    def open(self, query: str = "") -> App:
        self.page.goto(self.base + "/" + (f"?{query}" if query else ""))
        wait_for_dashboard(self.page)
        self.page.locator(".results-card [data-q=load]").wait_for()
        return self

    # --- reading -----------------------------------------------------------------------------
    def card(self, key: str) -> str:
        return self.page.locator(f".results-card [data-q={key}]").inner_text().strip()

    def input_value(self, name: str) -> str:
        return self.page.locator(f".input-{name} input").input_value()

    def source(self, name: str, column: str) -> list[float]:
        return self.page.evaluate(
            """([name, col]) => {
                const s = Bokeh.documents[0].get_model_by_name(name);
                return Array.from(s.data[col] || [], v => (v === null ? NaN : Number(v)));
            }""",
            [name, column],
        )

    def widget_value(self, css_class: str, prop: str = "value"):
        """A property of the Bokeh widget model carrying ``css_class`` (client-side state)."""
        return self.page.evaluate(
            """([cls, prop]) => {
                const doc = Bokeh.documents[0];
                const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
                const m = models.find(m => m.css_classes && m.css_classes.includes(cls));
                return m ? m[prop] : null;
            }""",
            [css_class, prop],
        )

    def legend(self, name: str) -> list[tuple[str, bool]]:
        return [
            tuple(x)
            for x in self.page.evaluate(
                """(name) => Bokeh.documents[0].get_model_by_name(name).items.map(it => {
                 const l = it.label; const t = (l && typeof l === 'object') ? l.value : l;
                 return [String(t), it.visible]; })""",
                name,
            )
        ]

    def text(self) -> str:
        """All text of the page, shadow DOMs included (Panel renders into shadow roots)."""
        return self.page.evaluate("""() => { const out = [];
            const walk = (n) => { if (n.shadowRoot) walk(n.shadowRoot);
              for (const c of n.childNodes) {
                if (c.nodeType === 3) out.push(c.textContent);
                else if (c.nodeName !== 'STYLE' && c.nodeName !== 'SCRIPT') walk(c); } };
            walk(document.body); return out.join(' '); }""")

    def status(self) -> str:
        """Text of the visible status alert, "" when hidden. Its text is in a shadow root beside
        the root's <style> sheets, whose order Bokeh does not fix (a prebuilt page put the
        message before them, a fresh one after), so only text outside <style> is read."""
        texts = self.page.locator(".status").evaluate_all(
            """els => els.filter(e => e.checkVisibility()).map(e => {
                 const root = e.shadowRoot || e, parts = [];
                 const walk = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
                 for (let n = walk.nextNode(); n; n = walk.nextNode())
                   if (!n.parentElement || n.parentElement.closest('style') === null)
                     parts.push(n.textContent);
                 return parts.join('');
               })"""
        )
        return max((t.strip() for t in texts), key=len, default="")

    # --- acting ------------------------------------------------------------------------------
    def type_value(self, name: str, value: str) -> None:
        box = self.page.locator(f".input-{name} input")
        box.fill(value)
        box.press("Enter")

    def wait_card_change(self, key: str, old: str, timeout: float = 30_000) -> str:
        self.page.locator(f".results-card [data-q={key}]").filter(has_not_text=old).wait_for(
            timeout=timeout
        )
        return self.card(key)

    def wait_status(self, text: str, timeout: float = 30_000) -> str:
        self.page.locator(".status").filter(has_text=text).wait_for(timeout=timeout)
        return self.status()


@pytest.fixture
def app(server, browser):
    context = browser.new_context(viewport={"width": 1420, "height": 1000}, accept_downloads=True)
    page = context.new_page()
    page.set_default_timeout(30_000)
    a = App(page, server)
    try:
        yield a
    finally:
        context.close()


#: Settings of :func:`small_sweep` (a short curve: the tests need points, not 20 angles).
SMALL_SWEEP_SETTINGS_KW = dict(
    deflections_m=(0.01, 0.02), load_N=2000.0, curve_deg=(1.0, 4.0, 8.0, 12.0, 16.0, 20.0)
)


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory):
    """``(path, settings)`` of a 12-design sweep output over EI, P and F_p (some designs have
    F_p > P·b, so the file has error rows)."""
    from tire2d_core.studies.sweep import DesignTable, SweepSettings, run_sweep

    settings = SweepSettings(**SMALL_SWEEP_SETTINGS_KW)
    out = tmp_path_factory.mktemp("sweep") / "small_sweep.parquet"
    designs = DesignTable.from_spec(
        {
            "method": "lhs",
            "n": 12,
            "seed": 3,
            "ranges": {
                "EI": {"min": 2.0, "max": 40.0},
                "P": {"min": 1e5, "max": 3e5},
                "F_p": {"min": 0.0, "max": 4e4, "scale": "linear"},
            },
        }
    )
    run_sweep(designs, out, settings, jobs=1, progress=False)
    return out, settings
