"""Circumferential sidewall stiffness (2.1.12)-(2.1.22): K_θ = C·P + D, torque, cord loads.

Rotating the belt by ``u_θ0`` stretches and tilts the sidewall cords; the tilt turns part of the
inflation tension into a circumferential load, so ``K_θ = C P + D``. Cord loads are loads on the
belt per unit belt area [Pa], positive radially outward and along positive ``u_θ0``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ._checks import _array, _out, _scalar

__all__ = [
    "k_theta_from_pressure",
    "pressure_coefficient",
    "fit_k_theta_vs_pressure",
    "k_theta_from_torque",
    "torque_from_k_theta",
    "cord_load",
    "cord_loads_exact",
    "cord_loads_small_rotation",
]


def k_theta_from_pressure(P: ArrayLike, C: float, D: float) -> np.ndarray | float:
    """Circumferential sidewall stiffness as a function of inflation pressure (2.1.20).

    Parameters
    ----------
    P : array_like
        Inflation pressure [Pa], >= 0.
    C : float
        Pressure coefficient ``F_p / (P SW)`` [-] (2.1.21), >= 0.
    D : float
        Structural (zero-pressure) stiffness [Pa], >= 0.

    Returns
    -------
    float or ndarray
        ``K_θ = C P + D`` [Pa].
    """
    P = _array("P", P, "Pa", minimum=0.0)
    C = _scalar("C", C, "-", minimum=0.0)
    D = _scalar("D", D, "Pa", minimum=0.0)
    return _out(C * P + D)  # (2.1.20)


def pressure_coefficient(F_p: float, P: float, SW: float) -> float:
    """Pressure coefficient of the circumferential stiffness, ``C = F_p / (P SW)`` (2.1.21).

    Parameters
    ----------
    F_p : float
        Sidewall cord tension from inflation, load per unit circumferential length [N/m], >= 0.
    P : float
        Inflation pressure at which ``F_p`` holds [Pa], > 0.
    SW : float
        Sidewall cord length between its ends [m], > 0.

    Returns
    -------
    float
        ``C`` [-] (Pa per Pa).
    """
    F_p = _scalar("F_p", F_p, "N/m", minimum=0.0)
    P = _scalar("P", P, "Pa", minimum=0.0, strict=True)
    SW = _scalar("SW", SW, "m", minimum=0.0, strict=True)
    return F_p / (P * SW)  # (2.1.21)


def fit_k_theta_vs_pressure(P: ArrayLike, K_theta: ArrayLike) -> tuple[float, float]:
    """Least-squares line ``K_θ = C P + D`` through measured stiffnesses (2.1.20).

    With ``SW`` known, ``F_p = C P SW`` (2.1.21): the thesis's route from torque tests at
    several pressures to ``F_p``.

    Parameters
    ----------
    P : array_like
        Inflation pressures [Pa], >= 0, at least two distinct values.
    K_theta : array_like
        Circumferential stiffness at each pressure [Pa] (e.g. from :func:`k_theta_from_torque`).

    Returns
    -------
    C : float
        Pressure coefficient [-].
    D : float
        Structural stiffness [Pa].
    """
    P = _array("P", P, "Pa", minimum=0.0)
    K = _array("K_theta", K_theta, "Pa")
    if P.ndim != 1 or K.shape != P.shape or np.unique(P).size < 2:
        raise InputError(
            f"P and K_theta must be 1-D of equal length with at least two distinct "
            f"pressures, got shapes {P.shape}, {K.shape}"
        )
    A = np.column_stack([P, np.ones_like(P)])
    (C, D), *_ = np.linalg.lstsq(A, K, rcond=None)
    return float(C), float(D)


def k_theta_from_torque(torque: ArrayLike, R: float, u_theta0: ArrayLike) -> np.ndarray | float:
    """Circumferential stiffness from a torque-rotation test (2.1.22).

    Parameters
    ----------
    torque : array_like
        Torque applied between rim and belt [N·m].
    R : float
        Belt radius [m], > 0.
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m], non-zero.

    Returns
    -------
    float or ndarray
        ``K_θ = T / (2π R² u_θ0)`` [Pa].
    """
    T = _array("torque", torque, "N·m")
    R = _scalar("R", R, "m", minimum=0.0, strict=True)
    u = _array("u_theta0", u_theta0, "m")
    if (u == 0.0).any():
        raise InputError("u_theta0 = 0 m is out of range; allowed range: u_theta0 != 0 m")
    return _out(T / (2.0 * np.pi * R**2 * u))  # (2.1.22)


def torque_from_k_theta(K_theta: ArrayLike, R: float, u_theta0: ArrayLike) -> np.ndarray | float:
    """Torque that rotates the belt by ``u_θ0``, the inverse of (2.1.22).

    Parameters
    ----------
    K_theta : array_like
        Circumferential stiffness [Pa].
    R : float
        Belt radius [m], > 0.
    u_theta0 : array_like
        Circumferential displacement of the belt [m].

    Returns
    -------
    float or ndarray
        ``T = 2π R² K_θ u_θ0`` [N·m].
    """
    K = _array("K_theta", K_theta, "Pa")
    R = _scalar("R", R, "m", minimum=0.0, strict=True)
    u = _array("u_theta0", u_theta0, "m")
    return _out(2.0 * np.pi * R**2 * K * u)  # (2.1.22)


def _cord_args(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> tuple[np.ndarray, float, float, float, float]:
    u = _array("u_theta0", u_theta0, "m")
    SW = _scalar("SW", SW, "m", minimum=0.0, strict=True)
    K_rT = _scalar("K_rT", K_rT, "Pa", minimum=0.0)
    F_p = _scalar("F_p", F_p, "N/m", minimum=0.0)
    b = _scalar("b", b, "m", minimum=0.0, strict=True)
    return u, SW, K_rT, F_p, b


def cord_load(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> np.ndarray | float:
    """Load along the sidewall cords after a belt rotation, (2.1.14)-(2.1.16).

    Parameters
    ----------
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m].
    SW : float
        Sidewall cord length between its ends (end-to-end distance) [m], > 0.
    K_rT : float
        Radial sidewall stiffness in tension [Pa], >= 0.
    F_p : float
        Cord tension from inflation [N/m], >= 0.
    b : float
        Tire width [m], > 0.

    Returns
    -------
    float or ndarray
        ``q_cord = −K_rT ΔSW / b − F_p / b`` [Pa], ``ΔSW = √(u_θ0² + SW²) − SW``; negative =
        the cords pull the belt towards the rim.
    """
    u, SW, K_rT, F_p, b = _cord_args(u_theta0, SW, K_rT, F_p, b)
    dSW = np.hypot(u, SW) - SW  # (2.1.15)
    return _out(-K_rT * dSW / b - F_p / b)  # (2.1.14), (2.1.16)


def cord_loads_exact(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> tuple[np.ndarray | float, np.ndarray | float]:
    """Radial and circumferential components of the de-radialized cord load (2.1.17)-(2.1.18).

    Parameters
    ----------
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m].
    SW : float
        Sidewall cord length between its ends [m], > 0.
    K_rT : float
        Radial sidewall stiffness in tension [Pa], >= 0.
    F_p : float
        Cord tension from inflation [N/m], >= 0.
    b : float
        Tire width [m], > 0.

    Returns
    -------
    q_r_prime : float or ndarray
        Radial load on the belt after the rotation [Pa] (positive outward).
    q_theta : float or ndarray
        Circumferential load on the belt [Pa] (positive along ``u_θ0``; it opposes it).
    """
    u, SW, K_rT, F_p, b = _cord_args(u_theta0, SW, K_rT, F_p, b)
    h = np.hypot(u, SW)
    stretch = (h - SW) / h
    q_r = -K_rT * SW / b * stretch - F_p / b * SW / h  # (2.1.18)
    q_t = -K_rT * u / b * stretch - F_p / b * u / h  # (2.1.18)
    return _out(q_r), _out(q_t)


def cord_loads_small_rotation(
    u_theta0: ArrayLike, SW: float, K_rT: float, F_p: float, b: float
) -> tuple[np.ndarray | float, np.ndarray | float]:
    """Leading-order terms of the cord loads for ``u_θ0 ≪ SW`` (2.1.19).

    Parameters
    ----------
    u_theta0 : array_like
        Circumferential displacement of the belt relative to the rim [m].
    SW : float
        Sidewall cord length between its ends [m], > 0.
    K_rT : float
        Radial sidewall stiffness in tension [Pa], >= 0.
    F_p : float
        Cord tension from inflation [N/m], >= 0.
    b : float
        Tire width [m], > 0.

    Returns
    -------
    q_r : float or ndarray
        ``−F_p/b + (F_p − K_rT SW) u_θ0² / (2 b SW²)`` [Pa], error ``O(u_θ0⁴)``.
    q_theta : float or ndarray
        ``−(F_p / SW) u_θ0 / b`` [Pa], error ``O(u_θ0³)``; the pressure part of ``K_θ`` is
        ``F_p / SW`` [Pa].
    """
    u, SW, K_rT, F_p, b = _cord_args(u_theta0, SW, K_rT, F_p, b)
    q_r = -F_p / b + (F_p - K_rT * SW) / SW**2 * u**2 / (2.0 * b)  # (2.1.19)
    q_t = -(F_p / SW) * u / b  # (2.1.19)
    return _out(q_r), _out(q_t)
