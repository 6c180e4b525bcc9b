"""Novelty search and MAP-Elites pools (:mod:`coevo.critters.diversity`) behind the ask/tell
contract, for the driver of one pool on fixed cases (docs/diversity.md).

:class:`DiversePool` is :class:`~coevo.driver.fixed.GPPool` with the diversity GP's own
rules: ``ask`` breeds by the GP's ``ask`` (parents on the selection value, or drawn from the
archive's elites), ``tell`` inserts by its ``tell`` (novelty, the archive's rule and the
replacement; or the offer to the archive), reading the descriptors that the GP's evaluation
kept (:attr:`~coevo.critters.diversity.NoveltyGP.last_descriptors`: the evaluator calls
``gp.evaluate`` just before). Batch by batch (:meth:`SinglePool.run_batch`) and many births
at once (:meth:`SinglePool.run_many`, the GP's ``step``) give the same births.
"""

from __future__ import annotations

import numpy as np

from coevo.critters.gp import Births, SteadyStateGP
from coevo.driver.fixed import FixedCases, GPPool, SinglePool
from coevo.pools.aggregators import AGGREGATORS, aggregate_rows
from coevo.pools.contract import Asked, Told


class DiversePool(GPPool):
    """A :class:`~coevo.critters.diversity.NoveltyGP` or
    :class:`~coevo.critters.diversity.MapElitesGP` as a pool of the driver."""

    def __init__(self, gp: SteadyStateGP, name: str | None = None):
        super().__init__(gp, name)
        self.aggregate = AGGREGATORS[gp.cfg.aggregate]
        self._told: Births | None = None

    def ask(self, n: int) -> Asked:
        gp = self.gp
        kids, parents = gp.ask(n)
        return Asked(list(range(gp.born, gp.born + n)), kids, parents)

    def tell(self, asked: Asked, told: Told) -> tuple[list[int], np.ndarray]:
        """The GP's ``tell`` on the newborns' scores, trials (``told.detail``) and the
        descriptors its evaluation kept."""
        gp = self.gp
        fit = aggregate_rows(self.aggregate, told.scores)
        self._told = gp.tell(asked.genomes, asked.parents, told.detail, told.scores, fit,
                             gp.last_descriptors)
        return self._told.replaced.tolist(), fit

    def births(self, asked: Asked, told: Told, replaced: list[int],
               fit: np.ndarray) -> Births:
        """The batch as the GP's ``tell`` logged it (``inserted``: entered the pool or
        the archive's grid)."""
        return self._told

    def run_many(self, limit: int | None = None) -> Births:
        """One batch of the GP's own (``step``: ask, evaluate, tell, the same births)."""
        return self.gp.step(limit)


def diverse_pool(gp: SteadyStateGP) -> SinglePool:
    """The driver of one diversity pool on the GP's fitness cases."""
    return SinglePool(DiversePool(gp), FixedCases(gp))
