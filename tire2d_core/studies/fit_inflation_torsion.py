"""The inflation and torsion tests in a fit: the model's expansion and torque, start values
from the data, the F_p that K_θ = C·P + D implies, and synthetic tests for round trips.

* Inflation (thesis 5.2, "inflation pressure vs expansion"): the belt radius grows from 0 bar
  by the model's own u_r0 = R²(P·b − F_p)/EA (2.4.3), the
  :func:`tire2d_core.model.ring.inflation_displacement` that puts the loaded problem on the
  inflated ring R_i = R + u_r0 (model notes §6); at 0 bar F_p ≤ P·b = 0, so the growth from
  0 bar is u_r0 itself.
* Torsion (2.1.22): a rotation ψ of the belt relative to the rim is u_θ0 = R ψ and needs the
  torque T = 2π R² K_θ u_θ0, with the uninflated R as in the thesis (R_i/R − 1 is about 1e-3
  at 2 bar, below a torsion rig's scatter) and K_θ at the test's pressure.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..errors import FitError
from ..model.params import TireParams
from ..model.ring import inflation_displacement
from ..sidewall import fit_k_theta_vs_pressure, k_theta_from_torque, torque_from_k_theta
from .fit_unknowns import K_THETA_C, K_THETA_D, Unknown, in_bar, value_at
from .measurements import InflationMeasurements, TorsionMeasurements

__all__ = [
    "model_expansion",
    "model_torque",
    "check_test_pressures",
    "start_values_from_tests",
    "implied_pre_tension",
    "synthetic_inflation",
    "synthetic_torsion",
]


def model_expansion(
    start: TireParams,
    unknowns: list[Unknown],
    x: np.ndarray,
    data: InflationMeasurements,
    index: np.ndarray,
) -> np.ndarray:
    """Model growth of the belt radius from 0 bar [m] at the inflation points ``index``."""
    P = data.pressure[index]
    out = np.empty(P.size)
    for Pk in np.unique(P):
        EA = value_at(start, unknowns, x, "EA", float(Pk))
        F_p = value_at(start, unknowns, x, "F_p", float(Pk))
        out[P == Pk] = inflation_displacement(start.R, float(Pk), start.b, F_p, EA)  # (2.4.3)
    return out


def model_torque(
    start: TireParams, unknowns: list[Unknown], x: np.ndarray, data: TorsionMeasurements
) -> np.ndarray:
    """Model torque [N·m] at each torsion point: T = 2π R² K_θ (R ψ) (2.1.22)."""
    out = np.empty(len(data))
    R = start.R
    for Pk in np.unique(data.pressure):
        sel = data.pressure == Pk
        K = value_at(start, unknowns, x, "K_theta", float(Pk))
        out[sel] = torque_from_k_theta(K, R, R * data.rotation[sel])  # (2.1.22)
    return out


def check_test_pressures(
    load_pressures: Sequence[float],
    per_pressure: Sequence[str],
    inflation_pressures: Sequence[float],
    torsion_pressures: Sequence[float],
    start: TireParams,
    free: Sequence[str],
) -> None:
    """FitError when an inflation or torsion point needs a per-pressure parameter at a
    pressure without load data, or a fixed F_p above P·b at an inflation pressure."""
    loads = {float(P) for P in load_pressures}
    for kind, names, pressures in (
        ("inflation", ("EA", "F_p"), inflation_pressures),
        ("torsion", ("K_theta",), torsion_pressures),
    ):
        for name in (n for n in names if n in per_pressure):
            missing = sorted({float(P) for P in pressures} - loads)
            if missing:
                raise FitError(
                    f"{name} is fitted per pressure, so it is known only at the load "
                    f"pressures ({', '.join(in_bar(P) for P in sorted(loads))}); the {kind} "
                    f"data at {in_bar(missing[0])} need it there: share it across "
                    f"pressures{' or fit K_θ = C·P + D' if name == 'K_theta' else ''}, or "
                    f"give {kind} points only at the load pressures"
                )
    if "F_p" not in free:
        for P in inflation_pressures:
            if start.F_p > P * start.b:
                raise FitError(
                    f"the start F_p = {start.F_p:g} N/m exceeds P·b = {P * start.b:g} N/m "
                    f"at the inflation pressure {in_bar(P)}; lower it or fit F_p"
                )


def start_values_from_tests(
    start: TireParams,
    free: Sequence[str],
    per_pressure: Sequence[str],
    linear_k: bool,
    inflation: InflationMeasurements | None,
    torsion: TorsionMeasurements | None,
    notes: list[str],
) -> dict[str, float]:
    """Start values read off the tests directly (EA from the inflation data, K_θ or C and D
    from the torsion data), by unknown label; what is done goes to ``notes``."""
    out: dict[str, float] = {}
    if inflation is not None and "EA" in free and "EA" not in per_pressure:
        sel = (inflation.pressure > 0) & (inflation.expansion > 0)
        if sel.any():
            P = inflation.pressure[sel]
            F_p = np.minimum(start.F_p, P * start.b)
            EA = float(np.median(start.R**2 * (P * start.b - F_p) / inflation.expansion[sel]))
            if EA > 0:
                out["EA"] = EA
                notes.append(
                    f"EA starts at {EA:.4g} N, R²(P·b − F_p)/expansion (2.4.3) of the "
                    "inflation data (median)"
                )
    if torsion is not None:
        sel = torsion.rotation != 0
        P = torsion.pressure[sel]
        K = np.asarray(
            k_theta_from_torque(torsion.torque[sel], start.R, start.R * torsion.rotation[sel])
        )
        if linear_k and np.unique(P).size >= 2:
            C, D = fit_k_theta_vs_pressure(P, K)  # (2.1.20) through T/(2π R² u_θ0) (2.1.22)
            if C > 0 and D > 0:
                out[K_THETA_C], out[K_THETA_D] = C, D
                notes.append(
                    f"K_θ = C·P + D (2.1.20): C = {C:.4g} and D = {D:.4g} Pa start from a "
                    "line through T/(2π R² u_θ0) (2.1.22) of the torsion data"
                )
        elif not linear_k and "K_theta" in free and "K_theta" not in per_pressure:
            out["K_theta"] = float(np.median(K))
            notes.append(
                f"K_theta starts at {out['K_theta']:.4g} Pa, T/(2π R² u_θ0) (2.1.22) of the "
                "torsion data (median)"
            )
    return out


def implied_pre_tension(
    values: dict[str, float],
    ci95: dict[str, tuple[float, float]],
    pressures: Sequence[float],
    SW: float,
    b: float,
) -> tuple[tuple[tuple[float, float, tuple[float, float]], ...], list[str]]:
    """F_p = C·P·SW (2.1.21) at each pressure [N/m] with the interval of C, and a warning
    where it exceeds P·b (more pre-tension than the inflation load on the belt)."""
    C = values[K_THETA_C]
    lo, hi = ci95[K_THETA_C]
    out, warnings = [], []
    for P in pressures:
        F_p = C * P * SW  # (2.1.21)
        out.append((float(P), F_p, (lo * P * SW, hi * P * SW)))
        if P > 0 and F_p > P * b:
            warnings.append(
                f"the F_p that C implies at {in_bar(P)}, C·P·SW = {F_p:.4g} N/m with "
                f"SW = {SW * 1e3:g} mm, exceeds P·b = {P * b:.4g} N/m: the pressure part of "
                "K_θ is larger than this sidewall's membrane gives (check SW)"
            )
    return tuple(out), warnings


def synthetic_inflation(
    params: TireParams,
    pressures_Pa: Sequence[float],
    *,
    noise: float = 0.0,
    seed: int = 0,
    F_p_of: dict[float, float] | None = None,
) -> InflationMeasurements:
    """Inflation test computed from known parameters: growth of the belt radius from 0 bar.

    Parameters
    ----------
    params : TireParams
        The "true" design [SI]; its P is replaced by each pressure.
    pressures_Pa : sequence of float
        Test pressures [Pa].
    noise : float
        Standard deviation of Gaussian noise on each expansion, relative to the RMS
        expansion [-].
    seed : int
        Of the random generator.
    F_p_of : dict of float to float, optional
        F_p [N/m] at each pressure (default ``params.F_p``, cut to P·b).
    """
    rng = np.random.default_rng(seed)
    P = np.asarray(pressures_Pa, dtype=float)
    F_p = np.array([(F_p_of or {}).get(float(Pk), min(params.F_p, Pk * params.b)) for Pk in P])
    u = np.array(
        [
            inflation_displacement(params.R, float(Pk), params.b, float(f), params.EA)
            for Pk, f in zip(P, F_p, strict=True)
        ]
    )
    scale = float(np.sqrt(np.mean(u[P > 0] ** 2))) if np.any(P > 0) else 0.0
    u = np.where(P > 0, np.abs(u + noise * scale * rng.standard_normal(P.size)), 0.0)
    return InflationMeasurements.from_arrays(P, u, source="<synthetic>")


def synthetic_torsion(
    params: TireParams,
    pressures_Pa: Sequence[float],
    rotations_rad: Sequence[float],
    *,
    k_theta: dict[float, float] | None = None,
    noise: float = 0.0,
    seed: int = 0,
) -> TorsionMeasurements:
    """Torsion test computed from known parameters: T = 2π R² K_θ (R ψ) (2.1.22).

    Parameters
    ----------
    params : TireParams
        The "true" design [SI].
    pressures_Pa : sequence of float
        Test pressures [Pa]; every rotation is tested at each.
    rotations_rad : sequence of float
        Rotations of the belt relative to the rim [rad].
    k_theta : dict of float to float, optional
        K_θ [Pa] at each pressure (default ``params.K_theta`` at all).
    noise : float
        Relative standard deviation of Gaussian noise on each torque [-].
    seed : int
        Of the random generator.
    """
    rng = np.random.default_rng(seed)
    P, rot, T = [], [], []
    for Pk in pressures_Pa:
        K = (k_theta or {}).get(float(Pk), params.K_theta)
        for psi in rotations_rad:
            P.append(float(Pk))
            rot.append(float(psi))
            T.append(float(torque_from_k_theta(K, params.R, params.R * psi)))
    T_arr = np.array(T) * (1.0 + noise * rng.standard_normal(len(T)))
    return TorsionMeasurements.from_arrays(P, rot, T_arr, source="<synthetic>")


def rms(values: np.ndarray, fallback: float) -> float:
    """RMS of ``values`` (the scale of one kind of residual), ``fallback`` if 0 or empty."""
    s = float(np.sqrt(np.mean(values**2))) if values.size else 0.0
    return s if s > 0 and math.isfinite(s) else fallback
