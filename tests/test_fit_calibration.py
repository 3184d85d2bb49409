"""The fit's standard errors and 95 % intervals against what they claim.

Two checks (issue 25): the statistics of :func:`fit_statistics` on a problem linear in its
unknowns, where s²(JᵀJ)⁻¹ and the Student-t intervals have closed forms (straight-line
regression, a textbook t quantile), the logarithmic unknown's ratio interval included; and a
calibration of the whole fit: over many seeded noisy data sets the spread of each fitted
value must match the standard error the fit reports, and the 95 % intervals must hold the
truth about 95 % of the time.

The calibration data are built so the linear theory applies: the standard errors assume
independent residuals of one variance. A line with both a deflection and a counter-deflection
does not give that (the counter-deflection is compared at the *measured*, noisy load, so its
residual carries the load's noise too: with such lines, 64 sets at 0.2 % noise gave spreads of
1.19 (EI), 1.26 (GA) and 0.79 (K_rT) times the reported standard error). Here each line has a
deflection or a counter-deflection, each with Gaussian noise of 0.3 % of the RMS of its kind
(the scale the fit divides by), on the other measured value none.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tire2d_core import preset
from tire2d_core.studies.fit import fit, synthetic_measurements
from tire2d_core.studies.fit_statistics import fit_statistics
from tire2d_core.studies.fit_unknowns import Unknown
from tire2d_core.studies.measurements import Measurements

T_975_DOF_8 = 2.306004  # Student's t, 97.5 % quantile, 8 degrees of freedom (printed tables)


def _unknown(label: str, log: bool, scale: float = 1.0) -> Unknown:
    return Unknown(label, label, None, log, scale, 1e-9, 1e9, 1.0)


def test_linear_problem_standard_errors_and_intervals_are_the_closed_forms():
    """y = a + g·t at 10 points (dof 8): a = 1000·x₀ is a linear unknown, g = x₁ = ln q a
    logarithmic one. Least squares' estimates have var(â) = s²(1/n + t̄²/Sₜₜ),
    var(ĝ) = s²/Sₜₜ, s² = Σr²/(n − 2), 95 % intervals â ± t·se(â) and q·exp(±t·se(ĝ)), and
    se(q) = q·se(ĝ) (the delta method); the correlation of â and ĝ is −t̄/√(Sₜₜ/n + t̄²)."""
    t = np.linspace(0.5, 5.0, 10)
    noise = np.array([0.3, -0.1, 0.4, -0.6, 0.2, 0.1, -0.5, 0.3, -0.2, 0.15])
    a_true, g_true = 2.0, 0.7
    y = a_true + g_true * t + noise
    n, tbar = t.size, t.mean()
    Stt = float(np.sum((t - tbar) ** 2))
    g_hat = float(np.sum((t - tbar) * (y - y.mean())) / Stt)
    a_hat = float(y.mean() - g_hat * tbar)
    resid = a_hat + g_hat * t - y
    s2 = float(resid @ resid) / (n - 2)
    se_a = math.sqrt(s2 * (1 / n + tbar**2 / Stt))
    se_g = math.sqrt(s2 / Stt)

    unknowns = [_unknown("a", log=False, scale=1000.0), _unknown("q", log=True)]
    x = np.array([a_hat / 1000.0, g_hat])
    J = np.column_stack([np.full(n, 1000.0), t])  # ∂r/∂x of r = 1000·x₀ + x₁·t − y
    st = fit_statistics(unknowns, x, resid, J, np.zeros(2))

    q = math.exp(g_hat)
    assert st.values == pytest.approx({"a": a_hat, "q": q}, rel=1e-12)
    assert st.stderr["a"] == pytest.approx(se_a, rel=1e-10)
    assert st.stderr["q"] == pytest.approx(q * se_g, rel=1e-10)
    lo, hi = st.ci95["a"]
    assert (lo, hi) == pytest.approx((a_hat - T_975_DOF_8 * se_a, a_hat + T_975_DOF_8 * se_a))
    lo, hi = st.ci95["q"]
    assert math.log(lo) == pytest.approx(g_hat - T_975_DOF_8 * se_g, rel=1e-6)
    assert math.log(hi) == pytest.approx(g_hat + T_975_DOF_8 * se_g, rel=1e-6)
    rho = -tbar / math.sqrt(Stt / n + tbar**2)
    assert st.correlation[0, 1] == pytest.approx(rho, rel=1e-10)
    assert st.warnings == ()


TRUE = preset("thesis-2bar").replace(EI=9.0, GA=1100.0, K_rT=1.4e5)
NAMES = ("EI", "GA", "K_rT")
N_SETS = 24
NOISE = 0.003


def _calibration_fits() -> tuple[dict[str, np.ndarray], dict[str, np.ndarray], int]:
    exact = synthetic_measurements(
        TRUE, (1e5, 3e5), np.linspace(4e-3, 40e-3, 16), counter_deflection=True
    )
    c_line = np.arange(len(exact)) % 2 == 1  # alternate lines: counter-deflection only
    F, c = exact.load, exact.counter_deflection
    s_F = math.sqrt(np.mean(F[~c_line] ** 2))
    s_c = math.sqrt(np.mean(c[c_line] ** 2))
    D = np.where(c_line, np.nan, exact.deflection)
    rng = np.random.default_rng(11)
    log_err = {k: np.empty(N_SETS) for k in NAMES}
    rel_se = {k: np.empty(N_SETS) for k in NAMES}
    covered = 0
    for i in range(N_SETS):
        z = rng.standard_normal(len(exact))
        data = Measurements.from_arrays(
            exact.pressure,
            D,
            np.where(c_line, F, F + NOISE * s_F * z),
            np.where(c_line, c + NOISE * s_c * z, np.nan),
        )
        r = fit(data, list(NAMES), start=TRUE)
        assert r.success and not r.warnings
        for k in NAMES:
            log_err[k][i] = math.log(r.values[k] / getattr(TRUE, k))
            rel_se[k][i] = r.stderr[k] / r.values[k]  # = σ(ln p)
            lo, hi = r.ci95[k]
            covered += lo < getattr(TRUE, k) < hi
    return log_err, rel_se, covered


def test_standard_errors_match_the_spread_of_fits_to_noisy_data():
    """24 seeded data sets (2 pressures × 16 lines, 0.3 % noise; about 0.4 s of CPU each).

    The sample standard deviation of 24 normal values lies within [0.55, 1.50] of the true
    one with 99.9 % probability (√(χ²₂₃/23) quantiles), so the spread of each ln p must lie in
    that band of the median reported σ(ln p): measured 0.85 (EI), 0.93 (GA), 0.77 (K_rT).
    Standard errors 3 times too large (ratio ≈ 0.3) or too small (≈ 2.6) fail. The 72
    intervals must hold the truth at least 80 % of the time (expected 95 %, binomial standard
    deviation 2.6 %; measured 93 %; with standard errors 3 times too small about 45 %)."""
    log_err, rel_se, covered = _calibration_fits()
    for k in NAMES:
        ratio = np.std(log_err[k], ddof=1) / np.median(rel_se[k])
        assert 0.55 < ratio < 1.50, (k, ratio)
    assert covered >= 0.80 * N_SETS * len(NAMES), covered
