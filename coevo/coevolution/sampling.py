"""How a newborn's opponents are drawn from the other pool, by name.

A rule takes the opponent pool's fitness, the size of its hall of fame and an RNG, and
returns one opponent: ``("pool", slot)`` or ``("hof", index)``. A configured ``sampling``
string names one rule or a mix, ``"uniform:0.8,hall_of_fame:0.2"``, each draw choosing its
rule by those weights.
"""

from __future__ import annotations

import numpy as np

from coevo.fastrng import pointers
from coevo.pools import kernels
from coevo.registry import RuleRegistry

SAMPLING = RuleRegistry("sampling rule")


@SAMPLING.register("uniform", code=kernels.SAMPLE_UNIFORM)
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


@SAMPLING.register("buffer")
def sample_buffer(rng: np.random.Generator, fitness: np.ndarray, hof_size: int,
                  size: int) -> tuple[str, int]:
    """A replay buffer's draw (Jiang et al.'s prioritised level replay, ACCEL): uniform over
    the ``size`` fittest opponents (the buffer; ties to the lower slot). Mixed with
    ``uniform`` it replays the buffer at the mix's weight: ``"buffer:0.5,uniform:0.5"``.
    Over layouts whose aggregate is ``regret`` the buffer holds the high-regret ones."""
    n = len(fitness)
    top = np.argsort(-np.asarray(fitness), kind="stable")[:min(size, n)]
    return "pool", int(top[int(rng.integers(len(top)))])


#: Rosin and Belew's shared sampling chooses a batch's whole opponent set from the recorded
#: scores (:func:`shared_sample`), so it is named here but not a per-draw rule.
SHARED = "shared"


def parse_sampling(spec: str) -> tuple[tuple[str, ...], np.ndarray]:
    """``"uniform:0.8,hall_of_fame:0.2"`` -> (names, normalised weights); ValueError if bad."""
    if spec.strip() == SHARED:
        return (SHARED,), np.ones(1)
    names, weights = [], []
    for part in spec.split(","):
        part = part.strip()
        if not part:
            raise ValueError(f"sampling {spec!r}: empty rule")
        name, _, w = part.partition(":")
        name = name.strip()
        if name not in SAMPLING:
            raise ValueError(f"sampling {spec!r}: unknown sampling rule {name!r}; known: "
                             f"{', '.join(SAMPLING.names())}, or {SHARED!r} alone")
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


def shared_sample(rng: np.random.Generator, defeated: list[set[int]], alive: set[int],
                  k: int) -> list[int]:
    """Rosin and Belew's (1997) shared sampling: ``k`` opponents (indices into
    ``defeated``) chosen greedily, each time the one whose victories are worth most, a
    victory over member ``i`` being worth ``1 / (1 + c_i)`` where ``c_i`` counts the
    opponents already chosen that defeated ``i``: the sample covers as many members as it
    can, members that few opponents defeat weighing more. ``defeated[j]`` holds the ids of
    the members that opponent ``j`` defeated; only ``alive`` members count. Ties go to a
    random order drawn once."""
    order = rng.permutation(len(defeated))
    count: dict[int, int] = {}
    chosen: list[int] = []
    left = list(order)
    for _ in range(min(k, len(left))):
        best, best_value = -1, -1.0
        for pos, j in enumerate(left):
            value = sum(1.0 / (1 + count.get(i, 0)) for i in defeated[j] if i in alive)
            if value > best_value:
                best, best_value = pos, value
        j = left.pop(best)
        chosen.append(int(j))
        for i in defeated[j]:
            count[i] = count.get(i, 0) + 1
    while len(chosen) < k:  # fewer opponents than k: repeat from the start
        chosen.append(chosen[len(chosen) % max(1, len(order))])
    return chosen


class Sampler:
    """Draws ``k`` opponents per newborn by a (mixed) rule; distinct pool members where the
    pool has enough of them."""

    def __init__(self, spec: str, size: int):
        self.names, self.weights = parse_sampling(spec)
        self.shared = self.names == (SHARED,)
        self.rules = [] if self.shared else [SAMPLING[n] for n in self.names]
        # one rule, whose compiled twin draws whole rows (kernels.uniform_rows: uniform)
        self._compiled = (len(self.rules) == 1
                          and self.rules[0].code == kernels.SAMPLE_UNIFORM)
        self.size = size

    def draw_slots(self, rng: np.random.Generator, fitness: np.ndarray, k: int,
                   rows: int) -> np.ndarray | None:
        """:meth:`draw_rows` as an ``(rows, k)`` array of pool slots, for one rule with a
        compiled twin (the same draws); None otherwise (nothing drawn)."""
        if self._compiled and len(fitness):
            return kernels.uniform_rows_at(pointers(rng), len(fitness), k, rows)
        return None

    def draw_rows(self, rng: np.random.Generator, fitness: np.ndarray, hof_size: int,
                  k: int, rows: int) -> list[list[tuple[str, int]]]:
        """``rows`` calls of :meth:`draw`, one after another; the ``uniform`` rule alone in
        one compiled call (``kernels.uniform_rows``: the same draws)."""
        if self._compiled and len(fitness):
            picks = kernels.uniform_rows_at(pointers(rng), len(fitness), k, rows).tolist()
            return [[("pool", j) for j in row] for row in picks]
        return [self.draw(rng, fitness, hof_size, k) for _ in range(rows)]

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
