"""The support regions θ_L ≤ θ ≤ π and the global boundary-value problem.

Outside the contact patch the ring equations have constant coefficients in each region
(K_r = K_r^C where u_r < u_r0, K_r^T where u_r > u_r0), so each region's solution is exact:
y(θ) = Σ_g Q_g exp(A_g (θ − ref_g)) x_g over its mode groups (``ring.Propagator``), the
decaying and central modes scaled at the region's start and the growing modes at its end,
so no exponential grows across a region however long or stiff it is and no region needs
sub-steps.  The unknowns are the three coordinates of the contact family and six mode
coordinates per region; the equations are continuity of all six states at θ_L and at every
switch θ_S… (2.5.5), and symmetry at π (u = φ = V = 0): 3 + 6 n unknowns for n regions.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ConvergenceError
from .contact import ContactFamily
from .grids import linspace
from .linalg import solve
from .ring import Propagator

__all__ = ["SupportSolution", "solve_support"]


@dataclass(frozen=True, eq=False)
class SupportSolution:
    """Mode coordinates of the support regions and the contact-family coordinates.

    Attributes
    ----------
    boundaries : ndarray
        Region boundaries θ_L, switches…, π [rad].
    kinds : tuple of str
        Region kind of each interval between boundaries.
    Y : ndarray (n + 1, 6)
        Dimensionless states at the boundaries (at a switch, from the region it starts).
    c : ndarray (3,)
        Coordinates in the contact family.
    x : ndarray (n, 6)
        Mode coordinates of each region (:class:`ring.Propagator`).
    ends : ndarray
        The boundaries the modes are scaled at (those solved for; ``boundaries`` may be
        replaced by polished switch angles, which moves the regions' limits only).
    system : ndarray (3 + 6 n, 3 + 6 n)
        The assembled boundary-value system G (for the switches' sensitivities).
    """

    boundaries: np.ndarray
    kinds: tuple[str, ...]
    Y: np.ndarray
    c: np.ndarray
    x: np.ndarray
    ends: np.ndarray
    system: np.ndarray

    def _regions(self, theta: np.ndarray) -> list[tuple[int, np.ndarray | slice]]:
        """(region, indices into θ) of each region holding some θ ∈ [θ_L, π]."""
        if theta.size > 1 and (theta[1:] >= theta[:-1]).all():  # a scan's grid: slices
            cuts = [0, *np.searchsorted(theta, self.boundaries[1:-1]).tolist(), theta.size]
            spans = zip(cuts[:-1], cuts[1:], strict=True)
            return [(k, slice(i, j)) for k, (i, j) in enumerate(spans) if j > i]
        idx = self.region_index(theta)
        if idx.size and idx[0] == idx[-1] and (idx == idx[0]).all():
            return [(int(idx[0]), slice(None))]
        return [(int(k), np.flatnonzero(idx == k)) for k in np.unique(idx)]

    def region_index(self, theta: np.ndarray) -> np.ndarray:
        """The region holding each θ: k for boundaries[k] ≤ θ < boundaries[k + 1], the
        first below θ_L and the last at π (one search among the switches: the same as
        searching all boundaries and clipping, without np.clip's wrappers)."""
        return np.searchsorted(self.boundaries[1:-1], theta, side="right")

    def scan_w(
        self, lo: float, hi: float, n: int, props: dict[str, Propagator]
    ) -> tuple[np.ndarray, np.ndarray]:
        """θ = linspace(lo, hi, n) and w there, remembered: the sign scans of the switch
        iteration and the regions' checks scan the same solution on the same grid."""
        key = (lo, hi, n)
        memo = self.__dict__.setdefault("_scans", {})  # not a field: frozen, compared by id
        if key not in memo:
            t = linspace(lo, hi, n)
            w = self._scan(t, props)
            t.flags.writeable = w.flags.writeable = False
            memo[key] = (t, w)
        return memo[key]

    def with_boundaries(self, boundaries: np.ndarray) -> SupportSolution:
        """The same solution with its region boundaries moved (polished switches), keeping
        the remembered scans whose grids have no point in [old, new) of any boundary (each
        point is then cut into the same region, :meth:`_regions`, so its w is the same)."""
        new = dataclasses.replace(self, boundaries=boundaries)
        lo, hi = np.minimum(self.boundaries, boundaries), np.maximum(self.boundaries, boundaries)
        for key, (t, w) in self.__dict__.get("_scans", {}).items():
            if np.array_equal(np.searchsorted(t, lo), np.searchsorted(t, hi)):
                new.__dict__.setdefault("_scans", {})[key] = (t, w)
        return new

    def _scan(self, t: np.ndarray, props: dict[str, Propagator]) -> np.ndarray:
        """:meth:`evaluate_w` on a uniform grid t (a linspace), each region's points as a
        progression (:meth:`Propagator.w_on_grid`: a table of exponentials shared by the
        scans instead of one exponential per point and mode)."""
        step = float(t[1] - t[0]) if t.size > 1 else 0.0
        out = np.empty(t.size)
        for k, sel in self._regions(t):
            a, b = self.ends[k], self.ends[k + 1]
            out[sel] = props[self.kinds[k]].w_on_grid(t[sel] - a, step, b - a, self.x[k])
        return out

    def evaluate_w(self, theta: np.ndarray, props: dict[str, Propagator]) -> np.ndarray:
        """Dimensionless w at θ ∈ [θ_L, π] (for sign scans)."""
        theta = np.asarray(theta, dtype=float)
        out = np.empty(theta.size)
        for k, sel in self._regions(theta):
            a, b = self.ends[k], self.ends[k + 1]
            out[sel] = props[self.kinds[k]].w(theta[sel] - a, b - a, self.x[k])
        return out

    def evaluate(
        self, theta: np.ndarray, props: dict[str, Propagator], step: float | None = None
    ) -> np.ndarray:
        """Dimensionless states (6, n) at θ ∈ [θ_L, π] (exact); ``step``: θ increasing and
        mostly on the lattice k·step (:meth:`Propagator.states_on_lattice`)."""
        theta = np.asarray(theta, dtype=float)
        out = np.empty((6, theta.size))
        for k, sel in self._regions(theta):
            a, b = self.ends[k], self.ends[k + 1]
            prop = props[self.kinds[k]]
            if step is None:
                out[:, sel] = prop.states(theta[sel] - a, b - a, self.x[k])
            else:
                out[:, sel] = prop.states_on_lattice(theta[sel], a, b, self.x[k], step)
        return out


def solve_support(
    family: ContactFamily,
    props: dict[str, Propagator],
    switches: list[float] | np.ndarray,
    first_kind: str,
) -> SupportSolution:
    """Solve the global linear BVP for given switch angles (sign changes of u_r − u_r0).

    Parameters
    ----------
    family : ContactFamily
        Admissible states at θ_L from the contact region.
    props : dict
        Propagator of each region kind ("compression", "tension").
    switches : sequence of float
        Region boundaries strictly inside (θ_L, π) [rad], increasing.
    first_kind : str
        Kind of the region starting at θ_L; kinds alternate at each switch.
    """
    # the few boundaries as Python floats (numpy calls on them cost more than the arithmetic)
    edges = [family.theta_L, *(float(x) for x in switches), math.pi]
    lengths = [b - a for a, b in zip(edges[:-1], edges[1:], strict=True)]
    if not all(length > 0.0 for length in lengths):
        raise ConvergenceError("sidewall regions: switch angles are not increasing")
    bounds = np.array(edges)
    other = {"compression": "tension", "tension": "compression"}
    kinds = [first_kind]
    for _ in range(len(lengths) - 1):
        kinds.append(other[kinds[-1]])
    n = len(kinds)
    size = 3 + 6 * n
    G = np.zeros((size, size))
    h = np.zeros(size)
    ends = [props[kind].end_states(length) for kind, length in zip(kinds, lengths, strict=True)]
    # θ_L: the first region's state belongs to the contact family (2.5.5)
    G[0:6, 0:3] = -family.edge_basis
    h[0:6] = family.edge_particular
    for k, (ya, yb) in enumerate(ends):
        col = 3 + 6 * k
        G[6 * k : 6 * k + 6, col : col + 6] = ya  # continuity at the region's start
        if k + 1 < n:
            G[6 * k + 6 : 6 * k + 12, col : col + 6] = -yb  # ... and at its end (a switch)
    last = ends[-1][1]
    G[size - 3 :, size - 6 :] = last[[1, 2, 4]]  # u = φ = V = 0 at θ = π
    try:
        sol = solve(G, h)
    except np.linalg.LinAlgError:
        raise ConvergenceError(
            "the loaded ring has no unique solution (singular system): the sidewall "
            "gives no support; make K_rT, K_rC or K_theta positive"
        ) from None
    if not np.isfinite(sol).all():
        raise ConvergenceError("the loaded ring's linear system gave non-finite values")
    x = sol[3:].reshape(n, 6)
    Y = np.array([ya @ xk for (ya, _), xk in zip(ends, x, strict=True)] + [last @ x[-1]])
    return SupportSolution(
        boundaries=bounds, kinds=tuple(kinds), Y=Y, c=sol[:3], x=x, ends=bounds, system=G
    )
