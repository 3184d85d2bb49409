"""What the dashboard computes, below every tab: the :class:`Design`, the memoized solves, and
the small interface (:class:`DesignSource`) through which a tab reads and sets the sidebar's
design without knowing the dashboard."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

from tire2d_core.model import solver
from tire2d_core.model.inverse import BRACKET_DEG
from tire2d_core.model.params import TireParams, parameter_specs

from .units import number_text, spec_unit

__all__ = [
    "Design",
    "DesignSource",
    "cached_solve",
    "cached_curve",
    "m_choices",
    "prescribed_theta_L",
    "reachable_range",
    "diff_text",
]


def m_choices() -> tuple[int, ...]:
    """The truncated series lengths m the solver offers (besides the converged series)."""
    return tuple(solver.M_CHOICES)


@functools.lru_cache(maxsize=256)
def cached_solve(
    params: TireParams, theta_L_deg: float, m: int | None, corrected: bool, sidewall_law: str
):
    return solver.solve(
        params, theta_L_deg, m=m, corrected=corrected, sidewall_law=sidewall_law, n_theta=361
    )


@functools.lru_cache(maxsize=256)
def cached_curve(params: TireParams, m: int | None, corrected: bool, sidewall_law: str):
    return solver.load_curve(params, None, m=m, corrected=corrected, sidewall_law=sidewall_law)


def prescribed_theta_L(
    params: TireParams,
    quantity: str,
    value: float,
    m: int | None,
    corrected: bool,
    sidewall_law: str,
) -> float:
    """The θ_L [deg] that gives a prescribed ``"load"`` [N] or ``"deflection"`` [m] (the
    core caches it); ``ValueError`` naming the reachable range when no θ_L gives it."""
    return solver.theta_L_for(
        params, **{quantity: value}, m=m, corrected=corrected, sidewall_law=sidewall_law
    )


def reachable_range(
    params: TireParams, quantity: str, m: int | None, corrected: bool, sidewall_law: str
) -> tuple[float, float]:
    """Smallest and largest ``"load"`` [N] or ``"deflection"`` [m] over θ_L ∈ [0.5°, 30°]
    (the curves the root find brackets with; the core caches them)."""
    values = [
        getattr(
            solver.load_curve(params, a, m=m, corrected=corrected, sidewall_law=sidewall_law),
            quantity,
        )
        for a in BRACKET_DEG
    ]
    return float(min(v.min() for v in values)), float(max(v.max() for v in values))


@dataclass(frozen=True)
class Design:
    """Everything that defines what is computed (the magnification is display only)."""

    params: TireParams
    theta_L_deg: float
    m: int | None
    corrected: bool
    sidewall_law: str

    def model_text(self) -> str:
        series = "converged" if self.m is None else f"m = {self.m}"
        corr = "P* correction on" if self.corrected else "linear (no P* correction)"
        return f"{series}, {corr}, {self.sidewall_law} sidewall law"


class DesignSource(Protocol):
    """What a tab needs of the sidebar (:class:`app.state.DesignState` provides it)."""

    def current_design(self) -> Design:
        """The design the sidebar describes; ``ValueError`` naming a bad input."""
        ...

    def apply_params(self, params: TireParams) -> None:
        """Put a whole parameter set into the sidebar (it redraws)."""
        ...

    def on_design(self, callback: Callable[[Design], None]) -> None:
        """Call ``callback(design)`` after every successful redraw of the sidebar's design."""
        ...

    #: the display units of the page, "si" or "us" (:mod:`app.units`)
    units: str

    def on_units(self, callback: Callable[[str], None]) -> None:
        """Call ``callback(units)`` when the page's display units change (the design does
        not change with them)."""
        ...


def diff_text(pin: Design, current: Design, units: str = "si") -> str:
    """What differs between a pinned design and the current one, in display units."""
    parts = []
    for spec in parameter_specs():
        a, b = getattr(pin.params, spec.name), getattr(current.params, spec.name)
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-300):
            u = spec_unit(spec, units)
            parts.append(
                f"{spec.symbol} = {number_text(u.to_display(a), 3)} "
                f"(now {number_text(u.to_display(b), 3)}) {u.label}"
            )
    if pin.m != current.m:
        parts.append(f"m = {'conv.' if pin.m is None else pin.m}")
    if pin.corrected != current.corrected:
        parts.append("P* corr. " + ("on" if pin.corrected else "off"))
    if pin.sidewall_law != current.sidewall_law:
        parts.append(pin.sidewall_law)
    if not parts:
        return "same as current"
    if len(parts) > 3:
        parts = parts[:3] + [f"+{len(parts) - 3} more"]
    return ", ".join(parts)
