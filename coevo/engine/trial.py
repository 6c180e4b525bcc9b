"""The score of one trial (docs/model.md, "Score of one trial") and its record.

Glossary, used everywhere in the project: a trial's value is its ``score``; ``fitness`` is an
aggregate of scores; ``steps`` are the steps survived; ``step_limit`` is the length of a
trial (300 in the paper); ``critter_steps`` counts the work done (steps simulated).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

_JIT = {"cache": True, "nogil": True}

#: Trial constants of the model (docs/model.md, "Units").
STEP_LIMIT = 300
STEP_LENGTH = 0.5
RADIUS = 0.5  # the critter is a disk of diameter 1 body length
TURN_LIMIT = 0.05
WHIPLASH = 0.075
FOG = 15.0
#: The endpoint rule's tolerance (body lengths): segments are closed, and a segment's end this
#: near a look ray's line (perpendicular distance) is on it, in both engines. It is far above
#: the rounding of a pose or a direction (~1e-14 at the coordinates the model uses) and far
#: below any distance the model resolves, so a ray that truly passes through an end is
#: decided the same way whatever the rounding (docs/model.md, "The endpoint rule").
END_TOLERANCE = 1e-10
#: The contact rule's tolerance: a collision is a centre nearer than ``RADIUS -
#: CONTACT_TOLERANCE`` to a segment, so that a critter that touches a wall at exactly its
#: radius (common on grid courses: a start 2 from a wall, four half-steps towards it) survives
#: in both engines, whichever way each one's distance formula rounds.
CONTACT_TOLERANCE = 1e-10
#: Default side of the coverage cells (docs/model.md, "Coverage and the other scores").
CELL = 1.0

#: Cause codes, as the engines return them.
SURVIVED, COLLISION, WHIPLASH_DEATH, ERROR = 0, 1, 2, 3
CAUSES: tuple[str, ...] = ("survived", "collision", "whiplash", "error")


@nb.njit(**_JIT)
def penalty(turn_total: float, steps: int) -> float:
    """A style penalty of a trial that survived ``steps`` steps: ``1 - 0.5 * min(1,
    |turn_total| / (steps * TURN_LIMIT))``, 1 where no step survived. With the sum of the
    steps' absolute net turns it is the excess penalty, with their signed sum the unbalance
    penalty: 1.0 for a critter that never turns, 0.5 for one at the legal maximum every
    step (one way, for the unbalance penalty)."""
    if steps == 0:
        return 1.0
    v = abs(turn_total) / (steps * TURN_LIMIT)
    return 1.0 - 0.5 * (1.0 if v > 1.0 else v)


@nb.njit(**_JIT)
def paper_score(steps: int, step_limit: int, sum_abs_turn: float, sum_turn: float) -> float:
    """The paper's score of one trial, ``raw * excess_penalty * unbalance_penalty`` with
    ``raw = steps / step_limit`` (its circumnavigator: 1.0, 0.69 and 0.93 give 0.64); 0 when
    ``step_limit`` is 0. The one definition of the project: every compiled path calls this
    function, and the array forms below loop over it."""
    raw = steps / step_limit if step_limit else 0.0
    return raw * penalty(sum_abs_turn, steps) * penalty(sum_turn, steps)


@nb.njit(**_JIT)
def paper_scores(steps, step_limit, sum_abs_turn, sum_turn, out):
    """:func:`paper_score` of each trial of 1-d arrays, into ``out``."""
    for i in range(steps.shape[0]):
        out[i] = paper_score(steps[i], step_limit, sum_abs_turn[i], sum_turn[i])
    return out


@nb.njit(**_JIT)
def _penalties(steps, sum_abs_turn, sum_turn, out):
    for i in range(steps.shape[0]):
        out[i, 0] = penalty(sum_abs_turn[i], steps[i])
        out[i, 1] = penalty(sum_turn[i], steps[i])
    return out


def _flat(steps, *sums):
    n = np.asarray(steps)
    # writable C arrays whatever came in: one signature of each scoring kernel
    return (n.shape, np.require(n.ravel(), np.int64, ["C", "W"]),
            *(np.require(np.broadcast_to(np.asarray(x, dtype=np.float64), n.shape).ravel(),
                         np.float64, ["C", "W"]) for x in sums))


def penalties(steps, sum_abs_turn, sum_turn) -> tuple[np.ndarray, np.ndarray]:
    """``(excess_penalty, unbalance_penalty)`` of trials that survived ``steps`` steps
    (scalars or arrays of one shape), by :func:`penalty`."""
    shape, n, sa, st = _flat(steps, sum_abs_turn, sum_turn)
    out = _penalties(n, sa, st, np.empty((n.shape[0], 2), np.float64))
    return out[:, 0].reshape(shape), out[:, 1].reshape(shape)


def trial_score(steps, step_limit: int, sum_abs_turn, sum_turn) -> np.ndarray:
    """:func:`paper_score` of trials (scalars or arrays of one shape)."""
    shape, n, sa, st = _flat(steps, sum_abs_turn, sum_turn)
    return paper_scores(n, int(step_limit), sa, st,
                        np.empty(n.shape[0], np.float64)).reshape(shape)


@dataclass(frozen=True, eq=False)
class Trial:
    """One critter's run on one course from one start.

    ``trail`` is ``(steps + 1, 3)``: the start pose, then the pose after each survived step.
    ``sum_abs_turn`` and ``sum_turn`` are over the survived steps' net turns (revolutions).
    ``cells`` is the number of distinct coverage cells among the trail's poses, start
    included (docs/model.md, "Coverage and the other scores").
    """

    steps: int
    cause: str
    trail: np.ndarray
    sum_abs_turn: float
    sum_turn: float
    left: int
    right: int
    step_limit: int = STEP_LIMIT
    cells: int = 0

    @property
    def raw(self) -> float:
        return self.steps / self.step_limit if self.step_limit else 0.0

    @property
    def excess_penalty(self) -> float:
        return penalty(float(self.sum_abs_turn), int(self.steps))

    @property
    def unbalance_penalty(self) -> float:
        return penalty(float(self.sum_turn), int(self.steps))

    @property
    def score(self) -> float:
        return paper_score(int(self.steps), int(self.step_limit), float(self.sum_abs_turn),
                           float(self.sum_turn))
