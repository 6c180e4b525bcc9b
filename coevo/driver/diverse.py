"""Novelty search and MAP-Elites pools (:mod:`coevo.critters.diversity`) behind the ask/tell
contract, for the driver of one pool on fixed cases (docs/diversity.md).

:class:`DiversePool` is :class:`~coevo.driver.fixed.GPPool` with the diversity GP's own
rules: ``ask`` breeds by the GP's ``ask`` (parents on the selection value, or drawn from the
archive's elites), ``tell`` inserts by its ``tell`` (novelty, the archive's rule and the
replacement; or the offer to the archive), reading the descriptors that the GP's evaluation
kept (:attr:`~coevo.critters.diversity.NoveltyGP.last_descriptors`: the evaluator calls
``gp.evaluate`` just before). Batch by batch (:meth:`SinglePool.run_batch`) and many births
at once (:meth:`SinglePool.run_many`, the GP's ``step``) give the same births.

:class:`NoveltyPool` and :class:`MapElitesPool` are the same two as the critter pool of a
coevolution (``critters.pool``): :class:`~coevo.driver.pool.EncounterPool` whose newborns'
encounters are described (the evaluator runs them through the described task runners,
:attr:`EncounterPool.describes`) and whose selection and insertion are those pools' own.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from coevo.coevolution.records import MEAN, mean_rows
from coevo.critters.diversity import elite_archive, novelty, novelty_history, offer, offer_elites
from coevo.critters.gp import Births, SteadyStateGP
from coevo.critters.species import breed_unique
from coevo.driver.fixed import FixedCases, GPPool, SinglePool
from coevo.driver.pool import EncounterPool
from coevo.engine.described import DESCRIPTORS
from coevo.fastrng import pointers
from coevo.pools import kernels
from coevo.pools.aggregators import AGGREGATORS, aggregate_rows
from coevo.pools.contract import Asked, PoolState, Told
from coevo.pools.selection import REPLACEMENT, SELECTION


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


# -- the critter side of a coevolution --------------------------------------------------


def _newborn_fitness(pool: EncounterPool, scores: np.ndarray) -> np.ndarray:
    """The newborns' fitness, the aggregate of their own first encounters (as
    :meth:`EncounterPool.tell` computes it: the same bits)."""
    n, k = scores.shape
    if pool.aggregate.code == MEAN and k:
        return mean_rows(np.ascontiguousarray(scores))
    return np.array([pool.fitness_of(scores[i]) for i in range(n)], dtype=np.float64)


def _record(opponents: np.ndarray, scores: np.ndarray) -> list[tuple[int, float]]:
    return list(zip(opponents.tolist(), scores.tolist(), strict=True))


@dataclass
class NoveltyPool(EncounterPool):
    """Novelty search as the critter pool of a coevolution (``critters.pool =
    "novelty"``, docs/diversity.md): :class:`EncounterPool` whose parents and replaced
    members are chosen on ``(1 - w) * fitness + w * novelty`` (the fitness as the records
    have it now, the novelty as last computed), and whose newborns may enter an archive of
    descriptors. A critter's descriptor is the mean over its encounters at birth."""

    archive_rng: np.random.Generator | None = None
    describes: ClassVar[bool] = True

    def __post_init__(self) -> None:
        self.ncfg = self.cfg.novelty
        self._cols = np.array([DESCRIPTORS.index(d) for d in self.ncfg.descriptors],
                              dtype=np.int64)
        dim = len(self._cols)
        self.desc = np.zeros((0, dim))  # per slot
        self.novelty = np.zeros(0)  # per slot, as last computed
        self.archive = np.zeros((0, dim))
        self.archive_ids: list[int] = []
        self.since_refresh = 0

    def _reference(self) -> np.ndarray:
        return np.concatenate([self.archive, self.desc])

    def refresh(self) -> None:
        """Every member's novelty against the archive and the pool as they are now."""
        self.novelty = novelty(self.desc, self._reference(), self.ncfg.k, exclude_self=True)
        self.since_refresh = 0

    def _value(self, fitness: np.ndarray, nov: np.ndarray) -> np.ndarray:
        w = self.ncfg.novelty_weight
        return (1.0 - w) * np.asarray(fitness, dtype=np.float64) + w * nov

    def selection_fitness(self) -> np.ndarray:
        return self._value(self.pool.fitness, self.novelty)

    def _offer(self, desc: np.ndarray, nov: np.ndarray, ids: np.ndarray) -> None:
        """The archive's insertion rule (:func:`~coevo.critters.diversity.offer`), on the
        pool's own archive stream."""
        self.archive = offer(self.ncfg, self.archive_rng, self.archive, self.archive_ids,
                             desc, nov, ids)

    def add_initial(self, genomes, idents, records, fitness, descriptors, rejections) -> None:
        super().add_initial(genomes, idents, records, fitness, descriptors, rejections)
        self.desc = np.ascontiguousarray(descriptors[:, self._cols])
        self.refresh()
        self._offer(self.desc, self.novelty, np.asarray(idents, dtype=np.int64))

    def tell(self, asked: Asked, told: Told) -> tuple[list[int], np.ndarray]:
        """The newborns' novelty (against the archive and the pool), the archive's rule,
        then each replaces the slot the replacement rule draws on the selection value
        (each draw reading the values the earlier insertions left)."""
        n = len(asked)
        fits = _newborn_fitness(self, told.scores)
        kd = np.ascontiguousarray(told.detail[:, self._cols])
        kn = novelty(kd, self._reference(), self.ncfg.k)
        kv = self._value(fits, kn)
        ids = np.asarray(asked.ids, dtype=np.int64)
        self._offer(kd, kn, ids)
        sel = np.array(self.selection_fitness(), dtype=np.float64)
        rule, size = REPLACEMENT[self.cfg.replacement], self.cfg.replacement_size
        if rule.code is not None:
            slots = kernels.replace_slots_at(pointers(self.replace_rng), sel, size, rule.code,
                                             kv, np.ones(n, dtype=np.bool_), True)
        else:
            slots = np.empty(n, dtype=np.int64)
            for i in range(n):
                slots[i] = rule(self.replace_rng, sel, size)
                sel[slots[i]] = kv[i]
        replaced = self.replace_in_order(slots, asked.genomes, asked.ids,
                                         np.asarray(told.opponents, dtype=np.int64),
                                         told.scores, fits)
        for i, slot in enumerate(slots.tolist()):
            self.desc[slot] = kd[i]
            self.novelty[slot] = kn[i]
        self.births += n
        self.since_refresh += n
        if self.since_refresh >= self.ncfg.refresh:
            self.refresh()
        return replaced, fits

    def history_row(self) -> dict:
        """The archive and the pool now (a row of the ``archive_history`` table)."""
        return novelty_history(self.births, len(self.archive_ids), self.pool.fitness,
                               self.novelty)

    def state(self) -> PoolState:
        st = super().state()
        st.extra = {"desc": self.desc.copy(), "novelty": self.novelty.copy(),
                    "archive": self.archive.copy(),
                    "archive_ids": np.asarray(self.archive_ids, dtype=np.int64),
                    "since_refresh": self.since_refresh}
        return st

    def load(self, st: PoolState) -> None:
        super().load(st)
        x, dim = st.extra, len(self._cols)
        self.desc = np.asarray(x["desc"], dtype=np.float64).reshape(-1, dim).copy()
        self.novelty = np.asarray(x["novelty"], dtype=np.float64).copy()
        self.archive = np.asarray(x["archive"], dtype=np.float64).reshape(-1, dim).copy()
        self.archive_ids = [int(i) for i in np.asarray(x["archive_ids"]).tolist()]
        self.since_refresh = int(x["since_refresh"])


@dataclass
class MapElitesPool(EncounterPool):
    """MAP-Elites as the critter pool of a coevolution (``critters.pool =
    "map_elites"``, docs/diversity.md): a pyribs ``GridArchive`` over two descriptors
    whose elites are the pool. An elite's objective is its fitness as its record has it
    now (the record grows as layouts meet it): before every offer the archive is set to
    the members' fitness, so a newborn competes with the elite of its cell as it stands.
    Parents are drawn from the elites; a newborn the archive refuses is counted as a
    rejection (reason ``archive``)."""

    archive_rng: np.random.Generator | None = None
    describes: ClassVar[bool] = True

    def __post_init__(self) -> None:
        m = self.mcfg = self.cfg.map_elites
        self._cols = np.array([DESCRIPTORS.index(d) for d in m.measures], dtype=np.int64)
        self._archive_seed, self.archive = elite_archive(m, self.archive_rng)
        self.slot_of_cell: dict[int, int] = {}
        self.cell_of_slot: list[int] = []
        self.measures = np.zeros((0, 2))  # per slot
        self._select = SELECTION["tournament" if m.parents == "tournament" else "random"]

    def sync(self) -> None:
        """pyribs holds the elites with their fitness as it is now (cleared, then each
        elite added again to its own cell)."""
        self.archive.clear()
        if len(self.pool):
            self.archive.add(solution=np.asarray(self.pool.ids, np.float64).reshape(-1, 1),
                             objective=np.array(self.pool.fitness), measures=self.measures)

    def _offer(self, genomes: list, ids: np.ndarray, records: list, fits: np.ndarray,
               meas: np.ndarray, rejections) -> list[int]:
        """Add a batch to the archive (synced first), then make the pool its elites: for
        every cell the batch touched, the occupant pyribs holds now. Returns the elite each
        newborn displaced (-1: a new cell, or refused)."""
        self.sync()
        n = len(ids)
        inserted = np.zeros(n, dtype=bool)
        replaced = [-1] * n
        for c, k, displaced in offer_elites(self.archive, self.slot_of_cell, self.pool.ids,
                                            ids, fits, meas):
            ident = int(ids[k])
            inserted[k] = True
            if c in self.slot_of_cell:
                slot = self.slot_of_cell[c]
                replaced[k] = displaced
                self.replace(slot, genomes[k], ident, records[k], float(fits[k]))
                self.measures[slot] = meas[k]
            else:
                self.slot_of_cell[c] = len(self.pool)
                self.cell_of_slot.append(c)
                self.add(genomes[k], ident, records[k], float(fits[k]))
                self.measures = np.concatenate([self.measures, meas[k:k + 1]])
        refused = int(n - inserted.sum())
        if refused:
            rejections["archive"] += refused
        return replaced

    def add_initial(self, genomes, idents, records, fitness, descriptors, rejections) -> None:
        self._offer(list(genomes), np.asarray(idents, dtype=np.int64), list(records),
                    np.asarray(fitness, dtype=np.float64),
                    np.ascontiguousarray(descriptors[:, self._cols]), rejections)

    def ask(self, n: int) -> Asked:
        """``n`` newborns of parents drawn from the elites (tournament on their fitness,
        or uniformly)."""
        c = self.cfg
        kids, parents = breed_unique(self.breed_rng, self.pool, n, self._select,
                                     c.tournament_size, c.variation, c.generator,
                                     c.max_breed_tries)
        ids = list(range(self.next_id, self.next_id + n))
        self.next_id += n
        return Asked(ids, kids, parents)

    def tell(self, asked: Asked, told: Told) -> tuple[list[int], np.ndarray]:
        """Offer the newborns to the archive (their measures: ``told.detail``)."""
        fits = _newborn_fitness(self, told.scores)
        opp = np.asarray(told.opponents, dtype=np.int64)
        records = [_record(opp[i], told.scores[i]) for i in range(len(asked))]
        replaced = self._offer(asked.genomes, np.asarray(asked.ids, dtype=np.int64),
                               records, fits,
                               np.ascontiguousarray(told.detail[:, self._cols]),
                               asked.rejections)
        self.births += len(asked)
        return replaced, fits

    def elites(self) -> dict:
        """The archive as columns (a row per elite, in slot order; synced first, so its
        fitness is what pyribs holds): cell, grid indices, the two measures, fitness, id,
        program."""
        self.sync()
        cells = np.asarray(self.cell_of_slot, dtype=np.int64)
        grid = np.asarray(self.archive.int_to_grid_index(cells), dtype=np.int64).reshape(-1, 2)
        return {"cell": cells, "index_0": grid[:, 0].copy(), "index_1": grid[:, 1].copy(),
                "measure_0": self.measures[:, 0].copy(),
                "measure_1": self.measures[:, 1].copy(),
                "fitness": np.array(self.pool.fitness),
                "id": np.asarray(self.pool.ids, dtype=np.int64),
                "program": [g.text for g in self.pool.genomes]}

    def history_row(self) -> dict:
        self.sync()
        f = self.pool.fitness
        return {"individuals": self.births, "members": int(self.archive.stats.num_elites),
                "coverage": float(self.archive.stats.coverage), "qd_score": float(f.sum()),
                "best_fitness": float(f.max()), "mean_fitness": float(f.mean()),
                "mean_novelty": float("nan")}

    def state(self) -> PoolState:
        st = super().state()
        st.extra = {"cells": np.asarray(self.cell_of_slot, dtype=np.int64),
                    "measures": self.measures.copy()}
        return st

    def load(self, st: PoolState) -> None:
        super().load(st)
        self.cell_of_slot = [int(c) for c in np.asarray(st.extra["cells"]).tolist()]
        self.slot_of_cell = {c: k for k, c in enumerate(self.cell_of_slot)}
        self.measures = np.asarray(st.extra["measures"], dtype=np.float64).reshape(-1, 2).copy()
        self.sync()


#: a critter pool's kind (``critters.pool``) -> its class in a coevolution
ENCOUNTER_POOLS: dict[str, type[EncounterPool]] = {
    "steady_state": EncounterPool, "novelty": NoveltyPool, "map_elites": MapElitesPool}
