"""The Modes tab without a browser (fast): what it shows is the core's free_modes and
loaded_modes for the sidebar's design and the belt mass in its boxes, ρA and ρI round-trip
through the URL, bad input is a message naming the box and its range. Not marked
``browser``."""

from __future__ import annotations

import csv
import io
import math

import numpy as np
import pytest

from app.dashboard import Dashboard
from app.jobs import Job
from app.plots.modes import LOADED_OFFSET
from app.units import INCH, LB
from tire2d_core import preset
from tire2d_core.dynamics import BRANCHES, free_modes, loaded_modes, mass_preset


def _open(query: dict[str, str] | None = None) -> Dashboard:
    d = Dashboard(query=query or {})
    d.__panel__()
    d.tabs.active = d.tab_index("Modes")
    return d


@pytest.fixture
def dash():
    d = _open()
    d.tab("Modes").loaded_check.value = False  # the FE only where a test asks for it
    return d


def test_the_tab_is_built_only_when_opened():
    d = Dashboard(query={})
    d.__panel__()
    assert "Modes" not in d.studies
    d.tabs.active = d.tab_index("Modes")
    assert "Modes" in d.studies and d.tab("Modes").free is not None


def test_shows_the_core_free_modes_of_the_sidebar_design_and_preset_mass(dash):
    tab = dash.tab("Modes")
    m = mass_preset("thesis-2bar")
    ref = free_modes(preset("thesis-2bar"), m.rho_A, m.rho_I, n_max=10, sidewall="mean")
    assert (dash.state.rho_A, dash.state.rho_I) == (m.rho_A, m.rho_I)
    for b in BRANCHES:
        data = tab.figs.branch_sources[b].data
        np.testing.assert_array_equal(data["n"], np.arange(11))
        np.testing.assert_array_equal(data["f"], ref.branch_f_Hz(b))
    # the table and the CSV give the same numbers
    for n in (0, 2, 10):
        for b in BRANCHES:
            cell = f"data-q='free-{n}-{b}'>{ref.frequency(n, b):.2f}<"
            assert cell in tab.table.object
    rows = list(csv.DictReader(io.StringIO(tab.csv())))
    free = [r for r in rows if r["tire"] == "free"]
    assert len(free) == 33
    for r in free:
        assert float(r["f_Hz"]) == pytest.approx(ref.frequency(int(r["n"]), r["branch"]), rel=1e-9)


def test_follows_the_sidebar_and_the_tab_inputs(dash):
    tab = dash.tab("Modes")
    dash.state.GA = 1600.0
    m = mass_preset("thesis-2bar")
    p = preset("thesis-2bar").replace(GA=1600.0)
    ref = free_modes(p, m.rho_A, m.rho_I, n_max=10)
    np.testing.assert_array_equal(tab.free.f_Hz, ref.f_Hz)
    tab.sidewall_select.value = "membrane"
    tab.n_max_select.value = 15
    ref = free_modes(p, m.rho_A, m.rho_I, n_max=15, sidewall="membrane")
    np.testing.assert_array_equal(
        tab.figs.branch_sources["flexural"].data["f"], ref.branch_f_Hz("flexural")
    )
    dash.state.preset = "non-pneumatic"  # loads its belt mass too; P = 0: no membrane
    assert tab.status.visible and "membrane sidewall needs an inflation pressure" in (
        tab.status.object
    )
    assert "choose a bilinear 'Sidewall stiffness for vibration'" in tab.status.object
    tab.sidewall_select.value = "mean"
    np_mass = mass_preset("non-pneumatic")
    assert not tab.status.visible and tab.free.mass == np_mass
    ref = free_modes(preset("non-pneumatic"), np_mass.rho_A, np_mass.rho_I, n_max=15)
    np.testing.assert_array_equal(tab.free.f_Hz, ref.f_Hz)


def test_a_typed_mass_recomputes_and_goes_into_the_link(dash):
    tab = dash.tab("Modes")
    assert "rho_A" not in dash.query() and "rho_I" not in dash.query()  # the preset's
    tab.rho_A_control.input.value = 4.2  # kg/m
    tab.rho_I_control.input.value = 0.07  # g·m
    assert (dash.state.rho_A, dash.state.rho_I) == (4.2, 7e-5)
    ref = free_modes(preset("thesis-2bar"), 4.2, 7e-5, n_max=10)
    np.testing.assert_array_equal(tab.free.f_Hz, ref.f_Hz)
    q = dash.query()
    assert (q["rho_A"], q["rho_I"]) == ("4.2", "7e-05")
    # the link opens the same belt mass, shown in the boxes and used
    again = _open(q)
    assert (again.state.rho_A, again.state.rho_I) == (4.2, 7e-5)
    t2 = again.tab("Modes")
    assert t2.rho_A_control.input.value == 4.2 and t2.rho_I_control.input.value == 0.07
    np.testing.assert_array_equal(t2.free.f_Hz, ref.f_Hz)
    assert again.query() == q


def test_a_bad_mass_in_the_link_is_a_notice_and_the_preset_value():
    d = Dashboard(query={"rho_A": "-3", "rho_I": "abc"})
    assert (d.state.rho_A, d.state.rho_I) == (3.43, 5.6e-5)
    status = d.design.status.object
    assert "rho_A='-3' is not a number in [0.05, 100] kg/m" in status
    assert "rho_I='abc'" in status


@pytest.mark.parametrize(
    ("units", "value", "words"),
    [
        ("si", 0.0, ["ρA = 0 kg/m", "a belt has mass", "0.05 … 100 kg/m"]),
        ("si", 500.0, ["ρA = 500 kg/m is out of range", "0.05 … 100 kg/m"]),
        ("us", 0.0, ["ρA = 0 lb/in", "0.0028 … 5.6 lb/in"]),
    ],
)
def test_an_invalid_mass_is_a_message_naming_the_box_and_its_range(dash, units, value, words):
    tab = dash.tab("Modes")
    dash.state.units = units
    before = tab.free
    tab.rho_A_control.input.value = value
    assert tab.status.visible
    for w in words:
        assert w in tab.status.object
    assert "Traceback" not in tab.status.object
    assert tab.free is before  # the figures keep the last valid modes
    tab.rho_A_control.input.value = tab.rho_A_control.unit.shown(3.0)
    assert not tab.status.visible and tab.free.mass.rho_A == pytest.approx(3.0, rel=1e-4)


def test_rho_I_out_of_range_is_said_in_the_box_unit(dash):
    tab = dash.tab("Modes")
    tab.rho_I_control.input.value = 5000.0  # g·m: 5 kg·m, above 1 kg·m
    assert "ρI = 5000 g·m is out of range; allowed 1e-06 … 1000 g·m" in tab.status.object


def test_us_units_convert_the_boxes_and_the_speeds(dash):
    tab = dash.tab("Modes")
    dash.state.units = "us"
    assert tab.rho_A_control.input.title == "ρA [lb/in]"
    assert tab.rho_A_control.input.value == pytest.approx(3.43 * INCH / LB, rel=1e-4)
    assert tab.rho_I_control.input.title == "ρI [lb·in]"
    assert tab.rho_I_control.input.value == pytest.approx(5.6e-5 / (LB * INCH), rel=1e-4)
    xs = tab.figs.forward_source.data["xs"][0]
    assert xs[-1] == pytest.approx(250 / 3.6 * 3600 / 1609.344, rel=1e-12)  # mph
    assert tab.figs.campbell.xaxis[0].axis_label == "rolling speed V [mph]"


def test_the_drawn_shape_is_the_core_mode_around_the_inflated_ring(dash):
    """Independently of the figure's code: the radial part of the drawn displacement is
    a·W cos nθ (u_r of the core's shape, scaled to one radius) at θ from the contact centre
    (the bottom of the ring)."""
    tab = dash.tab("Modes")
    tab.mode_select.value = ("free", 3, "flexural")
    d = tab.figs.shape_source.data
    fm = tab.free
    a = fm.foundation.radius
    x0, y0 = np.asarray(d["x0"]) * 1e-3, np.asarray(d["y0"]) * 1e-3  # mm
    theta = np.arctan2(x0, -y0)
    np.testing.assert_allclose(np.hypot(x0, y0), a, rtol=1e-12)
    radial = (np.asarray(d["dx"]) * x0 + np.asarray(d["dy"]) * y0) / a * 1e-3
    W = fm.amplitudes[3][list(fm.branch[3]).index("flexural")][0]
    np.testing.assert_allclose(radial, a * W * np.cos(3 * theta), atol=1e-12 * a)
    assert tab.figs.selected_source.data["f"] == [fm.frequency(3, "flexural")]
    assert "n = 3, flexural" in tab.figs.shape.title.text


def test_the_loaded_modes_are_the_core_ones_at_the_sidebar_theta_L():
    d = _open()
    tab = d.tab("Modes")
    lm = tab.loaded
    assert lm is not None and not tab.loaded_job.running
    m = mass_preset("thesis-2bar")
    ref = loaded_modes(preset("thesis-2bar"), m.rho_A, m.rho_I, theta_L_deg=10.0)
    np.testing.assert_allclose(lm.f_Hz, ref.f_Hz, rtol=1e-9)
    assert lm.symmetry == ref.symmetry
    sym = tab.figs.loaded_sources["symmetric"].data
    idx = [i for i, s in enumerate(ref.symmetry) if s == "symmetric"]
    np.testing.assert_allclose(sym["f"], ref.f_Hz[idx], rtol=1e-9)
    assert sym["n"] == [ref.dominant_n[i] + LOADED_OFFSET for i in idx]
    assert "data-q='loaded-1'>" + f"{ref.f_Hz[0]:.2f}<" in tab.table.object
    loaded_rows = [r for r in csv.DictReader(io.StringIO(tab.csv())) if r["tire"] == "loaded"]
    assert [float(r["f_Hz"]) for r in loaded_rows] == pytest.approx(list(ref.f_Hz), rel=1e-9)
    # a loaded mode can be drawn: on the ground, the patch held (δy = 0 there)
    tab.mode_select.value = ("loaded", 1)
    s = tab.figs.shape_source.data
    assert tab.figs.ground.visible
    on_ground = np.isclose(np.asarray(s["y0"]), tab.figs.ground.location, atol=1e-6)
    assert on_ground.sum() >= 3
    np.testing.assert_allclose(np.asarray(s["dy"])[on_ground], 0.0, atol=1e-9)


def test_cancel_stops_the_loaded_run_and_offers_to_run_it_again(dash):
    """A worker thread as in a session: Cancel sets its event, the FE stops (the core raises
    Cancelled), the page says so and offers the run again, which then delivers."""
    tab = dash.tab("Modes")
    tab.loaded_job = Job("test-loaded", threaded=True)
    tab.loaded_check.value = True
    assert tab.loaded_job.running and tab.cancel_button.visible and tab.progress.visible
    tab.cancel_button.clicks += 1
    tab.loaded_job.join(60)
    assert tab.loaded is None and not tab.loaded_job.running
    assert tab.loaded_note.object == "loaded modes cancelled"
    assert tab.rerun_button.visible and not tab.cancel_button.visible
    tab.rerun_button.clicks += 1
    tab.loaded_job.join(120)
    assert tab.loaded is not None and tab.loaded.f_Hz[0] > 0
    assert tab.progress.value == 3 and "patch nodes held" in tab.loaded_note.object


def test_campbell_marks_the_standing_wave_when_the_sidewall_carries_the_hoop_force(dash):
    tab = dash.tab("Modes")
    assert not tab.figs.critical.visible  # the belt carries it: no standing wave
    tab.hoop_select.value = 0.0
    c = tab.campbell_result
    assert c.critical_speed is not None and tab.figs.critical.visible
    assert tab.figs.critical.location == pytest.approx(c.critical_speed * 3.6, rel=1e-12)
    assert f"n = {c.critical_n}" in tab.caption.object
    assert math.isclose(c.speed_kmh[-1], 250.0)


def test_the_report_has_the_modes_only_once_the_tab_was_opened():
    d = Dashboard(query={})
    d.__panel__()
    assert "Modes (in-plane vibration)" not in d.downloads.report().getvalue()
    d.tabs.active = d.tab_index("Modes")
    tab = d.tab("Modes")
    tab.loaded_check.value = False
    html = d.downloads.report().getvalue()
    assert "Modes (in-plane vibration)" in html
    for name in ("fig_modes_freq", "fig_modes_shape", "fig_modes_campbell"):
        assert name in html
    assert f"data-q='free-2-flexural'>{tab.free.frequency(2, 'flexural'):.2f}<" in html
    # the report's figures are new ones: the live ones stay in the session
    assert tab.figs.freq.id not in html
