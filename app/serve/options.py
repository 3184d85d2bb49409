"""A serve option given on the command line or, failing that, in an environment variable."""

from __future__ import annotations

import os

from tire2d_core.errors import UsageError

__all__ = ["whole_number"]


def whole_number(
    value: int | None, flag: str, env: str, default: int, unit: str
) -> tuple[int, str]:
    """``value`` (from ``flag``), else the whole number in $``env``, else ``default``; with
    the source it came from, for error messages.  UsageError if $``env`` is not a whole
    number of ``unit``."""
    if value is not None:
        return value, flag
    text = os.environ.get(env, "").strip()
    if not text:
        return default, "default"
    try:
        return int(text), f"${env}"
    except ValueError:
        raise UsageError(f"${env} = {text!r} is not a whole number of {unit}") from None
