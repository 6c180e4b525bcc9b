"""A run folder: the one place that knows the names of the files a run writes.

    <run>/config.toml            the resolved configuration (read back to resume or replay)
    <run>/run.json               written last, when the run is complete
    <run>/checkpoint/state.json  everything needed to continue exactly
    <run>/<table>.parquet        a table: one file, or a folder of per-epoch parts
    <run>/best.txt               single-pool runs: the best program
    <run>/champions/             coevolution runs: each epoch's champions,
                                 <pool>-epoch<NNNN>.<suffix> (critter .lisp, layout .json)
    <run>/figures/, analysis/    what ``coevo plot`` and ``coevo analyze`` draw
    <run>/.lock, .lock.pid       the OS lock of the process running it, and that process's id
    <run>/**/.<name>.*.tmp       a file being written (atomically); stale after a kill

Inside these, the parts of a table folder are named by :mod:`coevo.runs.tables`, and the
files in ``figures/`` and ``analysis/`` by the analysis that draws them.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from coevo.runs.config import DEFAULT_KIND, ConfigError, read_toml
from coevo.runs.io import read_json, write_text

#: What a run writes (removed by :meth:`RunFolder.clear`, for ``--force``).
OUTPUTS: tuple[str, ...] = ("run.json", "best.txt", "checkpoint", "champions", "figures",
                            "analysis")

#: A champion file's name: pool, epoch (at least four digits), suffix.
CHAMPION_FILE = re.compile(r"([a-z]+)-epoch(\d+)\.([a-z]+)\Z")

#: The suffix of each pool's champion files (what the species write, and readers expect).
CHAMPION_SUFFIX = {"critter": "lisp", "layout": "json"}

#: How the champion files are named, for messages.
CHAMPION_NAMES = "champions/critter-epochNNNN.lisp with champions/layout-epochNNNN.json"


class RunFolderError(ConfigError):
    """A run folder that cannot be used as asked (it holds a run, or none, or is in use)."""


class RunFolder:
    """Paths and simple queries of one run folder (which need not exist yet)."""

    def __init__(self, path: str | Path):
        self.path = Path(path)

    def __fspath__(self) -> str:
        return str(self.path)

    def __str__(self) -> str:
        return str(self.path)

    @property
    def config(self) -> Path:
        return self.path / "config.toml"

    @property
    def checkpoint(self) -> Path:
        return self.path / "checkpoint" / "state.json"

    @property
    def run_json(self) -> Path:
        return self.path / "run.json"

    @property
    def best(self) -> Path:
        return self.path / "best.txt"

    @property
    def champions(self) -> Path:
        return self.path / "champions"

    def champion(self, pool: str, epoch: int, suffix: str) -> Path:
        """The file of ``pool``'s champion of ``epoch`` (``suffix``: the species' format)."""
        return self.champions / f"{pool}-epoch{epoch:04d}.{suffix}"

    def champion_files(self, pool: str) -> dict[int, Path]:
        """``{epoch: file}`` of ``pool``'s champions, in epoch order (by number, so that
        epoch 10000 comes after 9999), each with its pool's suffix."""
        found: dict[int, Path] = {}
        if self.champions.is_dir():
            for f in self.champions.iterdir():
                m = CHAMPION_FILE.match(f.name)
                if m and m[1] == pool and m[3] == CHAMPION_SUFFIX.get(pool):
                    found[int(m[2])] = f
        return dict(sorted(found.items()))

    @property
    def figures(self) -> Path:
        return self.path / "figures"

    @property
    def analysis(self) -> Path:
        return self.path / "analysis"

    @property
    def lock(self) -> Path:
        return self.path / ".lock"

    @property
    def lock_owner(self) -> Path:
        return self.path / ".lock.pid"

    def temporary_files(self) -> list[Path]:
        """Files an atomic write left behind when its process was killed (see
        :mod:`coevo.runs.io`); stale whenever no process holds the folder's lock."""
        if not self.path.is_dir():
            return []
        return sorted(p for p in self.path.rglob(".*.tmp") if p.is_file())

    def table(self, name: str) -> Path:
        return self.path / f"{name}.parquet"

    def is_run(self) -> bool:
        return self.config.is_file()

    def is_complete(self) -> bool:
        if not self.run_json.is_file():
            return False
        return read_json(self.run_json).get("status") == "complete"

    def read_config(self) -> dict:
        """The resolved configuration as a dict; ConfigError if this is not a run folder."""
        if not self.path.exists():
            raise RunFolderError(f"{self.path}: no such run folder")
        if not self.is_run():
            raise RunFolderError(f"{self.path}: not a run folder (no config.toml); start a run "
                                 "in it with `coevo run CONFIG --out DIR`")
        return read_toml(self.config)

    def kind(self) -> str:
        return self.read_config().get("kind", DEFAULT_KIND)

    def clear(self, tables: tuple[str, ...]) -> None:
        """Remove every output of a run (its ``tables`` and :data:`OUTPUTS`), keeping the
        folder itself and anything else in it."""
        for p in [self.table(t) for t in tables] + [self.path / n for n in OUTPUTS]:
            if p.is_dir():
                shutil.rmtree(p)
            elif p.exists():
                p.unlink()


def write_checkpoint(path: str | Path, state: dict) -> None:
    """Write a checkpoint atomically as compact JSON: the same content as ``write_json``
    (``read_json`` reads either), but through the C encoder, which ``indent`` turns off;
    a coevolution's checkpoint holds every recorded encounter and cost seconds per epoch
    indented."""
    write_text(path, json.dumps(state, separators=(",", ":")) + "\n")
