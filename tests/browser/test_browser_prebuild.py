"""``tire2d serve --prebuild N``: a page served from a set built ahead (the figures and the
sidebar made while the server was idle, app/serve/pool.py) shows what a page built fresh
shows (``--prebuild 0``), for a bare link and for links with a design, other units, a
prescribed load and projector mode; and the server logged that the pooled pages did come
from prebuilt sets."""

from __future__ import annotations

import re

import pytest

pytestmark = [pytest.mark.browser, pytest.mark.timeout(400)]

LINKS = [
    "",
    "EA=20000000&theta_L_deg=12.5",
    "EI=9.5&units=us&mag=5&prescribe=load&load=3000",
    "GA=300000&theta_L_deg=7&mode=present",
]
#: the card's numbers that say nothing of the design (a counter, the solve's time)
NOT_COMPARED = ("update", "compute_ms")

SHOWN_JS = """() => {
  const doc = Bokeh.documents[0];
  const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
  const card = {};
  const html = models.find(m => m.css_classes && m.css_classes.includes('results-card')).text;
  const t = document.createElement('textarea'); t.innerHTML = html;  // the pane's escaped text
  const div = document.createElement('div'); div.innerHTML = t.value;
  for (const q of div.querySelectorAll('[data-q]')) card[q.dataset.q] = q.textContent;
  const widgets = {}, sources = {};
  for (const m of models) {
    const cls = (m.css_classes || []).find(c => c.startsWith('input-') || c.startsWith('slider-')
      || c.endsWith('-select') || c === 'corrected-box');
    if (cls && 'value' in m) widgets[cls] = [m.value, m.label ?? m.title ?? null,
                                              m.start ?? null, m.end ?? null, m.visible];
    if (m.name && m.data) sources[m.name] = JSON.stringify(m.data, (k, v) =>
      (ArrayBuffer.isView(v) ? Array.from(v) : v));
  }
  return {card, widgets, sources, url: location.search};
}"""


def _shown(app, query: str) -> dict:
    app.open(query)
    app.page.locator(".results-card [data-q=load]").wait_for()
    shown = app.page.evaluate(SHOWN_JS)
    for key in NOT_COMPARED:
        shown["card"].pop(key, None)
    shown["status"] = app.status()
    return shown


def test_a_prebuilt_page_shows_what_a_fresh_one_shows(browser, tmp_path):
    from tests.browser.conftest import App
    from tests.support.browser import free_port, server_command, start_server, stop_server

    servers, logs = {}, {}
    try:
        for name, n in (("pooled", len(LINKS)), ("fresh", 0)):
            port = free_port()
            logs[name] = tmp_path / f"{name}.log"
            cmd = [*server_command(port), "--prebuild", str(n)]
            servers[name] = (start_server(cmd, port, log_path=logs[name]), port)
        pool_full = re.compile(r"prebuild pool full: \d+ sets ready")
        page = browser.new_context(viewport={"width": 1420, "height": 1000}).new_page()
        page.set_default_timeout(60_000)
        deadline = page.evaluate("Date.now()") + 120_000
        while not pool_full.search(logs["pooled"].read_text()):  # filled while idle
            assert page.evaluate("Date.now()") < deadline, "the pool did not fill in 120 s"
            page.wait_for_timeout(200)
        apps = {name: App(page, f"http://127.0.0.1:{port}") for name, (_, port) in servers.items()}
        for k, query in enumerate(LINKS):
            pooled = _shown(apps["pooled"], query)
            if k == 0:
                page.screenshot(path=str(tmp_path / "pooled.png"))
            fresh = _shown(apps["fresh"], query)
            assert pooled["card"]["load"], query  # results shown
            for part in ("card", "widgets", "sources", "status", "url"):
                assert pooled[part] == fresh[part], (query, part)
        assert apps["pooled"].errors == [] and apps["fresh"].errors == []
    finally:
        for proc, _ in servers.values():
            stop_server(proc)
    pooled_log, fresh_log = logs["pooled"].read_text(), logs["fresh"].read_text()
    print(pooled_log)
    assert len(re.findall(r"session built in .* from a prebuilt set", pooled_log)) == len(LINKS)
    assert "from a prebuilt set" not in fresh_log and "pool full" not in fresh_log
    assert "Traceback" not in pooled_log + fresh_log
