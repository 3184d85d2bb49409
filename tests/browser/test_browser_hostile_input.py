"""Hostile input in headless Chromium: HTML/JS and Markdown payloads in every URL parameter
the page reads, in an uploaded CSV's header, cells and file name (Fit tab) and in a Parquet
file's column names, string cells (shown in the plot's tooltips) and file name (Design space
tab). For each: no script ran (the payloads set ``window.__pwned`` and open a dialog; no
element of the page, shadow roots included, carries a handler, a ``javascript:`` address or a
script from them), the page shows the value literally, and the session still works (a slider
move updates the numbers). Then the limits of a shared server: a plain-text 503 page beyond
--max-sessions, a 414 for too long a link, and a place freed when a page closes.

One page per payload for the URL (a link is read when the page opens, so all parameters hold
the payload at once); one page for all the uploads of each tab."""

from __future__ import annotations

import csv
import io
import time
import urllib.error
import urllib.parse
import urllib.request

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from app.page.url import MAX_QUERY_CHARS
from app.tabs.fit import example_measurements
from tests.support.browser import (
    free_port,
    server_command,
    start_server,
    stop_server,
    wait_for_dashboard,
)
from tire2d_core.model.params import parameter_specs

pytestmark = [pytest.mark.browser, pytest.mark.timeout(300)]

PAYLOADS = {
    "tag": '<img src=x onerror="window.__pwned=1;alert(1)">',
    "script": "<script>window.__pwned=1;alert(1)</script>",
    "js_link": '<a href="javascript:window.__pwned=1;alert(1)">x</a>',
    "md_link": "[x](javascript:window.__pwned=1;alert(1))",
}
#: Every URL parameter the page reads.
URL_KEYS = [
    *(s.name for s in parameter_specs()),
    *("theta_L_deg", "m", "corrected", "law", "mag", "preset"),
    *("prescribe", "load", "deflection", "units", "mode"),
]

#: Elements that would run a payload: an event handler mentioning it, an address (href, src)
#: in javascript:, or a script holding it (Bokeh's JSON document and a value attribute are
#: data, not code).
MARKUP_FROM_PAYLOAD_JS = """() => { const bad = [];
  const URL_ATTRIBUTES = ['href', 'src', 'action', 'formaction', 'xlink:href'];
  const walk = (n) => { if (n.shadowRoot) walk(n.shadowRoot);
    for (const el of n.children || []) {
      for (const a of el.attributes) {
        const v = a.value.toLowerCase();
        if ((a.name.startsWith('on') && v.includes('__pwned'))
            || (URL_ATTRIBUTES.includes(a.name) && v.trim().startsWith('javascript:')))
          bad.push(`<${el.tagName.toLowerCase()} ${a.name}="${a.value}">`);
      }
      if (el.tagName === 'SCRIPT' && el.type !== 'application/json'
          && el.textContent.includes('__pwned')) bad.push('<script> ' + el.textContent);
      walk(el);
    } };
  walk(document); return bad; }"""


def _guard(app) -> list[str]:
    """Record (and dismiss) every dialog the page opens."""
    dialogs: list[str] = []

    def on_dialog(dialog) -> None:
        dialogs.append(dialog.message)
        dialog.dismiss()

    app.page.on("dialog", on_dialog)
    return dialogs


def _no_script_ran(app, dialogs: list[str]) -> None:
    assert app.page.evaluate("() => window.__pwned") is None
    assert dialogs == []
    assert app.page.evaluate(MARKUP_FROM_PAYLOAD_JS) == []
    assert app.errors == []


def _slider_updates_numbers(page) -> None:
    """Keyboard on the EI slider (a released move) changes the card's load."""
    page.get_by_text("Design", exact=True).click()
    load = page.locator(".results-card [data-q=load]")
    old = load.inner_text().strip()
    handle = page.locator(".slider-EI .noUi-handle")
    handle.focus()
    for _ in range(5):
        handle.press("ArrowRight")
    load.filter(has_not_text=old).wait_for(timeout=30_000)


def _shown(page, css: str, text: str) -> None:
    """Wait until the element ``css`` shows ``text`` literally (in its shadow DOM too)."""
    page.locator(css).filter(has_text=text).first.wait_for(timeout=30_000)


@pytest.mark.parametrize("payload", PAYLOADS.values(), ids=PAYLOADS)
def test_payload_in_every_url_parameter(app, payload):
    dialogs = _guard(app)
    query = {**dict.fromkeys(URL_KEYS, payload), payload: "1"}
    encoded = urllib.parse.urlencode(query)
    assert len(encoded) <= MAX_QUERY_CHARS  # read by the page, not refused
    app.open(encoded)
    status = app.wait_status("unknown URL parameter")
    for key in URL_KEYS:  # the same messages as ever, the value in them as text
        assert f"{key}={payload!r} is not" in status, key
    assert f"unknown URL parameter {payload!r} ignored" in status
    assert app.card("theta_L") == "10.00"  # the defaults
    _no_script_ran(app, dialogs)
    _slider_updates_numbers(app.page)
    _no_script_ran(app, dialogs)


def _csv_bytes(*rows) -> bytes:
    out = io.StringIO()
    csv.writer(out, lineterminator="\n").writerows(rows)
    return out.getvalue().encode()


def test_payloads_in_a_fit_csv_header_cells_and_file_name(app):
    dialogs = _guard(app)
    app.open()
    page = app.page
    page.get_by_text("Fit to data", exact=True).click()
    dropper = page.locator(".fit-upload input[type=file]")

    def upload(name: str, data: bytes) -> None:
        """Through FilePond, one file at a time (its replacing of a file still on its way
        can drop the new one): wait until the file shown is the one sent."""
        dropper.set_input_files({"name": name, "mimeType": "text/csv", "buffer": data})
        page.locator(
            ".fit-upload .filepond--item[data-filepond-item-state=processing-complete]"
        ).filter(has_text=name).wait_for(timeout=30_000)

    columns = ["pressure_bar", "deflection_mm", "load_kN"]
    good = example_measurements().to_csv().encode()
    for payload in PAYLOADS.values():
        header = _csv_bytes(["pressure_bar", "deflection_mm", payload], [2, 10, 1.8])
        upload("header.csv", header)
        _shown(page, ".fit-data-status", f"unknown column {payload!r}")
        cell = _csv_bytes(columns, [2, 10, payload])
        upload("cell.csv", cell)
        _shown(page, ".fit-data-status", f"load_kN = {payload!r} is not a number")
        name = f"{payload}.csv"
        upload(name, good)
        _shown(page, ".fit-data-summary", f"{name}: 30 points at 1, 2, 3 bar")
        _no_script_ran(app, dialogs)
    _slider_updates_numbers(page)
    _no_script_ran(app, dialogs)


#: Page coordinates and index of a plotted point of the Design space figure (the middle one).
POINT_ON_SCREEN_JS = """() => { const doc = Bokeh.documents[0];
  const view = Bokeh.index.find_one(doc.get_model_by_name('ds_figure'));
  const d = doc.get_model_by_name('ds_points').data;
  const shown = [...d.x.keys()].filter(k => Number.isFinite(d.x[k]) && Number.isFinite(d.y[k]));
  const i = shown.sort((a, b) => d.x[a] - d.x[b])[Math.floor(shown.length / 2)];
  const box = view.canvas_view.el.getBoundingClientRect();
  return [box.left + view.frame.x_scale.compute(d.x[i]),
          box.top + view.frame.y_scale.compute(d.y[i]), i]; }"""


def _parquet_bytes(table: pa.Table, payload: str) -> bytes:
    """``table`` (a sweep's output) with a numeric column named ``payload`` and the payload in
    the string cells of ``design`` (shown in the plot's tooltips)."""
    n = table.num_rows
    t = table.append_column(payload, pa.array(np.arange(n, dtype=float)))
    t = t.set_column(
        t.column_names.index("design"), "design", pa.array([f"{payload} {i}" for i in range(n)])
    )
    t = t.replace_schema_metadata(table.schema.metadata)
    out = io.BytesIO()
    pq.write_table(t, out)
    return out.getvalue()


def test_payloads_in_a_parquet_column_names_cells_and_file_name(app, small_sweep):
    dialogs = _guard(app)
    table = pq.read_table(small_sweep[0])
    app.open()
    page = app.page
    page.get_by_text("Design space", exact=True).click()
    upload = page.locator(".ds-upload input[type=file]")
    for payload in PAYLOADS.values():
        name = f"{payload}.parquet"
        data = _parquet_bytes(table, payload)
        upload.set_input_files(
            {"name": name, "mimeType": "application/octet-stream", "buffer": data}
        )
        _shown(page, ".ds-summary", f"{name}: 12 designs")
        x, y, i = page.evaluate(POINT_ON_SCREEN_JS)  # the tooltip of a point: its design
        page.mouse.move(x, y)
        page.get_by_text(f"{payload} {i}", exact=True).wait_for(timeout=30_000)
        page.mouse.move(5, 5)
        page.locator(".ds-x select").select_option(label=payload)  # the column, as an axis
        page.wait_for_function(
            """(p) => { const f = Bokeh.documents[0].get_model_by_name('ds_figure');
                const ends = (t) => t.text.endsWith(p);  // log₁₀ may come first
                return ends(f.below[0].axis_label) && ends(f.title.text); }""",
            arg=payload,
        )
        designs = page.evaluate(
            "() => Array.from(Bokeh.documents[0].get_model_by_name('ds_points').data.design)"
        )
        assert designs == [f"{payload} {i}" for i in range(12)]  # data, not markup
        upload.set_input_files(
            {"name": f"{payload}.bin", "mimeType": "application/octet-stream", "buffer": b"x"}
        )
        _shown(page, ".ds-message", f"{payload}.bin is not a readable Parquet file")
        _no_script_ran(app, dialogs)
    _slider_updates_numbers(page)
    _no_script_ran(app, dialogs)


def _status(url: str) -> tuple[int, dict[str, str], str]:
    try:
        with urllib.request.urlopen(url, timeout=30) as r:
            return r.status, dict(r.headers), r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read().decode()


def test_session_cap_and_link_length(browser, tmp_path):
    """A server with --max-sessions 2: two visitors work, a third gets a plain-text 503 page
    (in the browser too), too long a link gets a 414, and a closed page frees its place."""
    port = free_port()
    cmd = [*server_command(port), "--max-sessions", "2"]
    proc = start_server(cmd, port, log_path=tmp_path / "server.log")
    base = f"http://127.0.0.1:{port}/"
    context = browser.new_context(viewport={"width": 1420, "height": 1000})
    try:
        pages = [context.new_page() for _ in range(2)]
        for page in pages:
            page.set_default_timeout(60_000)
            page.goto(base)
            wait_for_dashboard(page)
        code, headers, body = _status(base)
        assert code == 503, body
        assert headers["Content-Type"].startswith("text/plain")
        assert int(headers["Retry-After"]) > 0
        assert body.startswith("tire2d: the server is busy (2 of 2 sessions in use)")
        third = context.new_page()
        response = third.goto(base)
        assert response.status == 503
        assert "Please try again in a minute." in third.inner_text("body")
        third.close()
        _slider_updates_numbers(pages[0])  # the sessions open are not slowed down or cut

        code, headers, body = _status(base + "?EI=" + "1" * MAX_QUERY_CHARS)
        assert code == 414 and headers["Content-Type"].startswith("text/plain")
        assert f"the dashboard reads at most {MAX_QUERY_CHARS}" in body

        pages[1].close()  # Bokeh discards its session within about 30 s
        deadline = time.monotonic() + 150
        while (code := _status(base)[0]) == 503 and time.monotonic() < deadline:
            time.sleep(2)
        assert code == 200
    finally:
        context.close()
        stop_server(proc)
    assert "Traceback" not in (tmp_path / "server.log").read_text(errors="replace")
