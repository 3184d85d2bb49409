"""Thesis section 4.2.1 (Figs. 4.1–4.7): the P = 2 bar sensitivity study, statement by
statement, as normalized sensitivities S = ∂ln F/∂ln p of the converged, corrected model at a
small (5 mm) and a large (45 mm) deflection."""

from __future__ import annotations

import pytest

from tire2d_core import preset, solve
from tire2d_core.studies.sensitivity import normalized_sensitivities

SMALL, LARGE = 0.005, 0.045  # deflections [m]


@pytest.fixture(scope="module")
def sens():
    p = preset("thesis-2bar")
    return {D: {s.name: s for s in normalized_sensitivities(p, D)} for D in (SMALL, LARGE)}


def test_fig_4_1_EA_barely_changes_deflection_or_counter_deflection(sens):
    # 4.2.1: "both the vertical deflection and the counter-deflection ... are mostly unchanged
    # by changing the value of EA"
    for D in (SMALL, LARGE):
        assert abs(sens[D]["EA"].load_at_deflection) < 0.01
        assert abs(sens[D]["EA"].load_at_counter_deflection) < 0.01
        assert abs(sens[D]["EA"].load_at_deflection) < 0.05 * abs(sens[D]["GA"].load_at_deflection)


def test_fig_4_2_EI_stiffens_initially_and_softens_finally(sens):
    # 4.2.1: "increasing EI stiffens the initial stiffness and softens the final stiffness"
    assert sens[SMALL]["EI"].load_at_deflection > 0
    assert sens[LARGE]["EI"].load_at_deflection < 0


def test_fig_4_3_GA_matters_most_for_the_initial_stiffness(sens):
    # 4.2.1: GA has "a significant impact on the initial stiffness, but does not affect the
    # stiffness much as the deformation becomes large"
    small = abs(sens[SMALL]["GA"].load_at_deflection)
    assert small > 0.3
    assert abs(sens[LARGE]["GA"].load_at_deflection) < 0.5 * small


def test_fig_4_4_K_theta_acts_more_on_counter_deflection(sens):
    # 4.2.1: "increasing this sidewall stiffness has more of an effect on the
    # counter-deflection than on the vertical deflection"
    for D in (SMALL, LARGE):
        s = sens[D]["K_theta"]
        assert abs(s.load_at_counter_deflection) > 2 * abs(s.load_at_deflection)


def test_fig_4_5_raising_K_rT_stiffens_the_tire(sens):
    for D in (SMALL, LARGE):
        assert sens[D]["K_rT"].load_at_deflection > 0


def test_fig_4_6_K_rC_stiffens_initially_less_later():
    # 4.2.1: K_r^C "stiffen[s] the initial stiffness ... as the bifurcation angle becomes
    # larger, the change ... has less of an effect" (base K_r^C = 0 has S = 0, so from 20 kPa)
    p = preset("thesis-2bar").replace(K_rC=2e4)
    s = {
        D: normalized_sensitivities(p, D, names=("K_rC",))[0].load_at_deflection
        for D in (SMALL, LARGE)
    }
    assert s[SMALL] > 0 and s[SMALL] > 2 * abs(s[LARGE])


def test_fig_4_7_pretension_softens_and_at_Pb_equals_the_uninflated_tire():
    # 4.2.1: "the effect of the inflation pressure pre-tensioning is primarily that of
    # softening the tire ... when F_p* is equal to P b, the vertical stiffness of the tire is
    # the same as it would be for the uninflated tire with all other parameters the same"
    p = preset("thesis-2bar")
    s = normalized_sensitivities(p.replace(F_p=5e3), SMALL, names=("F_p",))[0]
    assert s.load_at_deflection < 0
    full = solve(p.replace(F_p=p.P * p.b), 10.0)
    none = solve(p.replace(P=0.0), 10.0)
    assert full.load == pytest.approx(none.load, rel=1e-12)
    assert full.deflection == pytest.approx(none.deflection, rel=1e-12)
