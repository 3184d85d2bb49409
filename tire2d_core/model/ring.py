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

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg

from ..errors import InputError
from .params import TireParams

__all__ = [
    "inflation_displacement",
    "RingCoefficients",
    "system_matrix",
    "Propagator",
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


class Propagator:
    """Exact solution operator exp(A τ) of a constant-coefficient region.

    Uses the eigen-decomposition when it is well conditioned (fast, vectorized over τ) and
    the matrix exponential (scaling and squaring) otherwise, e.g. for K_θ = 0 where A is
    defective.  ``growth`` is the largest |Re λ|: multiple shooting keeps every step
    ``τ ≤ STEP_GROWTH / growth`` so no step amplifies by more than e^STEP_GROWTH.
    """

    #: Largest exponent per shooting step (exp(5) ≈ 150).
    STEP_GROWTH = 5.0
    #: Eigenvector condition number above which exp(A τ) is computed by expm.
    MAX_EIG_COND = 1e5

    def __init__(self, A: np.ndarray) -> None:
        self.A = A
        lam, vec = np.linalg.eig(A)
        self.growth = float(np.max(np.abs(lam.real)))
        try:
            inv = np.linalg.inv(vec)
            cond = np.linalg.norm(vec, 1) * np.linalg.norm(inv, 1)
        except np.linalg.LinAlgError:
            cond = np.inf
        self.modal = bool(np.isfinite(cond) and cond < self.MAX_EIG_COND)
        if self.modal:
            self.lam = lam
            self.vec = vec
            self.vec_inv = inv

    def matrix(self, tau: float) -> np.ndarray:
        """exp(A τ) for one τ."""
        if self.modal:
            return ((self.vec * np.exp(self.lam * tau)) @ self.vec_inv).real
        return scipy.linalg.expm(self.A * tau)

    def apply(self, tau: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """exp(A τ_j) y0 for an array of τ; returns shape (6, len(τ))."""
        tau = np.asarray(tau, dtype=float)
        if self.modal:
            coef = self.vec_inv @ y0
            return (self.vec @ (np.exp(np.outer(self.lam, tau)) * coef[:, None])).real
        if tau.size == 0:
            return np.zeros((6, 0))
        return self._march(tau, y0)

    def _march(self, tau: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """exp(A τ_j) y0 without eigenvectors: step from one sorted τ to the next with
        exp(A Δτ), reusing the exponential of equal steps (grids are mostly uniform).
        Every τ here lies within one shooting step (growth ≤ e⁵), so marching is stable."""
        order = np.argsort(tau)
        ts = tau[order]
        out = np.empty((6, tau.size))
        gaps = np.diff(ts)
        if ts.size > 8 and gaps[0] > 0.0 and np.all(np.abs(gaps - gaps[0]) <= 1e-9 * gaps[0]):
            # a uniform grid (sign scans): powers of exp(A h) by doubling, vectorized
            y1 = scipy.linalg.expm(self.A * ts[0]) @ y0
            powers = np.empty((ts.size, 6, 6))
            powers[0] = np.eye(6)
            powers[1] = scipy.linalg.expm(self.A * gaps[0])
            k = 2
            while k < ts.size:
                m = min(k, ts.size - k)
                powers[k : k + m] = (powers[k - 1] @ powers[1]) @ powers[:m]
                k += m
            out[:, order] = (powers @ y1).T
            return out
        steps: dict[float, np.ndarray] = {}
        y, t_prev = y0, 0.0
        for j, t in enumerate(ts):
            d = t - t_prev
            if d != 0.0:
                key = round(d, 15)
                mat = steps.get(key)
                if mat is None:
                    mat = steps[key] = scipy.linalg.expm(self.A * d)
                y = mat @ y
                t_prev = t
            out[:, order[j]] = y
        return out

    def apply_w(self, tau: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """First component (w) of exp(A τ_j) y0 for an array of τ."""
        if self.modal:
            coef = (self.vec_inv @ y0) * self.vec[0]
            return (np.exp(np.outer(tau, self.lam)) @ coef).real
        return self.apply(tau, y0)[0]

    def pieces(self, length: float) -> int:
        """Number of equal shooting steps for an interval of this length."""
        return max(1, int(np.ceil(length * self.growth / self.STEP_GROWTH)))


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
        kind: Propagator(system_matrix(coef, coef.k_r(kind))) for kind in ("compression", "tension")
    }
    return LoadedRing(params=params, R_i=R_i, coef=coef, props=props)
