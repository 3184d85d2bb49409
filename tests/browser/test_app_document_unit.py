"""The page's Bokeh document passes Bokeh's own checks with every part built.

``tire2d serve`` skips Bokeh's per-session check of the document (about 90 ms of each
session, the same page every time: app.serve.server.skip_document_validation); this test runs that
check instead, on a page with every tab opened, a pinned design and the other prescribed
inputs chosen, so that a broken reference or an empty layout fails here."""

from __future__ import annotations

import os
import subprocess
import sys

import panel as pn
from bokeh.core.validation.check import check_integrity
from bokeh.document import Document

from app.dashboard import STUDY_TABS, Dashboard


def test_the_whole_page_has_no_bokeh_errors_or_warnings():
    pn.extension(notifications=False)
    dash = Dashboard(query={})
    doc = Document()
    doc.add_root(dash.__panel__().get_root(doc))
    for title in STUDY_TABS:
        dash.tabs.active = dash.tab_index(title)
    dash.design.pin()
    dash.state.prescribe = "load"
    dash.state.prescribe = "deflection"
    issues = check_integrity(list(doc.models))
    assert len(doc.models) > 500  # the tabs' models are in it
    assert [(e.code, e.name, e.text) for e in issues.error] == []
    assert [(w.code, w.name, w.text) for w in issues.warning] == []


def _validation_skipped(env: dict[str, str]) -> str:
    code = "from app.serve.server import skip_document_validation as s; print(s())"
    return subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    ).stdout.strip()


def test_serve_skips_the_per_session_check_unless_asked_for():
    env = {k: v for k, v in os.environ.items() if k != "BOKEH_VALIDATE_DOC"}
    assert _validation_skipped(env) == "True"
    assert _validation_skipped({**env, "BOKEH_VALIDATE_DOC": "true"}) == "False"
