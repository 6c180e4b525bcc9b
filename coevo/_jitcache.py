"""Numba's disk cache, kept in step with the whole package's source.

Numba invalidates a cached function when *its own* file changes, not when a function it
calls in another file does: after an edit to the engine (``engine/numba_engine.py``) the
fused births loop (``critters/compiled.py``) kept running the engine it was first compiled
with, from its cache, on every later run. Its results were the old engine's, bit for bit,
so nothing failed; after an upgrade that changed the model they would have been wrong.

So the cache lives in a folder named by a digest of every ``.py`` file of the package:
``$XDG_CACHE_HOME/coevo/numba/<digest>`` (``~/.cache`` without ``XDG_CACHE_HOME``). Any
change to the source is a new folder and a fresh compilation. A ``NUMBA_CACHE_DIR`` set by
the user wins (and with it Numba's own rule). The folder is handed to child processes
(sweep workers) through the environment, marked as coevo's, so that a child running
another copy of the package (a benchmark comparing two trees) takes its own.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

#: set beside NUMBA_CACHE_DIR when coevo chose it (a child process may choose again)
_MARK = "COEVO_NUMBA_CACHE"


def source_digest(root: Path) -> str:
    """A digest of the names and bytes of every ``.py`` file under ``root``."""
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(p.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()[:16]


def cache_dir(root: Path) -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "coevo" / "numba" / source_digest(root)


def configure() -> None:
    """Point Numba's cache at this source's folder (before any function is compiled),
    unless the user chose one. Where the folder cannot be made, Numba's default stays."""
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user and os.environ.get(_MARK) != user:
        return
    try:
        d = cache_dir(Path(__file__).resolve().parent)
        d.mkdir(parents=True, exist_ok=True)
    except OSError:
        return
    os.environ["NUMBA_CACHE_DIR"] = os.environ[_MARK] = str(d)
    numba = sys.modules.get("numba")
    if numba is not None:  # imported before coevo: its config has read the environment
        numba.config.CACHE_DIR = str(d)
