"""The Sidewall tab without a browser (fast): what it shows is the core's sidewall_summary,
it follows the sidebar's pressure, "Apply to the sliders" sets the sidebar, bad input is a
message. Not marked ``browser``."""

from __future__ import annotations

import numpy as np
import pytest

from app.dashboard import Dashboard
from app.plots.sidewall import arc_points
from app.tabs.sidewall import tab_inputs
from tire2d_core.sidewall import deformed_sidewall, sidewall_summary


@pytest.fixture
def dash():
    d = Dashboard(query={})
    d.__panel__()
    d.tabs.active = d.tab_index("Sidewall")
    return d


def test_shows_the_core_summary_of_the_reference_sidewall_at_the_sidebar_pressure(dash):
    tab = dash.tab("Sidewall")
    ref = sidewall_summary(2e5)
    s = tab.summary
    assert (s.P, s.L, s.W) == (2e5, 0.09, 0.02)
    assert (s.K_rT, s.K_rC, s.F_p, s.K_theta) == (ref.K_rT, ref.K_rC, ref.F_p, ref.K_theta)
    data = tab.figs.curve.data
    np.testing.assert_allclose(data["F"], ref.characterization.load * 1e-3, rtol=1e-14)
    np.testing.assert_allclose(
        data["fit"], ref.characterization.fit.load(ref.characterization.displacement) * 1e-3
    )
    assert f"{ref.K_rT * 1e-3:.5g}" in tab.numbers.object and "data-q='K_rT'" in tab.numbers.object


def test_the_drawn_arcs_have_the_sidewalls_chord_sagitta_and_length():
    """Independent geometry: the arc drawn from (L1, W1) ends at the bead and belt, bulges by
    W1 and is as long as the inflated sidewall (2.1.1)."""
    L1, W1, R1, theta1 = deformed_sidewall(-0.02)
    x, y = arc_points(L1, W1, n=4001)
    assert (x[0], y[0]) == pytest.approx((0.0, 0.0), abs=1e-15)
    assert (x[-1], y[-1]) == pytest.approx((0.0, L1), abs=1e-15)
    assert x.max() == pytest.approx(W1, rel=1e-6)
    length = np.sum(np.hypot(np.diff(x), np.diff(y)))
    assert length == pytest.approx(R1 * theta1, rel=1e-6)


def test_follows_the_sidebar_pressure_and_the_inputs(dash):
    tab = dash.tab("Sidewall")
    dash.state.P = 3e5
    assert tab.P_input.value == 3.0 and tab.summary.P == 3e5
    assert tab.summary.K_rT == pytest.approx(1.5 * sidewall_summary(2e5).K_rT, rel=1e-12)
    tab.W_input.value = 25.0
    tab.D_input.value = 30.0
    tab.SW_input.value = 120.0
    ref = sidewall_summary(3e5, 0.09, 0.025, D=3e4, SW=0.12)
    assert tab.summary.K_theta == pytest.approx(ref.K_theta, rel=1e-14)
    n = tab.compute_count
    tab.request()  # same inputs: nothing recomputed
    assert tab.compute_count == n


def test_hidden_tab_catches_up_when_shown():
    d = Dashboard(query={})
    d.__panel__()
    tab = d.tab("Sidewall")
    assert not tab.shown
    d.state.P = 1e5
    assert tab.P_input.value == 1.0
    d.tabs.active = d.tab_index("Sidewall")
    assert tab.summary.P == 1e5


def test_apply_puts_the_values_and_the_pressure_into_the_sidebar(dash):
    tab = dash.tab("Sidewall")
    tab.P_input.value = 2.5  # typed in the tab, not the sidebar's
    tab.apply()
    s = tab.summary
    st = dash.state
    assert (st.P, st.K_rT, st.K_rC, st.F_p) == (2.5e5, s.K_rT, s.K_rC, s.F_p)
    assert st.K_theta == 6e4  # untouched without the checkbox
    assert dash.state.current_design().params.K_rT == s.K_rT
    assert "model notes §9" in tab.apply_note.object
    tab.with_k_theta.value = True
    tab.apply()
    assert st.K_theta == s.K_theta


@pytest.mark.parametrize(
    ("box", "value", "text"),
    [
        ("L_input", 0.0, "Chord L = 0.0 mm is out of range; allowed: > 0 mm"),
        ("W_input", None, "Sagitta W = None mm is out of range"),
        ("P_input", 12.0, "Pressure P = 12.0 bar is out of range; allowed: 0 … 10 bar"),
        ("D_input", -5.0, "Structural part D of K_θ = -5.0 kPa is out of range"),
    ],
)
def test_bad_inputs_are_messages_naming_the_box(dash, box, value, text):
    tab = dash.tab("Sidewall")
    before = tab.summary
    getattr(tab, box).value = value
    assert tab.status.visible and text in tab.status.object  # plain text (TextAlert)
    assert tab.summary is before


def test_values_the_model_refuses_are_a_message_on_apply(dash):
    tab = dash.tab("Sidewall")
    tab.L_input.value = 40.0
    tab.W_input.value = 30.0  # past a half circle: F_p < 0
    assert "past a half circle" in tab.numbers.object
    K_before = dash.state.K_rT
    tab.apply()
    assert tab.status.visible and "Cannot apply" in tab.status.object and "F_p" in tab.status.object
    assert dash.state.K_rT == K_before


def test_tab_inputs_in_si():
    assert tab_inputs(90.0, 20.0, 2.0, 10.0, None) == (2e5, 0.09, 0.02, 1e4, None)
