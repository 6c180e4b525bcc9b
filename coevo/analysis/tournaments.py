"""Progress in an arms race, read from a run folder's champions alone.

Every epoch's champion critter meets every epoch's champion layout on the run's starts;
``score`` is the critter's score of one trial and ``M[i, j]`` the critter champion of epoch
``i`` against the layout champion of epoch ``j``, averaged over the starts. From ``M``:

* **CIAO** (Cliff and Miller 1995, "current individual against ancestral opponents"): the
  critter side is ``M[i, j]`` for ``j <= i``; the layout side is the layout's score
  ``L[j, i]`` (the run's zero-sum or reduced-virulence score of ``M[i, j]``) for ``i <= j``.
  An arms race that progresses shows later champions beating earlier opponents.
* **Master tournament** (Floreano and Nolfi 1997): each champion's mean over *all* the
  other side's champions: ``M[i, :].mean()`` for critters, ``L[j, :].mean()`` for layouts.
* **Dominance tournament** (Stanley and Miikkulainen 2004): the first champion is
  dominant; a later champion becomes the next dominant one if it *dominates* every
  dominant one before it. Here ``a`` dominates ``b`` (same side) when, over the other
  side's champions of epochs ``0 .. max(epoch a, epoch b)``, ``a``'s start-averaged score
  is higher than ``b``'s on strictly more opponents than it is lower (ties ignored) and
  its mean over them is not lower. Starts count through the average: one opponent is one
  comparison, however many starts it is run from.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from coevo.analysis.coplots import champion_files
from coevo.engine.batch import simulate_batch
from coevo.engine.trial import CAUSES
from coevo.runs.config import ConfigError
from coevo.runs.folder import CHAMPION_NAMES, RunFolder
from coevo.runs.replay import read_program
from coevo.world.course import course as load_course_file

CACHE = "champion_encounters.parquet"


def champion_encounters(critters: dict[int, object], layouts: dict[int, object],
                        step_limit: int = 300) -> pd.DataFrame:
    """Every critter champion against every layout champion from each of the layout's
    starts, in one batch: a tidy frame ``critter_epoch, layout_epoch, start, score,
    steps, cause``. ``critters`` maps epoch to Program, ``layouts`` epoch to Course."""
    c_epochs, l_epochs = sorted(critters), sorted(layouts)
    cases, where = [], []
    for j in l_epochs:
        lay = layouts[j]
        for k, s in enumerate(lay.starts):
            cases.append((lay, tuple(map(float, s))))
            where.append((j, k))
    res = simulate_batch([critters[i] for i in c_epochs], cases, step_limit=step_limit)
    rows = {"critter_epoch": np.repeat(c_epochs, len(cases)).astype(np.int64),
            "layout_epoch": np.tile([w[0] for w in where], len(c_epochs)).astype(np.int64),
            "start": np.tile([w[1] for w in where], len(c_epochs)).astype(np.int64),
            "score": res.score.ravel(), "steps": res.steps.ravel().astype(np.int64),
            "cause": np.asarray(CAUSES, dtype=object)[res.cause.ravel()]}
    return pd.DataFrame(rows)


def read_champions(run_dir: str | Path) -> tuple[dict[int, object], dict[int, object]]:
    """``({epoch: Program}, {epoch: Course})`` of every epoch with both champion files."""
    files = champion_files(run_dir)
    if not files:
        raise ConfigError(f"{run_dir}: no champions ({CHAMPION_NAMES})")
    return ({e: read_program(c) for e, (c, _) in files.items()},
            {e: load_course_file(lay) for e, (_, lay) in files.items()})


def run_champion_encounters(run_dir: str | Path, step_limit: int = 300,
                            cache: bool = True) -> pd.DataFrame:
    """:func:`champion_encounters` of a run folder, cached in ``analysis/`` (recomputed when
    the champions on disk are not the ones cached)."""
    from coevo.runs.io import write_parquet

    critters, layouts = read_champions(run_dir)
    path = RunFolder(run_dir).analysis / CACHE
    if cache and path.is_file():
        df = pd.read_parquet(path)
        if (sorted(df["critter_epoch"].unique()) == sorted(critters)
                and sorted(df["layout_epoch"].unique()) == sorted(layouts)):
            return df
    df = champion_encounters(critters, layouts, step_limit)
    if cache:
        write_parquet(path, df)
    return df


def score_matrix(encounters: pd.DataFrame) -> pd.DataFrame:
    """``M``: rows critter epoch, columns layout epoch, the critter's mean score over the
    starts."""
    return encounters.pivot_table(index="critter_epoch", columns="layout_epoch",
                                  values="score", aggfunc="mean").sort_index(axis=0) \
        .sort_index(axis=1)


def layout_matrix(m: pd.DataFrame, virulence: float = 1.0) -> pd.DataFrame:
    """``L``: rows layout epoch, columns critter epoch, the layout's score of each meeting
    (``1 - s``, or reduced virulence) averaged as the critter's was."""
    from coevo.coevolution.encounters import layout_score

    return pd.DataFrame(layout_score(m.to_numpy().T, virulence), index=m.columns,
                        columns=m.index)


def ciao(m: pd.DataFrame) -> pd.DataFrame:
    """CIAO of one side: ``m`` (rows: this side's epochs, columns: the opponents'), with the
    meetings against later opponents masked (NaN)."""
    rows, cols = m.index.to_numpy()[:, None], m.columns.to_numpy()[None, :]
    return m.where(cols <= rows)


def master_tournament(m: pd.DataFrame) -> pd.Series:
    """Each champion's mean over every opponent champion (rows of ``m``)."""
    return m.mean(axis=1)


def dominates(m: pd.DataFrame, a: int, b: int) -> bool:
    """Whether champion ``a`` dominates champion ``b`` (rows of ``m``; see the module)."""
    upto = max(a, b)
    cols = [c for c in m.columns if c <= upto]
    x, y = m.loc[a, cols].to_numpy(), m.loc[b, cols].to_numpy()
    return int((x > y).sum()) > int((x < y).sum()) and float(x.mean()) >= float(y.mean())


def dominance_sequence(m: pd.DataFrame) -> list[int]:
    """The epochs of the successive dominant champions (rows of ``m``)."""
    seq: list[int] = []
    for e in m.index:
        if not seq or all(dominates(m, e, d) for d in seq):
            seq.append(int(e))
    return seq


def arms_race(encounters: pd.DataFrame, virulence: float = 1.0) -> dict[str, object]:
    """Everything the analysis draws, from the champion encounters: both sides' CIAO
    matrices, master tournament curves and dominance sequences."""
    m = score_matrix(encounters)
    lay = layout_matrix(m, virulence)
    return {"critter_matrix": m, "layout_matrix": lay,
            "critter_ciao": ciao(m), "layout_ciao": ciao(lay),
            "critter_master": master_tournament(m), "layout_master": master_tournament(lay),
            "critter_dominance": dominance_sequence(m),
            "layout_dominance": dominance_sequence(lay)}
