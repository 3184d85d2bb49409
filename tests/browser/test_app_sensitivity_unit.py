"""The Sensitivity tab without a browser (fast): levels, error messages, the numbers shown.
Not marked ``browser``."""

from __future__ import annotations

import numpy as np
import pytest

from app.dashboard import Dashboard
from app.tabs.sensitivity import study_levels
from tire2d_core import preset
from tire2d_core.studies.sensitivity import DEFAULT_FACTORS, parameter_sweep


def test_default_levels_are_the_issue_s_five_levels():
    assert np.allclose(study_levels(0.5, 2.0, 5), DEFAULT_FACTORS, rtol=1e-14)
    assert study_levels(0.5, 2.0, 5)[2] == 1.0


@pytest.mark.parametrize(
    ("lo", "hi", "n", "text"),
    [
        (0.0, 2.0, 5, "Smallest level = 0.0 is not allowed"),
        (0.5, None, 5, "Largest level = None is not allowed"),
        (2.0, 0.5, 5, "must exceed the smallest"),
        (0.5, 2.0, 1, "allowed 2 … 9"),
        (0.5, 2.0, 12, "allowed 2 … 9"),
    ],
)
def test_bad_levels_name_the_input(lo, hi, n, text):
    with pytest.raises(ValueError, match=text):
        study_levels(lo, hi, n)


@pytest.fixture
def tab():
    dash = Dashboard(query={})
    dash.__panel__()
    t = dash.tab("Sensitivity")
    t.request()
    return t


def test_curves_shown_are_the_core_sweep(tab):
    sweep = parameter_sweep(preset("thesis-2bar"), "GA")
    data = tab.sweep_figs.lines.data
    assert len(data["F"]) == 5
    for k, curve in enumerate(sweep.curves):
        assert np.allclose(data["F"][k], curve.load * 1e-3, rtol=1e-12)
        assert np.allclose(data["c"][k], curve.counter_deflection * 1e3, rtol=1e-12)
    assert data["color"][2] == "#000000"  # the base design in black


def test_zero_base_value_and_unreachable_deflection_are_messages(tab):
    tab.name_select.value = "K_rC"  # 0 in the thesis 2-bar design
    assert tab.status.visible and "K_rC is 0 in this design" in tab.status.object
    tab.name_select.value = "EI"
    assert not tab.status.visible
    tab.d_input.value = 500.0
    assert "beyond what this design reaches" in tab.status.object
    assert "mm" in tab.status.object
    tab.d_input.value = -1.0
    assert "give D > 0 mm" in tab.status.object
    names = tab.tornado.bars.data["name"]
    assert any(n.endswith("— 0 in this design") for n in names)


def test_a_hidden_tab_computes_nothing_when_the_page_is_built():
    """Building the page (and its first redraw) starts no study: the tabs after "Design" are
    not on screen until selected. A job started while a server session is being built can
    also lose its result (app/jobs.py)."""
    dash = Dashboard(query={})
    dash.__panel__()
    dash.design.refresh()
    tab = dash.tab("Sensitivity")
    assert not tab.shown and not tab.job.running and tab.compute_count == 0
    dash.tabs.active = dash.tab_index("Sensitivity")
    assert tab.shown and tab.compute_count == 1


def test_back_to_the_shown_design_while_another_runs_shows_the_design_asked_for(monkeypatch):
    """Design A shown, B requested (running), back to A: the page ends on A, not on B's late
    result."""
    import threading

    from app.jobs import Job
    from app.tabs.sensitivity import SensitivityTab

    dash = Dashboard(query={})
    dash.__panel__()
    dash.tabs.active = dash.tab_index("Sensitivity")
    tab = dash.tab("Sensitivity")
    design_a = tab._shown_key[0]
    gate = threading.Event()
    compute = SensitivityTab._compute

    def gated(*args):
        gate.wait(60)
        return compute(*args)

    monkeypatch.setattr(SensitivityTab, "_compute", staticmethod(gated))
    tab.job = Job("test-sensitivity", threaded=True)  # a worker thread, as in a server session
    dash.state.GA = 2 * dash.state.GA
    dash.design.refresh()  # design B: its run waits at the gate
    running_b = tab.job.thread
    assert tab.job.running
    dash.state.GA = dash.state.GA / 2
    dash.design.refresh()  # back to A while B runs
    gate.set()
    running_b.join(60)
    tab.job.join(60)
    assert not tab.job.running
    assert tab._shown_key[0] == design_a
