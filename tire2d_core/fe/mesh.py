"""The half ring mesh: nodes on the symmetric half of the belt, 0 ≤ Θ ≤ π.

Θ is the reference angle from the centre of contact (bottom), counter-clockwise; the wheel
(rim) centre is the origin, x horizontal along the ground, y vertical, up (the frame of
:class:`tire2d_core.Fields`).  A node at Θ sits at r (sinΘ, −cosΘ); its cross-section
frame has the tangent (cosΘ, sinΘ) = e_θ.  Elements are the straight chords between
neighbouring nodes (a regular polygon), which converges to the circle at O(h²).

Degrees of freedom per node: x, y and the section angle ψ (ψ = Θ in the reference, so the
section rotation is φ = ψ − Θ, counter-clockwise, as the thesis's φ).  Symmetry at Θ = 0
and Θ = π fixes x and the rotation there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["DEFAULT_ELEMENTS", "RingMesh", "ring_mesh"]

#: Elements on the half ring by default (0.5° each).
DEFAULT_ELEMENTS = 360


@dataclass(frozen=True, eq=False)
class RingMesh:
    """Reference geometry of the half ring.

    Attributes
    ----------
    n_elements : int
        Elements on the half ring (the full ring has twice as many).
    r_ref : float
        Radius of the stress-free reference ring (nodes lie on it) [m].
    theta : ndarray
        Reference angle of each node [rad], 0 … π.
    X : ndarray, shape (n + 1, 2)
        Reference node positions [m].
    L0 : float
        Reference element (chord) length [m].
    weight : ndarray
        Tributary reference angle of each node [rad] (Δ, and Δ/2 at the two symmetry nodes);
        nodal springs and contact pressures use it.
    dofs : ndarray, shape (n, 6)
        Global dof numbers of each element [x_i, y_i, ψ_i, x_j, y_j, ψ_j].
    fixed : ndarray
        Dofs fixed by symmetry (x and ψ at Θ = 0 and Θ = π).
    """

    n_elements: int
    r_ref: float
    theta: np.ndarray
    X: np.ndarray
    L0: float
    weight: np.ndarray
    dofs: np.ndarray
    fixed: np.ndarray

    @property
    def n_nodes(self) -> int:
        return self.n_elements + 1

    @property
    def n_dofs(self) -> int:
        return 3 * self.n_nodes

    @property
    def delta(self) -> float:
        """Angle subtended by one element [rad]."""
        return np.pi / self.n_elements


def ring_mesh(r_ref: float, n_elements: int) -> RingMesh:
    """The half ring of radius ``r_ref`` [m] in ``n_elements`` equal chords."""
    n = int(n_elements)
    theta = np.linspace(0.0, np.pi, n + 1)
    X = np.column_stack([r_ref * np.sin(theta), -r_ref * np.cos(theta)])
    X[0, 0] = X[-1, 0] = 0.0  # exactly on the symmetry line
    delta = np.pi / n
    weight = np.full(n + 1, delta)
    weight[[0, -1]] = 0.5 * delta
    dofs = 3 * np.arange(n)[:, None] + np.arange(6)[None, :]
    last = 3 * n
    fixed = np.array([0, 2, last, last + 2])
    for a in (theta, X, weight, dofs, fixed):
        a.flags.writeable = False
    return RingMesh(
        n_elements=n,
        r_ref=float(r_ref),
        theta=theta,
        X=X,
        L0=2.0 * r_ref * np.sin(0.5 * delta),
        weight=weight,
        dofs=dofs,
        fixed=fixed,
    )
