"""What a design-space sweep computes for one design, and the names of its output columns.

Each design gets one load–deflection curve (:func:`tire2d_core.load_curve` over
:attr:`SweepSettings.curve_deg`, by default 20 angles from 0.22° to 20°, graded towards small
θ_L, see :data:`DEFAULT_SWEEP_CURVE_DEG`). The outputs are read
off that curve by cubic-spline interpolation in θ_L (D, F, counter-deflection, contact length
and P* are smooth functions of θ_L):

* ``load_N_at_D_{d}m`` — load F [N] at each chosen deflection d [m] (θ_L from D(θ_L) = d);
* at the reference load F_ref (:attr:`SweepSettings.load_N`), θ_L from F(θ_L) = F_ref:
  ``stiffness_N_per_m_at_F_{F}N`` (vertical stiffness dF/dD = F'(θ_L)/D'(θ_L) [N/m]),
  ``theta_L_deg_at_F_{F}N``, ``deflection_m_at_F_{F}N``, ``counter_deflection_m_at_F_{F}N``,
  ``contact_length_m_at_F_{F}N`` and ``p_star_Pa_at_F_{F}N``;
* ``max_deflection_m`` and ``max_load_N`` — D and F at the largest angle of the curve (the
  range the interpolated outputs can come from);
* where the model holds (:mod:`tire2d_core.model.validity`), over the curve's angles:
  ``inflation_strain`` (u_r0/R), the largest ``belt_strain_max`` (|N|/EA),
  ``rotation_max_rad`` (|φ|), ``shear_angle_max_rad`` (|V|/GA) and ``deflection_ratio_max``
  (D/R), the smallest ``min_contact_pressure_Pa``, and ``first_warned_theta_L_deg``, the
  smallest curve angle with an assumption warning (NaN if none); the text column
  ``assumption_warnings`` holds, for each figure that leaves its range on the curve, its
  phrase at the first such angle ("from θ_L = 12.5°: …" unless already at the first angle).

A deflection or load outside the curve's range gives NaN in that column and a sentence in
``warnings``; the design's ``status`` stays ``"ok"``. Accuracy against exact solves at the
same deflection or load (tests/test_sweep_outputs.py, default curve, designs over wide
ranges): relative error at most 5e-4 for the loads, 1e-3 for the stiffness and 1e-4 for the
other reference values, typically 1e-6, wherever the value lies beyond the curve's first
interval. In the first interval (θ_L below the second angle, 0.63° by default: very small
deflections, or very soft belts) the error can reach about 1 %, and ``warnings`` says so.
Give a denser or lower-starting ``curve_deg`` for more.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy.interpolate import CubicSpline

from ..errors import InputError
from ..model.params import THETA_L_MAX_DEG, TireParams
from ..model.results import LoadCurve
from ..model.solver import M_CHOICES, SIDEWALL_LAWS, load_curve
from ..model.validity import validity_checks
from .time_limit import TimeLimitExceeded, call_with_time_limit

__all__ = [
    "SweepSettings",
    "DEFAULT_SWEEP_CURVE_DEG",
    "DEFAULT_DESIGN_TIMEOUT_S",
    "evaluate_design",
    "output_names",
    "VALIDITY_COLUMNS",
    "TEXT_COLUMNS",
]

#: Default time limit of one design [s] (a design takes 20–50 ms on one core).
DEFAULT_DESIGN_TIMEOUT_S = 60.0

#: Default curve of a sweep: 20 angles θ_k = 20°·(k/20)^1.5 (0.22°, 0.63°, 1.16° … 20°),
#: graded towards small θ_L where D(θ_L) bends most (D grows about like θ_L there, not θ_L²):
#: ten times more accurate at small deflections than 20 equal steps, at the same cost.
DEFAULT_SWEEP_CURVE_DEG: tuple[float, ...] = tuple(
    (20.0 * (np.arange(1, 21) / 20.0) ** 1.5).tolist()
)


#: The text columns of a row, after the numeric outputs.
TEXT_COLUMNS = ("status", "error", "warnings", "assumption_warnings")


def _label(x: float) -> str:
    return f"{x:g}"


@dataclass(frozen=True)
class SweepSettings:
    """What is computed for each design (validated on construction).

    Attributes
    ----------
    deflections_m : tuple of float
        Deflections D at which the load is reported [m] (distinct, > 0).
    load_N : float
        Reference load F_ref [N] (> 0): vertical stiffness, θ_L, D, counter-deflection,
        contact length and P* are reported there.
    curve_deg : tuple of float
        Contact half-angles of each design's curve [deg]: at least 4, increasing, in (0, 30].
    m, corrected, sidewall_law
        Model options, as in :func:`tire2d_core.solve`.
    design_timeout_s : float or None
        Time limit of one design [s] (> 0; None: none). A design still computing then is
        stopped and recorded as an error row (``status`` "error", the limit in ``error``); the
        sweep goes on. Default 60 s, about a thousand times what a design takes. A limit on
        the run, not part of what is computed: not in :meth:`to_dict` (the output's metadata
        and the sweep's identity), so changing it does not stop a rerun from resuming.
    """

    deflections_m: tuple[float, ...] = (0.01, 0.02)
    load_N: float = 1000.0
    curve_deg: tuple[float, ...] = DEFAULT_SWEEP_CURVE_DEG
    m: int | None = None
    corrected: bool = True
    sidewall_law: str = "bilinear"
    design_timeout_s: float | None = DEFAULT_DESIGN_TIMEOUT_S

    def __post_init__(self) -> None:
        d = tuple(float(x) for x in self.deflections_m)
        if not d or not all(math.isfinite(x) and x > 0.0 for x in d):
            raise InputError(f"deflections must be positive numbers [m], got {list(d)}")
        if len(set(map(_label, d))) != len(d):
            raise InputError(f"deflections must be distinct, got {list(d)}")
        object.__setattr__(self, "deflections_m", d)
        f = float(self.load_N)
        if not (math.isfinite(f) and f > 0.0):
            raise InputError(f"the reference load must be a positive number [N], got {f!r}")
        object.__setattr__(self, "load_N", f)
        c = tuple(float(x) for x in self.curve_deg)
        if len(c) < 4:
            raise InputError(
                f"the curve needs at least 4 angles for the cubic interpolation, got {len(c)}"
            )
        if not all(math.isfinite(x) and 0.0 < x <= THETA_L_MAX_DEG for x in c):
            raise InputError(f"curve angles must be in (0, {THETA_L_MAX_DEG:g}] deg, got {list(c)}")
        if any(b <= a for a, b in zip(c[:-1], c[1:], strict=True)):
            raise InputError("curve angles must be strictly increasing")
        object.__setattr__(self, "curve_deg", c)
        if self.sidewall_law not in SIDEWALL_LAWS:
            raise InputError(f"sidewall_law = {self.sidewall_law!r}; choose one of {SIDEWALL_LAWS}")
        if self.m is not None:
            if (
                isinstance(self.m, bool)
                or not isinstance(self.m, (int, np.integer))
                or self.m not in M_CHOICES
            ):
                raise InputError(
                    f"m = {self.m!r} is out of range; allowed: None (converged) "
                    f"or an integer {M_CHOICES[0]}…{M_CHOICES[-1]}"
                )
            object.__setattr__(self, "m", int(self.m))
        object.__setattr__(self, "corrected", bool(self.corrected))
        if self.design_timeout_s is not None:
            t = self.design_timeout_s
            if (
                isinstance(t, bool)
                or not isinstance(t, (int, float))
                or not (math.isfinite(t) and t > 0.0)
            ):
                raise InputError(
                    f"design timeout = {t!r} s; give a positive number of seconds (or None)"
                )
            object.__setattr__(self, "design_timeout_s", float(t))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (stored in the output's metadata)."""
        out = asdict(self)
        del out["design_timeout_s"]  # a limit on the run, not on what is computed
        out["deflections_m"] = list(self.deflections_m)
        out["curve_deg"] = list(self.curve_deg)
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SweepSettings:
        """Inverse of :meth:`to_dict`."""
        return cls(
            deflections_m=tuple(data["deflections_m"]),
            load_N=data["load_N"],
            curve_deg=tuple(data["curve_deg"]),
            m=data["m"],
            corrected=data["corrected"],
            sidewall_law=data["sidewall_law"],
        )

    # ------------------------------------------------------------------ column names
    def load_columns(self) -> list[str]:
        """``load_N_at_D_{d}m`` for each chosen deflection."""
        return [f"load_N_at_D_{_label(d)}m" for d in self.deflections_m]

    def reference_columns(self) -> list[str]:
        """Columns at the reference load, stiffness first."""
        f = _label(self.load_N)
        return [
            f"stiffness_N_per_m_at_F_{f}N",
            f"theta_L_deg_at_F_{f}N",
            f"deflection_m_at_F_{f}N",
            f"counter_deflection_m_at_F_{f}N",
            f"contact_length_m_at_F_{f}N",
            f"p_star_Pa_at_F_{f}N",
        ]


#: The validity columns of a sweep row: (column, figure of :class:`Validity`, worst as
#: max or min over the curve).
VALIDITY_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("inflation_strain", "inflation_strain", "max"),
    ("belt_strain_max", "belt_strain", "max"),
    ("rotation_max_rad", "rotation", "max"),
    ("shear_angle_max_rad", "shear_angle", "max"),
    ("deflection_ratio_max", "deflection_ratio", "max"),
    ("min_contact_pressure_Pa", "min_contact_pressure", "min"),
)


def output_names(settings: SweepSettings) -> list[str]:
    """Names of the numeric output columns, in file order."""
    return [
        *settings.load_columns(),
        *settings.reference_columns(),
        "max_deflection_m",
        "max_load_N",
        *(c for c, _, _ in VALIDITY_COLUMNS),
        "first_warned_theta_L_deg",
    ]


def _validity_outputs(curve: LoadCurve) -> tuple[dict[str, float], list[str]]:
    """The validity columns of a curve and its ``assumption_warnings`` phrases."""
    out: dict[str, float] = {}
    for col, figure, worst in VALIDITY_COLUMNS:
        values = [getattr(v, figure) for v in curve.validity]
        out[col] = float(max(values) if worst == "max" else min(values))
    phrases: dict[str, str] = {}
    first = math.nan
    for k, (t, v) in enumerate(zip(curve.theta_L_deg, curve.validity, strict=True)):
        checks = validity_checks(v)
        if checks and math.isnan(first):
            first = float(t)
        for key, phrase in checks:
            if key not in phrases:
                phrases[key] = phrase if k == 0 else f"from θ_L = {t:.3g}°: {phrase}"
    out["first_warned_theta_L_deg"] = first
    return out, list(phrases.values())


_FIRST = (
    "{} falls in the first interval of the curve (θ_L below {:.3g}°), where the "
    "interpolation is less accurate (up to about 1 %)"
)


def _first_root(spline: CubicSpline, value: float, lo: float, hi: float) -> float:
    """Smallest θ in [lo, hi] with spline(θ) = value, or NaN."""
    roots = spline.solve(value, extrapolate=False)
    roots = roots[np.isfinite(roots) & (roots >= lo - 1e-12) & (roots <= hi + 1e-12)]
    return float(roots.min()) if roots.size else math.nan


def evaluate_design(
    params: TireParams, settings: SweepSettings
) -> tuple[dict[str, float], list[str]]:
    """The outputs of one design and the warnings (values outside the curve, non-monotonic
    curve). Raises what the solver raises (ValueError, ConvergenceError)."""
    out, notes, _ = _evaluate(params, settings)
    return out, notes


def _evaluate(
    params: TireParams, settings: SweepSettings
) -> tuple[dict[str, float], list[str], list[str]]:
    """:func:`evaluate_design`'s outputs and notes, and the ``assumption_warnings``."""
    curve = load_curve(
        params,
        settings.curve_deg,
        m=settings.m,
        corrected=settings.corrected,
        sidewall_law=settings.sidewall_law,
    )
    th = np.asarray(curve.theta_L)
    D, F = np.asarray(curve.deflection), np.asarray(curve.load)
    lo, hi = float(th[0]), float(th[-1])
    s_D, s_F = CubicSpline(th, D), CubicSpline(th, F)
    notes: list[str] = []
    if np.any(np.diff(D) <= 0.0) or np.any(np.diff(F) <= 0.0):
        notes.append(
            "the load–deflection curve is not monotonic in θ_L; values are taken at "
            "the first crossing"
        )
    out: dict[str, float] = {}
    for d, name in zip(settings.deflections_m, settings.load_columns(), strict=True):
        t = _first_root(s_D, d, lo, hi)
        if math.isnan(t):
            notes.append(
                f"D = {d:g} m is outside this design's curve, D in [{D.min():.4g}, {D.max():.4g}] m"
            )
        elif t < th[1]:
            notes.append(_FIRST.format(f"D = {d:g} m", math.degrees(th[1])))
        out[name] = float(s_F(t)) if not math.isnan(t) else math.nan
    f_ref = settings.load_N
    t = _first_root(s_F, f_ref, lo, hi)
    ref = settings.reference_columns()
    if math.isnan(t):
        notes.append(
            f"F = {f_ref:g} N is outside this design's curve, F in [{F.min():.4g}, {F.max():.4g}] N"
        )
        values = [math.nan] * len(ref)
    else:
        if t < th[1]:
            notes.append(_FIRST.format(f"F = {f_ref:g} N", math.degrees(th[1])))
        series = (curve.counter_deflection, curve.contact_length, curve.p_star)
        values = [
            float(s_F(t, 1) / s_D(t, 1)),
            math.degrees(t),
            float(s_D(t)),
            *(float(CubicSpline(th, np.asarray(y))(t)) for y in series),
        ]
    out.update(zip(ref, values, strict=True))
    out["max_deflection_m"] = float(D[-1])
    out["max_load_N"] = float(F[-1])
    figures, assumptions = _validity_outputs(curve)
    out.update(figures)
    return out, notes, assumptions


def evaluate_rows(
    values: np.ndarray, names: Sequence[str], settings: SweepSettings
) -> dict[str, list]:
    """Outputs of a block of designs (rows of SI values in ``names`` order), never raising:
    a design that is invalid, does not converge or runs past ``settings.design_timeout_s``
    gets status ``"error"``, its message in ``error`` and NaN outputs."""
    from ..errors import ConvergenceError

    cols = output_names(settings)
    out: dict[str, list] = {c: [] for c in (*cols, *TEXT_COLUMNS)}
    for row in np.asarray(values, dtype=float):
        status, error, notes, assumptions = "ok", "", [], []
        result = dict.fromkeys(cols, math.nan)
        try:
            params = TireParams(**dict(zip(names, row.tolist(), strict=True)))
            result, notes, assumptions = call_with_time_limit(
                lambda: _evaluate(params, settings),  # noqa: B023 (called at once)
                settings.design_timeout_s,
            )
        except TimeLimitExceeded:
            status = "error"
            error = (
                f"timed out: the design was stopped after {settings.design_timeout_s:g} s "
                "(the per-design time limit, SweepSettings.design_timeout_s / --design-timeout)"
            )
        except ValueError as e:
            status, error = "error", f"invalid design: {e}"
        except ConvergenceError as e:
            status, error = "error", f"did not converge: {e}"
        except Exception as e:  # recorded, never stops the sweep
            status, error = "error", f"unexpected {type(e).__name__}: {e}"
        for c in cols:
            out[c].append(result[c])
        out["status"].append(status)
        out["error"].append(error)
        out["warnings"].append("; ".join(notes))
        out["assumption_warnings"].append("; ".join(assumptions))
    return out
