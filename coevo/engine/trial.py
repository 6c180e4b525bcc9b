"""The score of one trial (critter-model.md, "Score of one trial") and its record."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Trial constants of the model (critter-model.md).
STEPS = 300
STEP_LENGTH = 0.5
RADIUS = 0.5
TURN_LIMIT = 0.05
WHIPLASH = 0.075
FOG = 15.0
#: Default side of the coverage cells (coevolution.md, "Exploratory coverage"), body lengths.
CELL = 1.0

#: Cause codes, as the engines return them.
SURVIVED, COLLISION, WHIPLASH_DEATH, ERROR = 0, 1, 2, 3
CAUSES: tuple[str, ...] = ("survived", "collision", "whiplash", "error")


def penalties(n: int, sum_abs_turn: float, sum_turn: float) -> tuple[float, float]:
    """``(excess_penalty, unbalance_penalty)`` of a trial that survived ``n`` steps.

    1.0 for a critter that never turns, 0.5 for one at the legal maximum every step; both
    are 1 when no step survived.
    """
    if n == 0:
        return 1.0, 1.0
    full = n * TURN_LIMIT
    excess = 1.0 - 0.5 * min(1.0, sum_abs_turn / full)
    unbalance = 1.0 - 0.5 * min(1.0, abs(sum_turn) / full)
    return excess, unbalance


def fitness(raw: float, excess_penalty: float, unbalance_penalty: float) -> float:
    """``raw * excess_penalty * unbalance_penalty`` (the paper's circumnavigator: 1.0, 0.69
    and 0.93 give 0.64)."""
    return raw * excess_penalty * unbalance_penalty


@dataclass(frozen=True, eq=False)
class Trial:
    """One critter's run on one course from one start.

    ``trail`` is ``(steps + 1, 3)``: the start pose, then the pose after each survived step.
    ``sum_abs_turn`` and ``sum_turn`` are over the survived steps' net turns (revolutions).
    ``cells`` is the number of distinct coverage cells among the trail's poses, start
    included (coevolution.md, "Exploratory coverage"; the engines say where the grid lies).
    """

    steps: int
    cause: str
    trail: np.ndarray
    sum_abs_turn: float
    sum_turn: float
    left: int
    right: int
    max_steps: int = STEPS
    cells: int = 0

    @property
    def raw(self) -> float:
        return self.steps / self.max_steps

    @property
    def excess_penalty(self) -> float:
        return penalties(self.steps, self.sum_abs_turn, self.sum_turn)[0]

    @property
    def unbalance_penalty(self) -> float:
        return penalties(self.steps, self.sum_abs_turn, self.sum_turn)[1]

    @property
    def fitness(self) -> float:
        return fitness(self.raw, self.excess_penalty, self.unbalance_penalty)

    def summary(self) -> dict:
        return {"steps": self.steps, "cause": self.cause, "raw": self.raw,
                "excess_penalty": self.excess_penalty,
                "unbalance_penalty": self.unbalance_penalty, "fitness": self.fitness,
                "left": self.left, "right": self.right}
