"""Errors the solver raises besides ``ValueError`` for invalid input."""

from __future__ import annotations

__all__ = ["ConvergenceError"]


class ConvergenceError(RuntimeError):
    """A solve did not converge (root of u_r = u_r0, sidewall regions, or resolution).

    The message says which step failed and for which inputs.
    """
