"""Where the model's assumptions do not hold, the page says so (issue 22): the results card
(also in projector mode) and the HTML report list the Solution's ``assumption_warnings``
as text under "Outside the model's assumptions:", and say nothing of it inside them.
Not marked ``browser``."""

from __future__ import annotations

import html
import re

from app.dashboard import Dashboard
from app.tabs.design import assumptions_html
from app.text import literal
from tire2d_core import preset, solve

#: thesis-2bar at 10°: the P* correction's membrane term carries most of the load (warned);
#: the same design without the correction is inside every range
WARNED = {"preset": "thesis-2bar", "theta_L_deg": "10"}
INSIDE = {"preset": "thesis-2bar", "theta_L_deg": "10", "corrected": "0"}
TITLE = "Outside the model's assumptions:"


def _box(card: str) -> str:
    m = re.search(r"<div data-q='assumptions'[^>]*>(.*?)</div>", card)
    return m.group(1) if m else ""


def test_the_card_lists_each_assumption_left_as_text():
    d = Dashboard(query={**WARNED, "EA": "1e5"})  # inflation strain and belt strain too
    sol = solve(preset("thesis-2bar").replace(EA=1e5), 10.0)
    assert len(sol.assumption_warnings) >= 3
    assert d.design.last_result[1].assumption_warnings == sol.assumption_warnings
    box = _box(d.design.card.object)
    assert box.startswith(f"<b>{TITLE}</b>")
    items = re.findall(r"<li>(.*?)</li>", box)
    assert items == [literal(w) for w in sol.assumption_warnings]
    assert [html.unescape(i) for i in items] == list(sol.assumption_warnings)
    # the status line does not repeat them (only the solver's longer explanations, if any)
    for w in sol.assumption_warnings:
        assert w not in d.design.status.object


def test_the_card_says_nothing_inside_the_assumptions():
    d = Dashboard(query=INSIDE)
    assert d.design.last_result[1].assumption_warnings == ()
    assert "assumptions" not in d.design.card.object
    assert not d.design.status.visible
    d.state.corrected = True  # now outside: the box appears; and goes again
    assert TITLE in d.design.card.object
    d.state.corrected = False
    assert "assumptions" not in d.design.card.object


def test_the_box_is_text_never_markup():
    box = assumptions_html(("<img src=x onerror=alert(1)> & [x](javascript:y)",))
    assert "<img" not in box and "](" not in box
    assert "&#60;img src&#61;x onerror&#61;alert&#40;1&#41;&#62;" in box
    assert assumptions_html(()) == ""


def test_the_card_in_projector_mode_lists_them_too():
    d = Dashboard(query={**WARNED, "mode": "present"})
    assert d.mode == "present"
    assert TITLE in d.design.card.object
    assert any(o is d.design.card for o in d.design.__panel__().select(type(d.design.card)))


def test_the_report_says_outside_the_assumptions_or_nothing():
    d = Dashboard(query={**WARNED, "EA": "1e5"})
    text = d.downloads.report().read()
    sol = d.design.last_result[1]
    m = re.search(r"<div class='assumptions' data-q='assumptions'[^>]*>(.*?)</div>", text)
    assert m and m.group(1).startswith(f"<b>{TITLE}</b>")
    items = [html.unescape(i) for i in re.findall(r"<li>(.*?)</li>", m.group(1))]
    assert items == list(sol.assumption_warnings)
    assert text.index("data-q='assumptions'") < text.index("<div class='figs'>")  # on top
    d2 = Dashboard(query=INSIDE)
    text = d2.downloads.report().read()
    assert "data-q='assumptions'" not in text and "Outside the model" not in text
