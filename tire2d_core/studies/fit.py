"""Fit stiffness parameters to measured load–deflection (and counter-deflection) data.

The thesis ends on "the determination of stiffness parameters that allow the model to match
experimental data is not a trivial matter" (3.5, 5.2–5.3, 6.1); :func:`fit` does it by
nonlinear least squares on the analytical model (``scipy.optimize.least_squares``, 'trf').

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
  c_measured) / s_c at each measured load, with s_F and s_c the RMS of the measured loads and
  counter-deflections: each kind of data counts in proportion to its own scale.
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
from scipy.interpolate import CubicSpline
from scipy.optimize import least_squares
from scipy.stats import t as student_t

from ..errors import Cancelled, ConvergenceError, FitError
from ..model.params import THETA_L_MAX_DEG, TireParams, parameter_specs, preset
from ..model.results import LoadCurve
from ..model.solver import load_curve, solve
from .measurements import Measurements

__all__ = [
    "STIFFNESS_NAMES",
    "K_THETA_C",
    "K_THETA_D",
    "FitResult",
    "fit",
    "fitted_parameter_units",
    "synthetic_measurements",
]

#: The parameters a fit may free.
STIFFNESS_NAMES: tuple[str, ...] = ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p")
#: Names of the coefficients of K_θ = C·P + D (2.1.20) when K_θ is linear in pressure.
K_THETA_C, K_THETA_D = "K_theta_C", "K_theta_D"

_N_NODES = 16  # contact half-angles per load curve
_NODE_POWER = 1.5  # θ_k = θ_max (k/N)^1.5: denser at small θ where F(D) bends most
_MARGIN = 1.15  # the curve reaches 15 % beyond the largest measured deflection
_FD_STEP = 1e-5  # forward-difference step in the unknowns
_PENALTY = 1e3  # residual of a failed trial point (scaled residuals are O(0.01))
_STDERR_LIMIT = 0.5  # relative standard error above which a parameter is undetermined
_SENSITIVITY_LIMIT = 1e-3  # RMS of ∂(F/s_F)/∂ln p below which the data do not see p
_CORRELATION_LIMIT = 0.98


def fitted_parameter_units() -> dict[str, str]:
    """SI unit of every name a fit can report (the stiffnesses, K_theta_C, K_theta_D)."""
    units = {s.name: s.unit for s in parameter_specs() if s.name in STIFFNESS_NAMES}
    units[K_THETA_C] = "-"
    units[K_THETA_D] = "Pa"
    return units


@dataclass(frozen=True)
class _Unknown:
    label: str  # "EI", "F_p@2bar", "K_theta_C"
    name: str  # TireParams field, or K_THETA_C / K_THETA_D
    pressure: float | None  # Pa, for a per-pressure unknown
    log: bool
    scale: float  # linear unknowns: value = scale * x
    lower: float  # SI
    upper: float
    start: float

    def value(self, x: float) -> float:
        return math.exp(x) if self.log else self.scale * x

    def unknown(self, value: float) -> float:
        return math.log(value) if self.log else value / self.scale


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
        The data fitted.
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
            "condition_number": num(self.condition_number),
            "warnings": list(self.warnings),
            "notes": list(self.notes),
            "nfev": self.nfev,
            "success": self.success,
            "message": self.message,
        }


def _exp(x: float) -> float:
    return math.exp(x) if x < 700.0 else math.inf


def _bar(P: float) -> str:
    return f"{P * 1e-5:g} bar"


class _TrialFailed(Exception):
    pass


class _PressureModel:
    """The model at one pressure: a load curve on a θ grid covering the data, splined."""

    def __init__(self, m: Measurements, P: float, options: dict[str, object]) -> None:
        idx = m.at(P)
        self.P = P
        self.idx_D = idx[np.isfinite(m.deflection[idx])]
        self.idx_c = idx[np.isfinite(m.counter_deflection[idx])]
        self.D = m.deflection[self.idx_D]
        self.F_D = m.load[self.idx_D]
        self.F_c = m.load[self.idx_c]
        self.c = m.counter_deflection[self.idx_c]
        self.D_need = float(self.D.max()) if self.D.size else 0.0
        self.F_need = float(self.F_c.max()) if self.F_c.size else 0.0
        self.options = options
        self.theta_max: float | None = None
        self.version = 0

    def _nodes(self, theta_max: float, n: int = _N_NODES) -> tuple[float, ...]:
        return tuple(theta_max * (k / n) ** _NODE_POWER for k in range(1, n + 1))

    def _covers(self, curve: LoadCurve) -> float:
        """Factor by which θ_max must grow (≤ 1: the curve covers the data)."""
        need = 0.0
        if self.D_need:
            need = max(need, self.D_need * _MARGIN / curve.deflection[-1])
        if self.F_need:
            need = max(need, self.F_need * _MARGIN / float(np.max(curve.load)))
        return need

    def _curve(self, p: TireParams) -> LoadCurve:
        if self.theta_max is None:
            probe = solve(p, 10.0, n_theta=3, **self.options)
            grow = max(
                self.D_need * _MARGIN / probe.deflection if self.D_need else 0.0,
                self.F_need * _MARGIN / probe.load if self.F_need else 0.0,
            )
            self.theta_max = min(THETA_L_MAX_DEG, max(1.0, 10.0 * grow))
        curve = load_curve(p, self._nodes(self.theta_max), **self.options)
        for _ in range(4):
            grow = self._covers(curve)
            if grow <= 1.0:
                return curve
            if self.theta_max >= THETA_L_MAX_DEG:
                what = (
                    f"deflection {self.D_need * 1e3:.4g} mm"
                    if self.D_need and self.D_need * _MARGIN > curve.deflection[-1]
                    else f"load {self.F_need * 1e-3:.4g} kN"
                )
                raise _TrialFailed(
                    f"at {_bar(self.P)} the {what} is beyond what θ_L ≤ {THETA_L_MAX_DEG:g}° "
                    "gives for this design"
                )
            self.theta_max = min(THETA_L_MAX_DEG, self.theta_max * max(grow, 1.05))
            self.version += 1
            curve = load_curve(p, self._nodes(self.theta_max), **self.options)
        raise _TrialFailed(f"at {_bar(self.P)} the load curve does not reach the data")

    def evaluate(self, p: TireParams) -> tuple[np.ndarray, np.ndarray]:
        """Model load at the measured deflections [N] and counter-deflection at the
        measured loads [m]."""
        curve = self._curve(p)
        D = np.r_[0.0, curve.deflection]
        F = np.r_[0.0, curve.load]
        if np.any(np.diff(D) <= 0.0):
            raise _TrialFailed(
                f"at {_bar(self.P)} the deflection does not increase with θ_L for this design"
            )
        F_at_D = CubicSpline(D, F)(self.D) if self.D.size else np.empty(0)
        if not self.F_c.size:
            return F_at_D, np.empty(0)
        # c over F on the rising part of the load curve (it may peak at large θ_L)
        falls = np.flatnonzero(np.diff(F) <= 0.0)
        k = int(falls[0]) + 1 if falls.size else F.size
        if F[k - 1] < self.F_need:
            raise _TrialFailed(
                f"at {_bar(self.P)} the model's load peaks at "
                f"{F[k - 1] * 1e-3:.4g} kN, below the measured "
                f"{self.F_need * 1e-3:.4g} kN"
            )
        c = np.r_[0.0, curve.counter_deflection]
        return F_at_D, CubicSpline(F[:k], c[:k])(self.F_c)

    def plot_curve(self, p: TireParams) -> LoadCurve:
        theta_max = self.theta_max or 20.0
        return load_curve(p, self._nodes(theta_max, 40), **self.options)


def _spec_bounds(name: str) -> tuple[float, float, bool]:
    specs = {s.name: s for s in parameter_specs()}
    s = specs[name]
    lower = s.minimum if s.minimum > 0 or not s.log else s.log_floor
    return lower, s.maximum, s.log


def _unknowns(
    m: Measurements,
    free: Sequence[str],
    start: TireParams,
    bounds: dict[str, tuple[float, float]],
    per_pressure: Sequence[str],
    linear_k: bool,
    notes: list[str],
) -> list[_Unknown]:
    pressures = [float(P) for P in m.pressures]
    b = start.b
    free = list(dict.fromkeys(free))
    unknown_names = set(free) - set(STIFFNESS_NAMES)
    if unknown_names:
        raise FitError(
            f"cannot fit {', '.join(sorted(unknown_names))}; free parameters are "
            f"chosen from {', '.join(STIFFNESS_NAMES)}"
        )
    bad_pp = set(per_pressure) - set(free)
    if bad_pp:
        raise FitError(f"per-pressure parameter(s) {', '.join(sorted(bad_pp))} must also be free")
    if linear_k:
        if len(pressures) < 2:
            raise FitError(
                "K_θ = C·P + D needs data at two or more pressures; the data have "
                f"one ({_bar(pressures[0])})"
            )
        if "K_theta" in per_pressure:
            raise FitError("K_theta cannot be both per-pressure and C·P + D; choose one")
        free = [n for n in free if n != "K_theta"]
    if not free and not linear_k:
        raise FitError(f"no free parameters; choose some of {', '.join(STIFFNESS_NAMES)}")
    extra = set(bounds) - set(free) - ({K_THETA_C, K_THETA_D} if linear_k else set())
    if extra:
        raise FitError(f"bounds given for {', '.join(sorted(extra))}, which is not fitted")

    def make(
        name: str,
        P: float | None,
        lo: float,
        hi: float,
        log: bool,
        start_value: float,
        scale: float = 1.0,
        cap: float = math.inf,
    ) -> _Unknown:
        """``cap``: a further upper limit the user's bounds are cut to (F_p ≤ P·b)."""
        label = name if P is None else f"{name}@{_bar(P)}"
        if name in bounds:
            ulo, uhi = (float(v) for v in bounds[name])
            if not (math.isfinite(ulo) and math.isfinite(uhi)) or not ulo < uhi:
                raise FitError(f"bounds of {name}: need lower < upper, got [{ulo:g}, {uhi:g}]")
            if ulo < lo or uhi > hi:
                raise FitError(
                    f"bounds of {name} [{ulo:g}, {uhi:g}] leave its allowed range [{lo:g}, {hi:g}]"
                )
            lo, hi = ulo, uhi
        hi = min(hi, cap)
        if not lo < hi:
            raise FitError(
                f"bounds of {label}: the lower bound {lo:g} is not below the upper "
                f"limit P·b = {hi:g} N/m"
            )
        v = start_value
        if log and v <= 0.0:
            v = math.sqrt(lo * hi)
            notes.append(
                f"{label} starts at {v:.3g} (the geometric mean of its bounds): its "
                "start value 0 cannot start a fit in ln p"
            )
        elif not lo <= v <= hi:
            v = min(max(v, lo), hi)
            notes.append(
                f"{label} starts at its bound {v:.3g} (its start value "
                f"{start_value:.3g} is outside [{lo:.3g}, {hi:.3g}])"
            )
        return _Unknown(label, name, P, log, scale, lo, hi, v)

    out: list[_Unknown] = []
    for name in free:
        lo, hi, log = _spec_bounds(name)
        targets: list[float | None] = list(pressures) if name in per_pressure else [None]
        for P in targets:
            if name == "F_p":
                P_lim = min(pressures) if P is None else P
                if P_lim * b <= 0.0:
                    if P is None:
                        raise FitError(
                            "F_p cannot be shared across pressures here: F_p ≤ P·b is 0 at "
                            f"{_bar(P_lim)}; fit it per pressure (per_pressure / "
                            "--per-pressure F_p), which keeps it 0 at 0 bar"
                        )
                    notes.append(f"F_p@{_bar(P)} stays 0 (F_p ≤ P·b = 0 at 0 bar)")
                    continue
                scale = max(pressures) * b if P is None else P * b
                out.append(make(name, P, 0.0, hi, False, start.F_p, scale, cap=P_lim * b))
            else:
                out.append(make(name, P, lo, hi, log, getattr(start, name)))
    if linear_k:
        P_ref = start.P if start.P > 0 else max(pressures)
        K0 = start.K_theta if start.K_theta > 0 else 6e4
        c_hi = 1e7 / max(pressures)
        out.append(make(K_THETA_C, None, 1e-4, c_hi, True, min(K0 / (2 * P_ref), c_hi / 2)))
        out.append(make(K_THETA_D, None, 1e2, 1e7, True, K0 / 2))
        notes.append(
            "K_θ = C·P + D (2.1.20): C and D start at half of the start K_θ each "
            f"(structural and membrane halves at {_bar(P_ref)}, thesis 2.1.2)"
        )
    if not out:
        raise FitError("no parameter is left to fit")
    return out


def _params_at(
    start: TireParams, pressures: list[float], unknowns: list[_Unknown], x: np.ndarray
) -> list[TireParams]:
    out = []
    for P in pressures:
        values = {"P": P}
        C = D = None
        for u, xi in zip(unknowns, x, strict=True):
            v = u.value(float(xi))
            if u.name == K_THETA_C:
                C = v
            elif u.name == K_THETA_D:
                D = v
            elif u.pressure is None or u.pressure == P:
                values[u.name] = v
        if C is not None and D is not None:
            values["K_theta"] = C * P + D  # (2.1.20)
        if "F_p" in values:
            values["F_p"] = min(values["F_p"], P * start.b)  # rounding at the bound only
        out.append(start.replace(**values))
    return out


def fit(
    measurements: Measurements,
    free: Sequence[str] = ("EI", "GA", "K_rT"),
    *,
    start: TireParams | None = None,
    bounds: dict[str, tuple[float, float]] | None = None,
    per_pressure: Sequence[str] = (),
    k_theta_linear_in_pressure: bool = False,
    progress: Callable[[int, float], None] | None = None,
    cancel: threading.Event | None = None,
    max_nfev: int = 100,
    **options: object,
) -> FitResult:
    """Fit free stiffnesses to measured load–deflection (and counter-deflection) points.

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
        Fit K_θ = C·P + D (2.1.20) with C [-] and D [Pa] free (needs two or more pressures);
        K_θ in ``free`` is then implied.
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
        Bad options, fewer data than unknowns + 1, or a start design the model cannot solve
        at the data.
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
    notes: list[str] = []
    m = measurements
    pressures = [float(P) for P in m.pressures]
    unknowns = _unknowns(
        m,
        free,
        start,
        dict(bounds or {}),
        tuple(per_pressure),
        bool(k_theta_linear_in_pressure),
        notes,
    )
    fixed_fp = not any(u.name == "F_p" for u in unknowns)
    for P in pressures:
        if fixed_fp and start.F_p > P * start.b:
            raise FitError(
                f"the start F_p = {start.F_p:g} N/m exceeds P·b = {P * start.b:g} "
                f"N/m at {_bar(P)}; lower it or fit F_p per pressure"
            )
    models = [_PressureModel(m, P, dict(options)) for P in pressures]
    n_res = sum(pm.D.size + pm.c.size for pm in models)
    k = len(unknowns)
    if n_res <= k:
        raise FitError(
            f"{n_res} measured value(s) cannot determine {k} unknown(s) with an "
            "error estimate; give more points or free fewer parameters"
        )
    loads = m.load[np.isfinite(m.deflection)]
    s_F = float(np.sqrt(np.mean(loads**2))) if loads.size else 1.0
    cs = m.counter_deflection[np.isfinite(m.counter_deflection)]
    s_c = float(np.sqrt(np.mean(cs**2))) if cs.size else 1.0
    s_c = s_c if s_c > 0 else 1e-3

    state: dict[str, Any] = {"nfev": 0, "failures": 0, "first_failure": None, "best_rms": math.inf}

    def model(x: np.ndarray, count: bool = True) -> tuple[np.ndarray, np.ndarray]:
        if cancel is not None and cancel.is_set():
            raise Cancelled("fit cancelled")
        state["nfev"] += count
        params = _params_at(start, pressures, unknowns, x)
        F = np.full(len(m), np.nan)
        c = np.full(len(m), np.nan)
        for pm, p in zip(models, params, strict=True):
            F_at_D, c_at_F = pm.evaluate(p)
            F[pm.idx_D] = F_at_D
            c[pm.idx_c] = c_at_F
        return F, c

    def residuals_of(F: np.ndarray, c: np.ndarray) -> np.ndarray:
        rF = (F - m.load) / s_F
        rc = (c - m.counter_deflection) / s_c
        return np.r_[rF[np.isfinite(rF)], rc[np.isfinite(rc)]]

    def report(F: np.ndarray) -> None:
        dF = F - m.load
        rms = float(np.sqrt(np.nanmean(dF**2))) if np.any(np.isfinite(dF)) else math.nan
        if math.isfinite(rms):
            state["best_rms"] = min(state["best_rms"], rms)
        if progress is not None:
            progress(state["nfev"], state["best_rms"])

    def trial(x: np.ndarray) -> np.ndarray | None:
        try:
            F, c = model(x)
        except (ValueError, ConvergenceError, _TrialFailed) as e:
            state["failures"] += 1
            state["first_failure"] = state["first_failure"] or str(e)
            if progress is not None:
                progress(state["nfev"], state["best_rms"])
            return None
        report(F)
        return residuals_of(F, c)

    x0 = np.array([u.unknown(u.start) for u in unknowns])
    lower = np.array([u.unknown(u.lower) for u in unknowns])
    upper = np.array([u.unknown(u.upper) for u in unknowns])
    try:
        F0, c0 = model(x0)
        report(F0)
        r0 = residuals_of(F0, c0)
    except (ValueError, ConvergenceError, _TrialFailed) as e:
        raise FitError(f"the start design cannot be solved at the data: {e}") from None
    penalty = np.full(r0.size, _PENALTY * (1.0 + float(np.max(np.abs(r0)))))

    cache: dict[bytes, np.ndarray | None] = {x0.tobytes(): r0}

    def fun(x: np.ndarray) -> np.ndarray:
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            versions = [pm.version for pm in models]
            r = trial(x)
            cache[key] = r
            if [pm.version for pm in models] != versions:
                cache.clear()  # the θ grid grew: previous residuals are stale
                cache[key] = r
        r = cache[key]
        return penalty if r is None else r

    def jac(x: np.ndarray) -> np.ndarray:
        for _ in range(3):
            versions = [pm.version for pm in models]
            r = fun(x)
            if r is penalty:
                raise FitError("the Jacobian was requested at a point the model cannot solve")
            J = np.empty((r.size, x.size))
            for j in range(x.size):
                h = _FD_STEP if x[j] + _FD_STEP <= upper[j] else -_FD_STEP
                xh = x.copy()
                xh[j] += h
                rh = trial(xh)
                if rh is None:
                    xh[j] = x[j] - h
                    h = -h
                    rh = trial(xh)
                if rh is None:
                    raise FitError(
                        f"the model cannot be solved next to the point reached "
                        f"(varying {unknowns[j].label}): {state['first_failure']}"
                    )
                J[:, j] = (rh - r) / h
            if [pm.version for pm in models] == versions:
                return J
            cache.clear()
        return J

    res = least_squares(
        fun, x0, jac=jac, bounds=(lower, upper), method="trf", x_scale=1.0, max_nfev=max_nfev
    )
    x = res.x
    r = fun(x)
    if r is penalty:
        raise FitError(f"the fit ended at a point the model cannot solve: {state['first_failure']}")
    J = jac(x)
    r = fun(x)  # on the grid J was computed on
    F, c = model(x, count=False)  # the solves of fun(x) again, from the solver's cache
    params = _params_at(start, pressures, unknowns, x)

    n = r.size
    dof = n - k
    s2 = float(r @ r) / dof
    norms = np.linalg.norm(J, axis=0)
    safe = np.where(norms > 0, norms, 1.0)
    U, S, Vt = np.linalg.svd(J / safe, full_matrices=False)
    cond = float(S[0] / S[-1]) if S[-1] > 0 else math.inf
    singular = S < S[0] * 1e-8
    S_inv = np.where(singular, 0.0, 1.0 / np.where(singular, 1.0, S))
    cov_unit = (Vt.T * S_inv**2) @ Vt  # (JᵀJ)⁻¹ of the normalized columns
    cov = s2 * cov_unit / np.outer(safe, safe)
    sigma = np.sqrt(np.maximum(np.diag(cov), 0.0))
    in_null = np.zeros(k, dtype=bool)
    for i in np.flatnonzero(singular):
        in_null |= np.abs(Vt[i]) > 0.1
    in_null |= norms == 0
    sigma = np.where(in_null, math.inf, sigma)
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(np.sqrt(np.diag(cov)), np.sqrt(np.diag(cov)))
    corr = np.where(np.isfinite(corr), corr, np.nan)
    np.fill_diagonal(corr, 1.0)

    tq = float(student_t.ppf(0.975, dof))
    values, stderr, ci95 = {}, {}, {}
    for u, xi, si in zip(unknowns, x, sigma, strict=True):
        v = u.value(float(xi))
        values[u.label] = v
        if u.log:
            stderr[u.label] = float(v * si)
            ci95[u.label] = (
                (_exp(xi - tq * si), _exp(xi + tq * si)) if math.isfinite(si) else (0.0, math.inf)
            )
        else:
            stderr[u.label] = float(u.scale * si)
            ci95[u.label] = (
                (u.scale * (xi - tq * si), u.scale * (xi + tq * si))
                if math.isfinite(si)
                else (-math.inf, math.inf)
            )

    warnings = _identifiability(
        unknowns, x, sigma, norms / math.sqrt(n), corr, in_null, res.active_mask, cond
    )
    if state["failures"]:
        notes.append(
            f"{state['failures']} trial point(s) could not be solved and were "
            f"rejected (first: {state['first_failure']})"
        )

    dF = F - m.load
    dc = c - m.counter_deflection
    rms_F = float(np.sqrt(np.nanmean(dF**2))) if np.any(np.isfinite(dF)) else math.nan
    rms_c = float(np.sqrt(np.nanmean(dc**2))) if np.any(np.isfinite(dc)) else math.nan
    curves = tuple(pm.plot_curve(p) for pm, p in zip(models, params, strict=True))
    first = pressures.index(float(m.pressure[0]))
    return FitResult(
        params=params[first],
        params_by_pressure=tuple(zip(pressures, params, strict=True)),
        free=tuple(u.label for u in unknowns),
        values=values,
        stderr=stderr,
        ci95=ci95,
        correlation=corr,
        residual_load=dF,
        residual_counter_deflection=dc,
        rms_load_N=rms_F,
        rms_counter_deflection_m=rms_c,
        condition_number=cond,
        warnings=tuple(warnings),
        notes=tuple(notes),
        nfev=state["nfev"],
        success=bool(res.status > 0),
        message=str(res.message),
        curves=curves,
        measurements=m,
    )


def _identifiability(
    unknowns: list[_Unknown],
    x: np.ndarray,
    sigma: np.ndarray,
    sensitivity: np.ndarray,
    corr: np.ndarray,
    in_null: np.ndarray,
    active: np.ndarray,
    cond: float,
) -> list[str]:
    out = []
    for i, u in enumerate(unknowns):
        if sensitivity[i] < _SENSITIVITY_LIMIT:
            out.append(
                f"{u.label} is not identifiable from these data: a 100 % change of it "
                f"moves the model by {100 * sensitivity[i]:.2g} % of the measured scale "
                "(fix it, or add data it affects)"
            )
        elif in_null[i]:
            out.append(
                f"{u.label} is not identifiable from these data: only a combination "
                f"with other parameters is (condition number {cond:.3g})"
            )
        elif sigma[i] > _STDERR_LIMIT:
            ratio = _exp(1.96 * sigma[i]) if u.log else math.nan
            span = (
                f"its 95 % interval spans ×1/{ratio:.3g} … ×{ratio:.3g}"
                if u.log
                else f"its standard error is {100 * sigma[i]:.3g} % of P·b"
            )
            out.append(
                f"{u.label} is poorly determined by these data: {span} (fix it, or "
                "add data it affects)"
            )
        if active[i] != 0:
            side = "lower" if active[i] < 0 else "upper"
            out.append(
                f"{u.label} ended at its {side} bound {u.value(float(x[i])):.4g} "
                f"{fitted_parameter_units()[u.name]}: the best fit may lie beyond it; "
                "its interval is not meaningful"
            )
    for i in range(len(unknowns)):
        for j in range(i + 1, len(unknowns)):
            if abs(corr[i, j]) > _CORRELATION_LIMIT:
                out.append(
                    f"{unknowns[i].label} and {unknowns[j].label} are strongly "
                    f"correlated (ρ = {corr[i, j]:+.3f}): the data determine a "
                    "combination of them better than each"
                )
    return out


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
