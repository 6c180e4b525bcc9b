"""One process per run folder: an OS file lock held for as long as a run is being written.

``<run>/.lock`` is locked with :mod:`filelock` (``flock`` on POSIX), so the lock dies with
its process: a run killed with SIGKILL leaves nothing that blocks the next ``coevo resume``.
The holder writes its process id to ``<run>/.lock.pid`` so that a refused process can say
who holds the folder.
"""

from __future__ import annotations

import contextlib
import os

from filelock import FileLock, Timeout

from coevo.runs.folder import RunFolder, RunFolderError


class RunFolderInUseError(RunFolderError):
    """Another process is writing this run folder."""


class RunLock:
    """The lock of one run folder (the folder must exist)."""

    def __init__(self, folder: RunFolder):
        self.folder = folder
        self._lock = FileLock(str(folder.lock), timeout=0)
        self.held = False

    def holder(self) -> str:
        """The pid written by the holder, or ``unknown`` (it may not have written it yet)."""
        try:
            text = self.folder.lock_owner.read_text().strip()
        except OSError:
            return "unknown"
        return text if text.isdigit() else "unknown"

    def acquire(self) -> RunLock:
        try:
            self._lock.acquire(timeout=0)
        except Timeout:
            pid = self.holder()
            raise RunFolderInUseError(
                f"{self.folder}: in use by another coevo process (pid {pid}); wait for it to "
                f"finish, or stop it (kill {pid}) and then `coevo resume {self.folder}`"
            ) from None
        self.held = True
        try:
            self.folder.lock_owner.write_text(f"{os.getpid()}\n")
        except BaseException:
            self.release()
            raise
        return self

    def release(self) -> None:
        if not self.held:
            return
        if self.holder() == str(os.getpid()):
            with contextlib.suppress(OSError):
                self.folder.lock_owner.unlink()
        self._lock.release()
        self.held = False
