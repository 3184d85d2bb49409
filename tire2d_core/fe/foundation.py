"""Sidewall springs and inflation pressure on the belt, at large displacement.

**Sidewall** (notes §3 law, per unit length of the inflated ring r_inf): nodal springs
between the fixed rim centre (the origin) and each belt node.  A node with reference angle
Θ is at polar radius r and polar angle ϑ (from the bottom, counter-clockwise) now:

* radial spring, along the current line from the rim centre to the node:
  f_r = −[F_p + K_r (r − r_inf)], K_r = K_r^T where r > r_inf, K_r^C where r < r_inf
  (the bilinear law about the inflated radius, continuous at r_inf);
* circumferential spring, along the current e_θ(ϑ): f_θ = −K_θ r_inf (ϑ − Θ), i.e.
  K_θ times the circumferential displacement of the node measured as arc length on the
  inflated circle.

Both act on a node with its tributary length r_inf·weight (r_ref·weight when linear:
lengths of the reference ring, as in the thesis's linear equations); at small displacement they are
q_r = P − F_p/b − K_r(u_r − u_r0)/b and q_θ = −K_θ u_θ/b of the thesis.  With geometric
nonlinearity off the same springs act along the reference e_r(Θ), e_θ(Θ) on the
displacement components (w, u).  With ``sidewall="membrane"`` the radial law
F_p + K_r (r − r_inf) is replaced by the membrane's pull (``radial``, :mod:`.membrane`), along
the same line and with the same tangent structure.

**Pressure** P: a follower load on each deformed element chord, P b times the chord length
along its outward normal (exact for straight elements), half to each node.  With geometric
nonlinearity off it is the dead load on the reference chords (the thesis's linear model,
in which P enters the loaded solution only through the inflated radius, notes §6).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .mesh import RingMesh

__all__ = ["spring_forces", "pressure_forces", "radial_stiffness"]

_J = np.array([[0.0, 1.0], [-1.0, 0.0]])  # d ↦ outward normal (d_y, −d_x)


def radial_stiffness(stretch: np.ndarray, K_rT: float, K_rC: float) -> np.ndarray:
    """Bilinear radial stiffness per node: K_r^T where stretch > 0, K_r^C where < 0 and
    their mean at exactly 0 (only the tangent uses that value; the force is continuous)."""
    return np.where(stretch > 0.0, K_rT, np.where(stretch < 0.0, K_rC, 0.5 * (K_rT + K_rC)))


def _radial(stretch, F_p, K_rT, K_rC, radial):
    """Inward radial pull per unit length [N/m] and its derivative [Pa] per node."""
    if radial is not None:
        return radial(stretch)
    K_r = radial_stiffness(stretch, K_rT, K_rC)
    return F_p + K_r * stretch, K_r


def spring_forces(
    mesh: RingMesh,
    u: np.ndarray,
    *,
    r_inf: float,
    F_p: float,
    K_rT: float,
    K_rC: float,
    K_theta: float,
    linear: bool,
    radial: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """External sidewall forces on the nodes and d(force)/d(position).

    ``radial`` replaces the bilinear radial law (F_p, K_rT, K_rC then unused): a function of
    the stretch r − r_inf [m] returning the inward pull per unit length [N/m] and its
    derivative [Pa] (the membrane sidewall, :meth:`MembraneSidewall.pull`).

    Returns ``(f, dfdx, stretch)``: f of shape (n + 1, 2) [N], dfdx of shape (n + 1, 2, 2)
    [N/m], and the radial stretch r − r_inf per node [m].
    """
    th = mesh.theta
    # tributary length [m]: of the inflated ring, or of the reference ring when linear
    wgt = mesh.weight * (mesh.r_ref if linear else r_inf)
    ux = u[0::3]
    uy = u[1::3]
    if linear:
        er = np.column_stack([np.sin(th), -np.cos(th)])
        et = np.column_stack([np.cos(th), np.sin(th)])
        disp = np.column_stack([ux, uy])
        stretch = mesh.r_ref + np.einsum("ij,ij->i", disp, er) - r_inf
        s = np.einsum("ij,ij->i", disp, et)
        fr, K_r = _radial(stretch, F_p, K_rT, K_rC, radial)
        f = -wgt[:, None] * (fr[:, None] * er + (K_theta * s)[:, None] * et)
        dfdx = -wgt[:, None, None] * (
            K_r[:, None, None] * np.einsum("ni,nj->nij", er, er)
            + K_theta * np.einsum("ni,nj->nij", et, et)
        )
        return f, dfdx, stretch
    x = mesh.X + np.column_stack([ux, uy])
    r = np.hypot(x[:, 0], x[:, 1])
    er = x / r[:, None]
    et = np.column_stack([-er[:, 1], er[:, 0]])  # e_θ = (cos ϑ, sin ϑ)
    vartheta = np.arctan2(x[:, 0], -x[:, 1])
    dth = np.angle(np.exp(1j * (vartheta - th)))  # ϑ − Θ wrapped to (−π, π]
    stretch = r - r_inf
    fr, K_r = _radial(stretch, F_p, K_rT, K_rC, radial)
    ft = K_theta * r_inf * dth
    f = -wgt[:, None] * (fr[:, None] * er + ft[:, None] * et)
    eet = np.einsum("ni,nj->nij", et, et)
    ere = np.einsum("ni,nj->nij", er, er)
    ret = np.einsum("ni,nj->nij", er, et)
    dfdx = -wgt[:, None, None] * (
        K_r[:, None, None] * ere
        + (fr / r)[:, None, None] * eet
        + (K_theta * r_inf / r)[:, None, None] * eet
        - (ft / r)[:, None, None] * ret
    )
    return f, dfdx, stretch


def pressure_forces(
    mesh: RingMesh, u: np.ndarray, *, P: float, b: float, linear: bool
) -> tuple[np.ndarray, np.ndarray | None]:
    """Pressure forces per element on (x_i, y_i, x_j, y_j) [N], shape (n, 4), and their
    derivative with respect to those positions, shape (n, 4, 4) (None when linear: dead)."""
    X = mesh.X
    if linear:
        d = X[1:] - X[:-1]
    else:
        x = X + np.column_stack([u[0::3], u[1::3]])
        d = x[1:] - x[:-1]
    half = 0.5 * P * b * d @ _J.T  # (n, 2): force on each end node
    f = np.concatenate([half, half], axis=1)
    if linear:
        return f, None
    Jh = 0.5 * P * b * _J
    blk = np.block([[-Jh, Jh], [-Jh, Jh]])  # d f/d(x_i, x_j) for both nodes
    return f, np.broadcast_to(blk, (len(d), 4, 4))
