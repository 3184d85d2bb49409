"""Independent high-precision (mpmath) reference of the thesis's finite-series (Taylor) method.

This module re-implements, from the governing equations only, the solution method of
T. R. Lewis's thesis (sections 2.4-2.6): a cosine-series ground pressure
``p(θ) = Σ_{n=0}^{m} q_n cos(nθ)`` on the contact region, whose coefficients and the
deflection are fixed by matching the Taylor coefficients of the contact condition at θ = 0,
continuity of all six states at θ_L and θ_S, and the bifurcation condition ``w(θ_S) = 0``.
It follows the conventions of ``docs/model-notes.md`` (sections 2-6), which win over the
thesis where they differ.  It is meant for tests that check the project's float64 solver;
it deliberately imports nothing from ``tire2d_core`` except, optionally, the parameter set.

State about the inflated radius, ``y = (w, u, φ, N_s, V, M)`` with ``w = u_r − u_r0``,
``u = u_θ``, ``′ = d/dθ``, θ = 0 at the centre of contact (SI units)::

    w′ = u − Rφ + R V/GA          N_s′ = −V + R K_θ u − R b p sinθ
    u′ = R N_s/EA − w             V′  = N_s + R K_r w + R b p cosθ
    φ′ = R M/EI                   M′  = R V

with ``R`` the inflated radius ``R_i = R + R²(P b − F_p)/EA`` (notes §6).  Symmetry:
``u = φ = V = 0`` at θ = 0 and θ = π.

How it is solved (no closed-form particular solutions, so K_θ = 0 and K_r = 0 are fine):

* contact region ``|θ| ≤ θ_L``: a truncated power series in θ built from the first-order
  system, ``(k+1) y_{k+1} = A_C y_k + f_k``, one series per unknown (``w(0), N_s(0), M(0)``
  and each ``q_n``), summed until the tail at θ_L is below the working precision;
* compression region ``θ_L ≤ θ ≤ θ_S`` (``K_r = K_r^C``) and tension region
  ``θ_S ≤ θ ≤ π`` (``K_r = K_r^T``, the thesis's three-region law): ``mp.expm`` of the 6×6
  system matrix (no eigen-decomposition: K_θ = 0 makes the matrix defective);
* for a given θ_S the thesis's square system of ``14 + m`` equations (12 continuity
  equations (2.5.5) and ``m + 2`` Taylor-matching equations (2.5.7)-(2.5.8)) in ``14 + m``
  unknowns (3 symmetric constants of the tension region, 6 of the compression region, 3 of
  the contact region, D, q_0..q_m) is assembled and solved by LU with equilibration;
* θ_S is the first root of ``w(θ_S) = 0`` on ``(θ_L, π)``: a sign scan on a uniform grid
  followed by an Illinois (regula falsi) refinement.  The scan and the refinement use an
  algebraically equivalent condensed 6×6 form of the system; the final solution is the
  full ``14 + m`` system at the converged θ_S (the two are cross-checked).

The Taylor matching is extremely ill-conditioned (≈ 10^2.7 per unit m, notes §4), so the
arithmetic is carried with ``dps + guard`` digits, ``guard = 20 + 3 (m + 1)`` by default;
the results are then good to about ``dps`` digits of the *finite-m* problem.

Public functions: :func:`solve_taylor_mp` (one structural solution) and :func:`p_star_mp`
(the nonlinear-geometry correction of section 2.6 / notes §6).  ``python thesis_taylor_mp.py``
prints a small table.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import mpmath
from mpmath import mp, mpf

__all__ = [
    "STATE_NAMES",
    "solve_taylor_mp",
    "p_star_mp",
    "ode_rhs_mp",
]

#: Order of the six states in every state vector returned by this module.
STATE_NAMES = ("w", "u", "phi", "N_s", "V", "M")

_PARAM_NAMES = ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p", "P", "R", "b")


# ---------------------------------------------------------------------------------------
# inputs
# ---------------------------------------------------------------------------------------


def _param_values(params: Any) -> dict[str, float]:
    """Plain float values of the ten model inputs from a TireParams-like object, a mapping,
    or a preset name (the only use of ``tire2d_core``)."""
    if isinstance(params, str):
        from tire2d_core.model.params import preset  # inputs only

        params = preset(params)
    if isinstance(params, dict):
        get = params.__getitem__
    else:

        def get(name: str) -> Any:
            return getattr(params, name)

    out = {}
    for name in _PARAM_NAMES:
        out[name] = float(get(name))
    return out


def _mp(x: Any) -> mpf:
    """Exact conversion of a float (or a decimal string) to mpf at the current precision."""
    if isinstance(x, str):
        return mpf(x)
    return mpf(float(x))


def _theta_L_rad(theta_L_deg: Any) -> mpf:
    # Degrees given as a float are taken as the decimal number they print as (10.0 -> 10),
    # so that θ_L = 10° is exactly π/18 at every precision.
    return mpf(repr(float(theta_L_deg))) * mp.pi / 180


# ---------------------------------------------------------------------------------------
# the first-order system
# ---------------------------------------------------------------------------------------


def _system_matrix(R: mpf, EA: mpf, EI: mpf, GA: mpf, Kt: mpf, Kr: mpf) -> mpmath.matrix:
    """A of y′ = A y (+ forcing) for y = (w, u, φ, N_s, V, M)."""
    A = mp.zeros(6, 6)
    A[0, 1] = 1
    A[0, 2] = -R
    A[0, 4] = R / GA
    A[1, 3] = R / EA
    A[1, 0] = -1
    A[2, 5] = R / EI
    A[3, 4] = -1
    A[3, 1] = R * Kt
    A[4, 3] = 1
    A[4, 0] = R * Kr
    A[5, 4] = R
    return A


def ode_rhs_mp(c: dict[str, mpf], Kr: mpf, y: Sequence[mpf], p: mpf, theta: mpf) -> list[mpf]:
    """Right-hand side of the first-order system (for residual checks).

    ``c`` is the constants dict of a solution (``sol["constants"]``), ``Kr`` the radial
    sidewall stiffness of the region, ``y`` the state, ``p`` the ground pressure at θ."""
    R, EA, EI, GA, Kt, b = c["R_i"], c["EA"], c["EI"], c["GA"], c["K_theta"], c["b"]
    w, u, ph, N, V, M = y
    return [
        u - R * ph + R * V / GA,
        R * N / EA - w,
        R * M / EI,
        -V + R * Kt * u - R * b * p * mp.sin(theta),
        N + R * Kr * w + R * b * p * mp.cos(theta),
        R * V,
    ]


# ---------------------------------------------------------------------------------------
# contact-region power series
# ---------------------------------------------------------------------------------------


def _sin_coef(a: int, k: int) -> mpf:
    """Taylor coefficient of θ^k in sin(aθ)."""
    if k % 2 == 0 or a == 0:
        return mpf(0)
    return mpf((-1) ** ((k - 1) // 2) * a**k) / mp.factorial(k)


def _cos_coef(a: int, k: int) -> mpf:
    """Taylor coefficient of θ^k in cos(aθ)."""
    if k % 2 == 1:
        return mpf(0)
    if a == 0:
        return mpf(1) if k == 0 else mpf(0)
    return mpf((-1) ** (k // 2) * a**k) / mp.factorial(k)


class _ContactSeries:
    """Power series in θ of the contact-region states for each unknown.

    Column ``j`` of the series: j = 0, 1, 2 are the homogeneous solutions with
    ``y(0) = e_w, e_N, e_M``; j = 3 + n is the particular solution with ``y(0) = 0`` for the
    forcing of ``p = cos(nθ)``.  ``coef[k][j]`` is the 6-vector of θ^k coefficients.
    """

    def __init__(
        self,
        c: dict[str, mpf],
        m: int,
        theta_L: mpf,
        tol: mpf,
        min_terms: int,
        max_terms: int = 5000,
    ) -> None:
        R, EA, EI, GA, Kt, Kr, b = (
            c["R_i"],
            c["EA"],
            c["EI"],
            c["GA"],
            c["K_theta"],
            c["K_rC"],
            c["b"],
        )
        ncol = 3 + m + 1
        self.m = m
        self.ncol = ncol
        Rb = R * b
        y0: list[list[mpf]] = [[mpf(0)] * 6 for _ in range(ncol)]
        y0[0][0] = mpf(1)  # w(0)
        y0[1][3] = mpf(1)  # N_s(0)
        y0[2][5] = mpf(1)  # M(0)
        coef = [y0]
        scale = [[abs(y0[j][i]) for i in range(6)] for j in range(ncol)]
        r_GA, r_EA, r_EI, RKt, RKr = R / GA, R / EA, R / EI, R * Kt, R * Kr
        small_run = 0
        k = 0
        tk = mpf(1)  # θ_L^k
        while True:
            yk = coef[k]
            # forcing coefficients of θ^k for each q_n column
            nxt = []
            for j in range(ncol):
                w, u, ph, N, V, M = yk[j]
                if j >= 3:
                    n = j - 3
                    fN = (
                        -Rb
                        * (
                            _sin_coef(n + 1, k) - _sin_coef(n - 1, k)
                            if n >= 1
                            else _sin_coef(1, k) * 2
                        )
                        / 2
                    )
                    fV = Rb * (_cos_coef(n + 1, k) + _cos_coef(abs(n - 1), k)) / 2
                else:
                    fN = fV = 0
                kp1 = k + 1
                nxt.append(
                    [
                        (u - R * ph + r_GA * V) / kp1,
                        (r_EA * N - w) / kp1,
                        (r_EI * M) / kp1,
                        (-V + RKt * u + fN) / kp1,
                        (N + RKr * w + fV) / kp1,
                        (R * V) / kp1,
                    ]
                )
            coef.append(nxt)
            k += 1
            tk *= theta_L
            small = True
            for j in range(ncol):
                sj = scale[j]
                for i in range(6):
                    t = abs(nxt[j][i]) * tk
                    if t > sj[i]:
                        sj[i] = t
                    if t > tol * sj[i]:
                        small = False
            small_run = small_run + 1 if small else 0
            if k >= min_terms and small_run >= 6:
                break
            if k >= max_terms:
                raise RuntimeError(f"contact power series did not converge in {max_terms} terms")
        self.coef = coef
        self.n_terms = len(coef)
        # largest relative size of the last retained term at θ_L (a tail estimate)
        last = mpf(0)
        for j in range(ncol):
            for i in range(6):
                if scale[j][i] > 0:
                    t = abs(coef[-1][j][i]) * theta_L ** (len(coef) - 1) / scale[j][i]
                    last = max(last, t)
        self.tail = last

    def basis_at(self, theta: mpf) -> list[list[mpf]]:
        """6 × ncol matrix (as rows) of the basis solutions at θ (Horner)."""
        out = [[mpf(0)] * self.ncol for _ in range(6)]
        for k in range(self.n_terms - 1, -1, -1):
            ck = self.coef[k]
            for i in range(6):
                row = out[i]
                for j in range(self.ncol):
                    row[j] = row[j] * theta + ck[j][i]
        return out

    def combine(self, x: Sequence[mpf]) -> list[list[mpf]]:
        """Series coefficients (K × 6) of the solution Σ_j x_j column_j."""
        return [
            [mpmath.fsum(ck[j][i] * x[j] for j in range(self.ncol)) for i in range(6)]
            for ck in self.coef
        ]

    def taylor_rows(self, s: mpf) -> tuple[list[list[mpf]], list[mpf]]:
        """Matching equations: rows over the ncol series unknowns (D handled by caller),
        for the θ^{2i} coefficients, i = 0..m+1, of u sinθ − w cosθ − D + s(1 − cosθ)."""
        rows, rhs = [], []
        for i in range(self.m + 2):
            e = 2 * i
            row = []
            for j in range(self.ncol):
                acc = mpf(0)
                for kk in range(e + 1):
                    ck = self.coef[kk][j]
                    acc += ck[1] * _sin_coef(1, e - kk) - ck[0] * _cos_coef(1, e - kk)
                row.append(acc)
            rows.append(row)
            # residual = row·x − D δ_{i0} + s (δ_{i0} − C_e) = 0
            rhs.append(-s * ((1 if i == 0 else 0) - _cos_coef(1, e)))
        return rows, rhs


# ---------------------------------------------------------------------------------------
# linear algebra helpers
# ---------------------------------------------------------------------------------------


def _solve_equilibrated(Mrows: list[list[mpf]], rhs: list[mpf]) -> list[mpf]:
    """Solve a dense square system with column then row equilibration (LU, partial pivots)."""
    n = len(Mrows)
    cs = []
    for j in range(n):
        c = max(abs(Mrows[i][j]) for i in range(n))
        if c == 0:
            raise ZeroDivisionError(f"column {j} of the system is zero")
        cs.append(c)
    A = mp.matrix(n, n)
    bvec = mp.matrix(n, 1)
    for i in range(n):
        r = max(abs(Mrows[i][j]) / cs[j] for j in range(n))
        if r == 0:
            raise ZeroDivisionError(f"row {i} of the system is zero")
        for j in range(n):
            A[i, j] = Mrows[i][j] / cs[j] / r
        bvec[i] = rhs[i] / r
    z = mp.lu_solve(A, bvec)
    return [z[j] / cs[j] for j in range(n)]


def _matvec(A: mpmath.matrix, v: Sequence[mpf]) -> list[mpf]:
    n = A.rows
    return [mpmath.fsum(A[i, j] * v[j] for j in range(A.cols)) for i in range(n)]


_SYM_IDX = (0, 3, 5)  # (w, N_s, M): the states that may be non-zero at θ = 0 and θ = π


# ---------------------------------------------------------------------------------------
# the structural solution
# ---------------------------------------------------------------------------------------


class _Problem:
    """Everything for one (params, θ_L, m, P_s) that does not depend on θ_S."""

    def __init__(self, pv: dict[str, float], theta_L: mpf, m: int, P_s: mpf) -> None:
        c = {k: _mp(v) for k, v in pv.items()}
        R, EA = c["R"], c["EA"]
        c["R_i"] = R + R**2 * (c["P"] * c["b"] - c["F_p"]) / EA
        c["P_s"] = P_s
        c["u_r0"] = c["R_i"] ** 2 * (P_s * c["b"] - c["F_p"]) / EA
        c["s"] = c["R_i"] + c["u_r0"]
        self.c = c
        self.m = m
        self.theta_L = theta_L
        Ri = c["R_i"]
        self.A_C = _system_matrix(Ri, EA, c["EI"], c["GA"], c["K_theta"], c["K_rC"])
        self.A_T = _system_matrix(Ri, EA, c["EI"], c["GA"], c["K_theta"], c["K_rT"])
        tol = mpf(10) ** (-(mp.dps + 2))
        self.series = _ContactSeries(c, m, theta_L, tol, min_terms=2 * (m + 1) + 4)
        # basis at θ_L: 6 × ncol
        self.G_L = self.series.basis_at(theta_L)
        trows, trhs = self.series.taylor_rows(c["s"])
        self.T_rows, self.T_rhs = trows, trhs
        # Condensed form: the Taylor equations give D and q in terms of z = (w0, N0, M0):
        # i = 0 row is -w0 - D = 0; rows i >= 1 involve only w0, N0, M0 and q.
        ncol = self.series.ncol
        sub = [r[3:] for r in trows[1:]]  # (m+1) × (m+1) in q
        rhs_cols = [[trhs[i] for i in range(1, m + 2)]]
        for j in range(3):
            rhs_cols.append([-trows[i][j] for i in range(1, m + 2)])
        sols = [_solve_equilibrated(sub, rc) for rc in rhs_cols]
        # x_series = xp + Nz z  (length ncol), with xp = (0,0,0,q_p), Nz columns for z
        self.xp = [mpf(0)] * 3 + sols[0]
        self.Nz = []
        for j in range(3):
            col = [mpf(0)] * 3
            col[j] = mpf(1)
            self.Nz.append(col + sols[1 + j])
        # states at θ_L: g_p + H z
        self.g_p = [
            mpmath.fsum(self.G_L[i][jj] * self.xp[jj] for jj in range(ncol)) for i in range(6)
        ]
        self.H = [
            [mpmath.fsum(self.G_L[i][jj] * self.Nz[j][jj] for jj in range(ncol)) for j in range(3)]
            for i in range(6)
        ]

    # -- outer regions ----------------------------------------------------------------------
    def outer_matrices(self, bounds: Sequence[mpf]) -> list[mpmath.matrix]:
        """System matrix of each outer region between θ_L, bounds..., π.  Region 0 (next to
        the contact) is in compression (K_r^C); the law alternates at each boundary."""
        return [self.A_C if i % 2 == 0 else self.A_T for i in range(len(bounds) + 1)]

    def condensed(self, bounds: Sequence[mpf]) -> dict[str, Any]:
        """Condensed solve for given region boundaries: unknowns z = (w0, N0, M0) and
        y(π) = (w, N, M); 6 equations from carrying y(θ_L) = g_p + H z to π.

        Returns z, y(π) (full 6-vector) and w at every boundary."""
        edges = [self.theta_L, *bounds, +mp.pi]
        mats = self.outer_matrices(bounds)
        Phis = [mp.expm(Ai * (edges[i + 1] - edges[i])) for i, Ai in enumerate(mats)]
        Ptot = mp.eye(6)
        partial = []
        for Ph in Phis:
            Ptot = Ph * Ptot
            partial.append(Ptot)
        rows, rhs = [], []
        PCg = _matvec(Ptot, self.g_p)
        for i in range(6):
            row = [mpmath.fsum(Ptot[i, k] * self.H[k][j] for k in range(6)) for j in range(3)]
            row += [mpf(-1) if k == i else mpf(0) for k in _SYM_IDX]
            rows.append(row)
            rhs.append(-PCg[i])
        x = _solve_equilibrated(rows, rhs)
        z = x[:3]
        yL = [self.g_p[i] + mpmath.fsum(self.H[i][j] * z[j] for j in range(3)) for i in range(6)]
        w_b = [mpmath.fsum(partial[i][0, k] * yL[k] for k in range(6)) for i in range(len(bounds))]
        ypi = [mpf(0)] * 6
        for jj, k in enumerate(_SYM_IDX):
            ypi[k] = x[3 + jj]
        return {"z": z, "y_pi": ypi, "w_bounds": w_b}

    def bifurcation_residual(self, theta_S: mpf) -> mpf:
        """w(θ_S) of the three-region solution with the region boundary at θ_S."""
        PhiC = mp.expm(self.A_C * (theta_S - self.theta_L))
        PhiT = mp.expm(self.A_T * (theta_S - mp.pi))
        z, ypi = self._condensed2(PhiC, PhiT)
        return mpmath.fsum(PhiT[0, k] * ypi[i] for i, k in enumerate(_SYM_IDX))

    def _condensed2(self, PhiC: mpmath.matrix, PhiT: mpmath.matrix) -> tuple[list, list]:
        """Three-region condensed solve, continuity at θ_S written between the compression
        solution (carried from θ_L) and the tension solution (carried from π)."""
        rows, rhs = [], []
        PCg = _matvec(PhiC, self.g_p)
        for i in range(6):
            row = [mpmath.fsum(PhiC[i, k] * self.H[k][j] for k in range(6)) for j in range(3)]
            row += [-PhiT[i, k] for k in _SYM_IDX]
            rows.append(row)
            rhs.append(-PCg[i])
        x = _solve_equilibrated(rows, rhs)
        return x[:3], x[3:]

    def scan(self, n_grid: int) -> list[tuple[mpf, mpf]]:
        """(θ_S, w(θ_S)) of the three-region problem on a uniform grid of (θ_L, π),
        using Φ(jh) = Φ(h)^j."""
        h = (mp.pi - self.theta_L) / n_grid
        EC = mp.expm(self.A_C * h)
        ET = mp.expm(self.A_T * (-h))
        PhiC = [mp.eye(6)]
        PhiT = [mp.eye(6)]
        for _ in range(n_grid):
            PhiC.append(PhiC[-1] * EC)
            PhiT.append(PhiT[-1] * ET)
        out = []
        # j = 0 and j = n_grid are the limits of a compression (tension) region of zero
        # width; they are legitimate end points of the scan, so that a root just above θ_L
        # (or just below π) is bracketed too.
        for j in range(0, n_grid + 1):
            th = self.theta_L + j * h
            z, ypi = self._condensed2(PhiC[j], PhiT[n_grid - j])
            PT = PhiT[n_grid - j]
            out.append((th, mpmath.fsum(PT[0, k] * ypi[i] for i, k in enumerate(_SYM_IDX))))
        return out

    # -- the full system ------------------------------------------------------------------
    def full_solve(self, bounds: Sequence[mpf]) -> dict[str, Any]:
        """The thesis's square system for given region boundaries.

        Unknowns: y(π) = (w, N_s, M) (3 symmetric constants of the last region, which is
        written about π), the 6 states at the start of every other outer region, the 3
        symmetric contact constants (w0, N0, M0), D and q_0..q_m.  Equations: continuity
        of the 6 states at θ_L and at every boundary, and the m + 2 Taylor-matching
        equations.  With one boundary (θ_S) this is exactly the thesis's 14 + m system."""
        m = self.m
        k = len(bounds)
        nunk = 3 + 6 * k + 3 + 1 + (m + 1)
        edges = [self.theta_L, *bounds, +mp.pi]
        mats = self.outer_matrices(bounds)
        iT = 0
        iCs = [3 + 6 * i for i in range(k)]
        iG = 3 + 6 * k
        iD = iG + 3
        iq = iD + 1
        rows: list[list[mpf]] = []
        rhs: list[mpf] = []
        # continuity at θ_L: c_0 − G_L x_series = 0
        for i in range(6):
            r = [mpf(0)] * nunk
            r[iCs[0] + i] = mpf(1)
            for j in range(3):
                r[iG + j] = -self.G_L[i][j]
            for n in range(m + 1):
                r[iq + n] = -self.G_L[i][3 + n]
            rows.append(r)
            rhs.append(mpf(0))
        # continuity at each boundary
        for b in range(k):
            Phi = mp.expm(mats[b] * (edges[b + 1] - edges[b]))
            last = b == k - 1
            if last:
                PhiT = mp.expm(mats[b + 1] * (edges[b + 1] - mp.pi))
            for i in range(6):
                r = [mpf(0)] * nunk
                for kk in range(6):
                    r[iCs[b] + kk] = Phi[i, kk]
                if last:
                    for jj, kk in enumerate(_SYM_IDX):
                        r[iT + jj] = -PhiT[i, kk]
                else:
                    r[iCs[b + 1] + i] = mpf(-1)
                rows.append(r)
                rhs.append(mpf(0))
        # Taylor matching
        for i, (tr, th) in enumerate(zip(self.T_rows, self.T_rhs, strict=True)):
            r = [mpf(0)] * nunk
            for j in range(3):
                r[iG + j] = tr[j]
            r[iD] = mpf(-1) if i == 0 else mpf(0)
            for n in range(m + 1):
                r[iq + n] = tr[3 + n]
            rows.append(r)
            rhs.append(th)
        assert len(rows) == nunk
        x = _solve_equilibrated(rows, rhs)
        res = mpf(0)
        for r, h in zip(rows, rhs, strict=True):
            lhs = mpmath.fsum(r[j] * x[j] for j in range(nunk))
            nr = max(max(abs(r[j] * x[j]) for j in range(nunk)), abs(h))
            if nr > 0:
                res = max(res, abs(lhs - h) / nr)
        ypi = [mpf(0)] * 6
        for jj, kk in enumerate(_SYM_IDX):
            ypi[kk] = x[iT + jj]
        # outer regions as (start, end, A, anchor θ, anchor state)
        outer = []
        for i in range(k + 1):
            if i < k:
                outer.append(
                    (edges[i], edges[i + 1], mats[i], edges[i], list(x[iCs[i] : iCs[i] + 6]))
                )
            else:
                outer.append((edges[i], edges[i + 1], mats[i], +mp.pi, ypi))
        return {
            "n_unknowns": nunk,
            "y_pi": ypi,
            "outer": outer,
            "x_series": x[iG : iG + 3] + x[iq : iq + m + 1],
            "D": x[iD],
            "q": x[iq : iq + m + 1],
            "system_residual": res,
        }


def _illinois(
    f: Callable[[mpf], mpf], a: mpf, fa: mpf, b: mpf, fb: mpf, xtol: mpf, maxit: int = 200
) -> tuple[mpf, int]:
    """Bracketing Illinois (modified regula falsi) root finder."""
    if fa == 0:
        return a, 0
    if fb == 0:
        return b, 0
    if (fa > 0) == (fb > 0):
        raise ValueError("root not bracketed")
    side = 0
    for it in range(1, maxit + 1):
        cpt = (a * fb - b * fa) / (fb - fa)
        if not (min(a, b) < cpt < max(a, b)):
            cpt = (a + b) / 2
        fc = f(cpt)
        if fc == 0:
            return cpt, it
        if (fc > 0) == (fb > 0):
            b, fb = cpt, fc
            if side == -1:
                fa /= 2
            side = -1
        else:
            a, fa = cpt, fc
            if side == 1:
                fb /= 2
            side = 1
        if abs(b - a) < xtol:
            return (a * fb - b * fa) / (fb - fa) if fb != fa else cpt, it
    raise RuntimeError("θ_S root finding did not converge")


def _three_region_theta_S(
    prob: _Problem, dps: int, bracket_deg: tuple[float, float] | None, n_scan: int
) -> tuple[mpf, int]:
    theta_L = prob.theta_L
    xtol = mpf(10) ** (-(dps + 2))
    bracket = None
    if bracket_deg is not None:
        a = mpf(repr(float(bracket_deg[0]))) * mp.pi / 180
        b = mpf(repr(float(bracket_deg[1]))) * mp.pi / 180
        a = max(a, theta_L + mpf(10) ** (-dps // 2))
        b = min(b, mp.pi - mpf(10) ** (-dps // 2))
        fa, fb = prob.bifurcation_residual(a), prob.bifurcation_residual(b)
        if (fa > 0) != (fb > 0) or fa == 0 or fb == 0:
            bracket = (a, fa, b, fb)
    if bracket is None:
        prev = None
        for th, g in prob.scan(n_scan):
            if g == 0:
                bracket = (th, g, th, g)
                break
            if prev is not None and (prev[1] > 0) != (g > 0):
                bracket = (prev[0], prev[1], th, g)
                break
            prev = (th, g)
        if bracket is None:
            raise RuntimeError("no sign change of w(θ_S) found on (θ_L, π)")
    return _illinois(prob.bifurcation_residual, *bracket, xtol=xtol)


def _sign_changes(prob: _Problem, full: dict[str, Any], step: mpf) -> list[mpf]:
    """Estimated interior zeros of w in every outer region (linear interpolation on a grid
    of about ``step``), excluding the region boundaries themselves."""
    found = []
    for a, b, A, anchor, y0 in full["outer"]:
        n = max(8, int(mp.ceil((b - a) / step)))
        h = (b - a) / n
        E = mp.expm(A * h)
        y = _matvec(mp.expm(A * (a + h - anchor)), y0)
        pts = []
        for j in range(1, n):
            pts.append((a + j * h, y[0]))
            y = _matvec(E, y)
        for (t0, w0), (t1, w1) in zip(pts[:-1], pts[1:], strict=True):
            if w0 == 0:
                found.append(t0)
            elif (w0 > 0) != (w1 > 0) and w1 != 0:
                found.append(t0 - w0 * (t1 - t0) / (w1 - w0))
    return found


def _bilinear_bounds(
    prob: _Problem, theta_S: mpf, dps: int, max_rounds: int = 10
) -> tuple[list[mpf], int]:
    """Boundaries of the true bilinear law: all sign changes of w on (θ_L, π).

    Starts from the three-region θ_S; Newton (finite-difference Jacobian) on
    w(θ_i) = 0 for all boundaries; then re-scans w for further sign changes."""
    bounds = [theta_S]
    step = mp.pi / 720  # 0.25°
    work = mp.dps
    hfd = mpf(10) ** (-(work // 3))
    xtol = mpf(10) ** (-(dps + 2))
    iters = 0
    for _ in range(max_rounds):
        for _it in range(60):
            iters += 1
            f0 = prob.condensed(bounds)["w_bounds"]
            k = len(bounds)
            J = []
            for j in range(k):
                bp = list(bounds)
                bm = list(bounds)
                bp[j] += hfd
                bm[j] -= hfd
                fp = prob.condensed(bp)["w_bounds"]
                fm = prob.condensed(bm)["w_bounds"]
                J.append([(fp[i] - fm[i]) / (2 * hfd) for i in range(k)])
            Jm = [[J[j][i] for j in range(k)] for i in range(k)]
            dx = _solve_equilibrated(Jm, [-v for v in f0])
            for _halving in range(40):  # damp the step so that the boundaries stay ordered
                new = [bounds[i] + dx[i] for i in range(k)]
                edges = [prob.theta_L, *new, +mp.pi]
                if all(edges[i + 1] > edges[i] for i in range(k + 1)):
                    break
                dx = [d / 2 for d in dx]
            else:
                raise RuntimeError("bilinear law: region boundaries crossed during Newton")
            bounds = new
            if max(abs(d) for d in dx) < xtol:
                break
        else:
            raise RuntimeError("bilinear law: Newton on the region boundaries did not converge")
        full = prob.full_solve(bounds)
        extra = _sign_changes(prob, full, step)
        if not extra:
            return bounds, iters
        bounds = sorted([*bounds, *extra])
    raise RuntimeError("bilinear law: region pattern did not settle")


def solve_taylor_mp(
    params: Any,
    theta_L_deg: float,
    m: int,
    *,
    P_struct: Any = None,
    dps: int = 50,
    guard: int | None = None,
    law: str = "three-region",
    theta_S_bracket_deg: tuple[float, float] | None = None,
    n_scan: int = 64,
) -> dict[str, Any]:
    """The thesis's finite-series structural solution at high precision.

    Parameters
    ----------
    params : TireParams-like, mapping or preset name
        The ten inputs (SI): EA, EI, GA, K_theta, K_rT, K_rC, F_p, P, R, b.
    theta_L_deg : float
        Contact half-angle θ_L [deg], 0 < θ_L < 180.
    m : int
        Highest harmonic of the pressure series, m ≥ 0.
    P_struct : number or str, optional
        Pressure P_s [Pa] of the structural solution (enters only through
        ``u_r0 = R_i²(P_s b − F_p)/EA``); ``None`` means the actual P (the linear solution).
        A string is parsed as a decimal number at full precision.
    dps : int
        Target number of significant digits.
    guard : int, optional
        Extra digits carried (default ``20 + 3 (m + 1)``, for the ill-conditioning).
    law : "three-region" (default) or "bilinear"
        ``three-region``: the thesis's law, K_r^C on (θ_L, θ_S), K_r^T on (θ_S, π).
        ``bilinear``: the true bilinear law of notes §5: K_r^C wherever w < 0, K_r^T
        wherever w > 0, with as many region boundaries as w has sign changes.
    theta_S_bracket_deg : (float, float), optional
        A bracket of θ_S [deg]; skips the scan when it brackets a sign change of w(θ_S).
    n_scan : int
        Number of grid intervals of the θ_S sign scan on (θ_L, π).

    Returns
    -------
    dict with (mpf values, SI units unless noted): ``theta_S_deg``, ``theta_S`` [rad]
    (the first boundary), ``bounds_deg`` (all boundaries), ``theta_L`` [rad], ``D``
    (deflection from the inflated tire), ``delta`` (= D − u_r0), ``q`` (q_0..q_m [Pa]),
    ``pressure(θ)`` [Pa] (θ in rad, 0 outside contact), ``F_s`` = 2 R_i b ∫₀^θ_L p dθ,
    ``N_s_L`` = N_s(θ_L), ``N_total_L`` = N_s(θ_L) + R_i (P_s b − F_p), ``counter`` = w(π),
    ``states(θ)`` → [w, u, φ, N_s, V, M] at any θ [rad], ``states_in(i, θ)`` (the
    solution formula of region i, 0 = contact, evaluated at any θ ≥ 0: for continuity
    checks), ``regions`` (list of (start, end, name, K_r)), ``region_index(θ)``,
    ``Kr_at(θ)``, ``constants`` (R_i, u_r0, P_s, s = R_i + u_r0, inputs), and
    diagnostics ``n_terms``, ``series_tail``, ``system_residual``, ``n_unknowns``,
    ``w_bounds`` (w at every boundary), ``extra_sign_changes_deg`` (zeros of w outside the
    contact that are not region boundaries, from a 0.25° scan: empty when the law is
    self-consistent), ``work_dps``.
    """
    pv = _param_values(params)
    m = int(m)
    if m < 0:
        raise ValueError("m must be >= 0")
    if law not in ("three-region", "bilinear"):
        raise ValueError("law must be 'three-region' or 'bilinear'")
    if guard is None:
        guard = 20 + 3 * (m + 1)
    with mp.workdps(dps + guard):
        theta_L = _theta_L_rad(theta_L_deg)
        if not 0 < theta_L < mp.pi:
            raise ValueError("theta_L_deg must be in (0, 180)")
        P_s = _mp(pv["P"]) if P_struct is None else _mp(P_struct)
        prob = _Problem(pv, theta_L, m, P_s)
        theta_S, n_it = _three_region_theta_S(prob, dps, theta_S_bracket_deg, n_scan)
        bounds = [theta_S]
        if law == "bilinear":
            bounds, n_it2 = _bilinear_bounds(prob, theta_S, dps)
            n_it += n_it2
        full = prob.full_solve(bounds)
        out = _package(prob, bounds, full, dps, guard)
        out["law"] = law
        # zeros of w outside the contact other than the region boundaries (the three-region
        # law ignores them; e.g. thesis-0bar near 135° and 152°, notes §5)
        out["extra_sign_changes_deg"] = [
            t * 180 / mp.pi for t in _sign_changes(prob, full, mp.pi / 720)
        ]
        out["root_iterations"] = n_it
        return out


def _package(
    prob: _Problem, bounds: list[mpf], full: dict[str, Any], dps: int, guard: int
) -> dict[str, Any]:
    c = prob.c
    m = prob.m
    theta_L = prob.theta_L
    work = dps + guard
    q = list(full["q"])
    ser = prob.series
    sol_coef = ser.combine(full["x_series"])
    y_pi = list(full["y_pi"])
    outer = full["outer"]
    regions = [(mpf(0), theta_L, "contact", c["K_rC"])]
    for i, (a, b, _A, _anc, _y) in enumerate(outer):
        if i % 2 == 0:
            regions.append((a, b, "compression", c["K_rC"]))
        else:
            regions.append((a, b, "tension", c["K_rT"]))

    def _p_raw(theta: mpf) -> mpf:
        return mpmath.fsum(qn * mp.cos(n * theta) for n, qn in enumerate(q))

    def _reduce(theta: Any) -> tuple[mpf, int]:
        th = mpf(theta)
        th = th - 2 * mp.pi * mp.floor((th + mp.pi) / (2 * mp.pi))  # to [-π, π)
        sign = 1
        if th < 0:
            th, sign = -th, -1
        return th, sign

    def pressure(theta: Any) -> mpf:
        """Ground pressure p(θ) [Pa] of the structural solution (θ in rad)."""
        with mp.workdps(work):
            th, _ = _reduce(theta)
            if th > theta_L:
                return mpf(0)
            return +_p_raw(th)

    def region_index(theta: Any) -> int:
        """Index into ``regions`` of the region containing θ (boundaries go to the left)."""
        with mp.workdps(work):
            th, _ = _reduce(theta)
            for i, (_a, b, _n, _k) in enumerate(regions):
                if th <= b:
                    return i
            return len(regions) - 1

    def Kr_at(theta: Any) -> mpf:
        return regions[region_index(theta)][3]

    def states_in(i: int, theta: Any) -> list[mpf]:
        """The solution formula of region i evaluated at θ (no reduction, no symmetry)."""
        with mp.workdps(work):
            th = mpf(theta)
            if i == 0:
                y = [mpf(0)] * 6
                for k in range(len(sol_coef) - 1, -1, -1):
                    ck = sol_coef[k]
                    for j in range(6):
                        y[j] = y[j] * th + ck[j]
                return y
            _a, _b, A, anchor, y0 = outer[i - 1]
            return _matvec(mp.expm(A * (th - anchor)), y0)

    def states(theta: Any) -> list[mpf]:
        """[w, u, φ, N_s, V, M] at θ [rad] (any real θ; symmetry about 0 and π)."""
        with mp.workdps(work):
            th, sign = _reduce(theta)
            y = states_in(region_index(th), th)
            if sign < 0:
                y = [y[0], -y[1], -y[2], y[3], -y[4], y[5]]
            return y

    with mp.workdps(work):
        F_s = (
            2
            * c["R_i"]
            * c["b"]
            * (
                q[0] * theta_L
                + mpmath.fsum(q[n] * mp.sin(n * theta_L) / n for n in range(1, m + 1))
            )
        )
        y_L = states_in(0, theta_L)
        N_s_L = y_L[3]
        X = c["P_s"] * c["b"] - c["F_p"]
        N_total_L = N_s_L + c["R_i"] * X
        w_bounds = [states_in(i + 2, b)[0] for i, b in enumerate(bounds)]
        theta_S = bounds[0]
        return {
            "method": "thesis finite series (Taylor matching), mpmath",
            "m": m,
            "dps": dps,
            "work_dps": work,
            "theta_L": theta_L,
            "theta_L_deg": theta_L * 180 / mp.pi,
            "theta_S": theta_S,
            "theta_S_deg": theta_S * 180 / mp.pi,
            "bounds_deg": [b * 180 / mp.pi for b in bounds],
            "D": full["D"],
            "delta": full["D"] - c["u_r0"],
            "q": q,
            "pressure": pressure,
            "F_s": F_s,
            "N_s_L": N_s_L,
            "N_total_L": N_total_L,
            "counter": y_pi[0],
            "w_bounds": w_bounds,
            "states": states,
            "states_in": states_in,
            "region_index": region_index,
            "Kr_at": Kr_at,
            "state_names": STATE_NAMES,
            "y_theta_L": y_L,
            "y_pi": y_pi,
            "regions": regions,
            "constants": dict(c),
            "n_terms": ser.n_terms,
            "series_tail": ser.tail,
            "system_residual": full["system_residual"],
            "n_unknowns": full["n_unknowns"],
        }


# ---------------------------------------------------------------------------------------
# nonlinear-geometry correction (thesis 2.6, notes §6)
# ---------------------------------------------------------------------------------------


def p_star_mp(
    params: Any,
    theta_L_deg: float,
    m: int,
    *,
    dps: int = 50,
    guard: int | None = None,
    law: str = "three-region",
) -> dict[str, Any]:
    """The corrected (P*) solution.

    With R_i fixed the structural solution scales with ``s = R_i + u_r0(P_s)`` (the only
    place P_s enters), so ``N_s(θ_L) = ν s`` and ``N_total(θ_L) = ν s + R_i X`` with
    ``X = P_s b − F_p`` is affine in P_s.  From the linear solution (P_s = P) ν is known
    and ``N_total(θ_L) = 0`` gives ``X* = −ν / (1 + ν R_i/EA)``, ``P* = (X* + F_p)/b``.
    The structural solution is then recomputed at P* (a full solve, which checks
    ``N_total(θ_L) ≈ 0``).

    Returns a dict: ``P_star`` [Pa], ``F`` = F_s(P*) + (P − P*)·A [N], ``A`` [m²] =
    2 b [(R_i + u_r) sinθ_L + u_θ cosθ_L] at θ_L of the P* solution (u_r = w + u_r0),
    ``F_s`` (of the P* solution), ``D``, ``delta``, ``theta_S_deg``, ``counter`` (from the
    P* solution), ``pressure(θ)`` = p + (P − P*) on the contact, 0 outside,
    ``N_total(θ)`` = N_s + R_i (P* b − F_p) + R_i b (P − P*), ``N_total_L_star`` (≈ 0),
    ``linear`` (the solution at P) and ``star`` (the solution at P*).
    """
    pv = _param_values(params)
    if guard is None:
        guard = 20 + 3 * (int(m) + 1)
    lin = solve_taylor_mp(pv, theta_L_deg, m, dps=dps, guard=guard, law=law)
    with mp.workdps(dps + guard):
        c = lin["constants"]
        nu = lin["N_s_L"] / c["s"]
        X = -nu / (1 + nu * c["R_i"] / c["EA"])
        P_star = (X + c["F_p"]) / c["b"]
        th_S_deg = float(lin["theta_S_deg"])
        eps = 1e-6
        star = solve_taylor_mp(
            pv,
            theta_L_deg,
            m,
            P_struct=mpmath.nstr(P_star, dps + guard),
            dps=dps,
            guard=guard,
            law=law,
            theta_S_bracket_deg=(th_S_deg - eps, th_S_deg + eps),
        )
        cs = star["constants"]
        theta_L = star["theta_L"]
        yL = star["y_theta_L"]
        u_r = yL[0] + cs["u_r0"]
        A = 2 * cs["b"] * ((cs["R_i"] + u_r) * mp.sin(theta_L) + yL[1] * mp.cos(theta_L))
        P = cs["P"]
        dP = P - cs["P_s"]
        F = star["F_s"] + dP * A
        work = dps + guard

        def pressure(theta: Any) -> mpf:
            with mp.workdps(work):
                if star["region_index"](theta) != 0:
                    return mpf(0)
                return star["pressure"](theta) + dP

        def N_total(theta: Any) -> mpf:
            with mp.workdps(work):
                Xs = cs["P_s"] * cs["b"] - cs["F_p"]
                return star["states"](theta)[3] + cs["R_i"] * Xs + cs["R_i"] * cs["b"] * dP

        return {
            "P_star": cs["P_s"],
            "P_star_explicit": P_star,
            "F": F,
            "A": A,
            "F_s": star["F_s"],
            "D": star["D"],
            "delta": star["delta"],
            "theta_S_deg": star["theta_S_deg"],
            "counter": star["counter"],
            "N_total_L_star": star["N_total_L"],
            "pressure": pressure,
            "N_total": N_total,
            "linear": lin,
            "star": star,
        }


# ---------------------------------------------------------------------------------------


def _main() -> None:  # pragma: no cover - manual use
    import sys
    import time
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    name = sys.argv[1] if len(sys.argv) > 1 else "thesis-2bar"
    thL = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    mmax = int(sys.argv[3]) if len(sys.argv) > 3 else 12
    print(f"{name}, theta_L = {thL} deg, linear (P_s = P)")
    print(f"{'m':>3} {'D [mm]':>22} {'F_s [N]':>22} {'theta_S [deg]':>22} {'terms':>6} {'s':>6}")
    for mm in range(mmax + 1):
        t0 = time.perf_counter()
        r = solve_taylor_mp(name, thL, mm)
        dt = time.perf_counter() - t0
        print(
            f"{mm:3d} {mpmath.nstr(r['D'] * 1000, 16):>22} {mpmath.nstr(r['F_s'], 16):>22} "
            f"{mpmath.nstr(r['theta_S_deg'], 16):>22} {r['n_terms']:6d} {dt:6.2f}"
        )
    t0 = time.perf_counter()
    s = p_star_mp(name, thL, mmax)
    print(
        f"P* = {mpmath.nstr(s['P_star'], 12)} Pa, F = {mpmath.nstr(s['F'], 12)} N, "
        f"F_s = {mpmath.nstr(s['F_s'], 12)} N, D = {mpmath.nstr(s['D'] * 1000, 12)} mm, "
        f"theta_S = {mpmath.nstr(s['theta_S_deg'], 12)} deg, "
        f"counter = {mpmath.nstr(s['counter'] * 1000, 10)} mm "
        f"({time.perf_counter() - t0:.2f} s)"
    )


if __name__ == "__main__":  # pragma: no cover
    _main()
