"""Text from outside shown as text, and the limits of a shared server, without a browser
(fast): app.text, what the dashboard's panes send to the page for a hostile link, the caps on
the URL, the pins and the sessions. Not marked ``browser``; the page itself is
test_browser_hostile_input.py."""

from __future__ import annotations

import html

import panel as pn
import pytest

from app.dashboard import Dashboard
from app.page.url import MAX_QUERY_CHARS, MAX_URL_NOTICES
from app.plots.design import MAX_PINS
from app.serve.server import DEFAULT_MAX_SESSIONS, MAX_SESSIONS_ENV, refusal, session_limit
from app.text import TextAlert, literal
from tire2d_core import preset
from tire2d_core.cli import main
from tire2d_core.model.params import parameter_specs

PAYLOADS = [
    '<img src=x onerror="window.__pwned=1">',
    "<script>window.__pwned=1</script>",
    '<a href="javascript:window.__pwned=1">x</a>',
    "[x](javascript:window.__pwned=1)",
    "**bold** `code` $x$ www.example.com # heading",
]


def _rendered(pane) -> str:
    """The HTML a pane sends to the browser (its Bokeh model's text, unescaped once as the
    browser does)."""
    return html.unescape(pane.get_root().text)


@pytest.mark.parametrize("payload", PAYLOADS)
def test_literal_leaves_no_markup_in_html_or_markdown(payload):
    out = literal(payload)
    assert not set(out) & set("<>[]()*`$#\"'") - set("&#;")  # all syntax as references
    assert html.unescape(out) == payload  # and it reads back as the text itself
    for pane in (pn.pane.HTML(out), pn.pane.Markdown(out), TextAlert(payload)):
        shown = _rendered(pane)
        assert "<img" not in shown and "<script" not in shown and "<a " not in shown
        assert "<strong>" not in shown and "<code>" not in shown and "<h1" not in shown
        assert html.unescape(shown.replace("<p>", "").replace("</p>", "").strip()) == payload


def test_text_alert_keeps_lines_and_its_text():
    alert = TextAlert("first <b>\nsecond")
    assert alert.object == "first <b>\nsecond"  # what tests and callers read
    assert _rendered(alert) == "<p>first &lt;b&gt;<br>second</p>\n"


def test_hostile_link_is_reported_as_text():
    """Every URL parameter the page reads, and an unknown one, hold the same payload: the
    notices name each, with the same wording as before, and nothing in the alert is markup."""
    payload = PAYLOADS[0]
    names = [s.name for s in parameter_specs()]
    keys = [*names, "theta_L_deg", "m", "corrected", "law", "mag", "preset"]
    d = Dashboard(query={**{k: payload for k in keys}, payload: "1"})
    text = d.design.status.object
    for k in names:
        assert f"{k}={payload!r} is not a number in " in text
    for k in ("theta_L_deg", "m", "corrected", "law", "mag", "preset"):
        assert f"{k}={payload!r} is not" in text
    assert f"unknown URL parameter {payload!r} ignored" in text
    shown = _rendered(d.design.status)
    assert "<img" not in shown and html.escape(payload) in shown
    assert d.state.current_design().params == preset("thesis-2bar")


def test_too_long_a_link_is_ignored_whole():
    d = Dashboard(query={"EI": "12", "note": "x" * MAX_QUERY_CHARS})
    assert (
        d.design.status.visible and "more than the 2000 this page reads" in d.design.status.object
    )
    assert d.state.current_design().params == preset("thesis-2bar")  # EI=12 ignored too


def test_many_bad_parameters_are_counted_not_listed():
    d = Dashboard(query={f"k{i}": "1" for i in range(MAX_URL_NOTICES + 30)})
    lines = d.design.status.object.split("\n")
    assert len(lines) == MAX_URL_NOTICES + 1
    assert lines[-1] == "URL: … and 30 more problems in the link"


def test_pins_are_capped():
    d = Dashboard(query={})
    for k in range(MAX_PINS + 1):
        d.state.GA = 1000.0 + 100 * k
        d.design.pin()
    assert len(d.design.pins) == MAX_PINS == 5
    assert d.design.status.alert_type == "warning"
    assert d.design.status.object == f"At most {MAX_PINS} pinned designs; remove one first."


def test_refusals():
    assert refusal(400, 59, 60) is None
    status, text = refusal(400, 60, 60)
    assert status == 503 and "server is busy (60 of 60 sessions in use)" in text
    status, text = refusal(MAX_QUERY_CHARS + 1, 0, 60)
    assert status == 414 and f"at most {MAX_QUERY_CHARS}" in text
    assert refusal(MAX_QUERY_CHARS, 0, 60) is None


def test_session_limit_from_option_then_environment(monkeypatch, capsys):
    monkeypatch.delenv(MAX_SESSIONS_ENV, raising=False)
    assert session_limit() == DEFAULT_MAX_SESSIONS == 60
    monkeypatch.setenv(MAX_SESSIONS_ENV, " 25 ")
    assert session_limit() == 25 and session_limit(3) == 3
    monkeypatch.setenv(MAX_SESSIONS_ENV, "lots")
    assert main(["serve", "--port", "1"]) == 2
    err = capsys.readouterr().err
    assert (
        err == "tire2d serve: error: TIRE2D_MAX_SESSIONS='lots' is not a whole number of sessions\n"
    )
    assert main(["serve", "--max-sessions", "0"]) == 2
    assert capsys.readouterr().err.endswith("--max-sessions=0 must be at least 1 session\n")


def test_dependency_floors_refuse_the_vulnerable_versions():
    """pyproject.toml's requirements exclude pyarrow < 14.0.1 (CVE-2023-47248) and Bokeh
    < 3.8.2 (CVE-2026-21883), and the installed versions meet them (docs/security.md)."""
    tomllib = pytest.importorskip("tomllib")
    from importlib.metadata import version
    from pathlib import Path

    from packaging.requirements import Requirement

    meta = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text())
    reqs = {r.name: r.specifier for r in map(Requirement, meta["project"]["dependencies"])}
    for name, last_vulnerable in (("pyarrow", "14.0.0"), ("bokeh", "3.8.1")):
        assert last_vulnerable not in reqs[name], name
        assert version(name) in reqs[name], name
