"""The support solution's remembered sign scans (tire2d_core/model/support.py): a scan is
the exact w on its grid (to round-off), and moving the region boundaries keeps it only
where no grid point changes region."""

from __future__ import annotations

import math

import numpy as np

from tire2d_core import preset
from tire2d_core.model.solver import _internal


def _support(name: str = "thesis-0bar"):
    model, _, sup, _, _ = _internal(preset(name), math.radians(10.0), None, True, "bilinear")
    return model, sup


def test_a_scan_is_the_exact_w_and_is_remembered():
    model, sup = _support()
    lo = float(sup.boundaries[0])
    t, w = sup.scan_w(lo, math.pi, 341, model.props)
    np.testing.assert_array_equal(t, np.linspace(lo, math.pi, 341))
    # the scan takes its exponentials from a table per grid step (Propagator.w_on_grid),
    # the direct w one per point: the same to round-off (1e-15 of max |w| measured)
    exact = sup.evaluate_w(t, model.props)
    np.testing.assert_allclose(w, exact, rtol=0, atol=1e-13 * np.abs(exact).max())
    again = sup.scan_w(lo, math.pi, 341, model.props)
    assert again[1] is w and not w.flags.writeable


def test_moved_boundaries_keep_a_scan_only_where_no_point_changes_region():
    model, sup = _support()
    lo = float(sup.boundaries[0])
    t, w = sup.scan_w(lo, math.pi, 341, model.props)
    assert len(sup.boundaries) > 2
    k = 1  # the first switch, moved within its grid cell and across a grid point
    i = int(np.searchsorted(t, sup.boundaries[k]))
    inside = sup.boundaries.copy()
    inside[k] = 0.5 * (sup.boundaries[k] + t[i])  # still below t[i]
    kept = sup.with_boundaries(inside)
    assert kept.scan_w(lo, math.pi, 341, model.props)[1] is w
    # the kept scan is what scanning the moved solution afresh gives, to the bit
    np.testing.assert_array_equal(w, kept._scan(t, model.props))
    across = sup.boundaries.copy()
    across[k] = t[i] + 1e-9  # t[i] now falls in the region before
    moved = sup.with_boundaries(across)
    fresh = moved.scan_w(lo, math.pi, 341, model.props)[1]
    assert fresh is not w
    np.testing.assert_array_equal(fresh, moved._scan(t, model.props))
    assert not np.array_equal(fresh, w)
