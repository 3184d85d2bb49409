"""Result types of the finite-element reference (SI units; every unit in brackets)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.params import TireParams

__all__ = ["FESolution", "FECurve", "SidewallInfo"]


@dataclass(frozen=True)
class SidewallInfo:
    """The sidewall law an FE result used.

    Attributes
    ----------
    law : str
        ``"springs"`` (the entered F_p, K_r^T, K_r^C) or ``"membrane"`` (thesis 2.1).
    F_p : float
        Inflated sidewall pull on the belt [N/m] (the membrane's: sidewalls·P(L² − 4W²)/(8W)).
    K_theta : float
        Circumferential stiffness used [Pa] (membrane: entered K_θ + F_p/L, (2.1.20)).
    L, W : float
        Chord and sagitta of the inflated membrane sidewall [m] (nan for springs).
    count : int
        Membrane sidewalls lumped (0 for springs).
    """

    law: str = "springs"
    F_p: float = 0.0
    K_theta: float = 0.0
    L: float = float("nan")
    W: float = float("nan")
    count: int = 0

    def text(self) -> str:
        """Short description for legends and tables (mm)."""
        if self.law == "springs":
            return "sidewall springs as entered"
        n = "one sidewall" if self.count == 1 else f"{self.count} sidewalls"
        return f"membrane sidewall ({n}, L = {self.L * 1e3:g} mm, W = {self.W * 1e3:g} mm)"

    def scalars(self) -> dict[str, float | int | str]:
        """SI values under stable names (the CLI's ``--json``)."""
        out: dict[str, float | int | str] = {
            "sidewall": self.law,
            "sidewall_F_p_N_per_m": self.F_p,
            "sidewall_K_theta_Pa": self.K_theta,
        }
        if self.law == "membrane":
            out.update(sidewall_L_m=self.L, sidewall_W_m=self.W, sidewalls=self.count)
        return out


@dataclass(frozen=True, eq=False)
class FESolution:
    """The loaded tire by finite elements for one prescribed ground displacement.

    Node arrays cover the half ring 0 ≤ Θ ≤ π (the other half is the mirror image); element
    arrays are at element mid-points.

    Attributes
    ----------
    params : TireParams
        The inputs.
    linear : bool
        True: geometric nonlinearity off (small displacements about the inflated ring, the
        thesis's linear model); False: geometrically exact.
    beam_law : str
        Finite-strain law of the belt (``"centre-line"`` or ``"reissner"``).
    n_elements : int
        Elements on the half ring.
    sidewall : SidewallInfo
        The sidewall law used.
    deflection : float
        D, ground displacement from the inflated unloaded tire [m] (the prescribed input).
    load : float
        Total vertical ground force on the tire, F [N].
    counter_deflection : float
        Radial growth at the top of the tire from the inflated radius, r(π) − r_inf [m].
    contact_length : float
        Length of the contact patch on the ground, 2 x_e [m], x_e the patch edge refined
        between nodes (see ``docs/fe.md``).
    theta_L : float
        Reference angle of the patch edge [rad] (the analytical model's θ_L).
    r_inf : float
        Radius of the inflated, unloaded belt (the springs' neutral radius) [m].
    theta : ndarray
        Reference angle of each node [rad].
    x, y : ndarray
        Deformed node positions, wheel centre at the origin, y up [m].
    radial : ndarray
        Radial displacement from the inflated ring, r − r_inf [m] (w = u_r − u_r0).
    phi : ndarray
        Cross-section rotation [rad] (counter-clockwise, the thesis's φ).
    pressure : ndarray
        Contact pressure per unit reference belt area at each node [Pa] (0 off the patch).
    in_contact : ndarray of bool
        Nodes on the ground.
    theta_mid : ndarray
        Reference angle of each element mid-point [rad].
    N, V, M : ndarray
        Normal force (total, inflation included) [N], transverse shear force [N] and
        bending moment [N·m] at the element mid-points, sign conventions of the thesis.
    ground_y : float
        Height of the ground line, −r_inf + D [m].
    residual : float
        Largest out-of-balance nodal force at the solution, relative to the load scale.
    iterations : int
        Newton iterations used (all increments and contact-set passes).
    """

    params: TireParams
    linear: bool
    beam_law: str
    n_elements: int
    sidewall: SidewallInfo
    deflection: float
    load: float
    counter_deflection: float
    contact_length: float
    theta_L: float
    r_inf: float
    theta: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    y: np.ndarray = field(repr=False)
    radial: np.ndarray = field(repr=False)
    phi: np.ndarray = field(repr=False)
    pressure: np.ndarray = field(repr=False)
    in_contact: np.ndarray = field(repr=False)
    theta_mid: np.ndarray = field(repr=False)
    N: np.ndarray = field(repr=False)
    V: np.ndarray = field(repr=False)
    M: np.ndarray = field(repr=False)
    ground_y: float = 0.0
    residual: float = 0.0
    iterations: int = 0

    @property
    def theta_L_deg(self) -> float:
        """Reference angle of the patch edge [deg]."""
        return float(np.degrees(self.theta_L))

    def scalars(self) -> dict[str, float | int | bool]:
        """Scalar results in SI under stable names (the CLI's ``--json``)."""
        return {
            "deflection_m": self.deflection,
            "load_N": self.load,
            "counter_deflection_m": self.counter_deflection,
            "contact_length_m": self.contact_length,
            "theta_L_deg": self.theta_L_deg,
            "r_inf_m": self.r_inf,
            "peak_contact_pressure_Pa": float(np.max(self.pressure)),
            "linear": self.linear,
            "beam_law": self.beam_law,
            "n_elements": self.n_elements,
            **self.sidewall.scalars(),
            "residual": self.residual,
            "iterations": self.iterations,
        }


@dataclass(frozen=True, eq=False)
class FECurve:
    """Finite-element results over increasing ground displacements (one entry per point).

    Attributes
    ----------
    params : TireParams
        The inputs.
    linear : bool
        Geometric nonlinearity off (True) or on.
    beam_law : str
        Finite-strain law of the belt.
    n_elements : int
        Elements on the half ring.
    sidewall : SidewallInfo
        The sidewall law used.
    deflection : ndarray
        D [m].
    load : ndarray
        F [N].
    counter_deflection : ndarray
        r(π) − r_inf [m].
    contact_length : ndarray
        Patch length [m].
    theta_L : ndarray
        Reference angle of the patch edge [rad].
    """

    params: TireParams
    linear: bool
    beam_law: str
    n_elements: int
    sidewall: SidewallInfo
    deflection: np.ndarray
    load: np.ndarray
    counter_deflection: np.ndarray
    contact_length: np.ndarray
    theta_L: np.ndarray

    @property
    def theta_L_deg(self) -> np.ndarray:
        """Reference angle of the patch edge [deg]."""
        return np.degrees(self.theta_L)
