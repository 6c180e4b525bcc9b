"""Read a study back: one table of every run, tagged with its condition and seed."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from coevo.studies.manifest import axis_series, override_column
from coevo.studies.sweep import DEFINITION, RESOLVED, run_state


def read_study(folder: str | Path, table: str, *, incomplete: bool = False) -> pd.DataFrame:
    """Table ``table`` (``epochs``, ``births``, ...) of every complete run of a study folder
    as one DataFrame, with ``condition``, ``experiment``, ``seed`` and one column per grid
    key added in front (named ``set.<key>`` where the key is also one of the table's own
    columns), runs in the study's order.

    Runs not yet complete are left out (their tables are partial) unless ``incomplete``.
    """
    folder = Path(folder)
    path = folder / DEFINITION / RESOLVED
    if not path.exists():
        raise FileNotFoundError(f"{folder}: not a study folder (no {DEFINITION}/{RESOLVED})")
    definition = json.loads(path.read_text())
    keys = [k for k, _ in definition["grid"]]
    frames, tags = [], []
    from coevo.runs.tables import read_table

    for run in definition["runs"]:
        d = folder / run["run"]
        state = run_state(d)
        if state != "complete" and not (incomplete and state == "interrupted"):
            continue
        try:
            df = read_table(d, table)
        except FileNotFoundError:
            if state == "complete":
                raise
            continue
        frames.append(df)
        tags.append(run)
    if not frames:
        raise FileNotFoundError(f"{folder}: no {'' if incomplete else 'complete '}run has a "
                                f"table {table!r}")
    body = pd.concat(frames, ignore_index=True)
    lengths = [len(f) for f in frames]

    def repeat(values: list) -> list:
        return [v for v, n in zip(values, lengths, strict=True) for _ in range(n)]

    head = pd.DataFrame({
        "condition": pd.Series(repeat([r["condition"] for r in tags])),
        "experiment": pd.Series(repeat([r["experiment"] for r in tags])),
        "seed": pd.Series(repeat([r["seed"] for r in tags]), dtype="int64"),
    })
    taken = {*head.columns, *body.columns}
    for key in keys:
        head[override_column(key, taken)] = axis_series(repeat([r["overrides"][key]
                                                                for r in tags])).values
    clash = [c for c in head.columns if c in body.columns]
    if clash:
        raise ValueError(f"{folder}: table {table!r} has its own column(s) {clash}")
    return pd.concat([head, body], axis=1)
