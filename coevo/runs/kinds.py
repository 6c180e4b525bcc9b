"""The registry of run kinds, and the three things anyone does with a run folder: start a
new run in it, resume it, replay it.

A run kind (``evolve``: the paper's single pool; ``coevolve``: host-parasite) is named by an
experiment's ``kind`` key and implements one small protocol, so that the command line and
the sweep driver hold no branch on the kind:

* ``load(data, where) -> config`` (a frozen dataclass; errors name ``where`` and the key),
* ``new(config, folder) -> Run`` and ``resume(config, folder) -> Run``,
* ``replay(folder, program=None) -> str`` and ``replay_program(config, program) -> str``,
* ``tables``: the names of the tables its runs write.

A ``Run`` has ``start()``, ``run(progress=None, stop_after=None)``, ``done``,
``position``/``total`` (in its ``unit``), ``elapsed``, ``critter_steps`` and ``report()``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol

from coevo.registry import Registry
from coevo.runs.config import ConfigError, apply_overrides, read_toml
from coevo.runs.folder import RunFolder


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


RUN_KINDS: Registry = Registry("experiment kind")

#: The kind of an experiment file without a ``kind`` key (the paper's runs).
DEFAULT_KIND = "evolve"


def _registered() -> Registry:
    # the kinds register themselves on import; importing them here keeps this module light
    import coevo.runs.coevolve  # noqa: F401
    import coevo.runs.single  # noqa: F401
    return RUN_KINDS


def run_kind(name: str, where: str = "") -> RunKind:
    kinds = _registered()
    if name not in kinds:
        raise ConfigError(f"{where + ': ' if where else ''}kind: unknown experiment kind "
                          f"{name!r}; known: {', '.join(kinds.names())}")
    return kinds[name]()


def load_experiment(path: str | Path, seed: int | None = None,
                    sets: list[str] | None = None) -> tuple[RunKind, Any]:
    """The kind and configuration of an experiment file, with ``--set`` overrides and the
    seed applied."""
    where = str(path)
    data = apply_overrides(read_toml(path), sets or [])
    if seed is not None:
        data["seed"] = seed
    kind = run_kind(data.get("kind", DEFAULT_KIND), where)
    return kind, kind.load(data, where)


def folder_run(folder: RunFolder) -> tuple[RunKind, Any]:
    """The kind and configuration of an existing run folder."""
    data = folder.read_config()
    kind = run_kind(data.get("kind", DEFAULT_KIND), str(folder.config))
    return kind, kind.load(data, str(folder.config))


class RunFolderError(ConfigError):
    """A run folder that cannot be used as asked (it holds a run, or none)."""


def new_run(kind: RunKind, cfg: Any, folder: RunFolder, force: bool = False) -> Run:
    """A new run in ``folder``, its configuration written; a folder that already holds a
    run is refused unless ``force``, which removes that run's outputs first."""
    if folder.is_run():
        if not force:
            raise RunFolderError(f"{folder} already holds a run; use `coevo resume {folder}`, "
                                 "another --out, or --force")
        kinds = _registered()
        folder.clear(tuple(sorted({t for n in kinds.names() for t in kinds[n].tables})))
    run = kind.new(cfg, folder)
    run.start()
    return run


def resume_run(folder: RunFolder) -> Run:
    """The run of ``folder``, continued from its last checkpoint."""
    kind, cfg = folder_run(folder)
    return kind.resume(cfg, folder)
