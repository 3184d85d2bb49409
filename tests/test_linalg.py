"""tire2d_core.model.linalg.solve against numpy.linalg.solve (the LAPACK call it replaces)."""

from __future__ import annotations

import numpy as np
import pytest

from tire2d_core.model.linalg import solve


@pytest.mark.parametrize("shape", [(15,), (15, 3)])
def test_solve_is_numpys(shape):
    rng = np.random.default_rng(3)
    A = rng.normal(size=(15, 15))
    b = rng.normal(size=shape)
    x = solve(A, b)
    assert x.shape == shape
    np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(A @ x, b, rtol=0, atol=1e-12)


def test_an_exactly_singular_matrix_raises_numpys_error():
    A = np.ones((4, 4))
    A[:, 1] = 0.0
    with pytest.raises(np.linalg.LinAlgError):
        solve(A, np.ones(4))
