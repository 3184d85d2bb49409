"""What decides whether the Design tab draws at once or computes in a worker (issue 22):
the memoized solves (:class:`app.design.Memo`), the request before any solve
(:class:`app.design.DesignRequest`), :func:`app.tabs.design.is_memoized`. Not marked
``browser`` (the served behaviour is tests/browser/test_browser_busy.py)."""

from __future__ import annotations

import pytest

from app.dashboard import STUDY_TABS, Dashboard
from app.design import Memo, cached_curve, cached_solve, prescribed_theta_L
from app.state import DesignState
from app.tabs.design import compute, is_memoized
from app.tabs.fe_check import FECheck
from tire2d_core import preset, solve
from tire2d_core.model.solver import theta_L_for


def test_memo_answers_from_memory_and_says_so():
    calls = []

    def f(x, y):
        calls.append((x, y))
        return x + y

    m = Memo(f, maxsize=2)
    assert not m.cached(1, 2)
    assert m(1, 2) == 3 and m.cached(1, 2)
    assert m(1, 2) == 3 and calls == [(1, 2)]  # the second call is not computed
    m(2, 2), m(3, 2)  # the least recently used (1, 2) goes
    assert not m.cached(1, 2) and m.cached(2, 2) and m.cached(3, 2)
    assert m.cache_info().currsize == 2 and m.cache_info().hits == 1
    m.cache_clear()
    assert not m.cached(2, 2) and m.cache_info().currsize == 0


def test_a_new_design_is_not_memoized_until_computed():
    d = Dashboard(query={})
    d.state.GA = 1777.0  # outside a server session: drawn now
    req = d.state.design_request()
    assert is_memoized(req, (), True)  # the redraw has just computed it
    sol = d.design.last_result[1]
    assert sol.load == solve(preset("thesis-2bar").replace(GA=1777.0), 10.0).load
    other = req.params.replace(GA=1778.0, EI=13.3)
    assert not cached_solve.cached(other, 11.0, None, True, "bilinear")
    new = type(req)(other, "theta_L", 11.0, None, True, "bilinear")
    assert not is_memoized(new, (), True) and not is_memoized(new, (), False)
    compute(new, (), False, "si")  # the solution only: the curve is still to compute
    assert is_memoized(new, (), False) and not is_memoized(new, (), True)
    compute(new, (), True, "si")
    assert is_memoized(new, (), True)
    assert cached_curve.cached(*new.curve_key)
    # a pin's curve is part of the redraw
    pin = d.design.last_result[0]
    assert is_memoized(new, (pin,), True)
    unseen = type(pin)(other.replace(EI=14.4), 10.0, None, True, "bilinear")
    assert not is_memoized(new, (unseen,), True)


def test_a_prescribed_load_is_memoized_with_its_root_find_and_range():
    d = Dashboard(query={})
    p = preset("thesis-2bar").replace(EI=15.5)
    req = type(d.state.design_request())(p, "load", 3000.0, None, True, "bilinear")
    assert req.design(cached_only=True) is None  # the root find has not run
    assert not is_memoized(req, (), True)
    result = compute(req, (), True, "si")
    assert result.design.theta_L_deg == theta_L_for(p, load=3000.0)
    assert result.sol.load == pytest.approx(3000.0, rel=1e-9)
    lo, hi = result.reach
    assert lo < 3000.0 < hi
    assert prescribed_theta_L.cached(p, "load", 3000.0, None, True, "bilinear")
    assert req.design(cached_only=True) == result.design
    assert is_memoized(req, (), True)


def test_a_stand_in_solver_without_memory_is_not_memoized(monkeypatch):
    import app.tabs.design as design_tab

    d = Dashboard(query={})
    req = d.state.design_request()
    assert is_memoized(req, (), True)
    monkeypatch.setattr(design_tab, "cached_solve", lambda *a: solve(*a[:2]))
    assert not is_memoized(req, (), True)


def test_wait_returns_at_once_outside_a_server_session():
    d = Dashboard(query={})
    d.state.EI = 12.5
    assert not d.design.computing
    result = d.design.wait(timeout=0.0)
    assert result is d.design.last_result and result[0].params.EI == 12.5


def test_no_tab_callback_solves_the_sidebars_design(monkeypatch):
    """Under a prescribed load :meth:`DesignState.current_design` runs the θ_L root find,
    which in a server session would hold the event loop (seconds for some designs). The study
    tabs and the FE check read the inputs (``current_params``, ``design_request``) and find
    θ_L in their jobs: made to fail here, every tab still opens, follows the sidebar and shows
    the core's result for the prescribed load."""
    d = Dashboard(query={"prescribe": "load", "load": "3000"})
    d.__panel__()

    def on_the_loop(self):
        raise AssertionError("current_design() called from a page's callback")

    monkeypatch.setattr(DesignState, "current_design", on_the_loop)
    FECheck(d.state, d.plots)  # built with the page
    for title in STUDY_TABS:
        d.tabs.active = d.tab_index(title)
    d.tabs.active = d.tab_index("Sensitivity")
    d.state.P = 2.75e5  # the Design tab draws it (inline here); the tab shown follows
    p = preset("thesis-2bar").replace(P=2.75e5)
    theta = theta_L_for(p, load=3000.0)
    assert d.design.last_result[0].theta_L_deg == theta
    sens = d.tab("Sensitivity")
    assert not sens.status.visible, sens.status.object
    assert sens._shown[0].theta_L_deg == theta  # the study's base design
    assert sens._shown[2] == solve(p, theta).deflection  # the tornado at its D
    d.tabs.active = d.tab_index("Sidewall")
    assert d.tab("Sidewall").summary.P == 2.75e5  # follows the sidebar's P
    d.tabs.active = d.tab_index("Modes")
    modes = d.tab("Modes")
    assert not modes.status.visible, modes.status.object
    assert modes.loaded is not None and modes.loaded.params == p
    d.tabs.active = d.tab_index("Design space")
    assert d.tab("Design space")._params == p
    fit_tab = d.tab("Fit to data")
    fit_tab.use_example()
    fit_tab.run()
    assert not fit_tab.status.visible, fit_tab.status.object
    assert fit_tab.result is not None and fit_tab.apply_select.value == 3e5  # nearest 2.75 bar
