"""Geometrically exact shear-deformable beam elements (planar, large rotations).

Two-node elements with linear interpolation of position and section angle ψ, integrated at
the mid-point (one point: no shear locking), total Lagrangian about the stress-free
reference polygon.  With x′ = (x_j − x_i)/L0, its unit direction τ (angle β) and the
mid-point section angle ψm, the strains are exact for any rotation:

    ε = |x′| − 1 (stretch of the centre line),  γ = β − ψm (shear angle between the
    centre line and the section normal),  κ = (ψ_j − ψ_i − (Θ_j − Θ_i))/L0,

N = EA ε along the centre line, Q = GA γ across it, M = EI κ.  The thesis's resultants
(notes §2) are N, V = −Q and M: linearized about a circle, ε = (u′ + w)/R,
−γ = (w′ − u + Rφ)/R, κ = φ′/R, i.e. its (2.2.18)/(2.2.20).  Geometric nonlinearity off
("linear") uses the tangent at the reference, f = K0 u: exactly that small-displacement ring.

Why these strain measures and not Reissner's (t·x′ − 1, n·x′, normal force along the
section normal): with those, rotating a section against its centre line under a tension
N > GA lowers the energy, so the inflated belt (N ≈ R b P = 12 kN against GA = 800 N for
the 2 bar tire) would be unstable, an artefact of the material law.  The belt's tension is
carried by its cords, along the centre line; with N along τ the inflated ring is stable
and both laws agree to first order (docs/fe.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .mesh import RingMesh

__all__ = ["BEAM_LAWS", "ElementState", "beam_forces"]


@dataclass(frozen=True, eq=False)
class ElementState:
    """Mid-point resultants of every element: N, Q (= −V), M [N, N, N·m]."""

    N: np.ndarray
    Q: np.ndarray
    M: np.ndarray


#: Finite-strain laws of the belt section (docs/fe.md, "The belt's finite-shear law").
BEAM_LAWS = ("centre-line", "reissner")


def beam_forces(
    mesh: RingMesh,
    u: np.ndarray,
    EA: float,
    GA: float,
    EI: float,
    *,
    tangent: bool = True,
    law: str = "centre-line",
) -> tuple[np.ndarray, np.ndarray | None, ElementState]:
    """Internal nodal forces of the elements (and their 6×6 tangents) at displacement ``u``.

    ``law="centre-line"`` (default): N along the centre line, as above.  ``law="reissner"``:
    Reissner's measures Γ1 = t·x′ − 1, Γ2 = n·x′ (normal force along the section normal);
    the same linearization, different at finite shear (offered to show that sensitivity).

    Returns ``(f_e, K_e, state)`` with f_e of shape (n, 6) [N, N, N·m] per element in the
    dof order of :attr:`RingMesh.dofs`, K_e of shape (n, 6, 6) (None if not asked for).
    """
    if law not in BEAM_LAWS:
        raise InputError(f"law = {law!r}; choose one of {BEAM_LAWS}")
    L0 = mesh.L0
    ue = u[mesh.dofs]  # (n, 6)
    X = mesh.X
    th = mesh.theta
    xi = X[:-1] + ue[:, 0:2]
    xj = X[1:] + ue[:, 3:5]
    a = (xj - xi) / L0  # x′
    pm = 0.5 * (th[:-1] + ue[:, 2] + th[1:] + ue[:, 5])
    c, s = np.cos(pm), np.sin(pm)
    kap = (ue[:, 5] - ue[:, 2]) / L0
    ne = len(kap)
    B = np.zeros((ne, 3, 6))
    B[:, 2, 2] = -1.0 / L0
    B[:, 2, 5] = 1.0 / L0
    if law == "centre-line":
        la = np.hypot(a[:, 0], a[:, 1])
        tau = a / la[:, None]
        nu = np.column_stack([-tau[:, 1], tau[:, 0]])
        gam = np.arctan2(c * tau[:, 1] - s * tau[:, 0], c * tau[:, 0] + s * tau[:, 1])
        N, Q = EA * (la - 1.0), GA * gam
        B[:, 0, 0:2] = -tau / L0
        B[:, 0, 3:5] = tau / L0
        gb = nu / (la[:, None] * L0)
        B[:, 1, 0:2] = -gb
        B[:, 1, 3:5] = gb
        B[:, 1, 2] = B[:, 1, 5] = -0.5
    else:
        t = np.column_stack([c, s])
        nn = np.column_stack([-s, c])
        ta = np.einsum("ij,ij->i", t, a)
        na = np.einsum("ij,ij->i", nn, a)
        N, Q = EA * (ta - 1.0), GA * na
        B[:, 0, 0:2] = -t / L0
        B[:, 0, 3:5] = t / L0
        B[:, 0, 2] = B[:, 0, 5] = 0.5 * na
        B[:, 1, 0:2] = -nn / L0
        B[:, 1, 3:5] = nn / L0
        B[:, 1, 2] = B[:, 1, 5] = -0.5 * ta
    M = EI * kap
    S = np.column_stack([N, Q, M])
    f = L0 * np.einsum("eki,ek->ei", B, S)
    K = None
    if tangent:
        C = np.array([EA, GA, EI])
        K = L0 * np.einsum("eki,k,ekj->eij", B, C, B)
        if law == "centre-line":
            # geometric part: N ∂²|a|/∂a² + Q ∂²β/∂a², with δa = δ(x_j − x_i)/L0
            nn2 = np.einsum("ei,ej->eij", nu, nu)
            tn = np.einsum("ei,ej->eij", tau, nu)
            G = (
                (N / la)[:, None, None] * nn2
                - (Q / la**2)[:, None, None] * (tn + tn.transpose(0, 2, 1))
            ) / L0
            K[:, 0:2, 0:2] += G
            K[:, 3:5, 3:5] += G
            K[:, 0:2, 3:5] -= G
            K[:, 3:5, 0:2] -= G
        else:
            # geometric part: N ∂²Γ1 + Q ∂²Γ2 (cross terms x′–ψm and ψm–ψm)
            g = N[:, None] * nn - Q[:, None] * t
            h = -(N * ta + Q * na) * 0.25 * L0
            for ix, sign in ((slice(0, 2), -0.5), (slice(3, 5), 0.5)):
                for ip in (2, 5):
                    K[:, ix, ip] += sign * g
                    K[:, ip, ix] += sign * g
            for ip in (2, 5):
                for jp in (2, 5):
                    K[:, ip, jp] += h
    return f, K, ElementState(N=N, Q=Q, M=M)
