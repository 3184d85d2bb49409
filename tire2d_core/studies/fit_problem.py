"""The least-squares problem of a fit: data, unknowns, per-pressure models, residuals.

The data are load–deflection points and, optionally, an inflation and a torsion test
(:mod:`.fit_inflation_torsion`).

:class:`FitProblem` holds the measurements, the unknowns (:mod:`.fit_unknowns`) with their
bounds, one :class:`PressureModel` per pressure, and evaluates the scaled residuals and their
forward-difference Jacobian for ``scipy.optimize.least_squares``, counting model evaluations,
reporting progress and honouring a cancel event. See :mod:`tire2d_core.studies.fit`.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Sequence

import numpy as np
from scipy.interpolate import CubicSpline

from ..errors import Cancelled, ConvergenceError, FitError
from ..model.params import THETA_L_MAX_DEG, TireParams
from ..model.results import LoadCurve
from ..model.solver import load_curve, solve
from .fit_inflation_torsion import (
    check_test_pressures,
    model_expansion,
    model_torque,
    rms,
    start_values_from_tests,
)
from .fit_unknowns import Unknown, build_unknowns, in_bar, params_at
from .measurements import InflationMeasurements, Measurements, TorsionMeasurements

__all__ = ["FitProblem", "PressureModel", "TrialFailed"]

_N_NODES = 16  # contact half-angles per load curve
_NODE_POWER = 1.5  # θ_k = θ_max (k/N)^1.5: denser at small θ where F(D) bends most
_MARGIN = 1.15  # the curve reaches 15 % beyond the largest measured deflection
_FD_STEP = 1e-5  # forward-difference step in the unknowns
_PENALTY = 1e3  # residual of a failed trial point (scaled residuals are O(0.01))


class TrialFailed(Exception):
    """The model cannot be evaluated at a trial point (the least squares rejects it)."""


class PressureModel:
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
                raise TrialFailed(
                    f"at {in_bar(self.P)} the {what} is beyond what θ_L ≤ {THETA_L_MAX_DEG:g}° "
                    "gives for this design"
                )
            self.theta_max = min(THETA_L_MAX_DEG, self.theta_max * max(grow, 1.05))
            self.version += 1
            curve = load_curve(p, self._nodes(self.theta_max), **self.options)
        raise TrialFailed(f"at {in_bar(self.P)} the load curve does not reach the data")

    def evaluate(self, p: TireParams) -> tuple[np.ndarray, np.ndarray]:
        """Model load at the measured deflections [N] and counter-deflection at the
        measured loads [m]."""
        curve = self._curve(p)
        D = np.r_[0.0, curve.deflection]
        F = np.r_[0.0, curve.load]
        if np.any(np.diff(D) <= 0.0):
            raise TrialFailed(
                f"at {in_bar(self.P)} the deflection does not increase with θ_L for this design"
            )
        F_at_D = CubicSpline(D, F)(self.D) if self.D.size else np.empty(0)
        if not self.F_c.size:
            return F_at_D, np.empty(0)
        # c over F on the rising part of the load curve (it may peak at large θ_L)
        falls = np.flatnonzero(np.diff(F) <= 0.0)
        k = int(falls[0]) + 1 if falls.size else F.size
        if F[k - 1] < self.F_need:
            raise TrialFailed(
                f"at {in_bar(self.P)} the model's load peaks at "
                f"{F[k - 1] * 1e-3:.4g} kN, below the measured "
                f"{self.F_need * 1e-3:.4g} kN"
            )
        c = np.r_[0.0, curve.counter_deflection]
        return F_at_D, CubicSpline(F[:k], c[:k])(self.F_c)

    def plot_curve(self, p: TireParams) -> LoadCurve:
        theta_max = self.theta_max or 20.0
        return load_curve(p, self._nodes(theta_max, 40), **self.options)


class FitProblem:
    """Scaled residuals of the model at the measured points, as a function of the unknowns.

    Building one checks the options (:class:`FitError` names a bad one) and sets up the
    unknowns and the per-pressure models; :meth:`evaluate_start` then solves the start design
    (and fixes the penalty residual of a failed trial point), after which :meth:`residuals` and
    :meth:`jacobian` are the ``fun`` and ``jac`` of least squares and :meth:`final` evaluates
    the point it reached.

    Attributes
    ----------
    measurements : Measurements
    start : TireParams
        Start design and fixed values [SI].
    pressures : list of float
        Distinct measured pressures [Pa], in order of appearance.
    unknowns : list of Unknown
    x0, lower, upper : ndarray
        Start point and bounds in the unknowns.
    models : list of PressureModel
        One per pressure.
    inflation, torsion : InflationMeasurements, TorsionMeasurements or None
        The other two tests, if given.
    idx_u : ndarray of int
        Inflation points with a residual (P > 0).
    s_F, s_c, s_u, s_T : float
        Scales of the load [N], counter-deflection [m], expansion [m] and torque [N·m]
        residuals: the RMS of the measured values of each kind.
    notes : list of str
        Adjustments made while setting up.
    nfev, failures : int
        Model evaluations so far (the Jacobian's included); trial points that failed.
    first_failure : str or None
        Message of the first failed trial point.
    best_rms : float
        Smallest RMS load residual seen [N].
    """

    def __init__(
        self,
        measurements: Measurements,
        free: Sequence[str],
        start: TireParams,
        *,
        bounds: dict[str, tuple[float, float]],
        per_pressure: Sequence[str],
        k_theta_linear_in_pressure: bool,
        options: dict[str, object],
        progress: Callable[[int, float], None] | None = None,
        cancel: threading.Event | None = None,
        inflation: InflationMeasurements | None = None,
        torsion: TorsionMeasurements | None = None,
    ) -> None:
        m = measurements
        self.measurements = m
        self.start = start
        self.progress = progress
        self.cancel = cancel
        self.notes: list[str] = []
        self.pressures = [float(P) for P in m.pressures]
        self.inflation = inflation
        self.torsion = torsion
        # 0 bar inflation points hold by definition (growth from 0 bar): no residual
        self.idx_u = (
            np.flatnonzero(inflation.pressure > 0) if inflation is not None else np.empty(0, int)
        )
        p_inf = sorted({float(P) for P in inflation.pressure[self.idx_u]}) if inflation else []
        p_tor = sorted({float(P) for P in torsion.pressure}) if torsion is not None else []
        free_names = list(free) + (["K_theta"] if k_theta_linear_in_pressure else [])
        check_test_pressures(self.pressures, per_pressure, p_inf, p_tor, start, free_names)
        starts = start_values_from_tests(
            start,
            free,
            per_pressure,
            k_theta_linear_in_pressure,
            inflation,
            torsion,
            self.notes,
        )
        self.unknowns: list[Unknown] = build_unknowns(
            m,
            free,
            start,
            bounds,
            per_pressure,
            k_theta_linear_in_pressure,
            self.notes,
            inflation_pressures=p_inf,
            torsion_pressures=p_tor,
            start_values=starts,
        )
        fixed_fp = not any(u.name == "F_p" for u in self.unknowns)
        for P in self.pressures:
            if fixed_fp and start.F_p > P * start.b:
                raise FitError(
                    f"the start F_p = {start.F_p:g} N/m exceeds P·b = {P * start.b:g} "
                    f"N/m at {in_bar(P)}; lower it or fit F_p per pressure"
                )
        self.models = [PressureModel(m, P, dict(options)) for P in self.pressures]
        n_res = sum(pm.D.size + pm.c.size for pm in self.models)
        n_res += self.idx_u.size + (len(torsion) if torsion is not None else 0)
        k = len(self.unknowns)
        if n_res <= k:
            raise FitError(
                f"{n_res} measured value(s) cannot determine {k} unknown(s) with an "
                "error estimate; give more points or free fewer parameters"
            )
        loads = m.load[np.isfinite(m.deflection)]
        self.s_F = float(np.sqrt(np.mean(loads**2))) if loads.size else 1.0
        cs = m.counter_deflection[np.isfinite(m.counter_deflection)]
        s_c = float(np.sqrt(np.mean(cs**2))) if cs.size else 1.0
        self.s_c = s_c if s_c > 0 else 1e-3
        self.s_u = rms(inflation.expansion[self.idx_u], 1e-3) if inflation is not None else 1.0
        self.s_T = rms(torsion.torque, 1.0) if torsion is not None else 1.0
        self.x0 = np.array([u.unknown(u.start) for u in self.unknowns])
        self.lower = np.array([u.unknown(u.lower) for u in self.unknowns])
        self.upper = np.array([u.unknown(u.upper) for u in self.unknowns])
        self.nfev = 0
        self.failures = 0
        self.first_failure: str | None = None
        self.best_rms = math.inf
        self.penalty: np.ndarray | None = None
        self._cache: dict[bytes, np.ndarray | None] = {}

    # ------------------------------------------------------------------ model and residuals

    def params_at(self, x: np.ndarray) -> list[TireParams]:
        """The parameter set at each pressure for the unknowns ``x``."""
        return params_at(self.start, self.pressures, self.unknowns, x)

    def model(self, x: np.ndarray, count: bool = True) -> tuple[np.ndarray, ...]:
        """Model load [N] and counter-deflection [m] per line of the load data (nan where not
        measured), expansion [m] per line of the inflation data (nan at 0 bar) and torque
        [N·m] per line of the torsion data; raises :class:`Cancelled` when the cancel event
        is set."""
        if self.cancel is not None and self.cancel.is_set():
            raise Cancelled("fit cancelled")
        self.nfev += count
        m = self.measurements
        params = self.params_at(x)
        F = np.full(len(m), np.nan)
        c = np.full(len(m), np.nan)
        for pm, p in zip(self.models, params, strict=True):
            F_at_D, c_at_F = pm.evaluate(p)
            F[pm.idx_D] = F_at_D
            c[pm.idx_c] = c_at_F
        u = np.full(len(self.inflation) if self.inflation is not None else 0, np.nan)
        if self.inflation is not None:
            u[self.idx_u] = model_expansion(
                self.start, self.unknowns, x, self.inflation, self.idx_u
            )
        T = (
            model_torque(self.start, self.unknowns, x, self.torsion)
            if self.torsion is not None
            else np.empty(0)
        )
        return F, c, u, T

    def residuals_of(
        self, F: np.ndarray, c: np.ndarray, u: np.ndarray, T: np.ndarray
    ) -> np.ndarray:
        """Scaled residuals of a model evaluation: loads, counter-deflections, expansions,
        torques, each over the RMS of its measured values."""
        m = self.measurements
        rF = (F - m.load) / self.s_F
        rc = (c - m.counter_deflection) / self.s_c
        parts = [rF[np.isfinite(rF)], rc[np.isfinite(rc)]]
        if self.inflation is not None:
            parts.append((u[self.idx_u] - self.inflation.expansion[self.idx_u]) / self.s_u)
        if self.torsion is not None:
            parts.append((T - self.torsion.torque) / self.s_T)
        return np.concatenate(parts)

    def _report(self, F: np.ndarray) -> None:
        dF = F - self.measurements.load
        rms = float(np.sqrt(np.nanmean(dF**2))) if np.any(np.isfinite(dF)) else math.nan
        if math.isfinite(rms):
            self.best_rms = min(self.best_rms, rms)
        if self.progress is not None:
            self.progress(self.nfev, self.best_rms)

    def trial(self, x: np.ndarray) -> np.ndarray | None:
        """Scaled residuals at ``x``, or None where the model fails there (counted)."""
        try:
            F, c, u, T = self.model(x)
        except (ValueError, ConvergenceError, TrialFailed) as e:
            self.failures += 1
            self.first_failure = self.first_failure or str(e)
            if self.progress is not None:
                self.progress(self.nfev, self.best_rms)
            return None
        self._report(F)
        return self.residuals_of(F, c, u, T)

    def evaluate_start(self) -> np.ndarray:
        """Residuals at the start point; :class:`FitError` when the model fails there."""
        try:
            F0, c0, u0, T0 = self.model(self.x0)
            self._report(F0)
            r0 = self.residuals_of(F0, c0, u0, T0)
        except (ValueError, ConvergenceError, TrialFailed) as e:
            raise FitError(f"the start design cannot be solved at the data: {e}") from None
        self.penalty = np.full(r0.size, _PENALTY * (1.0 + float(np.max(np.abs(r0)))))
        self._cache = {self.x0.tobytes(): r0}
        return r0

    def _versions(self) -> list[int]:
        return [pm.version for pm in self.models]

    # ------------------------------------------------------------------ least squares

    def residuals(self, x: np.ndarray) -> np.ndarray:
        """``fun`` of least squares: the residuals at ``x``, :attr:`penalty` where the model
        fails (the last point is remembered, so the Jacobian at it reuses them)."""
        cache = self._cache
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            versions = self._versions()
            r = self.trial(x)
            cache[key] = r
            if self._versions() != versions:
                cache.clear()  # the θ grid grew: previous residuals are stale
                cache[key] = r
        r = cache[key]
        return self.penalty if r is None else r

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """``jac`` of least squares: forward differences of step 1e-5 in the unknowns
        (backwards at an upper bound or where the forward point fails), recomputed when the
        θ grid of a model grew meanwhile."""
        for _ in range(3):
            versions = self._versions()
            r = self.residuals(x)
            if r is self.penalty:
                raise FitError("the Jacobian was requested at a point the model cannot solve")
            J = np.empty((r.size, x.size))
            for j in range(x.size):
                h = _FD_STEP if x[j] + _FD_STEP <= self.upper[j] else -_FD_STEP
                xh = x.copy()
                xh[j] += h
                rh = self.trial(xh)
                if rh is None:
                    xh[j] = x[j] - h
                    h = -h
                    rh = self.trial(xh)
                if rh is None:
                    raise FitError(
                        f"the model cannot be solved next to the point reached "
                        f"(varying {self.unknowns[j].label}): {self.first_failure}"
                    )
                J[:, j] = (rh - r) / h
            if self._versions() == versions:
                return J
            self._cache.clear()
        return J

    def final(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """Residuals, Jacobian, model loads, counter-deflections, expansions and torques at
        the point reached.

        Raises :class:`FitError` when the model cannot be solved there.
        """
        r = self.residuals(x)
        if r is self.penalty:
            raise FitError(f"the fit ended at a point the model cannot solve: {self.first_failure}")
        J = self.jacobian(x)
        r = self.residuals(x)  # on the grid J was computed on
        F, c, u, T = self.model(x, count=False)  # the solves of residuals(x), from the cache
        return r, J, F, c, u, T

    def failure_note(self) -> str | None:
        """The note on rejected trial points, if any."""
        if not self.failures:
            return None
        return (
            f"{self.failures} trial point(s) could not be solved and were "
            f"rejected (first: {self.first_failure})"
        )

    def plot_curves(self, params: list[TireParams]) -> tuple[LoadCurve, ...]:
        """The model at each pressure over the range of the data, for plotting."""
        return tuple(pm.plot_curve(p) for pm, p in zip(self.models, params, strict=True))
