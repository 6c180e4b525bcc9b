"""The registry of run kinds, and the three things anyone does with a run folder: start a
new run in it, resume it, replay it.

A run kind (``evolve``: the paper's single pool; ``coevolve``: host-parasite) is named by an
experiment's ``kind`` key and implements one small protocol
(:class:`~coevo.runs.protocol.RunKind`, registered in :data:`~coevo.runs.protocol.RUN_KINDS`),
so that the command line and the sweep driver hold no branch on the kind:

* ``load(data, where) -> config`` (a frozen dataclass; errors name ``where`` and the key),
* ``new(config, folder) -> Run`` and ``resume(config, folder) -> Run``,
* ``replay(folder, program=None) -> str`` and ``replay_program(config, program) -> str``,
* ``memory(config) -> (bytes, hint)``: a rough estimate of a run's peak memory, and the
  settings that drive it,
* ``tables``: the names of the tables its runs write.

A ``Run`` has ``start()``, ``run(progress=None, stop_after=None)``, ``done``,
``position``/``total`` (in its ``unit``), ``elapsed``, ``critter_steps`` and ``report()``.
:func:`new_run` and :func:`resume_run` also give it ``lock``, the folder's lock (see
:mod:`coevo.runs.lock`), held until :func:`close_run`, or until the process ends.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from coevo.registry import Registry
from coevo.runs.config import DEFAULT_KIND, ConfigError, apply_overrides
from coevo.runs.experiments import read_experiment
from coevo.runs.folder import RunFolder, RunFolderError
from coevo.runs.lock import RunLock
from coevo.runs.memory import check_memory
from coevo.runs.protocol import RUN_KINDS, Run, RunKind

__all__ = ["DEFAULT_KIND", "RUN_KINDS", "Run", "RunKind", "close_run", "folder_run",
           "load_experiment", "new_run", "resume_run", "run_kind"]


def _registered() -> Registry:
    # the kinds register themselves in coevo.runs.protocol on import; importing them here,
    # not at the top, keeps this module light (no import circle either way: they do not
    # import this module)
    import coevo.runs.coevolve  # noqa: F401
    import coevo.runs.single  # noqa: F401
    return RUN_KINDS


def run_kind(name: str, where: str = "") -> RunKind:
    kinds = _registered()
    if name not in kinds:
        raise ConfigError(f"{where + ': ' if where else ''}kind: unknown experiment kind "
                          f"{name!r}; known: {', '.join(kinds.names())}")
    return kinds[name]()


#: What an experiment name may be: it names the default run folder.
_EXPERIMENT_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9._+-]{0,99}\Z")


def load_experiment(path: str | Path, seed: int | None = None,
                    sets: list[str] | None = None) -> tuple[RunKind, Any]:
    """The kind and configuration of an experiment file (or of a shipped experiment, by
    name), with ``--set`` overrides and the seed applied; a file that names no experiment
    is refused."""
    raw, where = read_experiment(path)
    data = apply_overrides(raw, sets or [])
    if seed is not None:
        data["seed"] = seed
    kind_name = data.get("kind", DEFAULT_KIND)
    if not isinstance(kind_name, str):
        raise ConfigError(f"{where}: kind: expected a string, got {kind_name!r}")
    kind = run_kind(kind_name, where)
    cfg = kind.load(data, where)
    if "experiment" not in data:
        raise ConfigError(f"{where}: names no experiment; add a line such as "
                          'experiment = "my-run" (an empty file is not an experiment)')
    if not _EXPERIMENT_NAME.match(cfg.experiment):
        raise ConfigError(f"{where}: experiment: {cfg.experiment!r} cannot name a run folder; "
                          "use letters, digits and . _ + - (at most 100, not starting with "
                          "a dot)")
    return kind, cfg


def folder_run(folder: RunFolder) -> tuple[RunKind, Any]:
    """The kind and configuration of an existing run folder."""
    data = folder.read_config()
    kind_name = data.get("kind", DEFAULT_KIND)
    kind = run_kind(kind_name if isinstance(kind_name, str) else repr(kind_name),
                    str(folder.config))
    return kind, kind.load(data, str(folder.config))


def check_run_memory(kind: RunKind, cfg: Any, where: str) -> None:
    estimate, hint = kind.memory(cfg)
    check_memory(estimate, hint, where)


def _hold(folder: RunFolder) -> RunLock:
    """Lock ``folder`` (refused if another process holds it), then remove what a killed
    writer left half-written."""
    lock = RunLock(folder).acquire()
    try:
        for tmp in folder.temporary_files():
            tmp.unlink(missing_ok=True)
    except BaseException:
        lock.release()
        raise
    return lock


def foreign_files(folder: RunFolder) -> list[str]:
    """The names in a folder without a configuration that no run left there (its lock,
    its outputs and tables, the temporary files of a killed write are a run's): a run
    started there would write beside someone else's files."""
    from coevo.runs.folder import OUTPUTS

    kinds = _registered()
    own = {folder.lock.name, folder.lock_owner.name, *OUTPUTS,
           *(folder.table(t).name for n in kinds.names() for t in kinds[n].tables)}
    return sorted(p.name for p in folder.path.iterdir()
                  if p.name not in own and not (p.name.startswith(".") and
                                                p.name.endswith(".tmp")))


def new_run(kind: RunKind, cfg: Any, folder: RunFolder, force: bool = False) -> Run:
    """A new run in ``folder``, its configuration written and the folder locked; a folder
    holding files but no run is refused (``force`` or not); one that already holds a run
    is refused unless ``force``, which removes that run's outputs
    first; a folder another process is writing is refused, ``force`` or not. A run too
    large for the machine's memory is refused before the folder is made."""
    check_run_memory(kind, cfg, cfg.experiment)
    if folder.path.exists() and not folder.path.is_dir():
        raise RunFolderError(f"{folder}: is a file, not a folder; give --out a folder path")
    if folder.path.is_dir() and not folder.is_run():
        other = foreign_files(folder)
        if other:
            raise RunFolderError(
                f"{folder}: holds files that are not a run's ({', '.join(other[:3])}"
                f"{', ...' if len(other) > 3 else ''}); give --out an empty or new folder")
    folder.path.mkdir(parents=True, exist_ok=True)
    lock = _hold(folder)
    try:
        if folder.is_run():
            if not force:
                raise RunFolderError(f"{folder} already holds a run; use `coevo resume "
                                     f"{folder}`, another --out, or --force")
            kinds = _registered()
            folder.clear(tuple(sorted({t for n in kinds.names() for t in kinds[n].tables})))
        run = kind.new(cfg, folder)
        run.start()
    except BaseException:
        lock.release()
        raise
    run.lock = lock
    return run


def resume_run(folder: RunFolder) -> Run:
    """The run of ``folder``, locked and continued from its last checkpoint."""
    if not folder.is_run() and not folder.lock.exists():
        folder.read_config()  # raises: no such folder, or not a run folder (left untouched)
    lock = _hold(folder)  # before the config: a run just starting has none yet, but the lock
    try:
        kind, cfg = folder_run(folder)
        check_run_memory(kind, cfg, str(folder))
        try:
            run = kind.resume(cfg, folder)
        except json.JSONDecodeError as e:
            raise RunFolderError(f"{folder.checkpoint}: damaged ({e}); the run cannot "
                                 f"continue: start it again with `coevo run CONFIG --out "
                                 f"{folder} --force`") from None
    except BaseException:
        lock.release()
        raise
    run.lock = lock
    return run


def close_run(run: Run) -> None:
    """Release the run folder's lock (the end of the process releases it too)."""
    lock = getattr(run, "lock", None)
    if lock is not None:
        lock.release()
