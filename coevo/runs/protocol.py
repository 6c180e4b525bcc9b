"""What a run kind is, and the registry the kinds enter themselves in.

Kept apart from :mod:`coevo.runs.kinds` (which starts, resumes and locks runs of any kind)
so that the imports run one way: the kinds (:mod:`coevo.runs.single`,
:mod:`coevo.runs.coevolve`) import this module to register, :mod:`coevo.runs.kinds` imports
the kinds, and nothing here imports either.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from coevo.registry import Registry
from coevo.runs.config import DEFAULT_KIND
from coevo.runs.folder import RunFolder

__all__ = ["DEFAULT_KIND", "RUN_KINDS", "Run", "RunKind"]


class Run(Protocol):
    cfg: Any
    folder: RunFolder
    unit: str
    elapsed: float
    critter_steps: int

    @property
    def done(self) -> bool: ...

    @property
    def position(self) -> int: ...

    @property
    def total(self) -> int: ...

    def start(self) -> None: ...

    def run(self, progress=None, stop_after: int | None = None) -> None: ...

    def report(self) -> str: ...


class RunKind(Protocol):
    name: str
    tables: tuple[str, ...]

    def load(self, data: dict, where: str) -> Any: ...

    def new(self, cfg: Any, folder: RunFolder) -> Run: ...

    def resume(self, cfg: Any, folder: RunFolder) -> Run: ...

    def replay(self, folder: RunFolder, program: str | Path | None = None) -> str: ...

    def replay_program(self, cfg: Any, program: str | Path) -> str: ...

    def memory(self, cfg: Any) -> tuple[int, str]: ...


RUN_KINDS: Registry = Registry("experiment kind")
