"""exp(B τ) of the mode groups that have no well-conditioned eigenvectors (K_θ = 0 and
K_r = 0 rings: the non-pneumatic preset and the regression set's zero-* designs).

tire2d_core/model/ring.py evaluates them by a Chebyshev interpolant in τ on [0, π]
(``_ChebyshevExponential``); here against scipy's scaling and squaring at random τ, and
outside [0, π] the fallback (the lattice march) against the same.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from tire2d_core import TireParams, preset
from tire2d_core.model.ring import loaded_ring

DESIGNS = json.loads((Path(__file__).parent / "reference" / "box_regression.json").read_text())[
    "designs"
]
PARAMS = {"non-pneumatic": preset("non-pneumatic")} | {
    d["label"]: TireParams(**d["params"])
    for d in DESIGNS
    if d["label"].startswith(("zero-", "issue-"))
}


def _defective_groups(p: TireParams) -> list:
    return [g.exp for prop in loaded_ring(p).props.values() for g in prop.groups if not g.exp.modal]


def test_the_designs_have_defective_groups():
    with_groups = [k for k, p in PARAMS.items() if _defective_groups(p)]
    assert "non-pneumatic" in with_groups and len(with_groups) >= 13


@pytest.mark.parametrize("label", sorted(PARAMS))
def test_chebyshev_exponential_is_expm(label):
    rng = np.random.default_rng(3)
    for exp in _defective_groups(PARAMS[label]):
        assert exp._table is not None, label
        tau = np.concatenate([[0.0, np.pi], rng.uniform(0.0, np.pi, 60)])
        y0 = rng.standard_normal(exp.n)
        ref = scipy.linalg.expm(exp.B[None] * tau[:, None, None])
        scale = np.abs(ref).max()
        got = exp.apply(tau, y0)
        np.testing.assert_allclose(got, (ref @ y0).T, rtol=0, atol=1e-13 * scale * np.abs(y0).sum())
        for t, e in zip(tau[:5], ref[:5], strict=True):
            np.testing.assert_allclose(exp.matrix(float(t)), e, rtol=0, atol=1e-13 * scale)
        np.testing.assert_array_equal(exp.matrix(0.0), np.eye(exp.n))  # a node: exact


def test_outside_zero_to_pi_the_march_is_used():
    exp = _defective_groups(PARAMS["non-pneumatic"])[0]
    tau = np.array([0.5, 3.5, 4.0])
    assert not exp._table.covers(tau)
    y0 = np.ones(exp.n)
    ref = scipy.linalg.expm(exp.B[None] * tau[:, None, None]) @ y0
    np.testing.assert_allclose(exp.apply(tau, y0), ref.T, rtol=1e-12, atol=1e-13)
