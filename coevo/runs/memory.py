"""A run's memory, estimated before any work, against what the machine has available.

The estimates (each run kind's ``memory(cfg)``) are rough upper-end formulas of what a run
holds at its peak: the interpreter and its libraries, the pools, the tables kept in memory
and their copies while a part or checkpoint is written. They exist to refuse runs that
cannot fit (a typo in a pool size), not to predict to the megabyte.
"""

from __future__ import annotations

import os

from coevo.runs.folder import RunFolderError

#: What the interpreter, NumPy, Numba, pandas and PyArrow take before a run starts.
BASELINE = 300 * 2**20


class RunTooLargeError(RunFolderError):
    """A run whose estimated memory exceeds what the machine has available."""


def available_bytes() -> int | None:
    """Memory available to a new process: ``MemAvailable`` of ``/proc/meminfo``, else the
    free physical pages, else None (unknown: no check)."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def human(n: float) -> str:
    for unit in ("B", "KB", "MB", "GB", "TB", "PB"):
        if abs(n) < 1024 or unit == "PB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1024
    raise AssertionError  # pragma: no cover


def check_memory(estimate: int, hint: str, where: str) -> None:
    """Refuse a run whose ``estimate`` (bytes, :data:`BASELINE` included) exceeds the
    available memory; ``hint`` names the settings that drive it."""
    have = available_bytes()
    if have is not None and estimate > have:
        raise RunTooLargeError(f"{where}: this run needs an estimated {human(estimate)} of memory, "
                          f"more than the {human(have)} available; {hint}")
