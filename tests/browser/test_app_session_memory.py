"""A closed session leaves nothing behind in the server (issue 11: memory after the sessions
close within 10 % of before).

A real Bokeh server runs in a fresh interpreter; light websocket clients
(``bokeh.client.pull_session``) open sessions, each with every study tab built, then close
them. Once the server has discarded the sessions, no ``Dashboard`` may still be alive. Panel's
``Callback.registry`` (a WeakKeyDictionary whose value, through the callback's args, refers
back to its key) used to keep every one of them (3 of 3 alive, their documents gone); no part
of a page registers Panel's link hook now."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

SCRIPT = r"""
import gc, json, os, sys, time, weakref
import panel as pn
pn.extension(notifications=False)
from bokeh.client import pull_session
from tests.support.browser import free_port
from app.dashboard import STUDY_TABS, Dashboard

alive = weakref.WeakSet()

def session():
    dash = Dashboard()
    alive.add(dash)
    view = dash.__panel__()
    for title in STUDY_TABS:
        dash.tab(title)
    return view

port = free_port()
server = pn.serve({"/": session}, port=port, threaded=True, show=False, start=True,
                  verbose=False, check_unused_sessions_milliseconds=200,
                  unused_session_lifetime_milliseconds=200,
                  websocket_origin=[f"localhost:{port}"])
deadline = time.monotonic() + 120
clients = []
while len(clients) < 3 and time.monotonic() < deadline:
    try:
        clients.append(pull_session(url=f"http://localhost:{port}/"))
    except OSError:
        time.sleep(0.5)  # the server is not listening yet
opened = len(alive)
for c in clients:
    c.close()
del clients
deadline = time.monotonic() + 60  # the server discards them within a second
while time.monotonic() < deadline:
    gc.collect()
    if not alive:
        break
    time.sleep(0.5)
from panel.links import Callback
from panel.viewable import Viewable
print(json.dumps({"opened": opened, "alive_after_close": len(alive),
                  "link_hook": Callback._process_callbacks in Viewable._preprocessing_hooks}))
sys.stdout.flush()
os._exit(0)
"""


@pytest.fixture(scope="module")
def result() -> dict:
    """What the script above reports: three sessions, every study tab built, closed."""
    env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_closed_sessions_leave_no_dashboard_alive(result):
    assert result["opened"] == 3, result
    assert result["alive_after_close"] == 0, result


def test_no_page_registers_panels_link_hook(result):
    """No part of a page, study tabs included, is a Panel ``jslink``/``jscallback``/
    ``js_on_click``: the first one would register Panel's link hook for the whole process,
    which then walks every Panel object and Bokeh model of each page it sends (a fifth of a
    page's Panel→Bokeh conversion, issue 24)."""
    assert result["opened"] == 3 and result["link_hook"] is False, result
