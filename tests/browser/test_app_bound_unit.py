"""app.page.bound and ParamControl: bare Bokeh widgets kept equal to a param state both ways,
and only the user's own changes set the state (issue 24).

A user's change arrives as Bokeh applies a browser's patch: the property is set on the model
and its ``on_change`` callbacks run; setting it from Python here does the same."""

from __future__ import annotations

import panel as pn
import param
import pytest
from bokeh.document import Document
from bokeh.models import Column

from app.page import bound
from app.page.controls import ParamControl
from app.state import DesignState
from app.units import spec_unit
from tire2d_core.model.params import parameter_specs


class Choice(param.Parameterized):
    pick = param.Selector(objects={"first": 1, "second": 2, "third": 3}, default=1, label="Pick")
    on = param.Boolean(default=False, label="On")
    sets = param.Integer(default=0)

    @param.depends("pick", "on", watch=True)
    def _count(self):
        self.sets += 1


def test_a_select_shows_the_state_and_sets_it():
    st = Choice()
    w = bound.select(st, "pick")
    assert w.title == "Pick" and w.options == ["first", "second", "third"] and w.value == "first"
    st.pick = 3  # the state, set elsewhere: shown
    assert w.value == "third" and st.sets == 1
    w.value = "second"  # the user
    assert st.pick == 2 and st.sets == 2
    w.value = "first"  # back to the first value shown: still the user's change
    assert st.pick == 1 and st.sets == 3


def test_radio_buttons_and_checkbox():
    st = Choice()
    radio, box = bound.radio_buttons(st, "pick"), bound.checkbox(st, "on")
    assert radio.labels == ["first", "second", "third"] and radio.active == 0
    assert box.label == "On" and box.active is False
    radio.active = 2
    box.active = True
    assert st.pick == 3 and st.on is True
    st.pick, st.on = 2, False
    assert radio.active == 1 and box.active is False


def test_changes_the_server_makes_under_a_held_document_are_not_user_changes():
    st = Choice()
    w = bound.select(st, "pick")
    doc = Document()
    doc.add_root(Column(children=[w]))
    doc.hold("combine")  # as pn.io.hold(): the reports wait, combined into one per property
    st.param.update(pick=2)
    st.param.update(pick=3)
    assert st.sets == 2
    doc.unhold()  # the report of "third" comes now: the server's own, so the state stays
    assert st.pick == 3 and st.sets == 2
    w.value = "first"  # the user's next change is applied
    assert st.pick == 1 and st.sets == 3


def test_a_typed_value_equal_to_the_first_shown_is_applied():
    """The browser test's sequence: a value out of range typed, then the original again."""
    st = DesignState()
    spec = next(s for s in parameter_specs() if s.name == "EA")
    ctl = ParamControl(spec, st, unit=spec_unit(spec, st.units))
    first = ctl.input.value
    ctl.input.value = first * 1e6
    assert st.EA == ctl.unit.from_display(first * 1e6)
    ctl.input.value = first
    assert st.EA == ctl.unit.from_display(first)


def test_a_slider_release_and_the_box_follow_each_other_in_one_message():
    st = DesignState()
    spec = next(s for s in parameter_specs() if s.name == "P")
    ctl = ParamControl(spec, st, unit=spec_unit(spec, st.units))
    doc = Document()
    doc.add_root(ctl.panel)
    ctl.slider.value = 3.0  # held: the state follows without a full redraw
    ctl.slider.set_from_json("value_throttled", 3.0)  # released (read-only but to a patch)
    assert st.P == ctl.unit.from_display(3.0)
    with pn.io.hold(doc):
        ctl.flush()  # the box shows the released value, with the redraw
    assert ctl.input.value == 3.0 and st.P == ctl.unit.from_display(3.0)
    st.P = ctl.unit.from_display(2.0)  # set elsewhere (a preset): both widgets, no user change
    assert ctl.slider.value == pytest.approx(2.0, rel=1e-12) and ctl.input.value == 2.0
    assert st.P == ctl.unit.from_display(2.0)
