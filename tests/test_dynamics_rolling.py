"""The rolling free ring's Campbell diagram (tire2d_core.dynamics.rolling)."""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core import preset
from tire2d_core.dynamics import free_modes, mass_preset
from tire2d_core.dynamics.ring import BRANCHES
from tire2d_core.dynamics.rolling import _roots, campbell
from tire2d_core.errors import InputError

RHO_A, RHO_I = 3.43, 5.6e-5


@pytest.mark.parametrize("name", ["thesis-2bar", "thesis-0bar", "non-pneumatic"])
def test_at_rest_both_waves_are_the_free_modes(name):
    m = mass_preset(name)
    c = campbell(preset(name), m.rho_A, m.rho_I, speeds_kmh=[0.0, 50.0])
    fm = free_modes(preset(name), m.rho_A, m.rho_I)
    for k in range(11):
        for j, b in enumerate(BRANCHES):
            f = fm.frequency(k, b)
            assert c.forward[0, k, j] == pytest.approx(f, rel=1e-9, abs=1e-9)
            assert c.backward[0, k, j] == pytest.approx(f, rel=1e-9, abs=1e-9)
    assert np.all(c.forward[1, 1:, 0] > c.backward[1, 1:, 0])  # split by the rotation


def test_standing_wave_speed_when_the_sidewall_carries_the_centrifugal_force():
    p = preset("thesis-2bar")
    speeds = np.arange(0.0, 301.0, 5.0)
    vs = []
    for n_max in (10, 40, 160):
        c = campbell(p, RHO_A, RHO_I, hoop_share=0.0, n_max=n_max, speeds_kmh=speeds)
        assert c.critical_n == n_max and c.critical_branch == "flexural"
        Om = c.critical_speed / c.foundation.radius
        pos, _ = _roots(np.array([c.critical_n]), p, c.mass, c.foundation, Om, 0.0)
        assert abs(pos[0, 0] - c.critical_n * Om) < 1e-8 * pos[0, 0]  # it stands still
        vs.append(c.critical_speed)
    lim = c.critical_speed_limit
    assert lim * 3.6 == pytest.approx(219.61, abs=0.01)
    gaps = np.array(vs) - lim
    assert np.all(gaps > 0) and np.all(gaps[1:] < gaps[:-1] / 10)  # ~1/n² from above
    i = int(np.searchsorted(c.speed, c.critical_speed))
    assert np.all(c.backward[: i - 1, 1:, 0] > 0)


@pytest.mark.parametrize("name", ["thesis-2bar", "thesis-0bar", "non-pneumatic"])
def test_no_standing_wave_when_the_belt_carries_its_centrifugal_force(name):
    """hoop_share = 1: the belt's waves travel at √(c₀² + V²) relative to it, faster than
    it moves, so no backward wave comes to rest on the road."""
    m = mass_preset(name)
    c = campbell(preset(name), m.rho_A, m.rho_I, n_max=40, speeds_kmh=np.arange(0, 1001, 20.0))
    assert c.critical_speed is None and c.critical_speed_limit is None
    assert c.unstable_speed is None
    assert np.all(c.backward[:, 1:, :] > 0)


def test_instability_is_reported_and_the_arrays_stop():
    c = campbell(
        preset("thesis-0bar"), RHO_A, RHO_I, hoop_share=0.0, speeds_kmh=np.arange(0, 1001, 10.0)
    )
    assert c.unstable_speed is not None and 250 / 3.6 < c.unstable_speed < 1000 / 3.6
    assert c.speed[-1] < c.unstable_speed and len(c.speed) == c.forward.shape[0]


def test_bad_input():
    p = preset("thesis-2bar")
    with pytest.raises(InputError, match="hoop_share"):
        campbell(p, RHO_A, RHO_I, hoop_share=1.5)
    with pytest.raises(InputError, match="speeds_kmh"):
        campbell(p, RHO_A, RHO_I, speeds_kmh=[0, 2000])
    with pytest.raises(InputError, match="speeds_kmh"):
        campbell(p, RHO_A, RHO_I, speeds_kmh=[0, float("nan")])
    with pytest.raises(InputError, match="rho_I"):
        campbell(p, RHO_A, 0.0)
