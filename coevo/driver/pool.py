"""A steady-state pool of a coevolution, behind the ask/tell contract.

:class:`EncounterPool` wraps a species (genome, variation, validity) with the rules of its
configuration: selection of parents, how its newborns draw opponents (sampling), how a
record of scores makes a fitness (aggregate), which newborns it admits (:meth:`admit`),
and whom a newborn replaces (replacement). It records every encounter of its members as
``(opponent key, score)`` (:class:`~coevo.coevolution.records.Records`, by slot): an
opponent's key is its id when one pool plays the other role, and ``id * m + j`` when ``m``
pools do (``j``: the opponent's pool among them), so that ids of two pools never mix.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from coevo.coevolution.records import MEAN, OTHER, Records, mean_rows
from coevo.coevolution.sampling import Sampler
from coevo.fastrng import pointers
from coevo.pools import kernels
from coevo.pools.aggregators import aggregate_1d
from coevo.pools.contract import Asked, PoolState, Told
from coevo.pools.pool import Pool
from coevo.pools.selection import REPLACEMENT
from coevo.pools.species import Species


@dataclass
class EncounterPool:
    """One named pool of the run: its species and rules, and every member's recorded
    encounters. ``breed_rng`` is its own stream; ``replace_rng`` is the run's stream of
    replacement draws (one for every pool, in the order the batches go)."""

    species: Species
    cfg: object  # the pool's configuration (selection, replacement, sampling, sizes)
    pool: Pool
    sampler: Sampler
    aggregate: object  # the aggregator rule (coevo.pools.aggregators.AGGREGATORS)
    breed_rng: np.random.Generator | None = None
    replace_rng: np.random.Generator | None = None
    store: Records = field(default_factory=Records)
    slot_of: dict[int, int] = field(default_factory=dict)
    hof: list[dict] = field(default_factory=list)  # epoch, id, fitness
    hof_genomes: list = field(default_factory=list)
    next_id: int = 0
    births: int = 0
    #: slot by id (-1: not in the pool), what ``slot_of`` holds, as an array
    slot_by_id: np.ndarray = field(default_factory=lambda: np.full(16, -1, np.int64))
    #: ``(m, j)``: a member's key in another pool's records is ``id * m + j``
    key_of: tuple[int, int] = (1, 0)
    #: whether its newborns' trials must give behaviour descriptors (``Told.detail``: a
    #: novelty or MAP-Elites pool, :mod:`coevo.driver.diverse`)
    describes: ClassVar[bool] = False

    @property
    def name(self) -> str:
        return self.species.name

    @property
    def role(self) -> str:
        return self.species.role

    @property
    def records(self) -> list[list[tuple[int, float]]]:
        """Every slot's record as ``(opponent key, score)`` pairs (a copy)."""
        return [self.store.record(slot) for slot in range(len(self.store))]

    @records.setter
    def records(self, records: list[list[tuple[int, float]]]) -> None:
        self.store = Records()
        for rec in records:
            self.store.append(rec)

    def keys(self, ids) -> np.ndarray:
        """The record keys of this pool's members ``ids`` (see the module's docstring)."""
        m, j = self.key_of
        ids = np.asarray(ids, dtype=np.int64)
        return ids if m == 1 else ids * m + j

    def scores(self, slot: int) -> np.ndarray:
        return np.array(self.store.row(slot), dtype=np.float64)

    def fitness_of(self, scores) -> float:
        """The aggregate of a record whose scores are ``scores``."""
        return aggregate_1d(self.aggregate, np.array(scores, dtype=np.float64))

    # -- members -----------------------------------------------------------------------
    def add_initial(self, genomes: list, idents: list[int], records: list, fitness: list,
                    descriptors: np.ndarray | None, rejections) -> None:
        """The initial members, evaluated (``descriptors``: each one's, if the pool
        :attr:`describes`; ``rejections``: the epoch's counts, for members refused)."""
        for g, i, rec, fit in zip(genomes, idents, records, fitness, strict=True):
            self.add(g, i, rec, fit)

    def _place(self, ident: int, slot: int) -> None:
        self.slot_of[ident] = slot
        if ident >= len(self.slot_by_id):
            grown = np.full(max(2 * len(self.slot_by_id), ident + 1), -1, np.int64)
            grown[:len(self.slot_by_id)] = self.slot_by_id
            self.slot_by_id = grown
        self.slot_by_id[ident] = slot

    def slots(self, idents: list[int]) -> np.ndarray:
        """The slots of the members ``idents``, -1 for those no longer in the pool."""
        ids = np.asarray(idents, dtype=np.int64)
        out = np.full(len(ids), -1, np.int64)
        known = ids < len(self.slot_by_id)
        out[known] = self.slot_by_id[ids[known]]
        return out

    def add(self, genome, ident: int, record: list[tuple[int, float]], fitness: float) -> None:
        self.pool.add(genome, ident, fitness)
        self.store.append(record)
        self._place(ident, len(self.pool) - 1)

    def _swap(self, slot: int, genome, ident: int, fitness: float) -> int:
        """The pool's side of :meth:`replace` (the record is the caller's)."""
        old = self.pool.ids[slot]
        del self.slot_of[old]
        self.slot_by_id[old] = -1
        self.pool.replace(slot, genome, ident, fitness)
        self._place(ident, slot)
        return old

    def replace_in_order(self, slots: np.ndarray, genomes: list, idents: list[int],
                         opponents: np.ndarray, scores: np.ndarray,
                         fitness: np.ndarray) -> list[int]:
        """:meth:`replace` of newborn ``i`` in ``slots[i]`` with the record
        ``(opponents[i], scores[i])`` (``(n, k)`` arrays), one after another; returns the
        ids replaced (a newborn replaced by a later one of the batch among them)."""
        olds = [self._swap(slot, genome, ident, fit) for slot, genome, ident, fit in
                zip(slots.tolist(), genomes, idents, fitness.tolist(), strict=True)]
        self.store.set_rows(slots, opponents, scores)
        return olds

    def replace(self, slot: int, genome, ident: int, record, fitness: float) -> int:
        """Put a newborn in ``slot``; ``record``: see :meth:`Records.set`."""
        old = self._swap(slot, genome, ident, fitness)
        self.store.set(slot, record)
        return old

    # -- fitness -----------------------------------------------------------------------
    def shared_fitness(self) -> np.ndarray:
        """Rosin and Belew's competitive fitness sharing over the recorded scores: each
        score ``v`` against opponent ``o`` counts ``v / D_o``, where ``D_o`` sums every
        member's scores against ``o``; a member's shared fitness is the mean of its counts
        (a mean, so that old members with many encounters and newborns are comparable)."""
        records = self.records
        totals: dict[int, float] = {}
        for rec in records:
            for o, v in rec:
                totals[o] = totals.get(o, 0.0) + v
        out = np.zeros(len(records))
        for i, rec in enumerate(records):
            if rec:
                out[i] = sum(v / totals[o] for o, v in rec if totals[o] > 0) / len(rec)
        return out

    def selection_fitness(self) -> np.ndarray:
        """What parents and the slot to replace are chosen on."""
        return self.shared_fitness() if self.cfg.fitness_sharing else self.pool.fitness

    def credit(self, idents: list[int], opponents: np.ndarray, scores) -> None:
        """Record encounters ``(opponent key, score)`` on the members ``idents`` still in
        the pool, in order, then set each credited member's fitness once: the aggregate of
        its whole record, what crediting one at a time leaves (no fitness of this pool is
        read in between: a batch reads and changes only the newborns' pool's)."""
        agg = self.aggregate
        mode = OTHER if agg.code is None else agg.code
        touched, new = self.store.credit(self.slots(idents), opponents, scores,
                                         self.pool.fitness, mode)
        if mode == OTHER:
            new = np.array([aggregate_1d(agg, self.store.row(slot))
                            for slot in touched.tolist()], dtype=np.float64)
        self.pool.set_fitness_many(touched, new)

    # -- ask / tell --------------------------------------------------------------------
    def ask(self, n: int) -> Asked:
        """``n`` newborns bred from the pool (parents chosen on :meth:`selection_fitness`),
        with the next ``n`` ids."""
        kids, parents, rej = self.species.breed(self.breed_rng, self.pool, n,
                                                self.selection_fitness())
        ids = list(range(self.next_id, self.next_id + n))
        self.next_id += n
        return Asked(ids, kids, parents, rej)

    def admit(self, told: Told) -> np.ndarray:
        """Which newborns enter the pool (a bool per newborn): the admission rule of the
        pool's configuration (``cfg.admit`` of whether each critter a newborn met survived
        it: a layout pool's ``band`` or ``minimal_criterion``); every newborn without
        one."""
        n = len(told.scores)
        admit = getattr(self.cfg, "admit", None)
        if admit is None or self.cfg.admits_all:
            return np.ones(n, dtype=np.bool_)
        return admit(told.survived.reshape(n, -1))

    @property
    def refusal(self) -> str:
        """The rejections' reason of a newborn :meth:`admit` refuses."""
        return "band" if getattr(self.cfg, "band", ()) else "minimal_criterion"

    def tell(self, asked: Asked, told: Told) -> tuple[list[int], np.ndarray]:
        """Admit (:meth:`admit`) and insert the newborns of ``asked``: each replaces the
        slot its replacement rule draws. Returns the ids replaced (-1: not admitted) and
        the newborns' fitness (the aggregate of their own first encounters)."""
        n, k = told.scores.shape
        mine, opp_arr = told.scores, np.asarray(told.opponents, dtype=np.int64)
        shared = self.shared_fitness() if self.cfg.fitness_sharing else None
        if self.aggregate.code == MEAN and k:  # the same bits, one compiled call
            fits = mean_rows(np.ascontiguousarray(mine))
        else:
            fits = np.array([self.fitness_of(mine[i]) for i in range(n)], dtype=np.float64)
        take = self.admit(told)
        slots = self._slots(fits, take, shared)
        kids, ids = asked.genomes, asked.ids
        if slots is not None and bool(take.all()):  # the loop below, in one call
            replaced = self.replace_in_order(slots, kids, ids, opp_arr, mine, fits)
            self.births += n
            return replaced, fits
        replaced = []
        for i in range(n):
            if not take[i]:
                asked.rejections[self.refusal] += 1
                replaced.append(-1)
                self.births += 1
                continue
            record = (opp_arr[i], mine[i])
            replaced.append(self._insert(kids[i], ids[i], record, shared, float(fits[i]),
                                         None if slots is None else int(slots[i])))
        return replaced, fits

    def _slots(self, fits: np.ndarray, take: np.ndarray,
               selection: np.ndarray | None) -> np.ndarray | None:
        """The slots the newborns ``take`` will replace, drawn in one compiled call where
        the rule has a compiled twin (None otherwise: :meth:`_insert` draws): inserting
        newborn ``i`` puts ``fits[i]`` in its slot before the next draw, unless the draws
        read a fixed ``selection`` array (fitness sharing's)."""
        code = REPLACEMENT[self.cfg.replacement].code
        if code is None:
            return None
        sel = self.pool.fitness if selection is None else selection
        return kernels.replace_slots_at(pointers(self.replace_rng),
                                        np.array(sel, dtype=np.float64),
                                        self.cfg.replacement_size, code, fits, take,
                                        selection is None)

    def _insert(self, genome, ident: int, record, selection: np.ndarray | None,
                fit: float, slot: int | None) -> int:
        """Insert a newborn in ``slot`` (None: drawn now by the replacement rule), count
        its birth; returns the id of the member it replaced."""
        if slot is None:
            slot = REPLACEMENT[self.cfg.replacement](
                self.replace_rng, self.pool.fitness if selection is None else selection,
                self.cfg.replacement_size)
        old = self.replace(slot, genome, ident, record, fit)
        self.births += 1
        return int(old)

    # -- state -------------------------------------------------------------------------
    def state(self) -> PoolState:
        """A snapshot (copies; genomes encoded): see :class:`PoolState`."""
        enc = self.species.encode
        return PoolState(genomes=[enc(g) for g in self.pool.genomes],
                         ids=list(self.pool.ids), fitness=self.pool.fitness.copy(),
                         records=self.store.flat(), hof=[dict(h) for h in self.hof],
                         hof_genomes=[enc(g) for g in self.hof_genomes],
                         next_id=self.next_id, births=self.births)

    def load(self, st: PoolState) -> None:
        """Continue from ``st`` (records decoded to lists:
        :func:`~coevo.runs.checkpoint.unpack_pool`)."""
        dec = self.species.decode
        self.pool = Pool(key=self.pool.key)
        self.store, self.slot_of = Records(), {}
        self.slot_by_id = np.full(16, -1, np.int64)
        for g, i, f, rec in zip(st.genomes, st.ids, st.fitness, st.records, strict=True):
            self.add(dec(g), int(i), rec, f)
        self.hof = [dict(h) for h in st.hof]
        self.hof_genomes = [dec(g) for g in st.hof_genomes]
        self.next_id, self.births = int(st.next_id), int(st.births)
