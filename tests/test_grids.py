"""tire2d_core/model/grids.py: the same grids as numpy.linspace, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core.model.grids import linspace


@pytest.mark.parametrize("seed", range(5))
def test_linspace_is_numpys_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    for _ in range(200):
        start, stop = rng.uniform(-4.0, 4.0, 2) * 10.0 ** rng.integers(-3, 3, 2)
        num = int(rng.integers(0, 800))
        np.testing.assert_array_equal(linspace(start, stop, num), np.linspace(start, stop, num))


@pytest.mark.parametrize(
    "start, stop, num",
    [
        (0.0, np.pi, 181),
        (0.0, np.pi, 721),
        (0.1745, np.pi, 341),
        (1.0, 1.0, 5),
        (2.0, 3.0, 1),
        (0.0, 1e-310, 7),
        (np.float64(0.3), np.float64(0.2), 2),
        (0.0, 0.0, 0),
    ],
)
def test_linspace_edge_cases(start, stop, num):
    got, ref = linspace(start, stop, num), np.linspace(start, stop, num)
    assert got.dtype == ref.dtype and got.shape == ref.shape
    np.testing.assert_array_equal(got, ref)
