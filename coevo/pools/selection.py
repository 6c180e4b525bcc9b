"""Selection of parents and of the individual to replace, by name.

Each rule takes the pool's fitness array and an explicit RNG and returns an index.
Tournaments draw with replacement; ties go to the earliest draw.
"""

from __future__ import annotations

import numpy as np

from coevo.registry import Registry

SELECTION: Registry = Registry("selection rule")
REPLACEMENT: Registry = Registry("replacement rule")


@SELECTION.register("tournament")
def tournament(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    """The fittest of ``size`` individuals drawn uniformly."""
    draws = rng.integers(len(fitness), size=size)
    return int(draws[np.argmax(fitness[draws])])


@SELECTION.register("random")
def select_random(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    return int(rng.integers(len(fitness)))


@REPLACEMENT.register("inverse_tournament")
def inverse_tournament(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    """The least fit of ``size`` individuals drawn uniformly."""
    draws = rng.integers(len(fitness), size=size)
    return int(draws[np.argmin(fitness[draws])])


@REPLACEMENT.register("worst")
def replace_worst(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    """The least fit of the pool (the earliest, among equals)."""
    return int(np.argmin(fitness))


@REPLACEMENT.register("random")
def replace_random(rng: np.random.Generator, fitness: np.ndarray, size: int) -> int:
    return int(rng.integers(len(fitness)))
