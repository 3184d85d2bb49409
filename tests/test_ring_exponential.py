"""exp(B τ) of the mode groups that have no well-conditioned eigenvectors (K_θ = 0 and
K_r = 0 rings: the non-pneumatic preset and the regression set's zero-* designs).

tire2d_core/model/ring.py evaluates them by a Chebyshev interpolant in τ on [0, π]
(``_ChebyshevExponential``); here against scipy's scaling and squaring at random τ, and
outside [0, π] the fallback (the lattice march) against the same.  Then the batched
evaluations a load curve's validity figures use (on the validity lattice, and a few points
per region in one stack) against the direct evaluation, region by region.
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


GRID = np.linspace(0.0, np.pi, 721)
STEP = np.pi / 720


def _regions(rng, count: int):
    """Random regions on the validity lattice: (j0, n, a, b, x), a region's ends within a
    step of its first and last lattice point (one slightly inside, as a polished switch)."""
    out = []
    for _ in range(count):
        j0 = int(rng.integers(1, 500))
        n = int(rng.integers(0, 720 - j0))
        a = GRID[j0] - rng.uniform(-1e-9, STEP)
        b = GRID[j0 + max(n - 1, 0)] + rng.uniform(1e-9, STEP)
        out.append((j0, n, a, b, rng.standard_normal(6)))
    return out


@pytest.mark.parametrize("label", ["non-pneumatic", "zero-11", "zero-15", "thesis-2bar"])
def test_lattice_states_are_the_direct_states(label):
    """Propagator.lattice_states (a table of exp(λ k step) or exp(B k step) and a short step
    per region, used for a load curve's validity figures) against the direct evaluation
    at the same points, for modal and defective groups, scaled at either end."""
    p = PARAMS.get(label) or preset(label)
    rng = np.random.default_rng(5)
    for prop in loaded_ring(p).props.values():
        regions = _regions(rng, 12)
        got = prop.lattice_states(GRID, STEP, regions, [0, 2, 3, 4])
        ref = np.concatenate(
            [
                prop.states(GRID[j0 : j0 + n] - a, b - a, x)[[0, 2, 3, 4]]
                for j0, n, a, b, x in regions
            ],
            axis=1,
        )
        assert got.shape == ref.shape
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


@pytest.mark.parametrize("label", ["non-pneumatic", "zero-11"])
def test_few_points_per_region_in_one_stack(label):
    """states_of_regions with a point or two per region (a curve's region ends) takes the
    defective groups' exponentials in one stack; the same as region by region."""
    rng = np.random.default_rng(8)
    for prop in loaded_ring(PARAMS[label]).props.values():
        regions = []
        for _ in range(10):
            length = rng.uniform(0.1, np.pi - 0.1)
            regions.append(
                (rng.uniform(0.0, length, int(rng.integers(1, 3))), length, rng.standard_normal(6))
            )
        got = prop.states_of_regions(regions, [2, 3, 4])
        ref = np.concatenate([prop.states(t, n, x)[[2, 3, 4]] for t, n, x in regions], axis=1)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def _modal_propagators():
    out = []
    for label in ["thesis-2bar", "thesis-0bar", *sorted(PARAMS)]:
        p = PARAMS.get(label) or preset(label)
        out += [(f"{label}/{k}", prop) for k, prop in loaded_ring(p).props.items()]
    return [(name, prop) for name, prop in out if prop._modes is not None]


def test_sign_scans_on_a_table_are_the_direct_w():
    """Propagator.w_on_grid (a table of exp(λ k step) kept per step, the end modes' rows
    upside down) against the direct w at the same uniform points: regions long and short,
    grids finer and coarser, a table grown after a smaller one and reused, scaled at either
    end; the fast-decaying modes of the stiff designs stay finite."""
    props = _modal_propagators()
    assert len(props) >= 4
    rng = np.random.default_rng(11)
    for name, prop in props:
        for n, step in [(48, np.pi / 360), (400, np.pi / 360), (120, np.pi / 360), (60, 0.035)]:
            length = (n - 1) * step + rng.uniform(0.0, step)
            tau0 = rng.uniform(-1e-9, step)
            tau = tau0 + np.arange(n) * step
            x = rng.standard_normal(6)
            ref = prop.w(tau, length, x)
            got = prop.w_on_grid(tau, step, length, x)
            assert np.isfinite(got).all(), name
            np.testing.assert_allclose(
                got, ref, rtol=0, atol=1e-12 * np.abs(ref).max(), err_msg=name
            )
    # a short grid takes the direct path: the same numbers
    name, prop = props[0]
    tau = np.arange(5) * 0.01
    np.testing.assert_array_equal(
        prop.w_on_grid(tau, 0.01, 0.05, np.ones(6)), prop.w(tau, 0.05, np.ones(6))
    )


def test_states_on_the_validity_lattice_are_the_direct_states():
    """Propagator.states_on_lattice (a solve's validity grid: a run of consecutive lattice
    points by a table, the switches at either end directly) against the direct states, and
    the fallbacks (a point off the lattice inside the run, a short run) the same numbers."""
    rng = np.random.default_rng(13)
    for name, prop in _modal_propagators():
        for j0, n in [(20, 600), (300, 250), (1, 719)]:
            a = GRID[j0] - rng.uniform(1e-9, STEP)  # a switch just before the first point
            b = GRID[j0 + n - 1] + rng.uniform(1e-9, STEP)
            theta = np.concatenate([[a], GRID[j0 : j0 + n], [b]])
            x = rng.standard_normal(6)
            ref = prop.states(theta - a, b - a, x)
            got = prop.states_on_lattice(theta, a, b, x, STEP)
            np.testing.assert_allclose(
                got, ref, rtol=0, atol=1e-12 * np.abs(ref).max(), err_msg=name
            )
        inside = np.sort(np.concatenate([GRID[20:300], [GRID[100] + 0.3 * STEP]]))
        short = GRID[20:120]
        for theta in (inside, short):
            a, b = float(theta[0]), float(theta[-1])
            np.testing.assert_array_equal(
                prop.states_on_lattice(theta, a, b, x, STEP), prop.states(theta - a, b - a, x)
            )
