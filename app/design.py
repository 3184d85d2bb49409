"""What the dashboard computes, below every tab: the :class:`Design`, the memoized solves, and
the small interface (:class:`DesignSource`) through which a tab reads and sets the sidebar's
design without knowing the dashboard."""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Generic, NamedTuple, Protocol, TypeVar

from tire2d_core.model import solver
from tire2d_core.model.inverse import BRACKET_DEG
from tire2d_core.model.params import TireParams, parameter_specs

from .units import number_text, spec_unit

__all__ = [
    "Design",
    "DesignRequest",
    "DesignSource",
    "Memo",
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


T = TypeVar("T")


class CacheInfo(NamedTuple):
    hits: int
    misses: int
    maxsize: int
    currsize: int


class Memo(Generic[T]):
    """``functools.lru_cache`` for the page's solves, plus :meth:`cached`: whether a call
    would be answered from memory. The Design tab draws a memoized design at once and
    computes any other off the event loop (:mod:`app.tabs.design`). Safe to call from
    worker threads (the lock guards the table, not the computation)."""

    def __init__(self, fn: Callable[..., T], maxsize: int) -> None:
        self.__wrapped__ = fn
        self.__doc__ = fn.__doc__
        self.maxsize = maxsize
        self._table: OrderedDict[tuple, T] = OrderedDict()
        self._lock = threading.Lock()
        self._hits = self._misses = 0

    def __call__(self, *args: Any) -> T:
        with self._lock:
            if args in self._table:
                self._table.move_to_end(args)
                self._hits += 1
                return self._table[args]
            self._misses += 1
        value = self.__wrapped__(*args)
        with self._lock:
            self._table[args] = value
            self._table.move_to_end(args)
            while len(self._table) > self.maxsize:
                self._table.popitem(last=False)
        return value

    def cached(self, *args: Any) -> bool:
        """Whether ``self(*args)`` would return at once (a value kept from an earlier call)."""
        with self._lock:
            return args in self._table

    def cache_clear(self) -> None:
        with self._lock:
            self._table.clear()
            self._hits = self._misses = 0

    def cache_info(self) -> CacheInfo:
        with self._lock:
            return CacheInfo(self._hits, self._misses, self.maxsize, len(self._table))


def _solve(
    params: TireParams, theta_L_deg: float, m: int | None, corrected: bool, sidewall_law: str
):
    return solver.solve(
        params, theta_L_deg, m=m, corrected=corrected, sidewall_law=sidewall_law, n_theta=361
    )


def _curve(params: TireParams, m: int | None, corrected: bool, sidewall_law: str):
    return solver.load_curve(params, None, m=m, corrected=corrected, sidewall_law=sidewall_law)


#: the solution shown for (params, θ_L [deg], m, corrected, sidewall_law)
cached_solve = Memo(_solve, maxsize=256)
#: the 40-angle load curve of (params, m, corrected, sidewall_law)
cached_curve = Memo(_curve, maxsize=256)


def _prescribed_theta_L(
    params: TireParams,
    quantity: str,
    value: float,
    m: int | None,
    corrected: bool,
    sidewall_law: str,
) -> float:
    """The θ_L [deg] that gives a prescribed ``"load"`` [N] or ``"deflection"`` [m];
    ``ValueError`` naming the reachable range when no θ_L gives it."""
    return solver.theta_L_for(
        params, **{quantity: value}, m=m, corrected=corrected, sidewall_law=sidewall_law
    )


def _reachable_range(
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


#: ``prescribed_theta_L(params, quantity, value, m, corrected, sidewall_law)`` [deg]
prescribed_theta_L = Memo(_prescribed_theta_L, maxsize=256)
#: ``reachable_range(params, quantity, m, corrected, sidewall_law)`` [N] or [m]
reachable_range = Memo(_reachable_range, maxsize=256)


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


@dataclass(frozen=True)
class DesignRequest:
    """What the sidebar asks for, before any solve: the inputs, and θ_L [deg] or the
    prescribed ``"load"`` [N] or ``"deflection"`` [m] (``prescribe``) with its ``value``."""

    params: TireParams
    prescribe: str
    value: float
    m: int | None
    corrected: bool
    sidewall_law: str

    @property
    def curve_key(self) -> tuple:
        """What the load curve depends on: (params, m, corrected, sidewall_law)."""
        return (self.params, self.m, self.corrected, self.sidewall_law)

    def design(self, cached_only: bool = False) -> Design | None:
        """The :class:`Design` (θ_L solved for under a prescribed load or deflection:
        ``ValueError`` if out of reach). ``cached_only``: None instead of solving for θ_L
        when that root find is not memoized."""
        if self.prescribe == "theta_L":
            theta = self.value
        else:
            args = (self.params, self.prescribe, self.value, *self.curve_key[1:])
            if cached_only and not prescribed_theta_L.cached(*args):
                return None
            theta = prescribed_theta_L(*args)
        return Design(self.params, float(theta), self.m, self.corrected, self.sidewall_law)


class DesignSource(Protocol):
    """What a tab needs of the sidebar (:class:`app.state.DesignState` provides it)."""

    def current_design(self) -> Design:
        """The design the sidebar describes; ``ValueError`` naming a bad input. May solve
        (for θ_L, under a prescribed load or deflection): not on the event loop."""
        ...

    def current_params(self) -> TireParams:
        """The sidebar's model inputs, no solve; ``ValueError`` naming a bad input."""
        ...

    def design_request(self) -> DesignRequest:
        """What the sidebar asks for, no solve (:meth:`DesignRequest.design` solves);
        ``ValueError`` naming a bad input or a θ_L out of range."""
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
