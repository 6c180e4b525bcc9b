"""How a newborn's opponents are drawn from the other pool, by name.

A rule takes the opponent pool's fitness, the size of its hall of fame and an RNG, and
returns one opponent: ``("pool", slot)`` or ``("hof", index)``. A configured ``sampling``
string names one rule or a mix, ``"uniform:0.8,hall_of_fame:0.2"``, each draw choosing its
rule by those weights.
"""

from __future__ import annotations

import numpy as np

from coevo.pools.registry import Registry

SAMPLING: Registry = Registry("sampling rule")


@SAMPLING.register("uniform")
def sample_uniform(rng: np.random.Generator, fitness: np.ndarray, hof_size: int,
                   size: int) -> tuple[str, int]:
    return "pool", int(rng.integers(len(fitness)))


@SAMPLING.register("tournament")
def sample_tournament(rng: np.random.Generator, fitness: np.ndarray, hof_size: int,
                      size: int) -> tuple[str, int]:
    """Fitness-biased: the fittest of ``size`` opponents drawn uniformly."""
    draws = rng.integers(len(fitness), size=size)
    return "pool", int(draws[np.argmax(fitness[draws])])


@SAMPLING.register("hall_of_fame")
def sample_hall_of_fame(rng: np.random.Generator, fitness: np.ndarray, hof_size: int,
                        size: int) -> tuple[str, int]:
    """A past champion of the other pool (uniform over its hall of fame; the pool itself
    while the hall is still empty)."""
    if hof_size == 0:
        return sample_uniform(rng, fitness, hof_size, size)
    return "hof", int(rng.integers(hof_size))


def parse_sampling(spec: str) -> tuple[tuple[str, ...], np.ndarray]:
    """``"uniform:0.8,hall_of_fame:0.2"`` -> (names, normalised weights); ValueError if bad."""
    names, weights = [], []
    for part in spec.split(","):
        part = part.strip()
        if not part:
            raise ValueError(f"sampling {spec!r}: empty rule")
        name, _, w = part.partition(":")
        name = name.strip()
        if name not in SAMPLING:
            raise ValueError(f"sampling {spec!r}: unknown sampling rule {name!r}; known: "
                             f"{', '.join(SAMPLING.names())}")
        try:
            weight = float(w) if w else 1.0
        except ValueError:
            raise ValueError(f"sampling {spec!r}: weight {w!r} is not a number") from None
        if not weight > 0:
            raise ValueError(f"sampling {spec!r}: weights must be positive")
        names.append(name)
        weights.append(weight)
    wts = np.asarray(weights)
    return tuple(names), wts / wts.sum()


class Sampler:
    """Draws ``k`` opponents per newborn by a (mixed) rule; distinct pool members where the
    pool has enough of them."""

    def __init__(self, spec: str, size: int):
        self.names, self.weights = parse_sampling(spec)
        self.rules = [SAMPLING[n] for n in self.names]
        self.size = size

    def draw(self, rng: np.random.Generator, fitness: np.ndarray, hof_size: int,
             k: int) -> list[tuple[str, int]]:
        out: list[tuple[str, int]] = []
        distinct = len(fitness) >= k
        redraws = 0
        while len(out) < k:
            r = 0 if len(self.rules) == 1 else int(rng.choice(len(self.rules), p=self.weights))
            pick = self.rules[r](rng, fitness, hof_size, self.size)
            if distinct and pick[0] == "pool" and pick in out and redraws < 100 * k:
                redraws += 1  # a strongly biased rule may keep choosing one opponent
                continue
            out.append(pick)
        return out
