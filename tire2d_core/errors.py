"""Every exception tire2d raises on purpose, under one base, :class:`Tire2dError`.

``except Tire2dError`` catches all of them. The input errors are also ``ValueError`` and the
run-time failures also ``RuntimeError``, so code written against the built-in kinds keeps
working.
"""

from __future__ import annotations

__all__ = [
    "Tire2dError",
    "InputError",
    "OutOfRangeError",
    "MeasurementError",
    "SpecError",
    "FitError",
    "UsageError",
    "ConvergenceError",
    "SweepError",
    "Cancelled",
]


class Tire2dError(Exception):
    """Base of every error tire2d raises on purpose; the message is meant for the user."""


class InputError(Tire2dError, ValueError):
    """An input is invalid: the message names it, its value and the allowed range."""


class OutOfRangeError(InputError):
    """A number outside what is allowed (or reachable). The message says it in SI; the
    attributes carry the numbers [SI] for a caller that shows them in other units:
    ``f"{quantity} = {value} is {what}; {allowed} {low} to {high} {detail}"``."""

    def __init__(
        self,
        message: str,
        *,
        quantity: str,
        value: float,
        unit: str,
        low: float,
        high: float,
        what: str = "out of range",
        allowed: str = "allowed range",
        detail: str = "",
    ) -> None:
        super().__init__(message)
        #: the input's name (``"GA"``, ``"load"``), its value and its SI unit (``"N"``)
        self.quantity, self.value, self.unit = quantity, value, unit
        #: the ends of the allowed (or reachable) range [SI]; ``high`` may be inf
        self.low, self.high = low, high
        #: ``"out of range"`` / ``"out of reach"``, what introduces the range, and the rest
        self.what, self.allowed, self.detail = what, allowed, detail


class MeasurementError(InputError):
    """A measurement file is unusable: the message names the line and what is wrong."""


class SpecError(InputError):
    """A sweep's design table or sampling spec is invalid: the message names the fix."""


class FitError(InputError):
    """A fit cannot be set up (unknown, duplicate or fixed parameters, too few data...)."""


class UsageError(InputError):
    """Bad command-line input: printed as one line, exit code 2."""


class ConvergenceError(Tire2dError, RuntimeError):
    """A solve did not converge (root of u_r = u_r0, sidewall regions, or resolution).

    The message says which step failed and for which inputs.
    """


class SweepError(Tire2dError, RuntimeError):
    """A sweep cannot go on (output of another sweep, a lock held, a chunk that keeps failing)."""


class Cancelled(Tire2dError):
    """A long computation (FE curve, fit, ...) was stopped through its cancel event."""
