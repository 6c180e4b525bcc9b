"""A steady-state pool of unique individuals, generic over the genome.

Uniqueness is by a canonical key (a program's printed form, the bytes of a layout's canonical
segments).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

import numpy as np

G = TypeVar("G")


class Pool(Generic[G]):
    """Fixed-size list of genomes with their keys, ids and fitness."""

    def __init__(self, key: Callable[[G], str]):
        self.key = key
        self.genomes: list[G] = []
        self.keys: list[str] = []
        self.ids: list[int] = []
        # fitness lives in one growing array, so that selection reads it without a copy
        self._fitness = np.empty(16, dtype=np.float64)
        self._view: np.ndarray | None = None
        self._index: set[str] = set()
        #: slots added or replaced since a mirror of the genomes (a flat program store)
        #: last read them; the mirror clears it
        self.changed: set[int] = set()

    def __len__(self) -> int:
        return len(self.genomes)

    def __contains__(self, key: str) -> bool:
        return key in self._index

    @property
    def fitness(self) -> np.ndarray:
        """The members' fitness by slot: a read-only *view* that follows later changes
        (copy it to keep a snapshot)."""
        n = len(self.genomes)
        view = self._view
        if view is None or view.shape[0] != n or view.base is not self._fitness:
            view = self._view = self._fitness[:n]
            view.flags.writeable = False
        return view

    def add(self, genome: G, ident: int, fitness: float, key: str | None = None) -> None:
        k = self.key(genome) if key is None else key
        if k in self._index:
            raise ValueError(f"duplicate individual {k!r}")
        n = len(self.genomes)
        if n == self._fitness.shape[0]:
            self._fitness = np.concatenate([self._fitness, np.empty(n, dtype=np.float64)])
        self._fitness[n] = float(fitness)
        self.genomes.append(genome)
        self.keys.append(k)
        self.ids.append(ident)
        self._index.add(k)
        self.changed.add(n)

    def replace(self, slot: int, genome: G, ident: int, fitness: float,
                key: str | None = None) -> None:
        k = self.key(genome) if key is None else key
        if k in self._index and self.keys[slot] != k:
            raise ValueError(f"duplicate individual {k!r}")
        self._index.discard(self.keys[slot])
        self.genomes[slot], self.keys[slot], self.ids[slot] = genome, k, ident
        self._fitness[slot] = float(fitness)
        self._index.add(k)
        self.changed.add(slot)

    def replace_many(self, slots: list[int], genomes: list[G], idents: list[int],
                     fitness: list[float], keys: list[str]) -> None:
        """Put ``genomes[i]`` in ``slots[i]`` (distinct slots), all at once: the pool that
        replacing them one after another leaves, whatever their order, so a newcomer may
        take the key of a member that another one replaces."""
        for s in slots:
            self._index.discard(self.keys[s])
        for s, g, i, f, k in zip(slots, genomes, idents, fitness, keys, strict=True):
            if k in self._index:
                raise ValueError(f"duplicate individual {k!r}")
            self.genomes[s], self.keys[s], self.ids[s] = g, k, i
            self._fitness[s] = float(f)
            self._index.add(k)
            self.changed.add(s)

    def set_fitness(self, slot: int, fitness: float) -> None:
        self._fitness[slot] = float(fitness)

    def set_fitness_many(self, slots: np.ndarray, fitness: np.ndarray) -> None:
        """``set_fitness(slots[i], fitness[i])`` for every ``i`` (distinct slots)."""
        self._fitness[np.asarray(slots, dtype=np.int64)] = np.asarray(fitness, np.float64)

    def best(self) -> int:
        """Slot of the fittest (the earliest-born among equals)."""
        f = self.fitness
        top = np.flatnonzero(f == f.max())
        return int(top[np.argmin(np.asarray(self.ids)[top])])
