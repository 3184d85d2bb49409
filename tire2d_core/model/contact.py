"""The contact region 0 ≤ θ ≤ θ_L: the exact (m → ∞) solution.

The thesis expands the ground pressure in a cosine series and matches a Taylor series of
the contact condition (2.5.6) at θ = 0; its m → ∞ limit is the solution whose belt is
exactly flat on the patch and whose six states are all continuous at θ_L (model notes §4).
Here that limit is computed directly. On the patch the vertical displacement is prescribed,

    v = u sinθ − w cosθ = g(θ) = D − ρ(1 − cosθ),      ρ = R + u_r0            (2.5.6)

so write the belt displacement with the free horizontal component h = w sinθ + u cosθ,
and the belt forces in Cartesian components X = N cosθ + V sinθ, Y = N sinθ − V cosθ.
Differentiating (2.5.6) once gives an algebraic equation for Y (no pressure), the horizontal
force balance X′ = R K_θ u cosθ + R K_r w sinθ contains no pressure, and the vertical one,
Y′ = R K_θ u sinθ − R K_r w cosθ − R b p, gives the pressure.  What is left is a regular
4-state ODE in z = (h, φ, M, X), well conditioned, solved by Chebyshev collocation.  No
pressure coefficients appear, so nothing is ill-conditioned.

Symmetry at θ = 0 gives h = φ = 0 (u = V = 0 follow); M(0), X(0) = N(0) and D stay free: the
solutions form a 3-parameter family, represented by an orthonormal basis of the null space
of the collocation equations and a particular solution for ρ = 1 (dimensionless, ρ in units
of the ring radius).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
from scipy.linalg import lapack

from ..errors import ConvergenceError
from . import chebyshev as cheb
from .linalg import orthonormal, solve
from .ring import RingCoefficients

__all__ = ["ContactFamily", "exact_contact_family", "exact_contact_families", "contact_states"]

#: Relative size of the last Chebyshev coefficients accepted as converged.
CHEB_TOL = 1e-13
CHEB_DEGREES = (14, 20, 32, 56, 100, 180, 320)


@dataclass(frozen=True, eq=False)
class ContactFamily:
    """Solutions on the contact region satisfying symmetry and the contact condition.

    Every solution is ``x = x_p + basis @ c`` (c ∈ R³), with ``x_p`` the solution for ρ = 1.
    ``edge`` maps x to the dimensionless state at θ_L.

    Attributes
    ----------
    theta_L : float
        Contact half-angle [rad].
    edge_particular : ndarray (6,)
        Dimensionless state at θ_L of the particular solution.
    edge_basis : ndarray (6, 3)
        Dimensionless states at θ_L of the homogeneous basis.
    deflection_particular : float
        D/R of the particular solution.
    deflection_basis : ndarray (3,)
        D/R of the basis solutions.
    load_particular : float
        ∫₀^θ_L p̂ dθ of the particular solution.
    load_basis : ndarray (3,)
        ∫₀^θ_L p̂ dθ of the basis solutions.
    """

    theta_L: float
    edge_particular: np.ndarray
    edge_basis: np.ndarray
    deflection_particular: float
    deflection_basis: np.ndarray
    load_particular: float
    load_basis: np.ndarray
    _coef: RingCoefficients
    _n: int
    _x_p: np.ndarray
    _null: np.ndarray
    _p_nodes: np.ndarray

    def combine(self, c: np.ndarray) -> np.ndarray:
        """Unknown vector (z at nodes, D̂) of the solution with coordinates c."""
        return self._x_p + self._null @ c

    def states(self, theta: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Dimensionless states (6, n) and pressure p̂ (n,) at θ ∈ [0, θ_L]."""
        theta = np.asarray(theta, dtype=float)
        interp = cheb.interp_matrix(self._n, 0.0, self.theta_L, theta)
        z, D = self.reduced(interp, c)
        return contact_states(self._coef, theta, z, D, 1.0)

    def reduced(self, interp: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, float]:
        """The reduced states z = (h, φ, M, X) (4, n) at the points of a Chebyshev
        interpolation matrix on [0, θ_L] of this family's degree, and D̂, of the solution
        with coordinates c (with :func:`contact_states`, the states there)."""
        x = self.combine(c)
        return x[:-1].reshape(4, self._n + 1) @ interp.T, float(x[-1])

    @staticmethod
    def reduced_many(
        families: Sequence[ContactFamily],
        cs: Sequence[np.ndarray],
        interp: np.ndarray,
        counts: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`reduced` of many families of one degree at once: family j with
        coordinates ``cs[j]`` at ``counts[j]`` consecutive rows of ``interp``; z (4, rows)
        and D̂ at each row."""
        n = families[0]._n
        x = np.array([f._x_p for f in families]) + np.einsum(
            "jlk,jk->jl", np.array([f._null for f in families]), np.array(cs)
        )
        owner = np.repeat(np.arange(len(families)), counts)
        # family by family: one small product each is half the time of gathering every
        # row's nodes for one einsum (a curve's 40 patches, 120 points each, degree 14:
        # 147 against 274 µs)
        z = np.empty((4, owner.size))
        at = 0
        for j, m in enumerate(np.asarray(counts).tolist()):
            z[:, at : at + m] = x[j, :-1].reshape(4, n + 1) @ interp[at : at + m].T
            at += m
        return z, x[owner, -1]

    @property
    def degree(self) -> int:
        """Degree of the Chebyshev interpolant on the patch."""
        return self._n

    def residual_tail(self) -> float:
        """Relative size of the last Chebyshev coefficients of the states and of the
        pressure (resolution check)."""
        return max(
            _tail(self._n, np.column_stack([self._x_p, self._null])), _pressure_tail(self._p_nodes)
        )


def contact_states(
    coef: RingCoefficients, theta: np.ndarray, z: np.ndarray, D: float, rho: float
) -> tuple[np.ndarray, np.ndarray]:
    """All six dimensionless states and p̂ from z = (h, φ, M, X) on the contact region.

    ``D`` is the dimensionless deflection, ``rho`` the dimensionless curvature radius of
    the prescribed flat (ρ/R). Linear in (z, D, rho) jointly.
    """
    h, phi, M, X = z
    s, c = np.sin(theta), np.cos(theta)
    a, sh, e = coef.a, coef.s, coef.e
    kt, kr = coef.k_theta, coef.k_rC
    g = D - rho * (1.0 - c)  # (2.5.6)
    gp = -rho * s
    gpp = -rho * c
    w = -g * c + h * s
    u = g * s + h * c
    den = a * s * s + sh * c * c
    num = gp - phi * c - (a - sh) * s * c * X
    Y = num / den
    N = X * c + Y * s
    V = X * s - Y * c
    dphi = e * M
    dX = kt * u * c + kr * w * s
    dnum = gpp - dphi * c + phi * s - (a - sh) * (dX * s * c + X * (c * c - s * s))
    dden = 2.0 * (a - sh) * s * c
    dY = (dnum - Y * dden) / den
    p = kt * u * s - kr * w * c - dY
    return np.array([w, u, phi, N, V, M]), p


def _rows(coef: RingCoefficients, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """z′ = B z + G_g g + G_gp g′ at each θ: returns B (k,4,4), G_g (k,4), G_gp (k,4)."""
    s, c = np.sin(theta), np.cos(theta)
    a, sh, e = coef.a, coef.s, coef.e
    kt, kr = coef.k_theta, coef.k_rC
    den = a * s * s + sh * c * c
    y_phi = -c / den
    y_x = -(a - sh) * s * c / den
    y_g = 1.0 / den
    B = np.zeros((*theta.shape, 4, 4))
    Gg = np.zeros((*theta.shape, 4))
    Ggp = np.zeros((*theta.shape, 4))
    # h′ = −R φ sinθ + R V sinθ/GA + R N cosθ/EA, with N, V from X and Y
    B[..., 0, 1] = -s + y_phi * s * c * (a - sh)
    B[..., 0, 3] = sh * s * s + a * c * c + y_x * s * c * (a - sh)
    Ggp[..., 0] = y_g * s * c * (a - sh)
    # φ′ = R M/EI
    B[..., 1, 2] = e
    # M′ = R V
    B[..., 2, 1] = -y_phi * c
    B[..., 2, 3] = s - y_x * c
    Ggp[..., 2] = -y_g * c
    # X′ = R K_θ u cosθ + R K_r w sinθ
    B[..., 3, 0] = kt * c * c + kr * s * s
    Gg[..., 3] = s * c * (kt - kr)
    return B, Gg, Ggp


def _pressure_tail(p: np.ndarray) -> float:
    """Last Chebyshev coefficients of the pressure of each column, relative to the
    largest pressure of all columns."""
    scale = float(np.abs(p).max())
    if scale == 0.0:
        return 0.0
    return float(np.abs(cheb.last_coefficients(p)).max()) / scale


def _tail(n: int, x: np.ndarray) -> float:
    """Size of the last two Chebyshev coefficients of the z components, relative to each
    component's largest value, with round-off (1e-14 of the largest component) forgiven."""
    z = x[:-1].reshape(4, n + 1, -1)
    scale = np.abs(z).max(axis=(1, 2))
    a = cheb.last_coefficients(z.transpose(1, 0, 2).reshape(n + 1, -1)).reshape(2, 4, -1)
    tail = np.abs(a).max(axis=(0, 2))
    tail = np.maximum(tail - 1e-14 * scale.max(), 0.0)
    ok = scale > 0.0
    return float(np.max(tail[ok] / scale[ok])) if ok.any() else 0.0


@lru_cache(maxsize=16)
def _layout(n: int) -> tuple[np.ndarray, ...]:
    """Index arrays of the collocation matrix for degree n."""
    m = n + 1
    base = np.arange(4)[:, None] * m + np.arange(m)[None, :]  # (4, m)
    ii, kk = np.broadcast_arrays(base[:, None, :], base[None, :, :])  # (4, 4, m)
    keep = (np.arange(4)[:, None] * m + np.arange(1, m)[None, :]).ravel()  # θ_1..θ_n
    free = np.array([2 * m, 3 * m, 4 * m])  # M(0), X(0), D
    rest = np.setdiff1d(np.arange(4 * m + 1), free)
    return ii, kk, keep, free, rest


def _family(coef: RingCoefficients, theta_L: float, n: int, stiff: bool) -> ContactFamily:
    theta = cheb.points(n, 0.0, theta_L)
    B, Gg, Ggp = _rows(coef, theta)
    m = n + 1
    s, c = np.sin(theta), np.cos(theta)
    # z′ − B z − G_g D = −G_g (1 − cosθ) − G_gp sinθ at every node  (g = D − (1 − cosθ))
    ii, kk, keep, free, rest = _layout(n)
    op = _kron_unit(n) * (2.0 / theta_L)
    op[ii, kk] -= B.transpose(1, 2, 0)
    k = 4 * n + 2
    rows = np.zeros((k, 4 * m + 1))
    rows[: 4 * n, : 4 * m] = op[keep]
    rows[: 4 * n, -1] = -Gg.T.ravel()[keep]
    rhs = np.zeros(k)
    rhs[: 4 * n] = (-Gg * (1.0 - c)[:, None] - Ggp * s[:, None]).T.ravel()[keep]
    rows[4 * n, 0] = 1.0  # h(0) = 0   (u(0) = 0)
    rows[4 * n + 1, m] = 1.0  # φ(0) = 0
    if stiff:
        x_p, null = _null_space_lu(rows, rhs)
    else:
        # initial-value form: M(0), X(0) and D free (cheaper; the patch is not stiff)
        try:
            sol = solve(rows[:, rest], np.column_stack([rhs, -rows[:, free]]))
        except np.linalg.LinAlgError:
            raise ConvergenceError("contact region: collocation equations are singular") from None
        x_p = np.zeros(4 * m + 1)
        x_p[rest] = sol[:, 0]
        basis = np.zeros((4 * m + 1, 3))
        basis[rest] = sol[:, 1:]
        basis[free, [0, 1, 2]] = 1.0
        null = orthonormal(basis)
    cols = np.column_stack([x_p, null])
    zall = cols[:-1].reshape(4, m, 4)  # (component, node, column)
    rho = np.array([1.0, 0.0, 0.0, 0.0])
    # the last node is θ_L itself (points' last is a + (b − a)·1.0): the edge states are
    # the nodes' last row
    states, p = contact_states(coef, theta[:, None], zall, cols[-1][None, :], rho[None, :])
    edge = states[:, -1, :]
    loads = cheb.cc_weights(n, 0.0, theta_L) @ p
    return _make_family(coef, theta_L, n, x_p, null, edge, loads, p)


def _make_family(
    coef: RingCoefficients,
    theta_L: float,
    n: int,
    x_p: np.ndarray,
    null: np.ndarray,
    edge: np.ndarray,
    loads: np.ndarray,
    p: np.ndarray,
) -> ContactFamily:
    """A ContactFamily from its particular solution (column 0) and null-space basis."""
    return ContactFamily(
        theta_L=float(theta_L),
        edge_particular=edge[:, 0].copy(),
        edge_basis=edge[:, 1:].copy(),
        deflection_particular=float(x_p[-1]),
        deflection_basis=null[-1].copy(),
        load_particular=float(loads[0]),
        load_basis=loads[1:].copy(),
        _coef=coef,
        _n=n,
        _x_p=x_p,
        _null=null,
        _p_nodes=p,
    )


def _null_space_lu(rows: np.ndarray, rhs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Minimal-norm solution of rows x = rhs and an orthonormal basis of the null space of
    rows (k × (k+3)), from an LU factorization of rows^T with partial pivoting.

    rows^T = P L U with L = [L1; L2] unit lower trapezoidal: rows x = 0 exactly when
    L^T P^T x = 0, so the null space is P [−L1^{-T} L2^T; I] (|L| ≤ 1 by pivoting, the free
    unknowns being those the pivoting leaves, i.e. the best determined ones are eliminated).
    A fifth of the work of a complete QR, and as robust when the modes grow strongly over
    the patch (the initial-value form is not: its free unknowns are fixed at θ = 0).
    """
    k, size = rows.shape
    lu, piv, info = lapack.dgetrf(rows.T)
    diag = np.abs(np.diag(lu[:k]))
    if info < 0 or diag.min() <= 1e-14 * diag.max():
        raise ConvergenceError("contact region: collocation equations are singular")
    perm = np.arange(size)
    for i, j in enumerate(piv):  # the row interchanges of rows^T, in order
        perm[i], perm[j] = perm[j], perm[i]
    top = lu[:k]
    v = np.zeros((size, 4))
    # particular: U^T w = rhs, L1^T v1 = w;  null space: L1^T v1 = −L2^T, v2 = I
    w = scipy.linalg.solve_triangular(top, rhs, trans="T", lower=False)
    v[:k] = scipy.linalg.solve_triangular(
        top, np.column_stack([w, -lu[k:].T]), trans="T", lower=True, unit_diagonal=True
    )
    v[k:, 1:] = np.eye(size - k)
    x = np.empty_like(v)
    x[perm] = v
    null = orthonormal(x[:, 1:])
    x_p = x[:, 0] - null @ (null.T @ x[:, 0])
    return x_p, null


@lru_cache(maxsize=16)
def _kron_unit(n: int) -> np.ndarray:
    k = np.kron(np.eye(4), cheb.diff_matrix(n, -1.0, 1.0))
    k.flags.writeable = False
    return k


def exact_contact_families(coef: RingCoefficients, thetas: Sequence[float]) -> list[ContactFamily]:
    """:func:`exact_contact_family` for many half-angles at once (vectorized over θ_L
    where the patch is not stiff; same results)."""
    th = np.asarray(thetas, dtype=float)
    if th.size == 0 or _growth(coef) * th.max() > 2.0:
        # one by one, in increasing θ_L, each starting at the degree the last one needed
        # (the degree needed grows with θ_L): the lower degrees would only be discarded
        out: list[ContactFamily | None] = [None] * th.size
        start = CHEB_DEGREES[0]
        for i in np.argsort(th):
            out[i] = exact_contact_family(coef, float(th[i]), start)
            start = out[i]._n
        return out  # type: ignore[return-value]
    n = CHEB_DEGREES[0]
    m = n + 1
    x = (1.0 - np.cos(np.pi * np.arange(m) / n)) / 2.0  # points on [0, 1]
    theta = th[:, None] * x[None, :]  # (A, m)
    B, Gg, Ggp = _rows(coef, theta)
    s, c = np.sin(theta), np.cos(theta)
    ii, kk, keep, free, rest = _layout(n)
    A = th.size
    op = _kron_unit(n)[None, :, :] * (2.0 / th)[:, None, None]
    op[:, ii, kk] -= B.transpose(0, 2, 3, 1)
    k = 4 * n + 2
    rows = np.zeros((A, k, 4 * m + 1))
    rows[:, : 4 * n, : 4 * m] = op[:, keep]
    rows[:, : 4 * n, -1] = -Gg.transpose(0, 2, 1).reshape(A, -1)[:, keep]
    rhs = np.zeros((A, k))
    rhs[:, : 4 * n] = (
        (-Gg * (1.0 - c)[..., None] - Ggp * s[..., None]).transpose(0, 2, 1).reshape(A, -1)[:, keep]
    )
    rows[:, 4 * n, 0] = 1.0
    rows[:, 4 * n + 1, m] = 1.0
    sol = np.linalg.solve(
        rows[:, :, rest], np.concatenate([rhs[:, :, None], -rows[:, :, free]], axis=2)
    )
    x_p = np.zeros((A, 4 * m + 1))
    x_p[:, rest] = sol[:, :, 0]
    basis = np.zeros((A, 4 * m + 1, 3))
    basis[:, rest] = sol[:, :, 1:]
    basis[:, free, [0, 1, 2]] = 1.0
    null, _ = np.linalg.qr(basis)
    cols = np.concatenate([x_p[:, :, None], null], axis=2)  # (A, 4m+1, 4)
    z = cols[:, :-1].reshape(A, 4, m, 4).transpose(1, 0, 2, 3)  # (4, A, m, 4)
    rho = np.array([1.0, 0.0, 0.0, 0.0])
    states, p = contact_states(coef, theta[:, :, None], z, cols[:, None, -1], rho)
    edge = states[:, :, -1, :]  # the last node is θ_L itself, as in _family
    w_cc = cheb.cc_weights(n, 0.0, 1.0)
    loads = np.einsum("j,ajc->ac", w_cc, p) * th[:, None]
    # resolution check per angle, as in ContactFamily.residual_tail
    zc = np.abs(cheb.coefficients(z, axis=2)[:, :, -2:, :]).max(axis=(2, 3))  # (4, A)
    zs = np.abs(z).max(axis=(2, 3))
    ztail = np.where(
        zs > 0, np.maximum(zc - 1e-14 * zs.max(axis=0), 0.0) / np.where(zs > 0, zs, 1.0), 0.0
    ).max(axis=0)
    ps = np.abs(p).max(axis=(1, 2))
    ptail = np.abs(cheb.coefficients(p, axis=1)[:, -2:, :]).max(axis=(1, 2)) / np.where(
        ps > 0, ps, 1.0
    )
    out = []
    for i in range(A):
        if max(ztail[i], ptail[i]) >= CHEB_TOL or not np.all(np.isfinite(cols[i])):
            out.append(exact_contact_family(coef, float(th[i])))
            continue
        out.append(_make_family(coef, th[i], n, x_p[i], null[i], edge[:, i], loads[i], p[i]))
    return out


@lru_cache(maxsize=256)
def _growth(coef: RingCoefficients) -> float:
    """Largest |Re λ| of the reduced equations' matrix B(θ) over 0 ≤ θ ≤ 30°."""
    B, _, _ = _rows(coef, np.radians([0.0, 10.0, 20.0, 30.0]))
    return max(float(np.max(np.abs(np.linalg.eigvals(b).real))) for b in B)


def exact_contact_family(
    coef: RingCoefficients, theta_L: float, start: int = CHEB_DEGREES[0]
) -> ContactFamily:
    """The exact contact-region family for half-angle θ_L [rad], resolved adaptively
    (Chebyshev degrees from ``start`` up).

    When the reduced equations grow strongly over the patch (largest |Re λ| of B(θ) times
    θ_L above 2) the null space is taken from a pivoted LU factorization (robust),
    otherwise from the initial-value form (faster).

    Raises
    ------
    ConvergenceError
        If the Chebyshev series has not converged at the largest degree tried.
    """
    tail = np.inf
    stiff = _growth(coef) * theta_L > 2.0
    for n in (d for d in CHEB_DEGREES if d >= start):
        fam = _family(coef, theta_L, n, stiff)
        tail = fam.residual_tail()
        # at high degree, round-off in the derived pressure sets a floor near n²·1e-17
        if tail < max(CHEB_TOL, n * n * 1e-17):
            return fam
    raise ConvergenceError(
        f"contact region not resolved: Chebyshev tail {tail:.1e} at degree "
        f"{CHEB_DEGREES[-1]} (stiffness too large for θ_L = {np.degrees(theta_L):.3g}°)"
    )
