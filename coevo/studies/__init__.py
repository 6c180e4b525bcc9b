"""Replicated studies: a study file (base experiments x a grid of overrides x seeds) run as
ordinary run folders on dask.distributed, with a manifest, and read back as one table.

The names below load on first use (coevo.lazy), as ``coevo``'s own do: ``coevo --help`` and
every command but ``sweep`` import ``coevo.studies.command`` for its sub-parser, and the
manifest and the reader would bring pandas with them (half a second of every start).
"""

from __future__ import annotations

from coevo.lazy import lazy_names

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
__all__ = sorted(_LAZY)
__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)
