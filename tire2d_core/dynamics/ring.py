"""In-plane modes of the free inflated tire: the prestressed Timoshenko ring on the sidewall
foundation, in closed form per circumferential wavenumber n (docs/dynamics.md).

The belt is the model's extensible, shear-deformable ring (EA, GA, EI; notes §2's
resultants), of mass ρA and rotary inertia ρI per unit length of the uninflated belt,
inflated by the follower pressure P b to the radius a with the hoop force
N₀ = a (P b − F_p), on the sidewall's radial (K_r) and circumferential (K_θ) springs and its
pre-tension F_p (a central force towards the rim centre, as in the FE).  Its second
variation about the inflated state, with the ring's reference radius R and the inflated
radius a kept apart as in the FE (strains of the stress-free ring R, springs per unit
inflated length a), is, per unit reference angle,

    2 Π₂ = (EA/R)(w + u′)² + GA R ((u − w′)/a − φ)² + (EI/R) φ′²      (belt)
         + (N/a)(w′ − u)² − P b (w² + u² − 2 u w′) + F_p u²             (prestress, follower P)
         + a K_r w² + a K_θ u²                                          (sidewall)
    2 T  = ρA R (u̇² + ẇ²) + ρI R φ̇²,

w = u_r − u_r0, u = u_θ, φ the section rotation, ′ = d/dθ.  The follower pressure's term is
−P b times the second variation of the enclosed area; with F_p = 0 the prestress terms are
(N₀/a)(w′² − w²): zero for the rigid translation (n = 1), and −N₀/a for the breathing
(n = 0), which is why the breathing frequency is (EA/R² + K_r a/R − P b/R)/ρA, not the
unpressurized (EA/R² + K_r)/ρA (the pressure's push grows with the circumference).

With w = W cos nθ, u = U sin nθ, φ = Φ sin nθ every n decouples into a 3 × 3 symmetric
eigenproblem K(n) x = ω² M x, x = (W, U, Φ) (:func:`ring_matrices`); its three roots are the
flexural, extensional and shear branches (labelled from the eigenvectors, not the order:
the shear branch is the one whose kinetic energy is most in the sections' rotation, the
extensional one the one whose strain energy is most in stretching).  At n = 0 the matrix is
block-diagonal: breathing (W, the n = 0 extensional mode), the rigid rotation on K_θ (the
n = 0 flexural mode: (U, Φ) in phase, ω² → a K_θ/(R(ρA + ρI/a²)) as GA → ∞) and the
thickness-shear mode.

**The sidewall's kink.** The bilinear law has K_r^T above and K_r^C below the inflated
radius, and a free vibration about it goes both ways.  ``sidewall="mean"`` (default) uses
(K_r^T + K_r^C)/2, the stiffness that gives the same mean restoring force over a symmetric
oscillation (the FE's tangent at exactly r = r_inf, docs/fe.md); ``"tension"`` and
``"compression"`` are the two branches, bounds on every frequency (each frequency is
monotone in K_r); ``"membrane"`` is the smooth tangent of the inflated membrane sidewall of
thesis 2.1 (``sidewalls``·P·g′(0), its F_p and K_θ's pressure part F_p/L, as
``fe_solve(sidewall="membrane")``), the defensible sidewall stiffness of a pneumatic tire
(notes §10).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..fe.membrane import (
    DEFAULT_SIDEWALLS,
    L_REFERENCE,
    W_REFERENCE,
    membrane_sidewall,
    normalized_pull,
)
from ..model.params import TireParams
from .mass import BeltMass

__all__ = [
    "BRANCHES",
    "SIDEWALL_TANGENTS",
    "N_MAX_LIMIT",
    "Foundation",
    "FreeModes",
    "foundation",
    "free_modes",
    "ring_matrices",
]

#: Branch names, in the order of the labels' rules (docstring).
BRANCHES = ("flexural", "extensional", "shear")
#: How the sidewall's bilinear kink at the inflated radius is linearized (docstring).
SIDEWALL_TANGENTS = ("mean", "tension", "compression", "membrane")
#: Largest wavenumber accepted.
N_MAX_LIMIT = 200


@dataclass(frozen=True)
class Foundation:
    """The linearized sidewall and inflated state a modal analysis uses (SI).

    Attributes
    ----------
    law : str
        One of :data:`SIDEWALL_TANGENTS`.
    K_r, K_theta : float
        Radial and circumferential stiffness per unit inflated length [Pa].
    F_p : float
        Inflated sidewall pull on the belt [N/m] (the membrane's with ``law="membrane"``).
    radius : float
        Inflated radius a = R/(1 − R(P b − F_p)/EA) [m] (the FE's, follower pressure).
    hoop_force : float
        Inflated hoop force N₀ = a (P b − F_p) [N].
    L, W : float
        Membrane sidewall chord and sagitta [m] (nan unless ``law="membrane"``).
    count : int
        Membrane sidewalls lumped (0 unless ``law="membrane"``).
    """

    law: str
    K_r: float
    K_theta: float
    F_p: float
    radius: float
    hoop_force: float
    L: float = float("nan")
    W: float = float("nan")
    count: int = 0

    def text(self) -> str:
        """Short description (mm, kPa) for tables and legends."""
        if self.law == "membrane":
            n = "one sidewall" if self.count == 1 else f"{self.count} sidewalls"
            return (
                f"membrane sidewall tangent ({n}, L = {self.L * 1e3:g} mm, W = {self.W * 1e3:g} "
                f"mm): K_r = {self.K_r * 1e-3:.4g} kPa"
            )
        what = {"mean": "mean of K_r^T and K_r^C", "tension": "K_r^T", "compression": "K_r^C"}
        return f"bilinear sidewall, {what[self.law]}: K_r = {self.K_r * 1e-3:.4g} kPa"


def foundation(
    params: TireParams,
    sidewall: str = "mean",
    *,
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
) -> Foundation:
    """The sidewall stiffness and inflated state for ``sidewall`` (one of
    :data:`SIDEWALL_TANGENTS`; the membrane's geometry [m] and count as in
    :func:`tire2d_core.fe.fe_solve`)."""
    if sidewall not in SIDEWALL_TANGENTS:
        raise InputError(f"sidewall = {sidewall!r}; choose one of {', '.join(SIDEWALL_TANGENTS)}")
    p = params
    extra: dict[str, float | int] = {}
    if sidewall == "membrane":
        sw = membrane_sidewall(p.P, p.b, p.R, sidewall_L, sidewall_W, sidewalls)
        F_p = sw.F_p
        K_theta = p.K_theta + sw.K_theta_pressure
        K_r = sw.count * sw.P * float(normalized_pull(np.array(0.0), sw.L, sw.W)[1])
        extra = {"L": sw.L, "W": sw.W, "count": sw.count}
    else:
        F_p, K_theta = p.F_p, p.K_theta
        K_r = {
            "mean": 0.5 * (p.K_rT + p.K_rC),
            "tension": p.K_rT,
            "compression": p.K_rC,
        }[sidewall]
    c = p.R * (p.P * p.b - F_p) / p.EA
    if c >= 0.5:
        raise InputError(
            "P·b is too large for EA: the belt would stretch by more than 100 % under "
            "inflation; lower P or raise EA"
        )
    a = p.R / (1.0 - c)  # EA(λ − 1) = λ R (P b − F_p), the follower pressure's inflation
    return Foundation(
        law=sidewall,
        K_r=float(K_r),
        K_theta=float(K_theta),
        F_p=float(F_p),
        radius=a,
        hoop_force=a * (p.P * p.b - F_p),
        **extra,
    )


def ring_matrices(
    n: np.ndarray,
    params: TireParams,
    mass: BeltMass,
    fnd: Foundation,
    *,
    omega_spin: float = 0.0,
    hoop_share: float = 1.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """K(n) [N], the diagonal of M [kg] and the gyroscopic C(n) [kg/s] per unit reference
    angle for amplitudes x = (W, U, Φ) of w = W cos(nθ ± ωt), u = U sin(·), φ = Φ sin(·).

    ``omega_spin`` Ω [rad/s] is the ring's rotation (in its own frame: centrifugal softening
    −ρA R Ω² on w and u, the Coriolis coupling C = 2Ω ρA R on (W, U), and the centrifugal
    hoop force, of which the belt carries ``hoop_share`` and the sidewall's pull the rest;
    :mod:`.rolling`).  Free, non-rotating: K x = ω² M x.

    Returns arrays of shape (len(n), 3, 3), (3,), (len(n), 3, 3).
    """
    p = params
    n = np.asarray(n, dtype=float)
    R, a = p.R, fnd.radius
    pl = p.P * p.b
    rA, rI = mass.rho_A, mass.rho_I
    cen = rA * R * omega_spin**2  # centrifugal force per unit reference angle / a [N/m·rad]
    N = fnd.hoop_force + hoop_share * cen * a
    # the sidewall's pull per unit inflated length carries the rest of the centrifugal force
    F_p = fnd.F_p + (1.0 - hoop_share) * rA * omega_spin**2 * R
    z = np.zeros_like(n)
    one = np.ones_like(n)
    ext = np.stack([one, n, z], axis=-1)  # w + u′ = (W + nU) cos
    shr = np.stack([n / a, one / a, -one], axis=-1)  # (u − w′)/a − φ = (…) sin
    geo = np.stack([n, one, z], axis=-1)  # w′ − u = −(nW + U) sin
    K = (
        (p.EA / R) * ext[:, :, None] * ext[:, None, :]
        + (p.GA * R) * shr[:, :, None] * shr[:, None, :]
        + (N / a) * geo[:, :, None] * geo[:, None, :]
    )
    K[:, 2, 2] += p.EI * n**2 / R
    K[:, 0, 0] += -pl + a * fnd.K_r - cen
    K[:, 1, 1] += -pl + F_p + a * fnd.K_theta - cen
    K[:, 0, 1] -= pl * n
    K[:, 1, 0] -= pl * n
    M = np.array([rA * R, rA * R, rI * R])
    C = np.zeros_like(K)
    C[:, 0, 1] = C[:, 1, 0] = 2.0 * omega_spin * rA * R
    return K, M, C


def _energy_parts(x: np.ndarray, n: np.ndarray, params: TireParams, fnd: Foundation):
    """Stretching and total elastic (belt + sidewall) strain energy of amplitudes x
    (..., 3) at wavenumbers n (...)."""
    p, R, a = params, params.R, fnd.radius
    W, U, Phi = x[..., 0], x[..., 1], x[..., 2]
    e_ext = p.EA / R * (W + n * U) ** 2
    e_shr = p.GA * R * ((n * W + U) / a - Phi) ** 2
    e_bnd = p.EI / R * (n * Phi) ** 2
    e_fnd = a * (fnd.K_r * W**2 + fnd.K_theta * U**2)
    return e_ext, e_ext + e_shr + e_bnd + e_fnd


def classify(
    vecs: np.ndarray, n: np.ndarray, params: TireParams, mass: BeltMass, fnd: Foundation
) -> np.ndarray:
    """Branch index (0 flexural, 1 extensional, 2 shear) of each of the three eigenvectors
    ``vecs[k, :, j]`` at wavenumber ``n[k]``: shear = most kinetic energy in the sections'
    rotation, extensional = of the other two the larger share of strain energy in
    stretching, flexural = the last.  Returns (len(n), 3) ints."""
    x = np.swapaxes(vecs, 1, 2)  # (k, j, 3)
    kin_rot = mass.rho_I * x[..., 2] ** 2
    kin = mass.rho_A * (x[..., 0] ** 2 + x[..., 1] ** 2) + kin_rot
    rot = kin_rot / kin
    e_ext, e_all = _energy_parts(x, n[:, None], params, fnd)
    ext = e_ext / np.where(e_all > 0.0, e_all, 1.0)
    out = np.empty(rot.shape, dtype=int)
    rows = np.arange(len(n))
    shear = np.argmax(rot, axis=1)
    ext_masked = np.where(np.arange(3)[None, :] == shear[:, None], -1.0, ext)
    extensional = np.argmax(ext_masked, axis=1)
    out[rows, shear] = 2
    out[rows, extensional] = 1
    out[rows, 3 - shear - extensional] = 0
    return out


def _normalize(x: np.ndarray, a: float) -> np.ndarray:
    """Scale amplitude vectors (..., 3) so that max(|W|, |U|, a|Φ|) = 1, that entry > 0."""
    s = np.abs(x) * np.array([1.0, 1.0, a])
    k = np.argmax(s, axis=-1)
    pick = np.take_along_axis(x * np.array([1.0, 1.0, a]), k[..., None], axis=-1)
    return x / pick


@dataclass(frozen=True, eq=False)
class FreeModes:
    """In-plane modes of the free inflated tire, per wavenumber n = 0 … n_max (SI).

    Attributes
    ----------
    params : TireParams
    mass : BeltMass
    foundation : Foundation
        The sidewall linearization and inflated state used.
    n : ndarray of int, shape (N,)
        Wavenumbers 0 … n_max.
    omega : ndarray, shape (N, 3)
        Angular frequencies [rad/s], ascending within each n.
    branch : ndarray of str, shape (N, 3)
        ``"flexural"``, ``"extensional"`` or ``"shear"`` for each entry of ``omega``.
    amplitudes : ndarray, shape (N, 3, 3)
        ``amplitudes[k, j] = (W, U, Φ)`` [m, m, rad per unit shape] of mode j at n[k],
        scaled so that max(|W|, |U|, a|Φ|) = 1: u_r = W cos nθ, u_θ = U sin nθ,
        φ = Φ sin nθ (n = 0: W, U, Φ uniform), θ from the centre of contact.
    """

    params: TireParams
    mass: BeltMass
    foundation: Foundation
    n: np.ndarray
    omega: np.ndarray
    branch: np.ndarray
    amplitudes: np.ndarray = field(repr=False)

    @property
    def f_Hz(self) -> np.ndarray:
        """Frequencies [Hz], shape (N, 3), ascending within each n."""
        return self.omega / (2.0 * math.pi)

    def branch_f_Hz(self, branch: str) -> np.ndarray:
        """One branch's frequencies [Hz] over n = 0 … n_max (a line of frequency against n)."""
        if branch not in BRANCHES:
            raise InputError(f"branch = {branch!r}; choose one of {', '.join(BRANCHES)}")
        return np.array([self.f_Hz[k][self.branch[k] == branch][0] for k in range(len(self.n))])

    def frequency(self, n: int, branch: str) -> float:
        """The frequency [Hz] of one branch at wavenumber ``n``."""
        k = self._index(n)
        j = self._branch_index(k, branch)
        return float(self.f_Hz[k, j])

    def shape(
        self, n: int, branch: str, theta: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mode shape (u_r [m], u_θ [m], φ [rad]) at angles ``theta`` [rad] from the centre
        of contact, scaled as :attr:`amplitudes` (multiply by the amplitude wanted)."""
        k = self._index(n)
        W, U, Phi = self.amplitudes[k, self._branch_index(k, branch)]
        theta = np.asarray(theta, dtype=float)
        if n == 0:
            one = np.ones_like(theta)
            return W * one, U * one, Phi * one
        c, s = np.cos(n * theta), np.sin(n * theta)
        return W * c, U * s, Phi * s

    def rows(self) -> list[dict[str, object]]:
        """``[{"n": n, "f_Hz": [ascending], "branch": [...]}, ...]`` (the CLI's JSON)."""
        return [
            {
                "n": int(n),
                "f_Hz": [float(f) for f in self.f_Hz[k]],
                "branch": [str(b) for b in self.branch[k]],
            }
            for k, n in enumerate(self.n)
        ]

    def _index(self, n: int) -> int:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise InputError(f"n must be an integer, got {n!r}")
        if not 0 <= n <= int(self.n[-1]):
            raise InputError(f"n = {n} is out of range; allowed 0…{int(self.n[-1])}")
        return int(n)

    def _branch_index(self, k: int, branch: str) -> int:
        if branch not in BRANCHES:
            raise InputError(f"branch = {branch!r}; choose one of {', '.join(BRANCHES)}")
        return int(np.nonzero(self.branch[k] == branch)[0][0])


def check_n_max(n_max: int) -> int:
    """``n_max`` if it is an integer 0 … :data:`N_MAX_LIMIT`, else an InputError."""
    if (
        isinstance(n_max, bool)
        or not isinstance(n_max, (int, np.integer))
        or not 0 <= n_max <= N_MAX_LIMIT
    ):
        raise InputError(f"n_max = {n_max!r} is out of range; allowed an integer 0…{N_MAX_LIMIT}")
    return int(n_max)


def solve_ring(
    n: np.ndarray, K: np.ndarray, M: np.ndarray, what: str = "the inflated ring"
) -> tuple[np.ndarray, np.ndarray]:
    """ω [rad/s] (ascending) and the eigenvectors of K x = ω² M x for a stack of 3 × 3
    problems; an InputError naming n if a mode is unstable (ω² < 0 beyond round-off).

    The branches of one n can be 10¹⁰ apart in ω² (a stiff shear band, a light section):
    the eigenvalues of M^-½ K M^-½ are then exact only to ε·ω²_max, too coarse for the
    flexural mode.  So each ω² comes from whichever of two solves is accurate for it: that
    one (relative error ε ω²_max/ω²) or the shifted inverse M^½ (K + σM)⁻¹ M^½ (eigenvalues
    1/(ω² + σ), relative error ε (ω² + σ)/(ω²_min + σ); backward stable in K itself).
    """
    s = 1.0 / np.sqrt(M)
    lam, y = np.linalg.eigh(K * s[None, :, None] * s[None, None, :])
    top = np.max(np.abs(lam), axis=1, keepdims=True)
    sigma = 1e-12 * top + 1e-6  # [s⁻²] keeps K + σM regular at a rigid-body mode
    Ks = K + sigma[:, :, None] * np.diag(M)[None]
    r = np.sqrt(M)
    C = np.linalg.solve(Ks, np.broadcast_to(np.diag(r), K.shape)) * r[None, :, None]
    mu, z = np.linalg.eigh(0.5 * (C + np.swapaxes(C, 1, 2)))
    lam_inv = (1.0 / mu - sigma)[:, ::-1]  # ascending in ω²
    z = z[:, :, ::-1]
    err_direct = top / np.maximum(np.abs(lam), 1e-30 * top)
    err_inv = np.abs(lam_inv + sigma) / np.abs(lam_inv[:, :1] + sigma)
    use_inv = err_inv < err_direct
    lam = np.where(use_inv, lam_inv, lam)
    vec = np.where(use_inv[:, None, :], z, y) * s[None, :, None]
    scale = np.max(np.abs(lam), axis=1)
    bad = lam < -1e-10 * scale[:, None]
    if bad.any():
        k = int(np.nonzero(bad.any(axis=1))[0][0])
        raise InputError(
            f"{what} is unstable at n = {int(n[k])} (a negative tangent stiffness, "
            f"ω² = {lam[k].min():.4g} s⁻²): the prestress or the rotation exceeds what the "
            "belt and the sidewall carry; no natural frequency there"
        )
    order = np.argsort(lam, axis=1)
    lam = np.take_along_axis(lam, order, axis=1)
    vec = np.take_along_axis(vec, order[:, None, :], axis=2)
    return np.sqrt(np.clip(lam, 0.0, None)), vec


def free_modes(
    params: TireParams,
    rho_A: float,
    rho_I: float,
    *,
    n_max: int = 10,
    sidewall: str = "mean",
    sidewall_L: float = L_REFERENCE,
    sidewall_W: float = W_REFERENCE,
    sidewalls: int = DEFAULT_SIDEWALLS,
) -> FreeModes:
    """Natural frequencies and mode shapes of the free (unloaded) inflated tire.

    Parameters
    ----------
    params : TireParams
        Model inputs [SI].
    rho_A : float
        Belt mass per unit length [kg/m] (:data:`~tire2d_core.RHO_A_SPEC`).
    rho_I : float
        Belt rotary inertia per unit length [kg·m] (:data:`~tire2d_core.RHO_I_SPEC`).
    n_max : int
        Largest circumferential wavenumber (default 10; 0 … 200).
    sidewall : str
        Linearization of the sidewall's kink, one of :data:`SIDEWALL_TANGENTS` (default
        ``"mean"``; module docstring).
    sidewall_L, sidewall_W, sidewalls
        The membrane sidewall's chord and sagitta [m] and count (``sidewall="membrane"``).

    Returns
    -------
    FreeModes
        Three branches per n, labelled, with their shapes.
    """
    if not isinstance(params, TireParams):
        raise InputError(f"params must be a TireParams, got {type(params).__name__}")
    mass = BeltMass(rho_A, rho_I)
    n = np.arange(check_n_max(n_max) + 1)
    fnd = foundation(
        params, sidewall, sidewall_L=sidewall_L, sidewall_W=sidewall_W, sidewalls=sidewalls
    )
    K, M, _ = ring_matrices(n, params, mass, fnd)
    omega, vecs = solve_ring(n, K, M)
    labels = classify(vecs, n.astype(float), params, mass, fnd)
    amps = _normalize(np.swapaxes(vecs, 1, 2), fnd.radius)
    for arr in (n, omega, amps):
        arr.flags.writeable = False
    branch = np.array(BRANCHES, dtype=object)[labels]
    branch.flags.writeable = False
    return FreeModes(
        params=params,
        mass=mass,
        foundation=fnd,
        n=n,
        omega=omega,
        branch=branch,
        amplitudes=amps,
    )
