"""The rolling free ring: ground-frame frequencies against speed (a Campbell diagram).

The belt turns at Ω = V/a (a the inflated radius; the free ring, no contact).  In the
ring's own frame a material point's acceleration has the Coriolis terms −2Ω u̇ (radial) and
+2Ω ẇ (circumferential) and the centrifugal ones; the second variation of
:mod:`.ring` gains the centrifugal softening −ρA R Ω² (w² + u²) and the centrifugal hoop
force (below).  A wave w = W cos(nθ + ωt), u = U sin(·), φ = Φ sin(·) then solves

    [K(n, Ω) − ω C − ω² M] x = 0,   C = 2Ω ρA R [[0, 1, 0], [1, 0, 0], [0, 0, 0]],

six real roots ω per n ≥ 1 (three of each sign).  Seen from the ground (θ = ϑ − Ωt) the
wave is cos(nϑ + (ω − nΩ)t): its ground-frame frequency is |ω − nΩ|.  A root ω > 0 travels
against the rotation in the ring (backward); its ground-frame frequency ω − nΩ falls with
speed and reaches zero at the **standing-wave (critical) speed**, where the backward wave
stands still on the road; a root ω < 0 is the forward wave, |ω| + nΩ.  At n = 0 nothing
travels (three roots ±ω).

**The centrifugal hoop force** ρA R Ω² a (per unit reference angle, radially outward) must
be carried by the belt's tension or by the sidewall's pull.  ``hoop_share`` is the fraction
the belt carries (its hoop force N₀ + hoop_share·ρA R Ω² a), the sidewall's pull the rest.
The linear steady rolling state gives the belt EA/(EA + K_r a R), 0.9995 for thesis-2bar:
``hoop_share = 1`` (default) is that physics, the free spinning ring.  With it the
centrifugal tension exactly makes up for the convection (a taut string's waves then travel
at c = √(N₀/ρA + V²) relative to the belt, so the backward wave's ground speed c − V never
reaches zero) and the ring has *no* standing-wave speed: the backward frequencies fall and
level off.  ``hoop_share = 0`` (the sidewall carries it all, the classical assumption of
the standing-wave estimates V_c = √((N₀ + 2√(K_r EI))/ρA)) gives one.  Which of the two a
tire is between is not settled by this model; docs/dynamics.md states the numbers for both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..fe.membrane import DEFAULT_SIDEWALLS, L_REFERENCE, W_REFERENCE
from ..model.params import TireParams
from .mass import BeltMass
from .ring import BRANCHES, Foundation, check_n_max, classify, foundation, ring_matrices

__all__ = ["Campbell", "campbell", "DEFAULT_SPEEDS_KMH", "MAX_SPEED_KMH"]

#: Speeds of the default Campbell diagram [km/h].
DEFAULT_SPEEDS_KMH = tuple(float(v) for v in range(0, 251, 5))
#: Largest speed accepted [km/h].
MAX_SPEED_KMH = 1000.0


def _roots(n, params, mass, fnd, Omega, hoop_share):
    """Rotating-frame roots ω [rad/s] per n: (N, 3) positive (backward) and (N, 3)
    negative (forward) ones, each column a branch of :data:`BRANCHES`; None if a root is
    complex (the spinning ring is unstable: centrifugal softening beyond its stiffness)."""
    K, M, C = ring_matrices(n, params, mass, fnd, omega_spin=Omega, hoop_share=hoop_share)
    s = 1.0 / np.sqrt(M)
    Kt = K * s[None, :, None] * s[None, None, :]
    Ct = C * s[None, :, None] * s[None, None, :]
    N = len(n)
    A = np.zeros((N, 6, 6))
    A[:, :3, 3:] = np.eye(3)
    A[:, 3:, :3] = Kt
    A[:, 3:, 3:] = -Ct
    # the pencil's roots from the scaled companion (K − ωC − ω²M: A y = ω y, y = (x, ωx))
    lam, vec = np.linalg.eig(A)
    top = np.max(np.abs(lam), axis=1, keepdims=True)
    if np.any(np.abs(lam.imag) > 1e-7 * top):
        return None
    lam = lam.real
    x = (vec[:, :3, :] * s[None, :, None]).real  # amplitudes (W, U, Φ) of each root
    order = np.argsort(lam, axis=1)
    out = []
    for idx in (order[:, 3:], order[:, :3]):  # positive (backward), negative (forward)
        roots = np.take_along_axis(lam, idx, axis=1)
        vecs = np.take_along_axis(x, idx[:, None, :], axis=2)
        labels = classify(vecs, n.astype(float), params, mass, fnd)
        by_branch = np.empty_like(roots)
        np.put_along_axis(by_branch, labels, roots, axis=1)
        out.append(by_branch)
    return out[0], out[1]


@dataclass(frozen=True, eq=False)
class Campbell:
    """Ground-frame frequencies of the rolling free ring against speed (SI).

    Attributes
    ----------
    params : TireParams
    mass : BeltMass
    foundation : Foundation
    hoop_share : float
        Fraction of the centrifugal hoop force the belt carries (module docstring).
    speed : ndarray, shape (S,)
        Rolling speeds [m/s].
    n : ndarray, shape (N,)
        Wavenumbers 0 … n_max.
    forward, backward : ndarray, shape (S, N, 3)
        Ground-frame frequencies [Hz] of the forward and backward waves, columns in the
        order of :data:`~tire2d_core.dynamics.BRANCHES` (flexural, extensional, shear).
        ``backward`` is signed, (ω − nΩ)/2π: below zero past the wave's standing-wave
        speed (it then moves forward on the road).  At n = 0 both are the standing mode.
    critical_speed : float or None
        Lowest speed [m/s] in the range at which a backward wave stands still on the road
        (None: none in the range).
    critical_n : int or None
        Its wavenumber (flexural branch unless ``critical_branch`` says otherwise).
    critical_branch : str or None
    unstable_speed : float or None
        Lowest speed [m/s] asked for at which the spinning ring is unstable (complex roots:
        the centrifugal softening exceeds its stiffness); the arrays stop below it.  None:
        stable over the whole range.
    """

    params: TireParams
    mass: BeltMass
    foundation: Foundation
    hoop_share: float
    speed: np.ndarray
    n: np.ndarray
    forward: np.ndarray = field(repr=False)
    backward: np.ndarray = field(repr=False)
    critical_speed: float | None = None
    critical_n: int | None = None
    critical_branch: str | None = None
    unstable_speed: float | None = None

    @property
    def speed_kmh(self) -> np.ndarray:
        """Rolling speeds [km/h]."""
        return self.speed * 3.6

    @property
    def critical_speed_limit(self) -> float | None:
        """The n → ∞ limit of the backward flexural waves' standing speeds [m/s],
        √((GA + N₀ a/R)/(ρA (1 − hoop_share))): at short wavelengths the shear-deformable
        belt's flexural wave is a shear wave in a string of tension N (the bending keeps the
        sections from turning), phase speed² (GA + N a/R)/ρA.  The crossing speeds of a
        shear-soft belt fall towards it as n grows, so ``critical_speed`` over n ≤ n_max is
        above it; None when the belt carries the whole centrifugal force (no standing wave).
        Wavelengths 2πa/n of a few belt thicknesses are outside the ring model."""
        if self.hoop_share >= 1.0:
            return None
        p, f = self.params, self.foundation
        return math.sqrt(
            (p.GA + f.hoop_force * f.radius / p.R) / (self.mass.rho_A * (1.0 - self.hoop_share))
        )


def _ground(pos, neg, n, Omega):
    fwd = (-neg + n[:, None] * Omega) / (2 * math.pi)
    bwd = (pos - n[:, None] * Omega) / (2 * math.pi)
    fwd[n == 0] = bwd[n == 0]
    return fwd, bwd


def _critical(roots, n, bwd, speeds, a):
    """First sign change of a backward frequency along the speeds, refined by bisection."""
    best = None
    for k in range(1, len(n)):
        for j in range(3):
            f = bwd[:, k, j]
            cross = np.nonzero((f[:-1] > 0.0) & (f[1:] <= 0.0))[0]
            if cross.size == 0:
                continue
            i = int(cross[0])
            lo, hi = speeds[i], speeds[i + 1]
            nk = n[k : k + 1]
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                got = roots(nk, mid / a)
                if got is not None and got[0][0, j] - nk[0] * mid / a > 0.0:
                    lo = mid
                else:
                    hi = mid
            v = 0.5 * (lo + hi)
            if best is None or v < best[0]:
                best = (v, int(n[k]), BRANCHES[j])
    return best


def campbell(
    params: TireParams,
    rho_A: float,
    rho_I: float,
    *,
    n_max: int = 10,
    speeds_kmh: np.ndarray | None = None,
    hoop_share: float = 1.0,
    sidewall: str = "mean",
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
) -> Campbell:
    """Campbell diagram of the rolling free ring (module docstring).

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    rho_A, rho_I : float
        Belt mass [kg/m] and rotary inertia [kg·m] per unit length.
    n_max : int
        Largest wavenumber (default 10).
    speeds_kmh : array or None
        Rolling speeds [km/h], 0 ≤ V ≤ 1000 (default 0, 5, …, 250).
    hoop_share : float
        Fraction of the centrifugal hoop force the belt carries, 0 … 1 (default 1).
    sidewall, sidewall_L, sidewall_W, sidewalls
        The sidewall's linearization, as in :func:`~tire2d_core.dynamics.free_modes`.

    Returns
    -------
    Campbell
    """
    if not isinstance(params, TireParams):
        raise InputError(f"params must be a TireParams, got {type(params).__name__}")
    mass = BeltMass(rho_A, rho_I)
    n = np.arange(check_n_max(n_max) + 1)
    try:
        share = float(hoop_share)
    except (TypeError, ValueError):
        raise InputError(f"hoop_share must be a number in [0, 1], got {hoop_share!r}") from None
    if not 0.0 <= share <= 1.0:
        raise InputError(f"hoop_share = {share:g} is out of range; allowed range [0, 1]")
    v = np.asarray(DEFAULT_SPEEDS_KMH if speeds_kmh is None else speeds_kmh, dtype=float)
    if v.ndim != 1 or v.size == 0 or not np.all(np.isfinite(v)):
        raise InputError("speeds_kmh must be a non-empty list of finite speeds [km/h]")
    if v.min() < 0.0 or v.max() > MAX_SPEED_KMH:
        raise InputError(
            f"speeds_kmh out of range: {v.min():g} … {v.max():g} km/h; allowed range "
            f"[0, {MAX_SPEED_KMH:g}] km/h"
        )
    v = np.sort(v)
    fnd = foundation(
        params, sidewall, sidewall_L=sidewall_L, sidewall_W=sidewall_W, sidewalls=sidewalls
    )
    a = fnd.radius
    speeds = v / 3.6
    fwd = np.empty((len(v), len(n), 3))
    bwd = np.empty_like(fwd)

    def roots(nn: np.ndarray, Omega: float) -> tuple[np.ndarray, np.ndarray]:
        return _roots(nn, params, mass, fnd, Omega, share)

    unstable = None
    for i, V in enumerate(speeds):
        got = roots(n, V / a)
        if got is None:
            unstable = float(V)
            speeds, fwd, bwd = speeds[:i], fwd[:i], bwd[:i]
            break
        fwd[i], bwd[i] = _ground(*got, n, V / a)
    crit = _critical(roots, n, bwd, speeds, a)
    for arr in (speeds, n, fwd, bwd):
        arr.flags.writeable = False
    return Campbell(
        params=params,
        mass=mass,
        foundation=fnd,
        hoop_share=share,
        speed=speeds,
        n=n,
        forward=fwd,
        backward=bwd,
        critical_speed=None if crit is None else crit[0],
        critical_n=None if crit is None else crit[1],
        critical_branch=None if crit is None else crit[2],
        unstable_speed=unstable,
    )
