"""Atomic files: write to a temporary name in the same folder, then rename over the target.

A reader (or a resumed run) sees either the old file or the new one, never a torn one.
A file written here has the mode any new file gets (``0o666`` less the umask), not the
``0o600`` of the temporary file. A temporary file left by a killed process is removed when
the next run starts or resumes in that folder (:func:`coevo.runs.kinds.new_run`).
"""

from __future__ import annotations

import json
import os
import queue
import tempfile
import threading
from pathlib import Path

import pandas as pd


def _file_mode() -> int:
    """The mode ``open()`` would give a new file: ``0o666`` less the umask."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def atomic_write(path: Path, write) -> None:
    """Call ``write(f)`` on a temporary file in ``path``'s folder (mode: the umask's), then
    rename it over ``path``: a reader sees the old file or the new one, never a torn one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            os.fchmod(f.fileno(), _file_mode())
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path: str | Path, text: str) -> None:
    atomic_write(Path(path), lambda f: f.write(text.encode()))


def write_json(path: str | Path, data) -> None:
    write_text(path, json.dumps(data, indent=1, sort_keys=False) + "\n")


def write_parquet(path: str | Path, df: pd.DataFrame) -> None:
    atomic_write(Path(path), lambda f: df.to_parquet(f, index=False))


def read_json(path: str | Path):
    return json.loads(Path(path).read_text())


class OrderedWriter:
    """Writes a run's files on one background thread, one job after another in the order
    given, while the run computes on: the files a reader (or a resumed run) can see are a
    prefix of what the run wrote, as when it writes them itself, since each job writes its
    files atomically in order and a job whose predecessor failed writes nothing.

    :meth:`submit` first waits for the job before it (one job in flight: its data is a
    snapshot the caller no longer changes) and raises that job's error, if any;
    :meth:`wait` waits for the last one (call it before the run returns, normally or not),
    and :meth:`close` ends the thread too. One thread for all of a run's jobs, started at
    the first: a thread per job cost a start and a hand-over of the interpreter lock at
    every flush, in the run's thread. With ``background=False`` a job runs in
    :meth:`submit` itself.
    """

    def __init__(self, background: bool = True) -> None:
        self.background = background
        self._thread: threading.Thread | None = None
        self._jobs: queue.SimpleQueue = queue.SimpleQueue()
        self._idle = threading.Event()
        self._idle.set()
        self._error: BaseException | None = None

    def _loop(self) -> None:
        while (job := self._jobs.get()) is not None:
            try:
                job()
            except BaseException as e:  # raised in the run's thread by the next submit or wait
                self._error = e
            finally:
                self._idle.set()

    def wait(self) -> None:
        """Block until the job in flight is done; raise its error (once)."""
        self._idle.wait()
        if self._error is not None:
            e, self._error = self._error, None
            raise e

    def submit(self, job) -> None:
        """Run ``job()`` (a function writing files) after the previous job, in the
        background."""
        self.wait()
        if not self.background:
            job()
            return
        if self._thread is None:
            self._thread = threading.Thread(target=self._loop, name="coevo-writer",
                                            daemon=True)
            self._thread.start()
        self._idle.clear()
        self._jobs.put(job)

    def close(self) -> None:
        """:meth:`wait`, then end the thread (a later :meth:`submit` starts another)."""
        try:
            self.wait()
        finally:
            if self._thread is not None:
                self._jobs.put(None)
                self._thread.join()
                self._thread = None
