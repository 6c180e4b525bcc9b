"""What produced a run: code, environment, command, machine and times, for its ``run.json``.

Six months later a result must be traceable to its code: the coevo version and, when run
from a git checkout, its commit and whether the tree had uncommitted changes; the versions of
Python and of every declared dependency; the command line; the host, its CPU count and the
threads the kernels used; the start and end times (UTC); and a digest of the resolved
configuration (``config.toml``), so that two runs can be told to share a configuration.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.metadata as md
import os
import platform
import re
import socket
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path

#: keys of the ``provenance`` object of ``run.json``
KEYS = ("coevo", "commit", "dirty", "python", "packages", "command", "host", "cpus",
        "threads", "started", "finished", "config_sha256")


def now() -> str:
    """The current time, UTC, ISO 8601 to the second."""
    return datetime.now(UTC).isoformat(timespec="seconds")


@functools.cache
def dependencies() -> tuple[str, ...]:
    """The distributions coevo declares it needs (not its extras), by name."""
    try:
        reqs = md.requires("coevo") or []
    except md.PackageNotFoundError:
        return ()
    names = []
    for r in reqs:
        if "extra ==" in r.replace("extra==", "extra =="):
            continue
        m = re.match(r"[A-Za-z0-9][A-Za-z0-9._-]*", r)
        if m:
            names.append(m.group(0))
    return tuple(dict.fromkeys(names))


def versions() -> dict[str, str | None]:
    """The installed version of each declared dependency (None: not installed)."""
    return dict(_versions())


@functools.cache
def _versions() -> tuple[tuple[str, str | None], ...]:
    """Read once per process: the versions of the modules this process imported (an install
    meanwhile changes the files, not what runs); each read parses every package's metadata,
    tens of milliseconds that every run's provenance paid again."""
    out = []
    for name in dependencies():
        try:
            out.append((name, md.version(name)))
        except md.PackageNotFoundError:
            out.append((name, None))
    return tuple(out)


@functools.cache
def checkout() -> tuple[str | None, bool | None]:
    """``(commit, dirty)`` of the git checkout the package runs from; ``(None, None)`` for
    an installed copy (or without git)."""
    root = Path(__file__).resolve().parents[2]
    if not (root / ".git").exists():
        return None, None
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], check=True,
                                capture_output=True, text=True, timeout=10).stdout.strip()
        status = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                 "--untracked-files=no", "--", "coevo", "pyproject.toml"],
                                check=True, capture_output=True, text=True,
                                timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return None, None
    return commit or None, bool(status.strip())


def config_digest(path: str | Path) -> str | None:
    """SHA-256 of a resolved configuration file's bytes."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return None


def provenance(config: str | Path, started: str) -> dict:
    """The ``provenance`` object of a run's ``run.json``, finished now."""
    import numba

    from coevo import __version__

    commit, dirty = checkout()
    return {
        "coevo": __version__, "commit": commit, "dirty": dirty,
        "python": platform.python_version(), "packages": versions(),
        "command": list(sys.argv), "host": socket.gethostname(), "cpus": os.cpu_count(),
        "threads": int(numba.get_num_threads()), "started": started, "finished": now(),
        "config_sha256": config_digest(config),
    }
