"""Statistics of a fitted point from its final Jacobian: covariance, standard errors, 95 %
intervals, correlation, condition number and the identifiability, correlation and bound
warnings. See :mod:`tire2d_core.studies.fit` and docs/fit.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .fit_unknowns import Unknown, fitted_parameter_units

__all__ = ["FitStatistics", "fit_statistics"]

_STDERR_LIMIT = 0.5  # relative standard error above which a parameter is undetermined
_SENSITIVITY_LIMIT = 1e-3  # RMS of ∂(F/s_F)/∂ln p below which the data do not see p
_CORRELATION_LIMIT = 0.98
# The test that determines a parameter the load curves cannot (thesis 3.2, 5.2-5.3).
_TEST_HINT = {
    "EA": "an inflation test (pressure vs expansion)",
    "K_theta": "a torsion test (torque vs rotation)",
    "K_theta_C": "torsion tests at several pressures",
    "K_theta_D": "torsion tests at several pressures",
}


def _advice(name: str) -> str:
    hint = _TEST_HINT.get(name)
    return (
        f"(fix it, or add data it affects: {hint})" if hint else "(fix it, or add data it affects)"
    )


def _exp(x: float) -> float:
    return math.exp(x) if x < 700.0 else math.inf


@dataclass(frozen=True, eq=False)
class FitStatistics:
    """What the final Jacobian says about the fitted unknowns.

    Attributes
    ----------
    values, stderr : dict of str to float
        Fitted value and standard error of each unknown, by label [SI] (stderr inf in a
        singular direction of the Jacobian).
    ci95 : dict of str to (float, float)
        95 % confidence intervals [SI] (ratio intervals for the logarithmic unknowns).
    correlation : ndarray
        Correlation matrix of the unknowns.
    condition_number : float
        Of the Jacobian with unit-norm columns [-].
    warnings : tuple of str
        Unknowns the data cannot determine, strongly correlated pairs, values at a bound.
    """

    values: dict[str, float]
    stderr: dict[str, float]
    ci95: dict[str, tuple[float, float]]
    correlation: np.ndarray
    condition_number: float
    warnings: tuple[str, ...]


def fit_statistics(
    unknowns: list[Unknown],
    x: np.ndarray,
    r: np.ndarray,
    J: np.ndarray,
    active_mask: np.ndarray,
) -> FitStatistics:
    """Statistics at the point ``x`` reached, from its scaled residuals ``r`` and their
    Jacobian ``J`` (n residuals × k unknowns, n > k); ``active_mask`` is least squares' (−1/+1
    where an unknown ended at its lower/upper bound).

    Covariance s² (JᵀJ)⁻¹ with s² = Σr² / (n − k), from the SVD of J with unit-norm columns
    (singular values below 1e-8 × the largest dropped; the unknowns with weight > 0.1 in those
    directions get an infinite standard error); 95 % intervals with Student's t.
    """
    k = len(unknowns)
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

    # scipy.stats costs ~0.4 s to import; only a finished fit needs it, not every command
    from scipy.stats import t as student_t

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
        unknowns, x, sigma, norms / math.sqrt(n), corr, in_null, active_mask, cond
    )
    return FitStatistics(values, stderr, ci95, corr, cond, tuple(warnings))


def _identifiability(
    unknowns: list[Unknown],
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
                f"{_advice(u.name)}"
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
            out.append(f"{u.label} is poorly determined by these data: {span} {_advice(u.name)}")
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
