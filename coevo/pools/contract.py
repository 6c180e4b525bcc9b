"""The pool contract of the driver: ask for genomes to evaluate, tell their results.

A driver (:mod:`coevo.driver`) knows nothing of a pool's genome or rules: it asks a pool for
``n`` newborns (:meth:`AskTellPool.ask`), has an evaluator score them (against fixed cases,
or against opponents drawn from other pools), and tells the pool what they scored and whom
they met (:meth:`AskTellPool.tell`); the pool decides which newborns it admits and whom they
replace. A pool's whole state is one :class:`PoolState` (its codec:
:mod:`coevo.runs.checkpoint`). A new pool
(a novelty archive, a MAP-Elites grid, a curriculum) is a class with these methods; see
``docs/driver.md``.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np


@dataclass
class Asked:
    """Newborns a pool asks to have evaluated: their ids, genomes and parents' ids
    ``(n, 2)``, and the offspring it rejected on the way (by reason)."""

    ids: list[int]
    genomes: list
    parents: np.ndarray
    rejections: Counter = field(default_factory=Counter)

    def __len__(self) -> int:
        return len(self.ids)


@dataclass
class Told:
    """What the evaluation of :class:`Asked` newborns gave: newborn ``i`` met the opponents
    ``opponents[i]`` (their record keys, see ``docs/driver.md``; fixed cases: the case
    indices) and scored
    ``scores[i]`` against them (``(n, k)`` arrays, ``k`` encounters each); ``survived[i, j]``
    whether the host of that encounter ran to the step limit (what an admission rule such
    as the minimal criterion reads)."""

    opponents: np.ndarray
    scores: np.ndarray
    survived: np.ndarray
    #: what else the evaluator measured, for the pool's own rows (fixed cases: the trials)
    detail: object = None


@dataclass
class PoolState:
    """Everything a pool of encounters needs to continue exactly: its members (genomes in
    the species' encoded form, ids, fitness), their records of encounters as flat arrays
    ``(lengths, opponents, scores)`` or, once decoded, as lists of ``(opponent, score)``,
    its hall of fame, and its counters. A snapshot: nothing in it changes as the run goes
    on (the pool gives copies). Its codec is :mod:`coevo.runs.checkpoint`."""

    genomes: list
    ids: list[int]
    fitness: np.ndarray | list[float]
    records: tuple | list  # (lengths, opponents, scores) arrays, or decoded lists
    hof: list[dict] = field(default_factory=list)  # epoch, id, fitness
    hof_genomes: list = field(default_factory=list)
    next_id: int = 0
    births: int = 0
    #: the pool's own state beyond its members (a novelty archive, a MAP-Elites grid's
    #: cells): names to arrays, numbers or lists (the codec packs arrays exactly)
    extra: dict = field(default_factory=dict)


@runtime_checkable
class AskTellPool(Protocol):
    """One named pool of a run. ``role`` is the side it plays in an encounter (``host``:
    it runs; ``parasite``: it is run on); ``name`` names it in every table."""

    name: str
    role: str

    def ask(self, n: int) -> Asked:
        """``n`` newborns to evaluate (none is in the pool yet)."""

    def state(self) -> PoolState:
        """A snapshot of the pool (copies)."""

    def load(self, state: PoolState) -> None:
        """Continue from ``state``."""

    def tell(self, asked: Asked, told: Told) -> tuple[list[int], np.ndarray]:
        """Admit and insert the newborns of ``asked`` given their results; returns, newborn
        by newborn, the id each replaced (-1: none, or not admitted) and its fitness (the
        aggregate of its own scores). Rejections at admission are added to
        ``asked.rejections``."""
