"""Selection of parents and of the individual to replace, by name.

Each rule takes the pool's fitness array and an explicit RNG and returns an index.
Tournaments draw with replacement; ties go to the earliest draw. Each rule carries the code
of its compiled twin in :mod:`coevo.pools.kernels` (same draws, tested).
"""

from __future__ import annotations

import numpy as np

from coevo.pools import kernels
from coevo.registry import RuleRegistry

SELECTION = RuleRegistry("selection rule")
REPLACEMENT = RuleRegistry("replacement rule")


@SELECTION.register("tournament", code=kernels.SELECT_TOURNAMENT)
def tournament(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    """The fittest of ``size`` individuals drawn uniformly."""
    draws = rng.integers(len(fitness), size=size)
    return int(draws[np.argmax(fitness[draws])])


@SELECTION.register("random", code=kernels.SELECT_RANDOM)
def select_random(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    return int(rng.integers(len(fitness)))


@REPLACEMENT.register("inverse_tournament", code=kernels.REPLACE_INVERSE_TOURNAMENT)
def inverse_tournament(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    """The least fit of ``size`` individuals drawn uniformly."""
    draws = rng.integers(len(fitness), size=size)
    return int(draws[np.argmin(fitness[draws])])


@REPLACEMENT.register("worst", code=kernels.REPLACE_WORST)
def replace_worst(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    """The least fit of the pool (the earliest, among equals)."""
    return int(np.argmin(fitness))


@REPLACEMENT.register("random", code=kernels.REPLACE_RANDOM)
def replace_random(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    return int(rng.integers(len(fitness)))
