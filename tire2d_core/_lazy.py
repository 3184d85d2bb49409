"""Public names of a package imported on first use (PEP 562), for the packages' ``__init__``:
``tire2d_core`` and ``tire2d_core.fe`` keep ``import tire2d_core.cli`` free of scipy."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Iterable
from typing import Any


def lazy_attributes(
    package: str, sources: dict[str, str], public: Iterable[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``: ``sources`` maps each public name to
    the module (relative to ``package``) it is imported from on first use; it is then cached
    in the package's namespace."""
    namespace = vars(sys.modules[package])
    names = tuple(public)

    def __getattr__(name: str) -> Any:
        source = sources.get(name)
        if source is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(source, package), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted({*namespace, *names})

    return __getattr__, __dir__
