"""``tire2d serve --num-procs 2``: two server processes share the port. A page's websocket may
land on the other process than its GET; that process then builds the session again from the
token (which carries the URL's arguments). Every page must work and show its URL's design."""

from __future__ import annotations

import re

import pytest

from app.units import number_text
from tire2d_core import preset
from tire2d_core.model.solver import solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(400)]

PAGES = 6


def test_two_processes_serve_every_page_with_its_url_state(browser, tmp_path):
    from tests.support.browser import (
        free_port,
        server_command,
        start_server,
        stop_server,
        wait_for_dashboard,
    )

    port = free_port()
    log = tmp_path / "server.log"
    proc = start_server([*server_command(port), "--num-procs", "2"], port, log_path=log)
    try:
        context = browser.new_context(viewport={"width": 1420, "height": 1000})
        errors: list[str] = []
        for k in range(PAGES):
            page = context.new_page()
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            ei = 5.0 + k
            page.goto(f"http://127.0.0.1:{port}/?EI={ei:g}&theta_L_deg=8")
            wait_for_dashboard(page, timeout_ms=120_000)
            want = number_text(solve(preset("thesis-2bar").replace(EI=ei), 8.0).load * 1e-3)
            card = page.locator(".results-card [data-q=load]")
            card.filter(has_text=want).wait_for(timeout=60_000)
            assert page.locator(".input-EI input").input_value() == f"{ei:g}"
            # the session answers (on whichever process holds its websocket)
            box = page.locator(".input-b input")
            box.fill("150")
            box.press("Enter")
            want = number_text(solve(preset("thesis-2bar").replace(EI=ei, b=0.15), 8.0).load * 1e-3)
            card.filter(has_text=want).wait_for(timeout=60_000)
            page.close()
        context.close()
    finally:
        stop_server(proc)
    text = log.read_text()
    pids = re.findall(r"session built in [0-9.]+ ms \(process (\d+)\)", text)
    print(
        f"{PAGES} pages, {len(pids)} sessions built, on {len(set(pids))} processes "
        f"({len(pids) - PAGES} rebuilt where the websocket landed on the other process)"
    )
    assert len(set(pids)) <= 2 and len(pids) >= PAGES
    assert "Traceback" not in text
    assert errors == []
