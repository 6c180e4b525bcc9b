"""A run's champion chosen on the validation split (docs/benchmark.md, "Champions").

A run's own fitness is noisy (a champion's held-out score can swing by half between
adjacent epochs), so it only nominates candidates: the champion critters of the run's last
epochs (by default the last fifth, at least one), or ``best.txt`` alone for a run that keeps
no per-epoch champions. The candidate with the highest validation headline is the run's
champion (ties: the later epoch); it is what the test split reports. Choosing on the test
split would spoil it.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

import pandas as pd

from coevo.bench.evaluate import evaluate_bench
from coevo.bench.splits import CURRENT
from coevo.lang.program import Program
from coevo.runs.config import ConfigError
from coevo.runs.folder import RunFolder
from coevo.runs.replay import read_program

#: Share of a run's last epochs whose champions are candidates.
LAST_SHARE = 0.2
VALIDATION = f"{CURRENT}/validation"


class Choice(NamedTuple):
    """The chosen champion (``name``: its file's stem, ``epoch``: None for ``best.txt``)
    and every candidate's validation headline and survival (``candidates``, by epoch)."""

    name: str
    program: Program
    epoch: int | None
    generalisation: float
    candidates: pd.DataFrame


def candidates(folder: RunFolder, last: float = LAST_SHARE) -> dict[str, tuple[int | None,
                                                                              Path]]:
    """``{name: (epoch, file)}`` of the champion critters of the last ``last`` share of the
    run's epochs (at least one), else ``{"best": (None, best.txt)}``."""
    if not 0 < last <= 1:
        raise ConfigError(f"last: a share of the epochs in (0, 1], got {last!r}")
    files = folder.champion_files("critter")
    if files:
        epochs = sorted(files)
        k = max(1, math.ceil(last * len(epochs)))
        return {files[e].stem: (e, files[e]) for e in epochs[-k:]}
    if folder.best.is_file():
        return {"best": (None, folder.best)}
    raise ConfigError(f"{folder}: neither champion critters nor best.txt to choose from")


def validation_curve(folder: RunFolder, split: str = VALIDATION, last: float = 1.0
                     ) -> pd.DataFrame:
    """Per candidate epoch (all of them by default): its champion's headline and survival
    on ``split``. Columns: name, epoch, generalisation, survival."""
    cands = candidates(folder, last)
    progs = {name: read_program(path) for name, (_, path) in cands.items()}
    ev = evaluate_bench(progs, split)
    return pd.DataFrame([{"name": n, "epoch": cands[n][0],
                          "generalisation": ev.headlines[n]["generalisation"],
                          "survival": ev.headlines[n]["survival"]} for n in cands])


def validation_champion(target: str | Path | RunFolder, split: str = VALIDATION,
                        last: float = LAST_SHARE) -> Choice:
    """The run's champion: the candidate (:func:`candidates`) with the best headline on
    ``split`` (the validation split; ties go to the later epoch)."""
    folder = target if isinstance(target, RunFolder) else RunFolder(target)
    table = validation_curve(folder, split, last)
    best = table.iloc[::-1]["generalisation"].idxmax()  # the later of equal ones
    row = table.loc[best]
    path = candidates(folder, last)[row["name"]][1]
    epoch = None if pd.isna(row["epoch"]) else int(row["epoch"])
    return Choice(str(row["name"]), read_program(path), epoch, float(row["generalisation"]),
                  table)
