"""Replicated studies: a study file (base experiments x a grid of overrides x seeds) run as
ordinary run folders on dask.distributed, with a manifest, and read back as one table.

The names below load on first use (PEP 562), as ``coevo``'s own do: ``coevo --help`` and
every command but ``sweep`` import ``coevo.studies.command`` for its sub-parser, and the
manifest and the reader would bring pandas with them (half a second of every start).
"""

from __future__ import annotations

import importlib

_LAZY = {
    "Condition": "coevo.studies.study",
    "RunSpec": "coevo.studies.study",
    "Study": "coevo.studies.study",
    "load_study": "coevo.studies.study",
    "toml_value": "coevo.studies.study",
    "read_manifest": "coevo.studies.manifest",
    "read_study": "coevo.studies.read",
    "run_sweep": "coevo.studies.sweep",
}

__all__ = ["Condition", "RunSpec", "Study", "load_study", "read_manifest", "read_study",
           "run_sweep", "toml_value"]


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'coevo.studies' has no attribute {name!r}")
