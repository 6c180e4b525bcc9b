"""Names of a package that load on first use (PEP 562).

A package that re-exports names from heavy modules (pandas behind the tables, Shapely behind
the layouts) would import them at every start of every command. :func:`lazy_names` gives
such a package the module ``__getattr__`` and ``__dir__`` that import a name's module when
the name is first read, and list the names before that.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable


def lazy_names(package: str, namespace: dict, names: dict[str, str]
               ) -> tuple[Callable[[str], object], Callable[[], list[str]]]:
    """``(__getattr__, __dir__)`` for ``package`` (its ``__name__``), whose ``names`` map
    each lazily loaded name to the module that defines it; ``namespace`` is the package's
    ``globals()``, listed by ``__dir__`` beside the lazy names."""

    def getattr_(name: str):
        if name in names:
            return getattr(importlib.import_module(names[name]), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def dir_() -> list[str]:
        return sorted(set(namespace) | set(names))

    return getattr_, dir_
