"""Everything thesis 2.1 says about one sidewall at one pressure, in one call: the membrane
curve and its bilinear fit (K_rT, K_rC, F_p), K_θ = C·P + D with C = F_p/(P·SW) (2.1.20)-
(2.1.21), the fit's error and the range where it holds. The ``tire2d sidewall`` command and the
dashboard's Sidewall tab print and draw this.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import _scalar
from .bilinear import SidewallCharacterization, characterize_sidewall
from .membrane import (
    L_REFERENCE,
    W_REFERENCE,
    half_circle_displacement,
    membrane_displacement_range,
    sidewall_arc_length,
    sidewall_geometry,
)

__all__ = ["SidewallSummary", "sidewall_summary"]


@dataclass(frozen=True, eq=False)
class SidewallSummary:
    """One sidewall's parameters for the 2-D model, from its inflated shape (thesis 2.1).

    Attributes
    ----------
    characterization : SidewallCharacterization
        The sampled membrane curve (Fig. 2.2) and its bilinear fit.
    K_rT, K_rC : float
        Radial stiffness in tension and compression of the fit [Pa].
    F_p : float
        Membrane load at the inflated position, ``P (L² − 4W²)/(8W)`` [N/m].
    C : float
        Pressure coefficient of K_θ, ``F_p/(P·SW)`` (2.1.21) [-] (from F_p/P, so defined at
        0 bar too).
    D : float
        Structural part of K_θ [Pa] (an input).
    K_theta : float
        ``C·P + D`` (2.1.20) [Pa].
    SW : float
        Sidewall cord length between its ends used for C [m] (default the chord L).
    R0, theta0, arc_length : float
        Radius [m], central angle [rad] and length [m] of the inflated sidewall's arc.
    rms_error, max_error : float
        RMS and largest |bilinear − membrane| load over the sampled range [N/m].
    relative_rms_error, relative_max_error : float
        The same over the largest |membrane load| there [-] (nan at 0 bar).
    fit_range : (float, float)
        Displacements u_r − u_r0 the fit was made over [m].
    shape_range : (float, float)
        Open interval where the membrane has a shape at all [m] (chord collapses; cords
        straight).
    zero_load_displacement : float
        Where the sidewall is a half circle and its load is zero [m] (Fig. 2.2).
    warnings : tuple of str
        Values the analytical model refuses or that mean the bilinear law is a poor picture.
    """

    characterization: SidewallCharacterization
    K_rT: float
    K_rC: float
    F_p: float
    C: float
    D: float
    K_theta: float
    SW: float
    R0: float
    theta0: float
    arc_length: float
    rms_error: float
    max_error: float
    relative_rms_error: float
    relative_max_error: float
    fit_range: tuple[float, float]
    shape_range: tuple[float, float]
    zero_load_displacement: float
    warnings: tuple[str, ...]

    @property
    def P(self) -> float:
        """Inflation pressure [Pa]."""
        return self.characterization.P

    @property
    def L(self) -> float:
        """Chord of the inflated sidewall [m]."""
        return self.characterization.L

    @property
    def W(self) -> float:
        """Sagitta of the inflated sidewall [m]."""
        return self.characterization.W

    def to_dict(self) -> dict[str, object]:
        """JSON-ready summary [SI]: the TireParams names at the top, then the rest."""

        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        return {
            "K_rT": self.K_rT,
            "K_rC": self.K_rC,
            "F_p": self.F_p,
            "K_theta": self.K_theta,
            "P": self.P,
            "K_theta_C": self.C,
            "K_theta_D": self.D,
            "geometry": {
                "L": self.L,
                "W": self.W,
                "SW": self.SW,
                "R0": self.R0,
                "theta0_rad": self.theta0,
                "arc_length": self.arc_length,
            },
            "fit_error": {
                "rms_N_per_m": self.rms_error,
                "max_N_per_m": self.max_error,
                "relative_rms": num(self.relative_rms_error),
                "relative_max": num(self.relative_max_error),
            },
            "validity": {
                "fit_displacement_range_m": list(self.fit_range),
                "shape_displacement_range_m": list(self.shape_range),
                "zero_load_displacement_m": self.zero_load_displacement,
            },
            "warnings": list(self.warnings),
        }


def sidewall_summary(
    P: float,
    L: float = L_REFERENCE,
    W: float = W_REFERENCE,
    D: float = 0.0,
    SW: float | None = None,
) -> SidewallSummary:
    """The 2-D model's sidewall parameters from an inflated membrane sidewall (thesis 2.1).

    Parameters
    ----------
    P : float
        Inflation pressure [Pa], >= 0.
    L, W : float
        Chord and sagitta of the inflated sidewall [m], > 0 (default the thesis's
        reference, 90 mm and 20 mm, (2.1.8)).
    D : float
        Structural part of K_θ [Pa], >= 0 (2.1.20; the membrane gives only C·P).
    SW : float or None
        Sidewall cord length between its ends [m], > 0, for C = F_p/(P·SW) (2.1.21);
        default the chord ``L``: the distance between the cord's ends at bead and belt of
        Fig. 2.1, which (2.1.15) stretches.

    Returns
    -------
    SidewallSummary
        The bilinear fit of :func:`characterize_sidewall` (F_p held at the exact membrane
        load at the inflated position), K_θ, the fit's error and range of validity.
    """
    P = _scalar("P", P, "Pa", minimum=0.0)
    L = _scalar("L", L, "m", minimum=0.0, strict=True)
    W = _scalar("W", W, "m", minimum=0.0, strict=True)
    D = _scalar("D", D, "Pa", minimum=0.0)
    SW = L if SW is None else _scalar("SW", SW, "m", minimum=0.0, strict=True)
    ch = characterize_sidewall(P, L, W)
    fit = ch.fit
    C = (L**2 - 4.0 * W**2) / (8.0 * W) / SW  # (2.1.21): F_p/P is the membrane's F/P at 0
    K_theta = C * P + D  # (2.1.20)
    err = np.asarray(fit.load(ch.displacement)) - ch.load
    scale = float(np.max(np.abs(ch.load)))
    rms = float(np.sqrt(np.mean(err**2)))
    largest = float(np.max(np.abs(err)))
    R0, theta0 = sidewall_geometry(L, W)
    warnings = []
    if fit.F_p < 0:
        warnings.append(
            f"F_p = {fit.F_p:.4g} N/m < 0: the inflated sidewall is past a half circle "
            "(W > L/2) and pushes the belt out; the model needs F_p >= 0"
        )
    if C < 0:
        warnings.append(f"C = {C:.4g} < 0: K_θ falls with pressure; the model needs K_θ >= 0")
    if fit.K_rC < 0:
        warnings.append(f"K_rC = {fit.K_rC:.4g} Pa < 0; the model needs K_rC >= 0")
    return SidewallSummary(
        characterization=ch,
        K_rT=fit.K_rT,
        K_rC=fit.K_rC,
        F_p=fit.F_p,
        C=C,
        D=D,
        K_theta=K_theta,
        SW=SW,
        R0=float(R0),
        theta0=float(theta0),
        arc_length=float(sidewall_arc_length(L, W)),
        rms_error=rms,
        max_error=largest,
        relative_rms_error=rms / scale if scale > 0 else math.nan,
        relative_max_error=largest / scale if scale > 0 else math.nan,
        fit_range=(float(ch.displacement[0]), float(ch.displacement[-1])),
        shape_range=membrane_displacement_range(L, W),
        zero_load_displacement=half_circle_displacement(L, W),
        warnings=tuple(warnings),
    )
