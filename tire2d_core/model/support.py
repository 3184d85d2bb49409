"""The support regions θ_L ≤ θ ≤ π and the global boundary-value problem.

Outside the contact patch the ring equations have constant coefficients in each region
(K_r = K_r^C where u_r < u_r0, K_r^T where u_r > u_r0), so the exact solution operator of a
region is exp(A τ).  The regions are tied together by multiple shooting: the unknowns are
the states at nodes θ_L = t_0 < … < t_K = π (region boundaries, plus equal sub-steps where a
region is stiff), with y(t_{k+1}) = exp(A τ_k) y(t_k).  Continuity of all six states at θ_L
and θ_S (2.5.5) is built in (the nodes are shared); symmetry at π gives u = φ = V = 0.
At θ_L the state must belong to the contact family (3 free coordinates). No step grows by
more than e⁵, so the linear system is well conditioned whatever the stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConvergenceError
from .contact import ContactFamily
from .ring import Propagator

__all__ = ["SupportSolution", "solve_support"]


@dataclass(frozen=True, eq=False)
class SupportSolution:
    """Node states of the support regions and the contact-family coordinates.

    Attributes
    ----------
    boundaries : ndarray
        Region boundaries θ_L, switches…, π [rad].
    kinds : tuple of str
        Region kind of each interval between boundaries.
    nodes : ndarray
        All shooting nodes [rad].
    node_kind : tuple of str
        Kind of the interval starting at each node (last entry: the last interval's).
    Y : ndarray (K+1, 6)
        Dimensionless states at the nodes.
    c : ndarray (3,)
        Coordinates in the contact family.
    boundary_nodes : ndarray of int
        Index into ``nodes`` of each boundary.
    """

    boundaries: np.ndarray
    kinds: tuple[str, ...]
    nodes: np.ndarray
    node_kind: tuple[str, ...]
    Y: np.ndarray
    c: np.ndarray
    boundary_nodes: np.ndarray

    def evaluate_w(self, theta: np.ndarray, props: dict[str, Propagator]) -> np.ndarray:
        """Dimensionless w at increasing θ ∈ [θ_L, π] (for sign scans)."""
        theta = np.asarray(theta, dtype=float)
        cut = np.searchsorted(theta, self.nodes[1:-1], side="right")
        parts = np.split(theta, cut)
        out = [
            props[self.node_kind[k]].apply_w(t - self.nodes[k], self.Y[k])
            for k, t in enumerate(parts)
            if t.size
        ]
        return np.concatenate(out) if out else np.zeros(0)

    def evaluate(self, theta: np.ndarray, props: dict[str, Propagator]) -> np.ndarray:
        """Dimensionless states (6, n) at θ ∈ [θ_L, π] (exact, from the left node)."""
        theta = np.asarray(theta, dtype=float)
        out = np.empty((6, theta.size))
        idx = np.clip(np.searchsorted(self.nodes, theta, side="right") - 1, 0, len(self.nodes) - 2)
        for k in np.unique(idx):
            sel = idx == k
            prop = props[self.node_kind[k]]
            out[:, sel] = prop.apply(theta[sel] - self.nodes[k], self.Y[k])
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
    theta_L = family.theta_L
    bounds = np.concatenate([[theta_L], np.asarray(switches, dtype=float), [np.pi]])
    other = {"compression": "tension", "tension": "compression"}
    kinds = []
    kind = first_kind
    for _ in range(len(bounds) - 1):
        kinds.append(kind)
        kind = other[kind]
    nodes = [theta_L]
    node_kind: list[str] = []
    mats: list[np.ndarray] = []
    boundary_nodes = [0]
    for i, kind in enumerate(kinds):
        length = bounds[i + 1] - bounds[i]
        if not length > 0.0:
            raise ConvergenceError("sidewall regions: switch angles are not increasing")
        prop = props[kind]
        n = prop.pieces(length)
        step = prop.matrix(length / n)
        for j in range(n):
            nodes.append(bounds[i] + length * (j + 1) / n if j < n - 1 else bounds[i + 1])
            node_kind.append(kind)
            mats.append(step)
        boundary_nodes.append(len(nodes) - 1)
    node_kind.append(kinds[-1])
    K = len(mats)
    size = 3 + 6 * (K + 1)
    G = np.zeros((size, size))
    h = np.zeros(size)
    eye = np.eye(6)
    G[0:6, 0:3] = -family.edge_basis
    G[0:6, 3:9] = eye
    h[0:6] = family.edge_particular
    for k, phi in enumerate(mats):
        r = 6 + 6 * k
        G[r : r + 6, 3 + 6 * k : 9 + 6 * k] = -phi
        G[r : r + 6, 9 + 6 * k : 15 + 6 * k] = eye
    last = 3 + 6 * K
    for r, comp in zip(range(size - 3, size), (1, 2, 4), strict=True):  # u = φ = V = 0, θ = π
        G[r, last + comp] = 1.0
    try:
        x = np.linalg.solve(G, h)
    except np.linalg.LinAlgError:
        raise ConvergenceError(
            "the loaded ring has no unique solution (singular system): the sidewall "
            "gives no support; make K_rT, K_rC or K_theta positive"
        ) from None
    if not np.all(np.isfinite(x)):
        raise ConvergenceError("the loaded ring's linear system gave non-finite values")
    return SupportSolution(
        boundaries=bounds,
        kinds=tuple(kinds),
        nodes=np.asarray(nodes),
        node_kind=tuple(node_kind),
        Y=x[3:].reshape(K + 1, 6),
        c=x[:3],
        boundary_nodes=np.asarray(boundary_nodes),
    )
