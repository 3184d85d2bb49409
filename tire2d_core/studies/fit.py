"""Fit stiffness parameters to measured load–deflection (and counter-deflection) data.

The thesis ends on "the determination of stiffness parameters that allow the model to match
experimental data is not a trivial matter" (3.5, 5.2–5.3, 6.1); :func:`fit` does it by
nonlinear least squares on the analytical model (``scipy.optimize.least_squares``, 'trf').

* Data: load–deflection (and counter-deflection) points and, optionally, the thesis's other
  two tests: inflation pressure vs expansion (EA, given F_p) and torque vs rotation (K_θ, at
  several pressures C and D of 2.1.20); see :mod:`.fit_inflation_torsion`.
* Free parameters: any of the seven stiffnesses (EA, EI, GA, K_theta, K_rT, K_rC, F_p), shared
  across the pressures of the data, or one value per pressure for the names in
  ``per_pressure``; optionally K_θ = C·P + D (2.1.20) with C and D free instead of K_θ.
  Everything else stays at the start design; P is the measured pressure.
* Model at the measured points: per pressure, one load curve on 16 contact half-angles
  θ_k = θ_max (k/16)^1.5 (plus the origin), then a cubic spline of F over D gives the load
  at each measured deflection, and one of u_r(π) − u_r0 over F the counter-deflection at each
  measured load (both F(θ) and D(θ) increase with θ). Against exact solves at the measured
  deflection the spline is within 5e-5 of the load (tests/test_fit.py), far below the
  scatter of a measurement.
* Residuals: (F_model − F_measured) / s_F at each measured deflection and (c_model −
  c_measured) / s_c at each measured load, (u_model − u_measured) / s_u at each inflation
  point and (T_model − T_measured) / s_T at each torsion point, each s the RMS of the measured
  values of its kind: each kind of data counts in proportion to its own scale.
* Unknowns: ln p for the positive stiffnesses (and C, D), F_p / (P·b) for F_p, so a unit step
  is a comparable change for all (x_scale = 1). Default bounds are the ParamSpec ranges (the
  logarithmic floor where the range starts at 0; F_p ≤ P·b at every pressure).
* A trial point where the model fails (an invalid design, a solve that does not converge, a
  deflection no θ_L ≤ 30° reaches) gets a large constant residual, so the trust region
  rejects it and shrinks; a failure at the start is an error naming the pressure.
* Statistics: Jacobian by forward differences (step 1e-5 in the unknowns), covariance
  s² (JᵀJ)⁻¹ with s² = Σr² / (n − k), standard errors, 95 % intervals with Student's t
  (in ln p for the logarithmic unknowns, so they are ratios), the correlation matrix, and a
  warning for each unknown that the data cannot determine (see :func:`fit`).

See docs/fit.md for the method and the choices.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import least_squares

from ..errors import FitError
from ..model.params import TireParams, preset
from ..model.results import LoadCurve
from ..sidewall import L_REFERENCE
from .fit_inflation_torsion import implied_pre_tension, synthetic_inflation, synthetic_torsion
from .fit_problem import FitProblem
from .fit_statistics import fit_statistics
from .fit_unknowns import K_THETA_C, K_THETA_D, STIFFNESS_NAMES, fitted_parameter_units
from .measurements import InflationMeasurements, Measurements, TorsionMeasurements

__all__ = [
    "STIFFNESS_NAMES",
    "K_THETA_C",
    "K_THETA_D",
    "FitResult",
    "fit",
    "fitted_parameter_units",
    "synthetic_measurements",
    "synthetic_inflation",
    "synthetic_torsion",
]


@dataclass(frozen=True, eq=False)
class FitResult:
    """Fitted parameters, their uncertainty and the fit's residuals.

    Attributes
    ----------
    params : TireParams
        The whole fitted parameter set at the first pressure of the data (the pressure of its
        first line) [SI].
    params_by_pressure : tuple of (float, TireParams)
        (pressure [Pa], fitted set) for each pressure, in the order they first appear in the
        data; they differ in P, in per-pressure parameters and in K_θ when it is C·P + D.
    free : tuple of str
        Labels of the fitted unknowns: a parameter name, ``name@X bar`` for a per-pressure
        one, ``K_theta_C`` [-] and ``K_theta_D`` [Pa] for K_θ = C·P + D.
    values, stderr : dict of str to float
        Fitted value and standard error of each unknown [SI]; stderr is inf where the data
        do not determine the unknown at all (a singular Jacobian direction).
    ci95 : dict of str to (float, float)
        95 % confidence interval [SI] (from ln p for positive stiffnesses: a ratio interval).
    correlation : ndarray
        Correlation matrix of the unknowns, in the order of ``free``.
    residual_load : ndarray
        F_model − F_measured at each measured deflection [N]; nan on lines without one.
    residual_counter_deflection : ndarray
        c_model − c_measured at each measured load [m]; nan on lines without one.
    rms_load_N : float
        RMS of ``residual_load`` [N].
    rms_counter_deflection_m : float
        RMS of ``residual_counter_deflection`` [m] (nan without counter-deflection data).
    condition_number : float
        Of the Jacobian with unit-norm columns [-] (1: independent effects).
    warnings : tuple of str
        Unknowns the data cannot determine, strongly correlated pairs, values at a bound.
    notes : tuple of str
        Adjustments made (start values moved into the bounds, fixed F_p at 0 bar, rejected
        trial points).
    nfev : int
        Model evaluations (each: one load curve per pressure), Jacobian included.
    success : bool
        Whether least squares met a convergence criterion.
    message : str
        least_squares' message.
    curves : tuple of LoadCurve
        The fitted model at each pressure (same order as ``params_by_pressure``), over the
        range of the data, for plotting.
    measurements : Measurements
        The load data fitted.
    inflation, torsion : InflationMeasurements or TorsionMeasurements or None
        The inflation and torsion tests fitted, if any.
    model_expansion, residual_expansion : ndarray
        Model growth of the belt radius from 0 bar, and model − measured, at each inflation
        point [m] (nan at 0 bar, which holds by definition); empty without inflation data.
    model_torque, residual_torque : ndarray
        Model torque, and model − measured, at each torsion point [N·m]; empty without.
    rms_expansion_m, rms_torque_Nm : float
        RMS of the expansion [m] and torque [N·m] residuals (nan without those data).
    SW : float
        Sidewall cord length between its ends used for the implied F_p [m].
    implied_F_p : tuple of (float, float, (float, float))
        With K_θ = C·P + D: (pressure [Pa], F_p = C·P·SW [N/m] (2.1.21), its 95 % interval
        from C's) at each pressure of the load and torsion data; empty otherwise.
    """

    params: TireParams
    params_by_pressure: tuple[tuple[float, TireParams], ...]
    free: tuple[str, ...]
    values: dict[str, float]
    stderr: dict[str, float]
    ci95: dict[str, tuple[float, float]]
    correlation: np.ndarray
    residual_load: np.ndarray
    residual_counter_deflection: np.ndarray
    rms_load_N: float
    rms_counter_deflection_m: float
    condition_number: float
    warnings: tuple[str, ...]
    notes: tuple[str, ...]
    nfev: int
    success: bool
    message: str
    curves: tuple[LoadCurve, ...] = field(repr=False)
    measurements: Measurements = field(repr=False)
    inflation: InflationMeasurements | None = field(default=None, repr=False)
    torsion: TorsionMeasurements | None = field(default=None, repr=False)
    model_expansion: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    residual_expansion: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    model_torque: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    residual_torque: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    rms_expansion_m: float = math.nan
    rms_torque_Nm: float = math.nan
    SW: float = L_REFERENCE
    implied_F_p: tuple[tuple[float, float, tuple[float, float]], ...] = ()

    def unit(self, label: str) -> str:
        """SI unit of an unknown's label."""
        return fitted_parameter_units()[label.split("@")[0]]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary [SI]; non-finite numbers become None."""

        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        def arr(a: np.ndarray) -> list[float | None]:
            return [num(v) for v in a]

        return {
            "params": self.params.to_dict(),
            "params_by_pressure": [
                {"pressure_Pa": P, "pressure_bar": P * 1e-5, "params": p.to_dict()}
                for P, p in self.params_by_pressure
            ],
            "free": list(self.free),
            "units": {k: self.unit(k) for k in self.free},
            "values": {k: num(v) for k, v in self.values.items()},
            "stderr": {k: num(v) for k, v in self.stderr.items()},
            "ci95": {k: [num(a), num(b)] for k, (a, b) in self.ci95.items()},
            "correlation": [arr(row) for row in self.correlation],
            "rms_load_N": num(self.rms_load_N),
            "rms_counter_deflection_m": num(self.rms_counter_deflection_m),
            "residual_load_N": arr(self.residual_load),
            "residual_counter_deflection_m": arr(self.residual_counter_deflection),
            "lines": [int(x) for x in self.measurements.line],
            "rms_expansion_m": num(self.rms_expansion_m),
            "rms_torque_Nm": num(self.rms_torque_Nm),
            "residual_expansion_m": arr(self.residual_expansion),
            "residual_torque_Nm": arr(self.residual_torque),
            "inflation_lines": (
                [int(x) for x in self.inflation.line] if self.inflation is not None else []
            ),
            "torsion_lines": (
                [int(x) for x in self.torsion.line] if self.torsion is not None else []
            ),
            "SW_m": self.SW,
            "implied_F_p": [
                {
                    "pressure_Pa": P,
                    "pressure_bar": P * 1e-5,
                    "F_p": num(F),
                    "ci95": [num(lo), num(hi)],
                }
                for P, F, (lo, hi) in self.implied_F_p
            ],
            "condition_number": num(self.condition_number),
            "warnings": list(self.warnings),
            "notes": list(self.notes),
            "nfev": self.nfev,
            "success": self.success,
            "message": self.message,
        }


def fit(
    measurements: Measurements,
    free: Sequence[str] = ("EI", "GA", "K_rT"),
    *,
    start: TireParams | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    per_pressure: Sequence[str] = (),
    k_theta_linear_in_pressure: bool = False,
    inflation: InflationMeasurements | None = None,
    torsion: TorsionMeasurements | None = None,
    SW: float = L_REFERENCE,
    progress: Callable[[int, float], None] | None = None,
    cancel: threading.Event | None = None,
    max_nfev: int = 100,
    **options: object,
) -> FitResult:
    """Fit free stiffnesses to measured load–deflection (and counter-deflection) points, and
    optionally an inflation and a torsion test (the thesis's four tests, 3.2 and 5.2–5.3).

    Parameters
    ----------
    measurements : Measurements
        From :func:`tire2d_core.studies.measurements.read_measurements` (SI units).
    free : sequence of str
        Parameters to fit, from :data:`STIFFNESS_NAMES`; the others keep their start values.
    start : TireParams or None
        Start design and the fixed values [SI] (default: the thesis's 2 bar set); its P is
        replaced by each measured pressure.
    bounds : dict of str to (float, float), or None
        Lower and upper bound of free parameters [SI] (also ``K_theta_C`` [-] and
        ``K_theta_D`` [Pa]); default: the ParamSpec range (from its logarithmic floor where
        the range starts at 0), F_p within [0, P·b] at every pressure, C in
        [1e-4, 1e7 Pa / P_max], D in [1e2, 1e7] Pa. A per-pressure parameter's bounds apply
        at every pressure.
    per_pressure : sequence of str
        Free parameters fitted with one value per pressure instead of one shared value
        (e.g. ``["F_p"]``: F_p ≤ P·b holds at each pressure; at 0 bar F_p stays 0).
    k_theta_linear_in_pressure : bool
        Fit K_θ = C·P + D (2.1.20) with C [-] and D [Pa] free (needs two or more pressures
        in the load or torsion data); K_θ in ``free`` is then implied.
    inflation : InflationMeasurements or None
        Growth of the belt radius from 0 bar vs pressure (from
        :func:`~tire2d_core.studies.measurements.read_inflation`), fitted with the model's
        u_r0 = R²(P·b − F_p)/EA (2.4.3): it determines EA (given F_p).
    torsion : TorsionMeasurements or None
        Torque vs rotation (from :func:`~tire2d_core.studies.measurements.read_torsion`),
        fitted with T = 2π R² K_θ R ψ (2.1.22): it determines K_θ at its pressures.
    SW : float
        Sidewall cord length between its ends [m] for the F_p that K_θ = C·P + D implies,
        F_p = C·P·SW (2.1.21); default the thesis's reference sidewall chord, 90 mm.
    progress : callable or None
        Called as ``progress(nfev, rms_load_N)`` after every model evaluation.
    cancel : threading.Event or None
        When set, the fit stops with :class:`Cancelled` at the next model evaluation.
    max_nfev : int
        Most residual evaluations of least squares (Jacobians not counted).
    **options
        Passed to :func:`tire2d_core.load_curve` (``m``, ``corrected``, ``sidewall_law``).

    Returns
    -------
    FitResult

    Raises
    ------
    FitError
        Bad options, fewer data than unknowns + 1, a per-pressure parameter an inflation or
        torsion point needs at a pressure without load data, or a start design the model
        cannot solve at the data.
    Cancelled
        ``cancel`` was set.

    Notes
    -----
    An unknown gets a warning when (i) the RMS change of the scaled residuals per unit of
    ln p is below 1e-3 (a 100 % change of the parameter moves the model by less than 0.1 %
    of the measured scale: no test of this kind can see it), (ii) its relative standard error
    exceeds 50 % (its 95 % interval spans more than a factor of about 2.7 either way), or
    (iii) it lies in a singular direction of the Jacobian; a pair gets one when |correlation|
    > 0.98, and a value that ends at a bound is named (its interval is then not meaningful).
    """
    if not isinstance(measurements, Measurements):
        raise FitError(f"measurements must be a Measurements, got {type(measurements).__name__}")
    start = preset("thesis-2bar") if start is None else start
    if not isinstance(start, TireParams):
        raise FitError(f"start must be a TireParams, got {type(start).__name__}")
    if inflation is not None and not isinstance(inflation, InflationMeasurements):
        raise FitError(
            f"inflation must be an InflationMeasurements, got {type(inflation).__name__}"
        )
    if torsion is not None and not isinstance(torsion, TorsionMeasurements):
        raise FitError(f"torsion must be a TorsionMeasurements, got {type(torsion).__name__}")
    if not (isinstance(SW, int | float) and math.isfinite(SW) and SW > 0):
        raise FitError(f"SW = {SW!r} m is out of range; allowed range: SW > 0 m")
    m = measurements
    problem = FitProblem(
        m,
        free,
        start,
        bounds=dict(bounds or {}),
        per_pressure=tuple(per_pressure),
        k_theta_linear_in_pressure=bool(k_theta_linear_in_pressure),
        options=dict(options),
        progress=progress,
        cancel=cancel,
        inflation=inflation,
        torsion=torsion,
    )
    problem.evaluate_start()
    res = least_squares(
        problem.residuals,
        problem.x0,
        jac=problem.jacobian,
        bounds=(problem.lower, problem.upper),
        method="trf",
        x_scale=1.0,
        max_nfev=max_nfev,
    )
    x = res.x
    r, J, F, c, u, T = problem.final(x)
    stats = fit_statistics(problem.unknowns, x, r, J, res.active_mask)
    notes = list(problem.notes)
    warnings = list(stats.warnings)
    implied: tuple[tuple[float, float, tuple[float, float]], ...] = ()
    if k_theta_linear_in_pressure:
        k_pressures = list(problem.pressures)
        if torsion is not None:
            k_pressures += [float(P) for P in torsion.pressures if float(P) not in k_pressures]
        implied, more = implied_pre_tension(stats.values, stats.ci95, k_pressures, SW, start.b)
        warnings += more
    du = u - inflation.expansion if inflation is not None else np.empty(0)
    dT = T - torsion.torque if torsion is not None else np.empty(0)
    if (note := problem.failure_note()) is not None:
        notes.append(note)

    params = problem.params_at(x)
    pressures = problem.pressures
    dF = F - m.load
    dc = c - m.counter_deflection
    rms_F = float(np.sqrt(np.nanmean(dF**2))) if np.any(np.isfinite(dF)) else math.nan
    rms_c = float(np.sqrt(np.nanmean(dc**2))) if np.any(np.isfinite(dc)) else math.nan
    first = pressures.index(float(m.pressure[0]))
    return FitResult(
        params=params[first],
        params_by_pressure=tuple(zip(pressures, params, strict=True)),
        free=tuple(u.label for u in problem.unknowns),
        values=stats.values,
        stderr=stats.stderr,
        ci95=stats.ci95,
        correlation=stats.correlation,
        residual_load=dF,
        residual_counter_deflection=dc,
        rms_load_N=rms_F,
        rms_counter_deflection_m=rms_c,
        condition_number=stats.condition_number,
        warnings=tuple(warnings),
        notes=tuple(notes),
        nfev=problem.nfev,
        success=bool(res.status > 0),
        message=str(res.message),
        curves=problem.plot_curves(params),
        measurements=m,
        inflation=inflation,
        torsion=torsion,
        model_expansion=u,
        residual_expansion=du,
        model_torque=T,
        residual_torque=dT,
        rms_expansion_m=_rms(du),
        rms_torque_Nm=_rms(dT),
        SW=float(SW),
        implied_F_p=implied,
    )


def _rms(d: np.ndarray) -> float:
    """RMS of the finite entries of ``d``, nan if none."""
    d = d[np.isfinite(d)]
    return float(np.sqrt(np.mean(d**2))) if d.size else math.nan


def synthetic_measurements(
    params: TireParams,
    pressures_Pa: Sequence[float],
    deflections_m: Sequence[float],
    *,
    noise: float = 0.0,
    counter_deflection: bool = False,
    seed: int = 0,
    **options: object,
) -> Measurements:
    """Measurements computed from known parameters (exact solves), optionally with noise.

    For tests, benchmarks and demonstrations of :func:`fit`.

    Parameters
    ----------
    params : TireParams
        The "true" design [SI]; its P is replaced by each pressure.
    pressures_Pa : sequence of float
        Inflation pressures [Pa].
    deflections_m : sequence of float
        Deflections measured at every pressure [m].
    noise : float
        Relative standard deviation of Gaussian noise on each load, and, relative to the RMS
        counter-deflection, on each counter-deflection [-].
    counter_deflection : bool
        Also give the counter-deflection at each point.
    seed : int
        Of the random generator (reproducible noise).
    **options
        Passed to :func:`tire2d_core.studies.sensitivity.solve_at_deflection`.
    """
    from .sensitivity import solve_at_deflection

    rng = np.random.default_rng(seed)
    P, D, F, c = [], [], [], []
    for p_val in pressures_Pa:
        p = params.replace(P=float(p_val))
        for d in deflections_m:
            sol = solve_at_deflection(p, float(d), **options)
            P.append(float(p_val))
            D.append(float(d))
            F.append(sol.load)
            c.append(sol.counter_deflection)
    F_arr = np.array(F) * (1.0 + noise * rng.standard_normal(len(F)))
    c_arr = np.array(c)
    c_arr = c_arr + noise * float(np.sqrt(np.mean(c_arr**2))) * rng.standard_normal(len(c))
    return Measurements.from_arrays(
        P, D, F_arr, c_arr if counter_deflection else None, source="<synthetic>"
    )
