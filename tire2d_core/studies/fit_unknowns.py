"""What a fit solves for: the free names, their units, the unknowns with their scaling, bounds
and start values, and the parameter sets an unknown vector stands for.

Unknowns are ln p for the positive stiffnesses (and C, D of K_θ = C·P + D, 2.1.20), F_p / (P·b)
for F_p, so a unit step is a comparable change for all. See :mod:`tire2d_core.studies.fit`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import FitError
from ..model.params import TireParams, parameter_specs
from ..sidewall import k_theta_from_pressure
from .measurements import Measurements

__all__ = [
    "STIFFNESS_NAMES",
    "K_THETA_C",
    "K_THETA_D",
    "Unknown",
    "build_unknowns",
    "fitted_parameter_units",
    "params_at",
    "value_at",
    "in_bar",
]


#: The parameters a fit may free.
STIFFNESS_NAMES: tuple[str, ...] = ("EA", "EI", "GA", "K_theta", "K_rT", "K_rC", "F_p")
#: Names of the coefficients of K_θ = C·P + D (2.1.20) when K_θ is linear in pressure.
K_THETA_C, K_THETA_D = "K_theta_C", "K_theta_D"


def fitted_parameter_units() -> dict[str, str]:
    """SI unit of every name a fit can report (the stiffnesses, K_theta_C, K_theta_D)."""
    units = {s.name: s.unit for s in parameter_specs() if s.name in STIFFNESS_NAMES}
    units[K_THETA_C] = "-"
    units[K_THETA_D] = "Pa"
    return units


@dataclass(frozen=True)
class Unknown:
    """One unknown of the fit: a stiffness (shared or at one pressure), or C or D of K_θ."""

    label: str  # "EI", "F_p@2bar", "K_theta_C"
    name: str  # TireParams field, or K_THETA_C / K_THETA_D
    pressure: float | None  # Pa, for a per-pressure unknown
    log: bool
    scale: float  # linear unknowns: value = scale * x
    lower: float  # SI
    upper: float
    start: float

    def value(self, x: float) -> float:
        """SI value of the unknown ``x``."""
        return math.exp(x) if self.log else self.scale * x

    def unknown(self, value: float) -> float:
        """Unknown ``x`` of an SI value."""
        return math.log(value) if self.log else value / self.scale


def in_bar(P: float) -> str:
    """``"2 bar"`` for P = 2e5 Pa."""
    return f"{P * 1e-5:g} bar"


def _spec_bounds(name: str) -> tuple[float, float, bool]:
    specs = {s.name: s for s in parameter_specs()}
    s = specs[name]
    lower = s.minimum if s.minimum > 0 or not s.log else s.log_floor
    return lower, s.maximum, s.log


def build_unknowns(
    m: Measurements,
    free: Sequence[str],
    start: TireParams,
    bounds: dict[str, tuple[float, float]],
    per_pressure: Sequence[str],
    linear_k: bool,
    notes: list[str],
    *,
    inflation_pressures: Sequence[float] = (),
    torsion_pressures: Sequence[float] = (),
    start_values: dict[str, float] | None = None,
) -> list[Unknown]:
    """The unknowns for ``free`` (checked; FitError names a bad option), in fit order.

    ``inflation_pressures`` (> 0) and ``torsion_pressures`` [Pa] are those of the inflation
    and torsion data: a shared F_p is kept ≤ P·b at the inflation pressures too, and
    K_θ = C·P + D may take its pressures from the torsion data. ``start_values`` overrides
    start values by name (e.g. EA from the inflation data). Adjustments (start values moved
    into the bounds, F_p kept 0 at 0 bar) go to ``notes``.
    """
    pressures = [float(P) for P in m.pressures]
    k_pressures = sorted(set(pressures) | {float(P) for P in torsion_pressures})
    starts = dict(start_values or {})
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
        if len(k_pressures) < 2:
            raise FitError(
                "K_θ = C·P + D needs data at two or more pressures (load or torsion data); "
                f"the data have one ({in_bar(k_pressures[0])})"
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
    ) -> Unknown:
        """``cap``: a further upper limit the user's bounds are cut to (F_p ≤ P·b)."""
        label = name if P is None else f"{name}@{in_bar(P)}"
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
        v = starts.get(label, start_value)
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
        return Unknown(label, name, P, log, scale, lo, hi, v)

    out: list[Unknown] = []
    for name in free:
        lo, hi, log = _spec_bounds(name)
        targets: list[float | None] = list(pressures) if name in per_pressure else [None]
        for P in targets:
            if name == "F_p":
                P_lim = min([*pressures, *inflation_pressures]) if P is None else P
                if P_lim * b <= 0.0:
                    if P is None:
                        raise FitError(
                            "F_p cannot be shared across pressures here: F_p ≤ P·b is 0 at "
                            f"{in_bar(P_lim)}; fit it per pressure (per_pressure / "
                            "--per-pressure F_p), which keeps it 0 at 0 bar"
                        )
                    notes.append(f"F_p@{in_bar(P)} stays 0 (F_p ≤ P·b = 0 at 0 bar)")
                    continue
                scale = max(pressures) * b if P is None else P * b
                out.append(make(name, P, 0.0, hi, False, start.F_p, scale, cap=P_lim * b))
            else:
                out.append(make(name, P, lo, hi, log, getattr(start, name)))
    if linear_k:
        P_ref = start.P if start.P > 0 else max(k_pressures)
        K0 = start.K_theta if start.K_theta > 0 else 6e4
        c_hi = 1e7 / max(k_pressures)
        out.append(make(K_THETA_C, None, 1e-4, c_hi, True, min(K0 / (2 * P_ref), c_hi / 2)))
        out.append(make(K_THETA_D, None, 1e2, 1e7, True, K0 / 2))
        if K_THETA_C not in starts:
            notes.append(
                "K_θ = C·P + D (2.1.20): C and D start at half of the start K_θ each "
                f"(structural and membrane halves at {in_bar(P_ref)}, thesis 2.1.2)"
            )
    if not out:
        raise FitError("no parameter is left to fit")
    return out


def params_at(
    start: TireParams, pressures: list[float], unknowns: list[Unknown], x: np.ndarray
) -> list[TireParams]:
    """The parameter set at each pressure for the unknown vector ``x``."""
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
            values["K_theta"] = k_theta_from_pressure(P, C, D)  # (2.1.20)
        if "F_p" in values:
            values["F_p"] = min(values["F_p"], P * start.b)  # rounding at the bound only
        out.append(start.replace(**values))
    return out


def value_at(
    start: TireParams, unknowns: list[Unknown], x: np.ndarray, name: str, P: float
) -> float:
    """SI value of the parameter ``name`` at pressure ``P`` [Pa] for the unknowns ``x``: the
    shared or per-pressure unknown, C·P + D for K_θ when it is linear in pressure (2.1.20),
    else the start value (F_p cut to P·b as in :func:`params_at`)."""
    v = getattr(start, name)
    C = D = None
    for u, xi in zip(unknowns, x, strict=True):
        if u.name == name and (u.pressure is None or u.pressure == P):
            v = u.value(float(xi))
        elif u.name == K_THETA_C:
            C = u.value(float(xi))
        elif u.name == K_THETA_D:
            D = u.value(float(xi))
    if name == "K_theta" and C is not None and D is not None:
        v = k_theta_from_pressure(P, C, D)  # (2.1.20)
    if name == "F_p" and any(u.name == "F_p" for u in unknowns):
        v = min(v, P * start.b)  # rounding at the bound only
    return float(v)
