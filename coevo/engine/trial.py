"""The score of one trial (docs/model.md, "Score of one trial") and its record.

Glossary, used everywhere in the project: a trial's value is its ``score``; ``fitness`` is an
aggregate of scores; ``steps`` are the steps survived; ``step_limit`` is the length of a
trial (300 in the paper); ``critter_steps`` counts the work done (steps simulated).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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


def penalties(steps, sum_abs_turn, sum_turn) -> tuple[np.ndarray, np.ndarray]:
    """``(excess_penalty, unbalance_penalty)`` of trials that survived ``steps`` steps
    (scalars or arrays of one shape).

    1.0 for a critter that never turns, 0.5 for one at the legal maximum every step; both
    are 1 when no step survived. The one formula of the project: :class:`Trial` and
    :class:`~coevo.engine.batch.BatchResult` both call it.
    """
    n = np.asarray(steps)
    full = n * TURN_LIMIT
    with np.errstate(divide="ignore", invalid="ignore"):
        excess = 1.0 - 0.5 * np.minimum(1.0, np.asarray(sum_abs_turn) / full)
        unbalance = 1.0 - 0.5 * np.minimum(1.0, np.abs(sum_turn) / full)
    return np.where(n == 0, 1.0, excess), np.where(n == 0, 1.0, unbalance)


def trial_score(steps, step_limit: int, sum_abs_turn, sum_turn) -> np.ndarray:
    """The paper's score, ``raw * excess_penalty * unbalance_penalty`` with ``raw = steps /
    step_limit`` (its circumnavigator: 1.0, 0.69 and 0.93 give 0.64); 0 when
    ``step_limit`` is 0."""
    excess, unbalance = penalties(steps, sum_abs_turn, sum_turn)
    raw = np.asarray(steps) / step_limit if step_limit else np.zeros_like(excess)
    return raw * excess * unbalance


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
        return float(penalties(self.steps, self.sum_abs_turn, self.sum_turn)[0])

    @property
    def unbalance_penalty(self) -> float:
        return float(penalties(self.steps, self.sum_abs_turn, self.sum_turn)[1])

    @property
    def score(self) -> float:
        return float(trial_score(self.steps, self.step_limit, self.sum_abs_turn, self.sum_turn))
