"""Progress in an arms race, read from a run folder's champions alone.

Every epoch's champion critter meets every epoch's champion layout on the run's starts, by
the run's own rules (its step limit, its score and coverage cell, its virulence: read from
the run's configuration); ``score`` is the critter's score of one trial, ``layout_score``
what the layout gains from that trial, and ``M[i, j]`` the critter champion of epoch ``i``
against the layout champion of epoch ``j``, averaged over the starts (``L[j, i]`` likewise,
of the layout scores: the mean of the layout's gains, not the gain of a mean). From them:

* **CIAO** (Cliff and Miller 1995, "current individual against ancestral opponents"): the
  critter side is ``M[i, j]`` for ``j <= i``; the layout side is ``L[j, i]`` for ``i <= j``.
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

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from coevo.analysis.coplots import champion_files
from coevo.coevolution.encounters import layout_score
from coevo.engine.batch import simulate_batch
from coevo.engine.scores import score_of
from coevo.engine.trial import CAUSES, CELL, STEP_LIMIT
from coevo.runs.config import ConfigError
from coevo.runs.folder import CHAMPION_NAMES, RunFolder
from coevo.runs.replay import read_program
from coevo.world.course import course as load_course_file

CACHE = "champion_encounters.parquet"


@dataclass(frozen=True)
class Rules:
    """The rules of a run that decide what a champions' meeting is worth."""

    step_limit: int = STEP_LIMIT
    score: str = "paper"
    cell: float = CELL
    virulence: float = 1.0

    @classmethod
    def of_run(cls, run_dir: str | Path) -> Rules:
        """The rules in a run folder's configuration."""
        from coevo.runs.kinds import folder_run

        _, cfg = folder_run(RunFolder(run_dir))
        return cls(int(cfg.step_limit), str(cfg.score), float(cfg.cell),
                   float(cfg.virulence))


def champion_encounters(critters: dict[int, object], layouts: dict[int, object],
                        rules: Rules | None = None) -> pd.DataFrame:
    """Every critter champion against every layout champion from each of the layout's
    starts, in one batch, by ``rules`` (default: the paper's score, 300 steps, zero-sum): a
    tidy frame ``critter_epoch, layout_epoch, start, score, layout_score, steps, cause``.
    ``critters`` maps epoch to Program, ``layouts`` epoch to Course."""
    rules = rules or Rules()
    c_epochs, l_epochs = sorted(critters), sorted(layouts)
    cases, where = [], []
    for j in l_epochs:
        lay = layouts[j]
        for k, s in enumerate(lay.starts):
            cases.append((lay, tuple(map(float, s))))
            where.append((j, k))
    res = simulate_batch([critters[i] for i in c_epochs], cases, step_limit=rules.step_limit,
                         cell=rules.cell)
    score = np.asarray(score_of(rules.score, res, rules.cell), dtype=np.float64).ravel()
    rows = {"critter_epoch": np.repeat(c_epochs, len(cases)).astype(np.int64),
            "layout_epoch": np.tile([w[0] for w in where], len(c_epochs)).astype(np.int64),
            "start": np.tile([w[1] for w in where], len(c_epochs)).astype(np.int64),
            "score": score, "layout_score": layout_score(score, rules.virulence),
            "steps": res.steps.ravel().astype(np.int64),
            "cause": np.asarray(CAUSES, dtype=object)[res.cause.ravel()]}
    return pd.DataFrame(rows)


def read_champions(run_dir: str | Path) -> tuple[dict[int, object], dict[int, object]]:
    """``({epoch: Program}, {epoch: Course})`` of every epoch with both champion files."""
    files = champion_files(run_dir)
    if not files:
        raise ConfigError(f"{run_dir}: no champions ({CHAMPION_NAMES})")
    return ({e: read_program(c) for e, (c, _) in files.items()},
            {e: load_course_file(lay) for e, (_, lay) in files.items()})


def _cache_key(run_dir: str | Path, rules: Rules) -> str:
    """A digest of what the cached meetings were computed from: the champion files' names
    and bytes and the rules."""
    h = hashlib.sha256(json.dumps(asdict(rules), sort_keys=True).encode())
    for epoch, pair in sorted(champion_files(run_dir).items()):
        for f in pair:
            h.update(f"{epoch}:{Path(f).name}\0".encode())
            h.update(Path(f).read_bytes())
    return h.hexdigest()


def run_champion_encounters(run_dir: str | Path, cache: bool = True,
                            rules: Rules | None = None) -> pd.DataFrame:
    """:func:`champion_encounters` of a run folder by the run's own rules (or ``rules``),
    cached in ``analysis/`` under a key of the champion files and the rules (recomputed
    when either changed)."""
    from coevo.runs.io import write_parquet, write_text

    rules = rules or Rules.of_run(run_dir)
    critters, layouts = read_champions(run_dir)
    path = RunFolder(run_dir).analysis / CACHE
    key_path = path.with_suffix(".key")
    key = _cache_key(run_dir, rules)
    if cache and path.is_file() and key_path.is_file() and key_path.read_text() == key:
        return pd.read_parquet(path)
    df = champion_encounters(critters, layouts, rules)
    if cache:
        write_parquet(path, df)
        write_text(key_path, key)
    return df


def score_matrix(encounters: pd.DataFrame) -> pd.DataFrame:
    """``M``: rows critter epoch, columns layout epoch, the critter's mean score over the
    starts."""
    return encounters.pivot_table(index="critter_epoch", columns="layout_epoch",
                                  values="score", aggfunc="mean").sort_index(axis=0) \
        .sort_index(axis=1)


def layout_matrix(encounters: pd.DataFrame) -> pd.DataFrame:
    """``L``: rows layout epoch, columns critter epoch, the layout's score of each trial
    (``1 - s``, or the reduced-virulence curve of it) averaged over the starts, as the
    critter's was: the mean of the layout's gains, which differs from the gain of the mean
    score under reduced virulence (the curve is not linear)."""
    return encounters.pivot_table(index="layout_epoch", columns="critter_epoch",
                                  values="layout_score", aggfunc="mean").sort_index(axis=0) \
        .sort_index(axis=1)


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


def arms_race(encounters: pd.DataFrame) -> dict[str, object]:
    """Everything the analysis draws, from the champion encounters: both sides' CIAO
    matrices, master tournament curves and dominance sequences."""
    m = score_matrix(encounters)
    lay = layout_matrix(encounters)
    return {"critter_matrix": m, "layout_matrix": lay,
            "critter_ciao": ciao(m), "layout_ciao": ciao(lay),
            "critter_master": master_tournament(m), "layout_master": master_tournament(lay),
            "critter_dominance": dominance_sequence(m),
            "layout_dominance": dominance_sequence(lay)}
