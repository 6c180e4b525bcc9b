"""The study manifest: one row per run, written atomically by the driver only.

``manifest.parquet`` (and ``manifest.csv`` for humans) in the study folder. It is a record,
not the source of truth: a rerun rebuilds each status from the run folders themselves (a run
is done when its ``run.json`` says complete), so a manifest left stale by a killed driver
costs nothing.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import pandas as pd

from coevo.runs.io import atomic_write
from coevo.studies.study import RunSpec, Study

MANIFEST = "manifest.parquet"
MANIFEST_CSV = "manifest.csv"
STATUSES = ("pending", "running", "done", "failed")
#: Fixed columns; the grid keys' columns go between ``overrides`` and ``status``.
HEAD = ("run", "condition", "experiment", "seed", "overrides")
TAIL = ("status", "attempts", "resumed", "wall_seconds", "worker", "started", "finished",
        "error")
#: What each done run's ``run.json`` says produced it (:mod:`coevo.runs.provenance`): the
#: code version, commit and dirty flag, and the resolved configuration's SHA-256 ("" for a
#: run not done, or made before provenance was recorded).
PROVENANCE = ("coevo", "commit", "dirty", "config_sha256")


def override_column(key: str, taken: Iterable[str]) -> str:
    """A grid key's column name: the key itself, or ``set.<key>`` where the key would
    clash with another column (``steps`` in the encounters table, say)."""
    return f"set.{key}" if key in set(taken) else key


def axis_series(values: list[Any]) -> pd.Series:
    """One grid axis's values as a column Parquet can hold: scalars of one kind keep their
    type (ints and floats together become floats), anything else becomes TOML text."""
    from coevo.studies.study import toml_value

    kinds = {type(v) for v in values}
    if kinds <= {bool}:
        return pd.Series(values, dtype=bool)
    if kinds <= {int}:
        return pd.Series(values, dtype="int64")
    if kinds <= {int, float}:
        return pd.Series([float(v) for v in values], dtype="float64")
    if kinds <= {str}:
        return pd.Series(values)
    return pd.Series([toml_value(v) for v in values])


def new_row(spec: RunSpec) -> dict:
    return {"run": spec.run_id, "condition": spec.condition.name,
            "experiment": spec.condition.experiment.path, "seed": spec.seed,
            "overrides": json.dumps(dict(spec.condition.overrides)),
            "status": "pending", "attempts": 0, "resumed": False, "wall_seconds": float("nan"),
            "worker": "", "started": "", "finished": "", "error": ""}


class Manifest:
    """The rows of a study's runs, kept in the study's order."""

    def __init__(self, study: Study, folder: Path):
        self.study, self.folder = study, Path(folder)
        self.specs = {s.run_id: s for s in study.runs()}
        self.rows: dict[str, dict] = {rid: new_row(s) for rid, s in self.specs.items()}
        self._provenance: dict[str, dict] = {}  # of done runs, read once from run.json

    def provenance(self, rid: str) -> dict:
        """The provenance columns of run ``rid`` (empty unless it is done)."""
        from coevo.runs.consistency import provenance_columns

        if self.rows[rid]["status"] != "done":
            return dict.fromkeys(PROVENANCE, "")
        if rid not in self._provenance:
            self._provenance[rid] = provenance_columns(self.folder / rid)
        return self._provenance[rid]

    def load_previous(self) -> None:
        """Carry over attempts, timings, workers and errors of an earlier sweep."""
        path = self.folder / MANIFEST
        if not path.exists():
            return
        old = pd.read_parquet(path)
        for rec in old.to_dict("records"):
            row = self.rows.get(rec["run"])
            if row is None:
                continue
            for key in ("status", "attempts", "resumed", "wall_seconds", "worker", "started",
                        "finished", "error"):
                if key in rec:
                    row[key] = rec[key]

    def counts(self) -> dict[str, int]:
        c = dict.fromkeys(STATUSES, 0)
        for row in self.rows.values():
            c[row["status"]] += 1
        return c

    def frame(self) -> pd.DataFrame:
        df = pd.DataFrame([{**self.rows[rid], **self.provenance(rid)} for rid in self.specs],
                          columns=[*HEAD, *TAIL, *PROVENANCE])
        df["seed"] = df["seed"].astype("int64")
        df["attempts"] = df["attempts"].astype("int64")
        df["resumed"] = df["resumed"].astype(bool)
        df["wall_seconds"] = df["wall_seconds"].astype("float64")
        at = len(HEAD)
        for key in self.study.grid_keys:
            values = [dict(self.specs[rid].condition.overrides)[key] for rid in self.specs]
            df.insert(at, override_column(key, (*HEAD, *TAIL, *PROVENANCE)),
                      axis_series(values))
            at += 1
        return df

    def write(self) -> None:
        df = self.frame()
        atomic_write(self.folder / MANIFEST, lambda f: df.to_parquet(f, index=False))
        atomic_write(self.folder / MANIFEST_CSV,
                     lambda f: f.write(df.to_csv(index=False).encode()))


def read_manifest(folder: str | Path) -> pd.DataFrame:
    """A study folder's manifest table."""
    return pd.read_parquet(Path(folder) / MANIFEST)
