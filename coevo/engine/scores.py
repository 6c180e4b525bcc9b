"""The registry of trial scores: what one trial is worth, by name.

``paper`` is Reynolds' survival with the style penalties (critter-model.md, "Score of one
trial"); ``coverage`` is the exploratory coverage the seed's Future Work asks for (the share
of the pinned coverage grid's cells a straight run could reach in the trial); ``paper_x_coverage``
is their product, which a critter maximises by surviving, turning little, and going places
(circling in place survives but covers a dozen cells). Each takes a
:class:`~coevo.engine.batch.BatchResult` and returns the score of each of its trials.
"""

from __future__ import annotations

import numpy as np

from coevo.engine.trial import STEP_LENGTH
from coevo.registry import Registry

SCORES: Registry = Registry("score")


@SCORES.register("paper")
def score_paper(res) -> np.ndarray:
    """Steps survived over the step limit, times the excess and unbalance penalties."""
    return res.score


@SCORES.register("coverage")
def score_coverage(res, cell: float = 1.0) -> np.ndarray:
    """``(cells - 1) / (step_limit * 0.5 / cell)``, capped at 1: 1 for a straight run that
    survives the whole trial (it enters a new cell every ``cell / 0.5`` steps), about 0.07
    for a circler at the turn limit; 0 for a critter that never leaves its first cell."""
    if res.step_limit == 0:
        return np.zeros(np.shape(res.steps))
    reach = res.step_limit * STEP_LENGTH / cell
    return np.minimum(1.0, (np.asarray(res.cells) - 1) / reach)


@SCORES.register("paper_x_coverage")
def score_paper_x_coverage(res, cell: float = 1.0) -> np.ndarray:
    """The product of the two: surviving in style, and exploring."""
    return score_paper(res) * score_coverage(res, cell)


def check_score(name: str, cell: float) -> None:
    """ValueError unless ``name`` is a registered score and ``cell`` a positive length."""
    if name not in SCORES:
        raise ValueError(f"score: unknown score {name!r}; known: {', '.join(SCORES.names())}")
    if not cell > 0:
        raise ValueError(f"cell must be positive, got {cell}")


def score_of(name: str, res, cell: float = 1.0) -> np.ndarray:
    """Score ``res`` by the registered score ``name`` (``cell``: the coverage grid's cell)."""
    fn = SCORES[name]
    return fn(res) if name == "paper" else fn(res, cell)
