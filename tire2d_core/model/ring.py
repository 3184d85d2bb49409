"""The belt as a curved Timoshenko ring on the sidewall foundation: first-order form.

State about the inflated radius (model notes §2), made dimensionless for conditioning::

    y = (w/R, u/R, φ, N_s/F0, V/F0, M/(F0 R)),   w = u_r − u_r0, u = u_θ

with R the ring radius of the loaded problem and F0 = GA.  The governing equations
(thesis (2.2.19)/(2.3.2) written as six first-order equations, notes §2) are

    w′ = u − Rφ + R V/GA          N_s′ = −V + R K_θ u − R b p sinθ
    u′ = R N_s/EA − w             V′  = N_s + R K_r w + R b p cosθ
    φ′ = R M/EI                   M′  = R V

i.e. y′ = A y + p̂ f(θ) with p̂ = p R b / F0 and f = (0, 0, 0, −sinθ, cosθ, 0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg

from ..errors import ConvergenceError, InputError
from . import chebyshev as cheb
from .linalg import orthonormal
from .params import TireParams

__all__ = [
    "inflation_displacement",
    "RingCoefficients",
    "system_matrix",
    "Propagator",
    "propagator",
    "STATE_NAMES",
    "LoadedRing",
    "loaded_ring",
]

STATE_NAMES = ("w", "u", "phi", "N", "V", "M")


def inflation_displacement(R: float, P: float, b: float, F_p: float, EA: float) -> float:
    """Radial expansion of the ring under inflation, eq. (2.4.3): u_r0 = R²(P b − F_p)/EA.

    Parameters
    ----------
    R : float
        Ring radius [m].
    P : float
        Inflation pressure [Pa].
    b : float
        Belt width [m].
    F_p : float
        Sidewall pre-tension [N/m].
    EA : float
        Belt extensional stiffness [N].

    Returns
    -------
    float
        u_r0 [m].
    """
    return R * R * (P * b - F_p) / EA


@dataclass(frozen=True)
class RingCoefficients:
    """Dimensionless coefficients of the ring equations for one ring radius.

    Attributes
    ----------
    R : float
        Ring radius (length scale) [m].
    F0 : float
        Force scale (= GA) [N].
    a : float
        F0/EA, extensional compliance [-].
    s : float
        F0/GA, shear compliance [-].
    e : float
        F0 R²/EI, bending compliance [-].
    k_theta : float
        R² K_θ/F0 [-].
    k_rT, k_rC : float
        R² K_r^T/F0 and R² K_r^C/F0 [-].
    """

    R: float
    F0: float
    a: float
    s: float
    e: float
    k_theta: float
    k_rT: float
    k_rC: float

    @classmethod
    def from_params(
        cls, EA: float, EI: float, GA: float, K_theta: float, K_rT: float, K_rC: float, R: float
    ) -> RingCoefficients:
        """Coefficients for stiffnesses in SI and ring radius R [m]."""
        F0 = GA
        return cls(
            R=R,
            F0=F0,
            a=F0 / EA,
            s=F0 / GA,
            e=F0 * R * R / EI,
            k_theta=R * R * K_theta / F0,
            k_rT=R * R * K_rT / F0,
            k_rC=R * R * K_rC / F0,
        )

    def k_r(self, kind: str) -> float:
        """Dimensionless radial stiffness of a region kind (contact uses K_r^C)."""
        return self.k_rT if kind == "tension" else self.k_rC

    def state_scale(self) -> np.ndarray:
        """Factors turning the dimensionless state into SI (w, u [m], φ, N, V [N], M [N·m])."""
        R, F0 = self.R, self.F0
        return np.array([R, R, 1.0, F0, F0, F0 * R])

    def pressure_scale(self, b: float) -> float:
        """Factor turning p̂ into the ground pressure p [Pa]: p = p̂ F0/(R b)."""
        return self.F0 / (self.R * b)


def system_matrix(c: RingCoefficients, k_r: float) -> np.ndarray:
    """The 6×6 matrix A of y′ = A y (+ forcing) for dimensionless radial stiffness k_r."""
    return np.array(
        [
            [0.0, 1.0, -1.0, 0.0, c.s, 0.0],
            [-1.0, 0.0, 0.0, c.a, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.0, c.e],
            [0.0, c.k_theta, 0.0, 0.0, -1.0, 0.0],
            [k_r, 0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        ]
    )


#: Taylor degree of :func:`_expm_many` on ‖B τ / 2^s‖₁ ≤ 1/2: truncation below
#: (1/2)^16/16! · e^(1/2) ≈ 1.2e-18 of ‖exp‖.
_TAYLOR_DEGREE = 15


def _expm_many(B: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """exp(B τ_j) for many τ_j, (len(τ), k, k): scaling and squaring with a Taylor
    series, every τ in one stack of products (scipy.linalg.expm takes one Padé
    approximant per matrix: 12 µs each, two thirds of building a table below)."""
    norm = float(np.abs(B).sum(axis=0).max() * np.max(np.abs(tau), initial=0.0))
    s = math.ceil(math.log2(norm / 0.5)) if norm > 0.5 else 0
    X = B[None, :, :] * (tau / 2.0**s)[:, None, None]
    eye = np.eye(B.shape[0])
    E = eye + X / _TAYLOR_DEGREE
    for j in range(_TAYLOR_DEGREE - 1, 0, -1):  # Horner: I + X/j (I + X/(j+1) (…))
        E = np.matmul(X, E)
        E *= 1.0 / j
        E += eye
    for _ in range(s):
        E = E @ E
    return E


def _eig(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """numpy.linalg.eig of a small real matrix (the same LAPACK dgeev and the same complex
    eigenvectors, without numpy's per-call checks: half its cost on 6×6)."""
    wr, wi, _, vr, info = scipy.linalg.lapack.dgeev(A, compute_vl=0)
    if info != 0:
        raise np.linalg.LinAlgError("eigenvalues did not converge")
    lam = np.empty(wr.size, dtype=complex)
    lam.real, lam.imag = wr, wi
    vec = vr.astype(complex)
    # conjugate pairs: columns j, j + 1 hold Re, Im (a loop over the two or three pairs:
    # fancy-indexed columns cost 2.5 times as much)
    for j in (wi > 0.0).nonzero()[0].tolist():
        pair = vr[:, j] + 1j * vr[:, j + 1]
        vec[:, j] = pair
        vec[:, j + 1] = pair.conj()
    return lam, vec


def _inv(M: np.ndarray) -> np.ndarray:
    """numpy.linalg.inv of a small matrix (LAPACK gesv on the identity, as numpy does)."""
    solve = scipy.linalg.lapack.zgesv if M.dtype.kind == "c" else scipy.linalg.lapack.dgesv
    _, _, x, info = solve(M, _eye(M.shape[0], M.dtype.kind))
    if info != 0:
        raise np.linalg.LinAlgError("singular matrix")
    return x


@lru_cache(maxsize=16)
def _eye(n: int, kind: str) -> np.ndarray:
    """The n×n identity, real or complex (``kind`` "f" or "c"), read-only (gesv copies it)."""
    eye = np.eye(n, dtype=complex if kind == "c" else float)
    eye.flags.writeable = False
    return eye


def _norm1(M: np.ndarray) -> float:
    """numpy.linalg.norm(M, 1): the largest column sum of |M|."""
    return float(np.abs(M).sum(axis=0).max())


def _eig_cond(vec: np.ndarray, inv: np.ndarray) -> float:
    """‖V‖₁ ‖V⁻¹‖₁ of unit eigenvectors V, or inf where an entry of V⁻¹ alone reaches
    :attr:`_Exponential.MAX_EIG_COND` or is NaN.  A nearly singular V (a defective A, e.g.
    K_θ = K_r = 0) can give an inverse of inf, NaN or entries near 1e308, which LAPACK does
    not report as singular and whose column sums overflow; unit columns make ‖V‖₁ ≥ 1, so
    such a V is refused either way."""
    size = np.abs(inv)
    if not float(size.max()) < _Exponential.MAX_EIG_COND:
        return math.inf
    return _column_sum_max(np.abs(vec)) * _column_sum_max(size)


def _column_sum_max(M: np.ndarray) -> float:
    """The largest column sum of a small finite matrix, in Python (numpy's two reductions
    cost more than the arithmetic on a group's 3×3 eigenvectors)."""
    return float(max(sum(col) for col in zip(*M.tolist(), strict=True)))


def _cond(M: np.ndarray) -> float:
    """numpy.linalg.cond(M): the ratio of the largest to the smallest singular value."""
    s = scipy.linalg.lapack.dgesdd(M, compute_uv=0)[1]
    return float(s[0] / s[-1])


class _ChebyshevExponential:
    """exp(B τ) on 0 ≤ τ ≤ π (every region's τ) as its Chebyshev interpolant in τ.

    exp(B τ) is entire in τ, so its Chebyshev coefficients on [0, π] fall faster than
    geometrically, like (‖B‖ π/4)^k / k!: the groups without well-conditioned eigenvectors
    (K_θ = 0 and K_r = 0 rings, ‖B‖ ≤ 5 over the allowed box) reach round-off by degree
    16–24.  The interpolant is accepted when its last two coefficients are below
    :data:`TOL` of max |exp(B τ)|; evaluating it is one barycentric matrix and one product
    for any number of τ, where scaling and squaring is one expm per distinct τ.  (16–24
    measured: degree 20 is the first tried.)"""

    DEGREES = (20, 32, 48, 64)
    TOL = 1e-14
    #: Largest τ interpolated [rad]: a region is at most π − θ_L long.
    SPAN = math.pi

    def __init__(self, n: int, values: np.ndarray) -> None:
        self.n = n
        self.values = values  # exp(B τ_j) at the n + 1 points τ_j, (n + 1, k, k)

    @classmethod
    def build(cls, B: np.ndarray) -> _ChebyshevExponential | None:
        """The interpolant of exp(B τ), or None if no degree tried resolves it."""
        k = B.shape[0]
        for n in cls.DEGREES:
            tau = cheb.points(n, 0.0, cls.SPAN)
            values = _expm_many(B, tau)
            tail = np.abs(cheb.coefficients(values.reshape(n + 1, k * k))[-2:]).max()
            if tail <= cls.TOL * np.abs(values).max():
                return cls(n, values)
        return None

    def covers(self, tau: np.ndarray) -> bool:
        return bool(tau.size and tau.min() >= -1e-9 and tau.max() <= self.SPAN * (1 + 1e-9))

    def apply(self, tau: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """exp(B τ_j) y0, shape (k, len(τ)), for 0 ≤ τ ≤ π."""
        return (cheb.interp_matrix(self.n, 0.0, self.SPAN, tau) @ (self.values @ y0)).T

    def matrix(self, tau: float) -> np.ndarray:
        """exp(B τ) for one 0 ≤ τ ≤ π."""
        row = cheb.interp_matrix(self.n, 0.0, self.SPAN, np.array([tau]))[0]
        k = self.values.shape[1]
        return (row @ self.values.reshape(self.n + 1, k * k)).reshape(k, k)  # Σ_j row_j E_j


class _Exponential:
    """exp(B τ) of a small matrix B at τ ≥ 0, where it does not grow much: a mode group's
    generator taken in the direction in which its modes decay (or barely grow).

    Uses the eigen-decomposition when it is well conditioned (fast, vectorized over τ),
    otherwise the Chebyshev interpolant of exp(B τ) on [0, π] (:class:`_ChebyshevExponential`,
    e.g. the defective group of K_θ = 0), and the matrix exponential (scaling and squaring)
    where neither applies.
    """

    #: Eigenvector condition number above which exp(B τ) is computed by expm.
    MAX_EIG_COND = 1e5

    def __init__(
        self, B: np.ndarray, eig: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    ) -> None:
        """``eig``: B's eigenvalues, eigenvectors and their inverse, if already known to
        be well conditioned."""
        self.B = B
        self.n = B.shape[0]
        if eig is not None:
            lam, vec, inv = eig
            cond = 0.0
        else:
            lam, vec = _eig(B)
            try:
                inv = _inv(vec)
                cond = _eig_cond(vec, inv)
            except np.linalg.LinAlgError:
                cond = np.inf
        self.modal = bool(math.isfinite(cond) and cond < self.MAX_EIG_COND)
        self._table = None if self.modal else _ChebyshevExponential.build(B)
        self._lattice: tuple[float, np.ndarray] | None = None  # (step, exp(B k step))
        if self.modal:
            self.lam = lam
            self.vec = vec
            self.vec_inv = inv

    def matrix(self, tau: float) -> np.ndarray:
        """exp(B τ) for one τ ≥ 0 (a group without eigenvectors)."""
        if self._table is not None and self._table.covers(np.array([tau])):
            return self._table.matrix(tau)
        return scipy.linalg.expm(self.B * tau)

    def lattice(self, step: float, size: int) -> np.ndarray:
        """exp(B k step) for k = 0 … size − 1, (size, n, n) (cached for the largest size
        asked; ``size`` · step ≤ π)."""
        cached = self._lattice
        if cached is None or cached[0] != step or cached[1].shape[0] < size:
            tau = np.arange(max(size, 1)) * step
            if self.modal:
                values = (
                    (self.vec[None] * np.exp(np.outer(tau, self.lam))[:, None, :]) @ self.vec_inv
                ).real
            elif self._table is not None and self._table.covers(tau):
                interp = cheb.interp_matrix(self._table.n, 0.0, self._table.SPAN, tau)
                values = np.tensordot(interp, self._table.values, axes=1)
            else:
                values = _expm_many(self.B, tau)
            self._lattice = cached = (step, values)
        return cached[1]

    def apply(self, tau: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """exp(B τ_j) y0 for an array of τ; returns shape (n, len(τ))."""
        tau = np.asarray(tau, dtype=float)
        if self.modal:
            coef = self.vec_inv @ y0
            return (self.vec @ (np.exp(np.outer(self.lam, tau)) * coef[:, None])).real
        if tau.size == 0:
            return np.zeros((self.n, 0))
        if self._table is not None and self._table.covers(tau):
            return self._table.apply(tau, y0)
        return self._march(tau, y0)

    def apply_row(self, tau: np.ndarray, y0: np.ndarray, row: np.ndarray) -> np.ndarray:
        """row · exp(B τ_j) y0 for an array of τ (one component of the state)."""
        tau = np.asarray(tau, dtype=float)
        if self.modal:
            coef = (self.vec_inv @ y0) * (row @ self.vec)
            return (np.exp(np.outer(tau, self.lam)) @ coef).real
        return row @ self.apply(tau, y0)

    def _march(self, tau: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """exp(B τ_j) y0 without eigenvectors.  Grids are mostly uniform with a few points
        added (the patch's edge, region boundaries): the points on the lattice of the
        commonest step h, from where a run of it starts, are stepped from the lattice's
        first point by exp(B h)^k (blocks doubled with squared exponentials, vectorized);
        every other point takes its own exp(B τ_j), all in one batched expm.  exp(B τ) does
        not grow much on the τ used, so the stepping is stable (error ~ log k ε)."""
        n = tau.size
        out = np.empty((self.n, n))
        order = np.argsort(tau)
        ts = tau[order]
        gaps = np.diff(ts)
        positive = gaps[gaps > 0.0]
        on = np.zeros(n, dtype=bool)
        h = base = 0.0
        if n > 8 and positive.size:
            h = _median(positive)
            base = ts[int(np.argmax(np.abs(gaps - h) <= 1e-9 * h))]  # where a run of h starts
            k = np.rint((ts - base) / h).astype(np.intp)
            on = (k >= 0) & (np.abs(ts - base - k * h) <= 1e-9 * h)
        off = np.flatnonzero(~on)
        # one expm call for the step, the lattice's start and every point off the lattice
        args = np.concatenate([[h, base] if on.any() else [], ts[off]])
        exps = scipy.linalg.expm(self.B[None, :, :] * args[:, None, None])
        if on.any():
            kmax = int(k[on].max())
            z = np.empty((self.n, kmax + 1))
            z[:, 0] = exps[1] @ y0
            step, m = exps[0], 1
            while m <= kmax:
                cnt = min(m, kmax + 1 - m)
                z[:, m : m + cnt] = step @ z[:, :cnt]
                step, m = step @ step, 2 * m
            out[:, order[on]] = z[:, k[on]]
            exps = exps[2:]
        out[:, order[off]] = (exps @ y0).T
        return out


def _median(x: np.ndarray) -> float:
    """np.median of a 1-D array (the same value: the middle one, or the mean of the middle
    two) by one partition, without np.median's generic machinery (a sixth of a march)."""
    k = x.size // 2
    if x.size % 2:
        return float(np.partition(x, k)[k])
    part = np.partition(x, (k - 1, k))
    return float((part[k - 1] + part[k]) / 2)


class _ModeGroup:
    """Modes of one region kind spanning an invariant subspace of A (orthonormal basis Q).

    In a region [a, b] the group contributes Q exp(A_g (θ − a)) x (decaying and central
    groups) or Q exp(A_g (θ − b)) x (growing group, ``from_end``), x its coordinates:
    ``exp`` is exp(B τ) with B = A_g or −A_g and τ = θ − a or b − θ ≥ 0.
    """

    def __init__(self, basis: np.ndarray, exp: _Exponential, from_end: bool) -> None:
        self.basis = basis
        self.exp = exp
        self.from_end = from_end
        self._qv = basis @ exp.vec if exp.modal else None

    def far(self, length: float) -> np.ndarray:
        """Q exp(B length): the group's modes at the region's other end."""
        if self._qv is not None:
            return ((self._qv * np.exp(self.exp.lam * length)) @ self.exp.vec_inv).real
        return self.basis @ self.exp.matrix(length)


def _exp_steps(lam: np.ndarray, step: float, n: int) -> np.ndarray:
    """exp(λ k step) for k = 0 … n − 1, (n, len(λ)), as exp(λ p b step) · exp(λ q step)
    with k = p b + q and b = ⌈√n⌉: 2√n exponentials per mode instead of n (a complex
    exponential is some 200 instructions, a product a few), each factor bounded where
    the table is; the same values to a few units of round-off."""
    b = math.isqrt(max(n - 1, 0)) + 1
    lo = np.exp(np.outer(np.arange(b) * step, lam))
    hi = np.exp(np.outer(np.arange(-(-n // b)) * (b * step), lam))
    return (hi[:, None, :] * lo[None, :, :]).reshape(-1, lam.size)[:n]


class _Modes:
    """All groups of a :class:`Propagator` at once when each has an eigen-decomposition:
    the same sums Σ_g Q_g V_g exp(Λ_g τ_g) V_g⁻¹ x_g, with every mode's own argument
    (τ = θ − a, or b − θ for a growing group's), in one exponential and one product
    instead of one per group (the per-call cost of a group was most of a preset's load
    curve: a w evaluation per scan and per root check).  A real matrix's complex modes
    come in conjugate pairs whose terms are conjugate, so their sum is twice the real part
    of one: only the modes with Im λ ≥ 0 are evaluated, those with Im λ > 0 counted twice."""

    def __init__(self, groups: tuple[_ModeGroup, ...]) -> None:
        lam = np.concatenate([g.exp.lam for g in groups])
        # which modes are scaled at the end, which are kept and their weights: Python lists
        # (six modes: numpy calls cost more than the arithmetic)
        from_end = [g.from_end for g in groups for _ in range(g.exp.lam.size)]
        im = lam.imag.tolist()
        paired = sum(x > 0.0 for x in im) == sum(x < 0.0 for x in im)
        keep = [i for i, x in enumerate(im) if x >= 0.0 or not paired]
        weight = [2.0 if paired and im[i] > 0.0 else 1.0 for i in keep]
        qv = np.concatenate([g._qv for g in groups], axis=1)  # Q_g V_g, column by column
        # V_g⁻¹ on the diagonal (scipy.linalg.block_diag costs a tenth of a propagator)
        inv = np.zeros((lam.size, lam.size), dtype=complex)
        at = 0
        for g in groups:
            k = g.exp.vec_inv.shape[0]
            inv[at : at + k, at : at + k] = g.exp.vec_inv
            at += k
        self.lam = lam[keep]
        self.from_end = np.array([from_end[i] for i in keep])
        self.qv = qv[:, keep] * np.array(weight)
        self.inv = inv[keep]
        self.basis = np.concatenate([g.basis for g in groups], axis=1)
        self.basis_from_end = np.array(from_end)
        # (step, exp(λ k step) for k ≥ 0 of the modes scaled at the start, of those at the end)
        self._lattice: tuple[float, np.ndarray, np.ndarray] | None = None
        self._steps: dict[float, np.ndarray] = {}  # step: exp(λ k step), k ≥ 0 (scans)
        # (mode scaled at the start?, at the end?) as 0/1 columns
        self._ends = np.array([[not from_end[i], from_end[i]] for i in keep], dtype=float)
        self._qv_ends: np.ndarray | None = None  # Q V as rows, start and end modes apart

    def _exp(self, tau: np.ndarray, length: float) -> np.ndarray:
        """exp(λ_j τ_j) (n, modes kept), τ_j = length − τ for the modes scaled at the end."""
        args = np.where(self.from_end, length - tau[:, None], tau[:, None])
        return np.exp(args * self.lam)

    def states(self, tau: np.ndarray, length: float, x: np.ndarray) -> np.ndarray:
        coef = self.inv @ x
        return (self.qv @ (self._exp(tau, length) * coef).T).real

    def w(self, tau: np.ndarray, length: float, x: np.ndarray) -> np.ndarray:
        return (self._exp(tau, length) @ (self.qv[0] * (self.inv @ x))).real

    def w_progression(
        self, tau0: float, step: float, n: int, length: float, x: np.ndarray
    ) -> np.ndarray:
        """:meth:`w` at τ_j = τ0 + j·step (j < n) from a table of exp(λ k step): the modes
        scaled at the start take exp(λ τ0) exp(λ j step), those at the end
        exp(λ(length − τ_last)) exp(λ (n − 1 − j) step), the table upside down (every
        factor bounded, as in :meth:`lattice_states`).  The table is kept per step: a
        solve's sign scans all use one or two grids, at every switch iteration."""
        table = self._step_table(step, n)
        first = np.where(self.from_end, length - (tau0 + (n - 1) * step), tau0)
        g = np.exp(first * self.lam) * (self.qv[0] * (self.inv @ x))
        r = table[:n] @ (g[:, None] * self._ends)  # (n, 2): modes from the start, the end
        return (r[:, 0] + r[::-1, 1]).real

    def states_progression(
        self, tau0: float, step: float, n: int, length: float, x: np.ndarray
    ) -> np.ndarray:
        """:meth:`states` (6, n) at τ_j = τ0 + j·step, as :meth:`w_progression`."""
        table = self._step_table(step, n)
        first = np.where(self.from_end, length - (tau0 + (n - 1) * step), tau0)
        g = np.exp(first * self.lam) * (self.inv @ x)
        if self._qv_ends is None:
            qv = self.qv.T
            self._qv_ends = np.concatenate([qv * self._ends[:, :1], qv * self._ends[:, 1:]], 1)
        r = table[:n] @ (g[:, None] * self._qv_ends)  # (n, 12): from the start, the end
        return (r[:, :6] + r[::-1, 6:]).real.T

    def _step_table(self, step: float, n: int) -> np.ndarray:
        """exp(λ k step) for k = 0 … at least n − 1 (:func:`_exp_steps`, kept per step)."""
        table = self._steps.get(step)
        if table is None or table.shape[0] < n:
            if len(self._steps) >= 4:
                self._steps.clear()
            table = self._steps[step] = _exp_steps(self.lam, step, n)
        return table

    def states_many(
        self, tau: np.ndarray, length: np.ndarray, x: np.ndarray, counts: list[int], rows: list[int]
    ) -> np.ndarray:
        """Rows of :meth:`states` for many regions: region j has ``counts[j]`` of the
        points τ, its length ``length[j]`` and coordinates ``x[j]``; one exponential and
        one product for all."""
        args = np.where(
            self.from_end, np.repeat(length, counts)[:, None] - tau[:, None], tau[:, None]
        )
        coef = np.repeat(x @ self.inv.T, counts, axis=0)
        return (self.qv[rows] @ (np.exp(args * self.lam) * coef).T).real

    def lattice_states(
        self,
        grid: np.ndarray,
        step: float,
        regions: list[tuple[int, int, float, float, np.ndarray]],
        rows: list[int],
    ) -> np.ndarray:
        """Rows of :meth:`states` at the points of a uniform lattice (``grid[j]`` = j·step),
        region r = (j0, n, a, b, x) holding ``grid[j0 : j0 + n]``.

        On a lattice exp(λ(θ_j − a)) = exp(λ (j − j0) step) · exp(λ(θ_j0 − a)), and for the
        modes scaled at the end exp(λ(b − θ_j)) = exp(λ (j_last − j) step) · exp(λ(b − θ_jlast)):
        one table of exp(λ k step) (k ≥ 0, bounded like the modes) and one factor per region
        instead of an exponential per point and mode (a load curve's validity figures take
        some 28000 points), then two small products per region on slices of the table (no
        gather).  The same values to round-off (the arguments are split in two)."""
        n = np.array([r[1] for r in regions])
        j0 = np.array([r[0] for r in regions])
        a = np.array([r[2] for r in regions])
        b = np.array([r[3] for r in regions])
        x = np.array([r[4] for r in regions])
        size = int(n.max(initial=0))
        fe = self.from_end
        if self._lattice is None or self._lattice[0] != step or self._lattice[1].shape[0] < size:
            table = _exp_steps(self.lam, step, max(size, 1))
            # in real form, Re(T c) = [Re T, Im T] [Re c; −Im c] (real products: half the
            # multiplications of complex ones, and no complex result to take the real part
            # of); the end modes' table upside down, so that the rows m − 1 … 0 a region
            # takes are its last m rows, contiguous
            start, end = table[:, ~fe], table[::-1, fe]
            self._lattice = (
                step,
                np.concatenate([start.real, start.imag], axis=1),
                np.concatenate([end.real, end.imag], axis=1),
            )
        _, start_table, end_table = self._lattice
        last = np.maximum(j0 + n - 1, j0)
        offset = np.where(fe, (b - grid[last])[:, None], (grid[j0] - a)[:, None])
        factor = (x @ self.inv.T) * np.exp(offset * self.lam)  # (regions, modes)
        qv = self.qv[rows]
        start_coef = (qv[:, ~fe][None] * factor[:, None, ~fe]).transpose(0, 2, 1)  # (r, m, rows)
        end_coef = (qv[:, fe][None] * factor[:, None, fe]).transpose(0, 2, 1)
        start_coef = np.concatenate([start_coef.real, -start_coef.imag], axis=1)
        end_coef = np.concatenate([end_coef.real, -end_coef.imag], axis=1)
        out = np.empty((int(n.sum()), len(rows)))
        col = 0
        top = end_table.shape[0]
        for r, m in enumerate(n.tolist()):
            # the modes scaled at the start: the table's first m rows; at the end: the rows
            # m − 1 … 0 of exp(λ k step), the last m of the upside-down table
            out[col : col + m] = (
                start_table[:m] @ start_coef[r] + end_table[top - m :] @ end_coef[r]
            )
            col += m
        return out.T

    def end_states(self, length: float) -> tuple[np.ndarray, np.ndarray]:
        far = ((self.qv * np.exp(self.lam * length)) @ self.inv).real  # Q_g exp(B_g length)
        return (
            np.where(self.basis_from_end, far, self.basis),
            np.where(self.basis_from_end, self.basis, far),
        )


class Propagator:
    """Exact solution of a constant-coefficient region, y′ = A y, in modes scaled at their
    own ends, so that no exponential grows across the region however long and stiff it is.

    The spectrum of A is split into three groups: growing modes (Re λ > t), decaying modes
    (Re λ < −t) and central modes (|Re λ| ≤ t), each spanning an invariant subspace with an
    orthonormal basis from an ordered real Schur form (no eigenvectors, so a defective A,
    e.g. K_θ = 0, needs nothing special).  In a region [a, b] the decaying and central
    groups are scaled at a and the growing group at b: y(θ) = Σ_g Q_g exp(A_g (θ − ref_g)) x_g
    with every |exp(λ (θ − ref))| ≤ 1 except the central group's, which is at most
    exp(π t_c) (``central_growth`` = t_c, its largest |Re λ|).  The threshold t is chosen
    among the gaps of |Re λ| so that this growth stays small and the groups stay well
    separated (``basis_cond`` = cond [Q_G Q_C Q_D], the price of the split).
    """

    #: Largest accepted condition number of the joint basis of the mode groups.
    MAX_BASIS_COND = 1e8
    #: A split whose basis is conditioned better than this is taken without trying others.
    GOOD_BASIS_COND = 1e3

    def __init__(self, A: np.ndarray) -> None:
        self.A = A
        # balance first (A_b = S⁻¹ A S, S diagonal): the states' scales differ by decades
        # when EI, GA and K_r do, and the invariant subspaces are far better separated in
        # the balanced coordinates (basis condition ~1 instead of ~1e4)
        # (LAPACK's gebal directly: scipy.linalg.matrix_balance is the same call with ten
        # times its cost in argument checks, a tenth of a preset's solve over its regions)
        Ab, _, _, scale, _ = scipy.linalg.lapack.dgebal(A, scale=1, permute=0)
        lam, vec = _eig(Ab)
        self.growth = max(abs(r) for r in lam.real.tolist())
        best = None
        for growth, t in _split_thresholds(Ab, lam):
            # well-conditioned eigenvectors span the groups directly (and give each group's
            # eigen-decomposition); otherwise (e.g. the defective K_θ = 0) ordered Schur forms
            split = _eigen_subspaces(Ab, lam, vec, t) or _invariant_subspaces(Ab, lam, t)
            if split is None:
                continue
            cond = _cond(np.concatenate([q for q, *_ in split], axis=1))
            if cond > self.MAX_BASIS_COND:
                continue
            cost = math.log(cond) + growth
            if best is None or cost < best[0]:
                best = (cost, split, cond, t)
            if cond <= self.GOOD_BASIS_COND:
                break
        if best is None:
            if math.pi * self.growth > _MAX_UNSPLIT_GROWTH:
                raise ConvergenceError(
                    "the ring equations' modes cannot be separated into growing and decaying "
                    "ones (no well-conditioned invariant subspaces) for these stiffnesses"
                )
            best = (0.0, [(np.eye(6), Ab, False, None)], 1.0, np.inf)
        _, split, cond, t = best
        self.groups = tuple(
            _ModeGroup(
                scale[:, None] * q,
                _Exponential(
                    -Tg if end else Tg, None if e is None else (-e[0], *e[1:]) if end else e
                ),
                end,
            )
            for q, Tg, end, e in split
        )
        self.basis_cond = cond
        central = [r for r in np.abs(lam.real).tolist() if r <= t]
        self.central_growth = max(central) if central else 0.0
        self._slices = []
        at = 0
        for g in self.groups:
            self._slices.append(slice(at, at + g.basis.shape[1]))
            at += g.basis.shape[1]
        self._modes = _Modes(self.groups) if all(g.exp.modal for g in self.groups) else None

    def end_states(self, length: float) -> tuple[np.ndarray, np.ndarray]:
        """Matrices Y_a, Y_b (6×6) with y(a) = Y_a x and y(b) = Y_b x for a region of this
        length and coordinates x; every entry bounded by the bases (no growth)."""
        if self._modes is not None:
            return self._modes.end_states(length)
        ya = np.empty((6, 6))
        yb = np.empty((6, 6))
        for g, sl in zip(self.groups, self._slices, strict=True):
            far = g.far(length)
            ya[:, sl], yb[:, sl] = (far, g.basis) if g.from_end else (g.basis, far)
        return ya, yb

    def states(self, tau: np.ndarray, length: float, x: np.ndarray) -> np.ndarray:
        """States (6, n) at θ = a + τ (0 ≤ τ ≤ length) of the region with coordinates x."""
        tau = np.asarray(tau, dtype=float)
        if self._modes is not None:
            return self._modes.states(tau, length, x)
        out = np.zeros((6, tau.size))
        for g, sl in zip(self.groups, self._slices, strict=True):
            out += g.basis @ g.exp.apply(length - tau if g.from_end else tau, x[sl])
        return out

    def states_of_regions(
        self, regions: list[tuple[np.ndarray, float, np.ndarray]], rows: list[int]
    ) -> np.ndarray:
        """Rows of :meth:`states` for many regions of this kind, each (τ, length, x), the
        points one after the other: one evaluation for all when the groups are modal (a
        load curve's validity figures evaluate two regions at each of 40 angles)."""
        if not regions:
            return np.empty((len(rows), 0))
        counts = [t.size for t, _, _ in regions]
        if self._modes is None and sum(counts) > 8 * len(regions):
            return np.concatenate([self.states(t, n, x)[rows] for t, n, x in regions], axis=1)
        if self._modes is None:
            # a few points per region (a curve's region ends): every group's exponentials
            # at all of them in one stack (_expm_many), not one evaluation per region
            out = np.zeros((len(rows), sum(counts)))
            for g, sl in zip(self.groups, self._slices, strict=True):
                tau = np.concatenate([n - t if g.from_end else t for t, n, _ in regions])
                x = np.repeat(np.array([x[sl] for _, _, x in regions]), counts, axis=0)
                z = np.einsum("pkl,pl->pk", _expm_many(g.exp.B, tau), x)
                out += g.basis[rows] @ z.T
            return out
        tau = np.concatenate([t for t, _, _ in regions])
        length = np.array([n for _, n, _ in regions])
        x = np.array([x for _, _, x in regions])
        return self._modes.states_many(tau, length, x, counts, rows)

    def lattice_states(
        self,
        grid: np.ndarray,
        step: float,
        regions: list[tuple[int, int, float, float, np.ndarray]],
        rows: list[int],
    ) -> np.ndarray:
        """Rows of :meth:`states` for many regions of this kind at points of a uniform
        lattice: region r = (j0, n, a, b, x) holds ``grid[j0 : j0 + n]`` (``grid[j]`` =
        j·step), one after the other (:meth:`_Modes.lattice_states` when the groups are
        modal and the regions many; otherwise as :meth:`states_of_regions`)."""
        if not regions:
            return np.empty((len(rows), 0))
        counts = [n for _, n, *_ in regions]
        if sum(counts) <= 2 * max(counts):
            # a table costs an exponential per row of the largest region: worth it when
            # there are more points than that (a curve's regions, not a solve's one)
            return self.states_of_regions(
                [(grid[j0 : j0 + n] - a, b - a, x) for j0, n, a, b, x in regions], rows
            )
        if self._modes is not None:
            return self._modes.lattice_states(grid, step, regions, rows)
        # groups without eigenvectors: exp(B_g (θ_j − a)) = exp(B_g (j − j0) step)
        # exp(B_g (θ_j0 − a)) (and from the end as in _Modes.lattice_states), a table of
        # matrices and, per region, the short step exp(B_g offset) (offset < step) by
        # Taylor series
        size = max(counts)
        out = np.zeros((sum(counts), len(rows)))
        for g, sl in zip(self.groups, self._slices, strict=True):
            # Q_g[rows] exp(B_g k step), (size, rows, k)
            proj = np.einsum("rk,nkl->nrl", g.basis[rows], g.exp.lattice(step, size))
            offsets = np.array(
                [
                    b - grid[j0 + max(n - 1, 0)] if g.from_end else grid[j0] - a
                    for j0, n, a, b, _ in regions
                ]
            )
            short = _expm_many(g.exp.B, offsets)  # |offset| < step (or ~1e-9 below 0)
            flat = proj.reshape(-1, proj.shape[2])  # rows (k, row) one after the other
            col = 0
            for (_, n, _, _, x), step_in in zip(regions, short, strict=True):
                z = (flat[: n * len(rows)] @ (step_in @ x[sl])).reshape(n, len(rows))
                out[col : col + n] += z[::-1] if g.from_end else z  # Q_g exp(B_g τ_j) x_g
                col += n
        return out.T

    #: Fewest points of a uniform grid evaluated from a table of exp(λ k step): below it
    #: the table's few more array operations cost more than the exponentials they save.
    MIN_PROGRESSION = 48
    #: Fewest lattice points of a region evaluated by :meth:`states_on_lattice`'s table:
    #: finding them and evaluating the others apart costs some 15 array operations.
    MIN_LATTICE = 200

    def states_on_lattice(
        self, theta: np.ndarray, a: float, b: float, x: np.ndarray, step: float
    ) -> np.ndarray:
        """:meth:`states` at increasing θ of the region [a, b] that are, but for a few at
        either end (the switches), the consecutive lattice points k·step (a solve's
        validity grid): those by :meth:`_Modes.states_progression`, the rest directly."""
        if self._modes is None or theta.size < self.MIN_LATTICE:
            return self.states(theta - a, b - a, x)
        k = np.rint(theta * (1.0 / step))
        on = np.flatnonzero(k * step == theta)
        i0, i1 = (int(on[0]), int(on[-1]) + 1) if on.size else (0, 0)
        n = i1 - i0
        if n < self.MIN_LATTICE or on.size != n or int(k[i1 - 1] - k[i0]) != n - 1:
            return self.states(theta - a, b - a, x)
        out = np.empty((6, theta.size))
        out[:, i0:i1] = self._modes.states_progression(float(k[i0]) * step - a, step, n, b - a, x)
        if n < theta.size:  # the points before and after the run, in one evaluation
            y = self.states(np.concatenate([theta[:i0], theta[i1:]]) - a, b - a, x)
            out[:, :i0], out[:, i1:] = y[:, :i0], y[:, i0:]
        return out

    def w_on_grid(self, tau: np.ndarray, step: float, length: float, x: np.ndarray) -> np.ndarray:
        """:meth:`w` at uniform τ (τ_j = τ_0 + j·step, a sign scan's grid)."""
        if self._modes is not None and tau.size >= self.MIN_PROGRESSION:
            return self._modes.w_progression(float(tau[0]), step, tau.size, length, x)
        return self.w(tau, length, x)

    def w(self, tau: np.ndarray, length: float, x: np.ndarray) -> np.ndarray:
        """First component (w) of :meth:`states`."""
        tau = np.asarray(tau, dtype=float)
        if self._modes is not None:
            return self._modes.w(tau, length, x)
        out = np.zeros(tau.size)
        for g, sl in zip(self.groups, self._slices, strict=True):
            arg = length - tau if g.from_end else tau
            out += g.exp.apply_row(arg, x[sl], g.basis[0])
        return out


#: Largest growth exponent accepted for a region solved without splitting its modes.
_MAX_UNSPLIT_GROWTH = 30.0


def _split_thresholds(A: np.ndarray, lam: np.ndarray) -> list[tuple[float, float]]:
    """Candidate thresholds t between the distinct levels of |Re λ|, best first, each with
    the growth exponent π t_c of its central group.

    Central modes |Re λ| ≤ t are scaled at the region's start and grow by up to
    exp(π t_c) over the longest region; splitting modes whose real parts are close costs
    about ‖A‖ / gap in the conditioning of the basis.  Rank by the sum of both exponents.
    """
    r = sorted(abs(x) for x in lam.real.tolist())  # six: Python's sort is cheaper here
    spread = 1e-6 * max(1.0, r[-1])
    levels = [r[0]]
    for x in r[1:]:
        if x - levels[-1] > spread:
            levels.append(x)
    norm = _norm1(A)
    ranked = []
    for k in range(len(levels) + 1):
        growth = math.pi * levels[k - 1] if k else 0.0
        if k == len(levels):
            t, gap = np.inf, np.inf
        elif k == 0:
            t, gap = 0.5 * levels[0], 2.0 * levels[0]
        else:
            t, gap = 0.5 * (levels[k - 1] + levels[k]), levels[k] - levels[k - 1]
        if gap <= spread:
            continue
        split = max(0.0, math.log(norm / gap)) if math.isfinite(gap) else 0.0
        ranked.append((growth + split, growth, t))
    return [(growth, t) for _, growth, t in sorted(ranked)]


def _invariant_subspaces(
    A: np.ndarray, lam: np.ndarray, t: float
) -> list[tuple[np.ndarray, np.ndarray, bool, None]] | None:
    """(orthonormal basis Q, block A_g = Qᵀ A Q, scaled at the end?) of the growing, central
    and decaying groups for threshold t, from ordered real Schur forms (None if one does not
    give the expected dimension)."""
    tests = (
        (lambda re, im: re > t, True),
        (lambda re, im: abs(re) <= t, False),
        (lambda re, im: re < -t, False),
    )
    out = []
    for select, from_end in tests:
        n = int(np.count_nonzero(select(lam.real, lam.imag)))
        if n == 0:
            continue
        T, Z, sdim = scipy.linalg.schur(A, output="real", sort=select)
        if sdim != n:
            return None
        out.append((Z[:, :n], T[:n, :n], from_end, None))
    return out


def _eigen_subspaces(
    A: np.ndarray, lam: np.ndarray, vec: np.ndarray, t: float
) -> list[tuple[np.ndarray, np.ndarray, bool, tuple[np.ndarray, ...]]] | None:
    """As :func:`_invariant_subspaces`, from the eigenvectors: each group's orthonormal
    basis Q from a QR of its real eigenvectors and of the real and imaginary parts of one
    of each conjugate pair (both have the same Re λ, so a pair stays in one group), with the
    group's own eigen-decomposition (λ, Qᵀ v and its inverse) for its exponential.  None if
    a group's eigenvectors are not well conditioned (then the Schur forms are used)."""
    out = []
    # the selections on Python lists (six eigenvalues: numpy calls cost more than this)
    re, im = lam.real.tolist(), lam.imag.tolist()
    for select, from_end in (
        ([r > t for r in re], True),
        ([abs(r) <= t for r in re], False),
        ([r < -t for r in re], False),
    ):
        idx = [i for i, s in enumerate(select) if s]
        if not idx:
            continue
        v = vec[:, idx]
        upper = [i for i in idx if im[i] >= 0.0]
        real = np.concatenate(
            (vec[:, upper].real, vec[:, [i for i in upper if im[i] > 0.0]].imag), axis=1
        )
        if real.shape[1] != len(idx):
            return None  # an unpaired complex eigenvalue: leave it to the Schur form
        q = orthonormal(real)
        vg = q.T @ v
        try:
            inv = _inv(vg)
        except np.linalg.LinAlgError:
            return None
        if not _eig_cond(vg, inv) < _Exponential.MAX_EIG_COND:
            return None
        out.append((q, q.T @ A @ q, from_end, (lam[idx], vg, inv)))
    return out


@dataclass(frozen=True, eq=False)
class LoadedRing:
    """The ring equations of one parameter set, on the inflated ring (independent of θ_L).

    Attributes
    ----------
    params : TireParams
        The inputs.
    R_i : float
        Radius of the inflated ring the loaded problem is solved on [m].
    coef : RingCoefficients
        Dimensionless coefficients for R_i.
    props : dict
        :class:`Propagator` of the "compression" and "tension" regions.
    """

    params: TireParams
    R_i: float
    coef: RingCoefficients
    props: dict[str, Propagator]


@lru_cache(maxsize=512)
def propagator(a: float, s: float, e: float, k_theta: float, k_r: float) -> Propagator:
    """The :class:`Propagator` of one region kind's coefficients (cached: building the mode
    split is a quarter of a preset solve, and a design that changes only K_rT, K_rC or
    θ_L keeps the other kind's matrix A)."""
    c = RingCoefficients(R=1.0, F0=1.0, a=a, s=s, e=e, k_theta=k_theta, k_rT=k_r, k_rC=k_r)
    return Propagator(system_matrix(c, k_r))


@lru_cache(maxsize=256)
def loaded_ring(params: TireParams) -> LoadedRing:
    """The :class:`LoadedRing` of a parameter set (cached)."""
    if params.K_rT == 0.0 and params.K_theta == 0.0:
        raise InputError(
            "K_rT = 0 and K_theta = 0: the belt has no sidewall support where it moves "
            "outward (tension side); make K_rT or K_theta positive"
        )
    # Notes §6: the loaded problem is solved on the inflated ring R_i = R + u_r0(R, P).
    R_i = params.R + inflation_displacement(params.R, params.P, params.b, params.F_p, params.EA)
    coef = RingCoefficients.from_params(
        params.EA, params.EI, params.GA, params.K_theta, params.K_rT, params.K_rC, R_i
    )
    props = {
        kind: propagator(coef.a, coef.s, coef.e, coef.k_theta, coef.k_r(kind))
        for kind in ("compression", "tension")
    }
    return LoadedRing(params=params, R_i=R_i, coef=coef, props=props)
