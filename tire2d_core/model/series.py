"""The thesis's finite series: m + 1 pressure terms matched by Taylor series at θ = 0.

Thesis (2.4.21) writes the ground pressure as p = Σ_{n=0}^{m} q_n cos(nθ) and fixes the
q_n and δ by matching the Taylor coefficients of θ^0 … θ^{2(m+1)} of the contact condition
(2.5.6) at θ = 0, eqs. (2.5.7)–(2.5.8).  That solution is computed here exactly, but in a
well-conditioned form (model notes §4 explain why the thesis needed 70 digits):

* span{cos nθ : n ≤ m} is the space of polynomials of degree ≤ m in cosθ, so the same
  pressures are written as p̂ = Σ_j a_j T_j(τ), τ = 2t − 1, t = (1 − cosθ)/(1 − cosθ_L):
  Chebyshev polynomials on the patch, well conditioned, instead of cosines that are
  nearly parallel on a short interval;
* the contact region is solved by its power series in s = θ/θ_L from the first-order ring
  equations (recurrence (k+1) y_{k+1} = θ_L (A y_k + [p̂ f]_k)), so K_θ = 0 or K_r = 0,
  where the closed-form particular solutions (2.4.22)/(2.4.25) are resonant, need nothing
  special;
* "Taylor coefficient of θ^{2i} vanishes" is the same condition as "coefficient of s^{2i}
  vanishes", and the s-coefficients are all of comparable size.

The result is the thesis's finite-m solution (the same pressure, deflection, fields), not
an approximation of it; tests compare it with the thesis's method in 50-digit arithmetic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as npcheb

from ..errors import ConvergenceError
from . import chebyshev as cheb
from .ring import RingCoefficients, system_matrix

__all__ = ["SeriesContactFamily", "series_contact_family"]

#: Largest ratio of the sum of the series terms' moduli to the series' value accepted: its
#: round-off bound relative to the value, ε × this (at most 1e-10; cancellation bound).
MAX_CANCELLATION = 1e6
_MAX_TERMS = 400


def _mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Product of two power series (coefficients on the last axis), truncated."""
    k = a.shape[-1]
    return np.convolve(a, b)[:k]


@dataclass(frozen=True, eq=False)
class SeriesContactFamily:
    """Contact-region solutions of the finite series (same interface as ContactFamily).

    Every solution is ``x = x_p + basis @ c`` with x = (w0, N0, M0, a_0…a_m, D̂).

    Attributes
    ----------
    theta_L : float
        Contact half-angle [rad].
    m : int
        Number of pressure terms minus one.
    edge_particular, edge_basis, deflection_particular, deflection_basis,
    load_particular, load_basis
        As in :class:`tire2d_core.model.contact.ContactFamily`.
    """

    theta_L: float
    m: int
    edge_particular: np.ndarray
    edge_basis: np.ndarray
    deflection_particular: float
    deflection_basis: np.ndarray
    load_particular: float
    load_basis: np.ndarray
    _Y: np.ndarray  # (K, 6, m+4): series coefficients per unknown
    _x_p: np.ndarray
    _null: np.ndarray

    def combine(self, c: np.ndarray) -> np.ndarray:
        """Unknown vector (w0, N0, M0, a_0…a_m, D̂) of the solution with coordinates c."""
        return self._x_p + self._null @ c

    def pressure_coefficients(self, c: np.ndarray) -> np.ndarray:
        """Chebyshev coefficients a_j of p̂ in τ (dimensionless)."""
        return self.combine(c)[3:-1]

    def states(self, theta: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Dimensionless states (6, n) and pressure p̂ (n,) at θ ∈ [0, θ_L]."""
        theta = np.asarray(theta, dtype=float)
        x = self.combine(c)
        coeff = self._Y @ x[:-1]  # (K, 6)
        s = theta / self.theta_L
        y = np.zeros((6, theta.size))
        for k in range(coeff.shape[0] - 1, -1, -1):  # Horner
            y = y * s + coeff[k][:, None]
        return y, _pressure(theta, self.theta_L, x[3:-1])


def _pressure(theta: np.ndarray, theta_L: float, a: np.ndarray) -> np.ndarray:
    t = (1.0 - np.cos(theta)) / (1.0 - np.cos(theta_L))
    return npcheb.chebval(2.0 * t - 1.0, a)


def series_contact_family(coef: RingCoefficients, theta_L: float, m: int) -> SeriesContactFamily:
    """The finite-series contact family with m + 1 pressure terms (2.5.7)–(2.5.10).

    Raises
    ------
    ConvergenceError
        If the power series cannot be summed accurately in float64 (very stiff inputs).
    """
    A = system_matrix(coef, coef.k_rC)
    nu = m + 4  # w0, N0, M0, a_0..a_m
    K = _MAX_TERMS
    k = np.arange(K)
    # power series in s of sinθ, cosθ, t, on θ = θ_L s
    with np.errstate(over="ignore"):
        fact = np.cumprod(np.concatenate([[1.0], np.arange(1, K)]).astype(float))
        powers = theta_L**k / fact
    sin_s = np.where(k % 2 == 1, powers * (-1.0) ** ((k - 1) // 2), 0.0)
    cos_s = np.where(k % 2 == 0, powers * (-1.0) ** (k // 2), 0.0)
    t_s = -cos_s / (1.0 - np.cos(theta_L))
    t_s[0] = 0.0  # (1 − cos θ)/(1 − cos θ_L)
    tau = 2.0 * t_s
    tau[0] -= 1.0
    basis = [np.zeros(K), tau.copy()]
    basis[0][0] = 1.0
    for _ in range(2, m + 1):
        basis.append(2.0 * _mul(tau, basis[-1]) - basis[-2])
    basis = basis[: m + 1]
    forcing = np.zeros((K, 6, nu))  # [p̂ f]_k per unknown a_j
    for j, psi in enumerate(basis):
        forcing[:, 3, 3 + j] = -_mul(psi, sin_s)
        forcing[:, 4, 3 + j] = _mul(psi, cos_s)
    Y = np.zeros((K, 6, nu))
    Y[0, 0, 0] = 1.0  # w(0) = w0
    Y[0, 3, 1] = 1.0  # N(0) = N0
    Y[0, 5, 2] = 1.0  # M(0) = M0  (u = φ = V = 0)
    biggest = np.abs(Y[0]).max()
    used = K
    for i in range(K - 1):
        Y[i + 1] = theta_L * (A @ Y[i] + forcing[i]) / (i + 1)
        size = np.abs(Y[i + 1]).max()
        if not np.isfinite(size) or size > 1e250:
            raise ConvergenceError(
                f"finite series (m = {m}): the contact region's power series overflows for "
                "these stiff inputs; use the converged solution (m = None)"
            )
        biggest = max(biggest, size)
        if i > 8 and size < 1e-18 * biggest and np.abs(Y[i]).max() < 1e-18 * biggest:
            used = i + 2
            break
    else:
        raise ConvergenceError(
            f"finite series (m = {m}): power series of the contact region did not converge; "
            "use the converged solution (m = None)"
        )
    Y = Y[:used]
    # contact condition residual r = u sinθ − w cosθ − D + (1 − cosθ), per unknown
    sin_u, cos_u = sin_s[:used], cos_s[:used]
    r = np.zeros((used, nu))
    for j in range(nu):
        r[:, j] = _mul(Y[:, 1, j], sin_u) - _mul(Y[:, 0, j], cos_u)
    r_const = -cos_u.copy()
    r_const[0] += 1.0  # 1 − cosθ
    rows_i = 2 * np.arange(m + 2)  # s^0, s^2, …, s^{2(m+1)}   (2.5.8)
    T = np.zeros((m + 2, nu + 1))
    T[:, :nu] = r[rows_i]
    T[:, nu] = 0.0
    T[0, nu] = -1.0  # −D in the s^0 coefficient
    rhs = -r_const[rows_i]
    scale = np.linalg.norm(T, axis=0)
    scale[scale == 0.0] = 1.0
    Ts = T / scale
    u_, sv, vt = np.linalg.svd(Ts)
    rank = m + 2
    if sv[-1] <= 1e-13 * sv[0]:
        raise ConvergenceError(f"finite series (m = {m}): Taylor-matching equations are singular")
    x_p = (vt[:rank].T @ ((u_.T @ rhs) / sv)) / scale
    null = vt[rank:].T / scale[:, None]
    null, _ = np.linalg.qr(null)
    cols = np.column_stack([x_p, null])
    # states at θ_L (s = 1) and cancellation check: the sum over the terms and the
    # unknowns, Σ_k Y_k x, has round-off ε Σ_k |Y_k| |x| (the series of single unknowns
    # can be 1e15 times larger than their combination, e.g. λ θ_L ≈ 42)
    edge = np.einsum("kiu,uc->ic", Y, cols[:-1])
    bound = np.einsum("kiu,uc->ic", np.abs(Y), np.abs(cols[:-1]))
    for j in range(cols.shape[1]):
        value = np.abs(edge[:, j]).max()
        worst = bound[:, j].max()
        if value > 0 and worst > MAX_CANCELLATION * value:
            raise ConvergenceError(
                f"finite series (m = {m}) loses accuracy in float64 for these inputs "
                "(power series cancellation); use the converged solution (m = None)"
            )
    nq = 48
    tq = cheb.points(nq, 0.0, theta_L)
    wq = cheb.cc_weights(nq, 0.0, theta_L)
    loads = np.array([wq @ _pressure(tq, theta_L, col[3:-1]) for col in cols.T])
    return SeriesContactFamily(
        theta_L=theta_L,
        m=m,
        edge_particular=edge[:, 0].copy(),
        edge_basis=edge[:, 1:].copy(),
        deflection_particular=float(x_p[-1]),
        deflection_basis=null[-1].copy(),
        load_particular=float(loads[0]),
        load_basis=loads[1:].copy(),
        _Y=Y,
        _x_p=x_p,
        _null=null,
    )
