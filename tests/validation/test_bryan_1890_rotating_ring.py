"""Bryan, "On the beats in the vibrations of a revolving cylinder or bell", Proc. Cambridge
Phil. Soc. 7, 101-111 (1890): in a ring spinning at Ω the n-th inextensional mode's two
travelling waves split, in the ring's own frame, by ±2nΩ/(n² + 1) (the Coriolis force; the
pattern lags the rotation by the factor 2/(n² + 1) seen from the ground)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from tire2d_core.dynamics import BeltMass
from tire2d_core.dynamics.ring import foundation
from tire2d_core.dynamics.rolling import _roots

RHO_A = 3.43


def test_bryan_factor_of_the_inextensible_ring():
    """Bryan (1890): in a spinning inextensible ring the n-th mode's two waves split, in the
    ring's frame, by ±2nΩ/(n² + 1) (Coriolis; centrifugal terms are O(Ω²))."""
    p = SimpleNamespace(
        EA=1e11,
        GA=1e11,
        EI=6.0,
        K_theta=6e4,
        K_rT=1e5,
        K_rC=1e5,
        F_p=0.0,
        P=2e5,
        R=0.3263,
        b=0.1829,
    )
    mass = BeltMass(RHO_A, 1e-9)
    fnd = foundation(p, "mean")
    n = np.arange(2, 9)
    Omega = 0.1  # the O(Ω²) shifts are the same for both waves and cancel in the split
    pos, neg = _roots(n, p, mass, fnd, Omega, 1.0)
    split = (pos[:, 0] + neg[:, 0]) / (2 * Omega)  # (|ω₊| − |ω₋|)/2Ω
    np.testing.assert_allclose(split, 2 * n / (n**2 + 1), rtol=1e-6)
