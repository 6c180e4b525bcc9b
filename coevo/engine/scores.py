"""The registry of trial scores: what one trial is worth, by name.

``paper`` is Reynolds' survival with the style penalties (docs/model.md, "Score of one
trial"); ``coverage`` is the exploratory coverage the seed's Future Work asks for (the share
of the pinned coverage grid's cells a straight run could reach in the trial); ``paper_x_coverage``
is their product, which a critter maximises by surviving, turning little, and going places
(circling in place survives but covers a dozen cells). Each takes a
:class:`~coevo.engine.batch.BatchResult` and returns the score of each of its trials.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.engine.trial import STEP_LENGTH, paper_score
from coevo.registry import RuleRegistry

#: name -> rule ``(BatchResult, cell) -> scores``; each built-in score carries the code of its
#: branch in :func:`_score_pairs`
SCORES = RuleRegistry("score")
CODE_PAPER, CODE_COVERAGE, CODE_PAPER_X_COVERAGE = 0, 1, 2


@SCORES.register("paper", code=CODE_PAPER)
def score_paper(res, cell: float = 1.0) -> np.ndarray:
    """Steps survived over the step limit, times the excess and unbalance penalties."""
    return res.score


@SCORES.register("coverage", code=CODE_COVERAGE)
def score_coverage(res, cell: float = 1.0) -> np.ndarray:
    """``(cells - 1) / (step_limit * 0.5 / cell)``, capped at 1: 1 for a straight run that
    survives the whole trial (it enters a new cell every ``cell / 0.5`` steps), about 0.07
    for a circler at the turn limit; 0 for a critter that never leaves its first cell."""
    if res.step_limit == 0:
        return np.zeros(np.shape(res.steps))
    reach = res.step_limit * STEP_LENGTH / cell
    return np.minimum(1.0, (np.asarray(res.cells) - 1) / reach)


@SCORES.register("paper_x_coverage", code=CODE_PAPER_X_COVERAGE)
def score_paper_x_coverage(res, cell: float = 1.0) -> np.ndarray:
    """The product of the two: surviving in style, and exploring."""
    return score_paper(res) * score_coverage(res, cell)


def check_score(name: str, cell: float) -> None:
    """ValueError unless ``name`` is a registered score and ``cell`` a positive length."""
    if name not in SCORES:
        raise ValueError(f"score: unknown score {name!r}; known: {', '.join(SCORES.names())}")
    if not cell > 0:
        raise ValueError(f"cell must be positive, got {cell}")


@nb.njit(cache=True, nogil=True)
def _score_pairs(steps, sum_abs_turn, sum_turn, cells, step_limit, reach, code, virulence,
                 out):
    """``out[:, 0]``: the score ``code`` of each trial, by the numpy formulas' operations
    in their order (:func:`coevo.engine.trial.paper_score`, :func:`score_coverage`);
    ``out[:, 1]``: what its layout gains (``coevolution.encounters.layout_score``)."""
    for i in range(steps.shape[0]):
        paper = 0.0
        if code != CODE_COVERAGE:
            paper = paper_score(steps[i], step_limit, sum_abs_turn[i], sum_turn[i])
        cover = 0.0
        if code != CODE_PAPER and step_limit != 0:
            v = (cells[i] - 1) / reach
            cover = 1.0 if v > 1.0 else v
        s = paper if code == CODE_PAPER else cover if code == CODE_COVERAGE else paper * cover
        x = 1.0 - s
        out[i, 0] = s
        out[i, 1] = x if virulence >= 1.0 else \
            2.0 * x / virulence - (x * x) / (virulence * virulence)
    return out


def score_pairs(name: str, res, cell: float, virulence: float) -> np.ndarray:
    """``(n, 2)``: the score ``name`` of each trial of ``res`` and what its layout gains
    (``1 - s``, or at ``virulence < 1`` Cartlidge and Bullock's curve): for a built-in
    score with a ``code``, one compiled call giving the numpy path's bits (tested)."""
    code = SCORES[name].code
    steps = np.ascontiguousarray(res.steps, dtype=np.int64)
    reach = res.step_limit * STEP_LENGTH / cell if res.step_limit else 1.0
    return _score_pairs(steps, np.ascontiguousarray(res.sum_abs_turn, dtype=np.float64),
                        np.ascontiguousarray(res.sum_turn, dtype=np.float64),
                        np.ascontiguousarray(res.cells, dtype=np.int64), int(res.step_limit),
                        float(reach), code, float(virulence),
                        np.empty((steps.shape[0], 2), np.float64))


def score_of(name: str, res, cell: float = 1.0) -> np.ndarray:
    """Score ``res`` by the registered score ``name`` (``cell``: the coverage grid's cell)."""
    return SCORES[name](res, cell)
