"""Hillis-style host-parasite coevolution: two steady-state pools scored against each other.

Every newborn meets ``k`` opponents of the other pool; every encounter (one critter, one
layout, one start: a trial) is recorded for both sides with the opponent's id, and an
individual's fitness is the configured aggregate of its recorded scores. Batches of births
alternate between the pools at the ratio of their births per epoch; each batch's encounters
run in one call of the engine's batch entry point. The loop is written once for any two
species: side ``r`` plays role ``r`` of :data:`~coevo.coevolution.encounters.ROLES`.
All randomness comes from named streams spawned off the run's ``SeedSequence``, and
:meth:`Coevolution.state` captures everything, so a run resumed from a checkpoint continues
exactly.
"""

from __future__ import annotations

import base64
from collections import Counter
from dataclasses import dataclass, field
from itertools import chain

import numpy as np

from coevo.coevolution.config import CoevolveConfig
from coevo.coevolution.encounters import ROLES, ColumnRows, Encounters
from coevo.coevolution.records import MEAN, OTHER, Records, mean_rows
from coevo.coevolution.sampling import Sampler, shared_sample
from coevo.critters.species import CritterSpecies
from coevo.fastrng import pointers
from coevo.layouts.species import LayoutSpecies
from coevo.pools import kernels
from coevo.pools.aggregators import AGGREGATORS, aggregate_1d
from coevo.pools.pool import Pool
from coevo.pools.selection import REPLACEMENT
from coevo.pools.species import Species

#: the registered replacement rules that have a compiled twin


def fitness_entropy(fitness: np.ndarray, bins: int = 100) -> float:
    """Rosca's (1995) phenotypic entropy: Shannon entropy (bits) of the pool over fitness
    classes (here ``bins`` equal classes of [0, 1])."""
    counts = np.bincount(np.clip((np.asarray(fitness) * bins).astype(int), 0, bins - 1),
                         minlength=bins)
    p = counts[counts > 0] / counts.sum()
    return float(-(p * np.log2(p)).sum())


def _distinct(opps: list[list[tuple[int, object]]]):
    """The distinct opponents ``(id, genome)`` of a batch's newborns, in first-met order, and
    ``(newborn, opponent index)`` for every encounter, newborn by newborn."""
    unique: list[tuple[int, object]] = []
    index: dict[int, int] = {}
    which: list[tuple[int, int]] = []
    for i, row in enumerate(opps):
        for ident, genome in row:
            if ident not in index:
                index[ident] = len(unique)
                unique.append((ident, genome))
            which.append((i, index[ident]))
    return unique, which


def _distinct_slots(pool: Pool, picks: np.ndarray, r: int):
    """:func:`_distinct` of opponents given as pool slots ``picks`` ``(n, k)`` (a slot is
    one id while the batch plays): the distinct ``(id, genome)`` in first-met order, the
    pairs ``(n * k, 2)`` (column ``r``: the newborn, the other: the opponent's index) and
    the opponents' ids, newborn by newborn."""
    n, k = picks.shape
    flat = picks.ravel().tolist()
    index: dict[int, int] = {}
    for s in flat:  # first met first
        if s not in index:
            index[s] = len(index)
    ids, genomes = pool.ids, pool.genomes
    distinct = [(ids[s], genomes[s]) for s in index]
    pairs = np.empty((n * k, 2), dtype=np.int64)
    pairs[:, r] = np.repeat(np.arange(n, dtype=np.int64), k)
    pairs[:, 1 - r] = [index[s] for s in flat]
    return distinct, pairs, [ids[s] for s in flat]


@dataclass
class Side:
    """One pool of the arms race: its species and rules, and every member's recorded
    encounters ``(opponent id, score)`` (:class:`~coevo.coevolution.records.Records`, by
    slot)."""

    species: Species
    cfg: object  # the pool's configuration (selection, replacement, sampling, sizes)
    pool: Pool
    sampler: Sampler
    store: Records = field(default_factory=Records)
    slot_of: dict[int, int] = field(default_factory=dict)
    hof: list[dict] = field(default_factory=list)  # epoch, id, fitness
    hof_genomes: list = field(default_factory=list)
    next_id: int = 0
    births: int = 0
    #: slot by id (-1: not in the pool), what ``slot_of`` holds, as an array
    slot_by_id: np.ndarray = field(default_factory=lambda: np.full(16, -1, np.int64))

    @property
    def name(self) -> str:
        return self.species.name

    @property
    def records(self) -> list[list[tuple[int, float]]]:
        """Every slot's record as ``(opponent id, score)`` pairs (a copy)."""
        return [self.store.record(slot) for slot in range(len(self.store))]

    @records.setter
    def records(self, records: list[list[tuple[int, float]]]) -> None:
        self.store = Records()
        for rec in records:
            self.store.append(rec)

    def scores(self, slot: int) -> np.ndarray:
        return np.array(self.store.row(slot), dtype=np.float64)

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


@dataclass
class EpochLog:
    """Rows produced by one epoch (epoch 0: the initial pools), column lists per table."""

    epoch: int
    births: ColumnRows = field(default_factory=ColumnRows)  # iterates row dicts
    encounters: ColumnRows = field(default_factory=ColumnRows)  # iterates row dicts
    rejections: dict[str, Counter] = field(default_factory=dict)  # pool -> reason -> count
    stats: list[dict] = field(default_factory=list)
    champions: dict = field(default_factory=dict)  # pool -> (id, genome)
    critter_steps: int = 0


def default_species(cfg: CoevolveConfig) -> tuple[Species, Species]:
    """The project's arms race: GP critters against obstacle layouts."""
    return (CritterSpecies(cfg.critters),
            LayoutSpecies(cfg.layouts, cfg.layouts.genome))


class Coevolution:
    """The two-pool loop. ``initial()`` makes epoch 0, then ``epoch()`` one epoch at a time.

    ``species`` are the two sides, in the roles' order (host, parasite); by default
    :func:`default_species` of the configuration.
    """

    def __init__(self, cfg: CoevolveConfig, species: tuple[Species, Species] | None = None):
        self.cfg = cfg
        species = default_species(cfg) if species is None else species
        pool_cfgs = (cfg.critters, cfg.layouts)
        self.sides = tuple(
            Side(sp, pc, Pool(key=sp.key), Sampler(pc.sampling, pc.sampling_size))
            for sp, pc in zip(species, pool_cfgs, strict=True))
        names = [s.name for s in self.sides]
        if tuple(names) != ROLES:
            raise ValueError(f"species must play the roles {ROLES}, got {tuple(names)}")
        streams = ([f"{n}_init" for n in names] + [f"{n}_breed" for n in names]
                   + ["opponents", "starts", "replace"])
        seq = np.random.SeedSequence(cfg.seed)
        self.rng = {name: np.random.default_rng(s)
                    for name, s in zip(streams, seq.spawn(len(streams)), strict=True)}
        genome = cfg.layouts.genome
        self.encounters = Encounters(genome.starts, genome.arena, cfg.step_limit,
                                     cfg.virulence, self.rng["starts"], genome.random_starts,
                                     cfg.score, cfg.cell, noise=cfg.noise, seed=cfg.seed)
        self.epochs_done = -1  # -1: not even the initial pools
        self._agg = {side.name: AGGREGATORS[side.cfg.aggregate or cfg.aggregate]
                     for side in self.sides}

    def _fitness(self, side: Side, record: list[tuple[int, float]]) -> float:
        return aggregate_1d(self._agg[side.name],
                            np.asarray([s for _, s in record], dtype=np.float64))

    def _fitness_of(self, side: Side, scores: np.ndarray) -> float:
        """:meth:`_fitness` of a record whose scores are ``scores`` (float64, 1-d)."""
        return aggregate_1d(self._agg[side.name], np.array(scores, dtype=np.float64))

    def _play(self, log: EpochLog, members, pairs, initiator: str):
        scores, survived, rows, work = self.encounters.play(
            members, np.asarray(pairs, dtype=np.int64).reshape(-1, 2), log.epoch, initiator)
        log.encounters.extend(rows)
        log.critter_steps += work
        return scores, survived

    def _credit_all(self, side: Side, idents: list[int], opponents: list[int],
                    scores) -> None:
        """Record encounters ``(opponent, score)`` on the members ``idents`` still in the
        pool, in order, then set each credited member's fitness once: the aggregate of its
        whole record, what crediting one at a time leaves (no fitness of this side is read
        in between: the batch reads and changes only the other side's)."""
        agg = self._agg[side.name]
        mode = OTHER if agg.code is None else agg.code
        touched, new = side.store.credit(side.slots(idents), opponents, scores,
                                         side.pool.fitness, mode)
        if mode == OTHER:
            new = np.array([aggregate_1d(agg, side.store.row(slot))
                            for slot in touched.tolist()], dtype=np.float64)
        side.pool.set_fitness_many(touched, new)

    @staticmethod
    def shared_fitness(side: Side) -> np.ndarray:
        """Rosin and Belew's competitive fitness sharing over the recorded scores: each
        score ``v`` against opponent ``o`` counts ``v / D_o``, where ``D_o`` sums every
        member's scores against ``o``; a member's shared fitness is the mean of its counts
        (a mean, so that old members with many encounters and newborns are comparable)."""
        totals: dict[int, float] = {}
        for rec in side.records:
            for o, v in rec:
                totals[o] = totals.get(o, 0.0) + v
        out = np.zeros(len(side.records))
        for i, rec in enumerate(side.records):
            if rec:
                out[i] = sum(v / totals[o] for o, v in rec if totals[o] > 0) / len(rec)
        return out

    def _selection_fitness(self, side: Side) -> np.ndarray:
        return self.shared_fitness(side) if side.cfg.fitness_sharing else side.pool.fitness

    # -- epoch 0 ---------------------------------------------------------------------
    def initial(self) -> EpochLog:
        cfg = self.cfg
        log = EpochLog(epoch=0)
        members = []
        for side in self.sides:
            genomes, rej = side.species.initial(self.rng[f"{side.name}_init"],
                                                side.cfg.pool_size)
            log.rejections[side.name] = rej
            members.append(list(enumerate(genomes)))
        # each initial member of a side meets k initial members of the other side
        k = cfg.encounters
        opp = self.rng["opponents"]
        pairs = []
        for r in range(2):
            n_other = len(members[1 - r])
            for m in range(len(members[r])):
                for j in opp.choice(n_other, size=min(k, n_other), replace=False):
                    pair = [0, 0]
                    pair[r], pair[1 - r] = m, int(j)
                    pairs.append(pair)
        scores, _ = self._play(log, members, pairs, "initial")
        records: list[list[list]] = [[[] for _ in m] for m in members]
        for t, pair in enumerate(pairs):
            for r in range(2):
                opponent = members[1 - r][pair[1 - r]][0]
                records[r][pair[r]].append((opponent, float(scores[t, r])))
        for r, side in enumerate(self.sides):
            fits = []
            for (i, g), rec in zip(members[r], records[r], strict=True):
                fit = self._fitness(side, rec)
                side.add(g, i, rec, fit)
                fits.append(fit)
            n = len(members[r])
            log.births.extend(self._birth_rows(
                side, [i for i, _ in members[r]], 0, 0, np.full((n, 2), -1),
                [g for _, g in members[r]], [len(rec) for rec in records[r]], fits,
                [-1] * n))
            side.next_id = side.births = n
        self._close_epoch(log)
        return log

    # -- one epoch of births -----------------------------------------------------------
    def epoch(self) -> EpochLog:
        if self.epochs_done < 0:
            raise RuntimeError("call initial() first")
        log = EpochLog(epoch=self.epochs_done + 1)
        for side in self.sides:
            log.rejections[side.name] = Counter()
        want = [side.cfg.epoch_births for side in self.sides]
        done = [0, 0]
        while done[0] < want[0] or done[1] < want[1]:
            # the pool further behind its share of the epoch goes next (the host on ties)
            frac = [d / w if w else 1.0 for d, w in zip(done, want, strict=True)]
            r = 0 if frac[0] <= frac[1] else 1
            n = min(self.sides[r].cfg.batch_size, want[r] - done[r])
            self._batch(log, r, n)
            done[r] += n
        self._close_epoch(log)
        return log

    def _opponents(self, r: int, n: int) -> list[list[tuple[int, object]]]:
        """For ``n`` newborns of side ``r``: k opponents ``(id, genome)`` from the other."""
        me, other = self.sides[r], self.sides[1 - r]
        k = self.cfg.encounters
        if me.sampler.shared:  # one set for the batch, chosen from the recorded scores
            # an opponent defeated a member where its own recorded score was above one half
            defeated = [{o for o, v in rec if v > 0.5} for rec in other.records]
            picks = shared_sample(self.rng["opponents"], defeated, set(me.slot_of), k)
            row = [(other.pool.ids[j], other.pool.genomes[j]) for j in picks]
            return [row] * n
        fit = other.pool.fitness
        out = []
        rows = me.sampler.draw_rows(self.rng["opponents"], fit, len(other.hof),
                                    self.cfg.encounters, 1 if me.cfg.batch_opponents else n)
        ids, genomes = other.pool.ids, other.pool.genomes
        for picks in rows:
            out.append([(ids[i], genomes[i]) if where == "pool"
                        else (other.hof[i]["id"], other.hof_genomes[i]) for where, i in picks])
        return out * n if me.cfg.batch_opponents else out

    def _opponent_slots(self, r: int, n: int) -> np.ndarray | None:
        """:meth:`_opponents` as an ``(n, k)`` array of the other pool's slots, when the
        rule draws pool members alone (``uniform``: the same draws); None otherwise,
        having drawn nothing."""
        me, other = self.sides[r], self.sides[1 - r]
        if me.sampler.shared:
            return None
        rows = 1 if me.cfg.batch_opponents else n
        picks = me.sampler.draw_slots(self.rng["opponents"], other.pool.fitness,
                                      self.cfg.encounters, rows)
        if picks is not None and me.cfg.batch_opponents:
            picks = np.repeat(picks, n, axis=0)
        return picks

    def _batch(self, log: EpochLog, r: int, n: int) -> None:
        """Breed ``n`` newborns of side ``r``, play them against their opponents, credit
        both sides, insert the newborns."""
        me, other = self.sides[r], self.sides[1 - r]
        kids, parents, rej = me.species.breed(self.rng[f"{me.name}_breed"], me.pool, n,
                                              self._selection_fitness(me))
        log.rejections[me.name].update(rej)
        ids = list(range(me.next_id, me.next_id + n))
        me.next_id += n
        k = self.cfg.encounters
        picks = self._opponent_slots(r, n)
        if picks is None:
            opps = self._opponents(r, n)
            distinct, which = _distinct(opps)
            pairs = np.empty((len(which), 2), dtype=np.int64)
            if which:
                w = np.asarray(which, dtype=np.int64)
                pairs[:, r], pairs[:, 1 - r] = w[:, 0], w[:, 1]
            opp_ids = [oid for row in opps for oid, _ in row]  # newborn by newborn
        else:  # the same opponents, pairs and order, from the slots drawn
            distinct, pairs, opp_ids = _distinct_slots(other.pool, picks, r)
        members: list = [None, None]
        members[r], members[1 - r] = list(zip(ids, kids, strict=True)), distinct
        scores, survived = self._play(log, members, pairs, me.name)
        met = np.repeat(np.asarray(ids, dtype=np.int64), k)
        theirs, mine = scores[:, 1 - r], scores[:, r]
        sharing = me.cfg.fitness_sharing
        # the opponents are credited before any insertion: inserting reads and changes only
        # this side's fitness, so the order between the two does not matter
        self._credit_all(other, opp_ids, met, theirs)
        shared = self.shared_fitness(me) if sharing else None
        admit = getattr(me.cfg, "admit", None)  # an admission rule (layouts')
        if admit is not None and me.cfg.admits_all:
            admit = None
        if self._agg[me.name].code == MEAN and k:  # the same bits, one compiled call
            fits = mean_rows(np.ascontiguousarray(mine.reshape(n, k)))
        else:
            fits = np.array([self._fitness_of(me, mine[i * k:(i + 1) * k])
                             for i in range(n)], dtype=np.float64)
        take = np.ones(n, dtype=np.bool_)
        if admit is not None:  # e.g. a newborn that all its critters survived, or none
            take = admit(survived.reshape(n, k))
        slots = self._slots(me, fits, take, shared)
        replaced = []
        first_birth = me.births
        opp_arr = np.asarray(opp_ids, dtype=np.int64)
        in_order = slots is not None and bool(take.all())
        if in_order:  # the loop below, in one call
            replaced = me.replace_in_order(slots, kids, ids, opp_arr.reshape(n, k),
                                           mine.reshape(n, k), fits)
            me.births += n
        for i in range(0 if in_order else n):
            record = (opp_arr[i * k:(i + 1) * k], mine[i * k:(i + 1) * k])
            fit = float(fits[i])
            if not take[i]:
                log.rejections[me.name]["band" if me.cfg.band else "minimal_criterion"] += 1
                replaced.append(-1)
                me.births += 1
                continue
            replaced.append(self._insert(log, me, kids[i], ids[i], parents[i], record, shared,
                                         fit, None if slots is None else int(slots[i])))
        log.births.extend(self._birth_rows(me, ids, log.epoch, first_birth, parents, kids,
                                           [k] * n, fits, replaced))

    def _slots(self, side: Side, fits: np.ndarray, take: np.ndarray,
               selection: np.ndarray | None) -> np.ndarray | None:
        """The slots the newborns ``take`` will replace, drawn in one compiled call where
        the rule has a compiled twin (None otherwise: :meth:`_insert` draws): inserting
        newborn ``i`` puts ``fits[i]`` in its slot before the next draw, unless the draws
        read a fixed ``selection`` array (fitness sharing's)."""
        code = REPLACEMENT[side.cfg.replacement].code
        if code is None:
            return None
        sel = side.pool.fitness if selection is None else selection
        return kernels.replace_slots_at(pointers(self.rng["replace"]),
                                        np.array(sel, dtype=np.float64),
                                        side.cfg.replacement_size, code, fits, take,
                                        selection is None)

    def _insert(self, log: EpochLog, side: Side, genome, ident: int, parents, record,
                selection: np.ndarray | None = None, fit: float | None = None,
                slot: int | None = None) -> int:
        """Insert a newborn in ``slot`` (default: drawn now by the replacement rule), count
        its birth; returns the id of the member it replaced (the caller logs the row)."""
        if fit is None:
            fit = self._fitness(side, record if isinstance(record, list)
                                else list(zip(*(a.tolist() for a in record), strict=True)))
        if slot is None:
            slot = REPLACEMENT[side.cfg.replacement](
                self.rng["replace"], side.pool.fitness if selection is None else selection,
                side.cfg.replacement_size)
        old = side.replace(slot, genome, ident, record, fit)
        side.births += 1
        return int(old)

    @staticmethod
    def _birth_rows(side: Side, ids, epoch: int, first_birth: int, parents, genomes,
                    encounters, fitness, replaced) -> dict[str, np.ndarray]:
        """Rows of the births table, as columns, for newborns born one after another from
        birth number ``first_birth``; ``fitness`` is the aggregate of each newborn's own
        first encounters (it changes later, as opponents meet it: see the encounters)."""
        n = len(ids)
        many = getattr(side.species, "describe_many", None)
        if many is not None:  # the same columns, without a dict per genome
            text, size, material = many(genomes)
        else:
            desc = [side.species.describe(g) for g in genomes]
            text, size, material = ([d["genome"] for d in desc], [d["size"] for d in desc],
                                    [d["material"] for d in desc])
        par = np.asarray(parents, dtype=np.int64).reshape(n, 2)
        return {"pool": np.full(n, side.name, dtype=object),
                "id": np.asarray(ids, dtype=np.int64),
                "epoch": np.full(n, epoch, dtype=np.int64),
                "birth": np.arange(first_birth, first_birth + n, dtype=np.int64),
                "parent_a": par[:, 0].copy(), "parent_b": par[:, 1].copy(),
                "genome": np.array(text, dtype=object),
                "size": np.array(size, dtype=np.int64),
                "material": np.array(material, dtype=np.float64),
                "encounters": np.asarray(encounters, dtype=np.int64),
                "fitness": np.asarray(fitness, dtype=np.float64),
                "replaced": np.asarray(replaced, dtype=np.int64)}

    # -- epoch end -------------------------------------------------------------------
    def _close_epoch(self, log: EpochLog) -> None:
        self.epochs_done = log.epoch
        for side in self.sides:
            pool = side.pool
            f = pool.fitness
            best = pool.best()
            genome = pool.genomes[best]
            side.hof.append({"epoch": log.epoch, "id": int(pool.ids[best]),
                             "fitness": float(f[best])})
            side.hof_genomes.append(genome)
            log.champions[side.name] = (int(pool.ids[best]), genome)
            log.stats.append({
                "pool": side.name, "epoch": log.epoch, "best": float(f[best]),
                "median": float(np.median(f)), "mean": float(f.mean()),
                "diversity": fitness_entropy(f), "champion_id": int(pool.ids[best]),
                "births": side.births,
                "mean_encounters": float(np.mean(side.store.n)),
                **side.species.stats(pool.genomes),
                "rejections": int(sum(log.rejections[side.name].values()))})

    @property
    def done(self) -> bool:
        return self.epochs_done >= self.cfg.epochs

    def step(self) -> EpochLog:
        return self.initial() if self.epochs_done < 0 else self.epoch()

    @property
    def births(self) -> dict[str, int]:
        return {side.name: side.births for side in self.sides}

    # -- checkpoints -------------------------------------------------------------------
    def state(self) -> dict:
        """Everything needed to continue exactly, as JSON-ready data: :meth:`pack` of
        :meth:`snapshot`."""
        return self.pack(self.snapshot())

    def snapshot(self) -> dict:
        """The state as it is now, cheaply (the main thread's part of a checkpoint): the
        records as flat copies of their arrays (:meth:`Records.flat`), nothing encoded;
        :meth:`pack` (the writer thread's part) turns it into the checkpoint's JSON-ready
        data. Nothing in it changes as the run goes on."""
        def side_state(side: Side) -> dict:
            enc = side.species.encode
            return {"genomes": [enc(g) for g in side.pool.genomes], "ids": list(side.pool.ids),
                    "fitness": side.pool.fitness.copy(),
                    "records": side.store.flat(),  # copies
                    "hof": [dict(h) for h in side.hof],  # a snapshot: the hall grows
                    "hof_genomes": [enc(g) for g in side.hof_genomes],
                    "next_id": side.next_id, "births": side.births}
        return {"epochs_done": self.epochs_done, "encounter_count": self.encounters.count,
                "sides": {side.name: side_state(side) for side in self.sides},
                "rng": {k: r.bit_generator.state for k, r in self.rng.items()}}

    @staticmethod
    def pack(snapshot: dict) -> dict:
        """A :meth:`snapshot` as the checkpoint's JSON-ready data: each side's fitness and
        records as exact little-endian arrays in base64 (:func:`pack_records`), not nested
        lists of decimal floats (which cost most of a checkpoint's encoding)."""
        sides = {}
        for name, st in snapshot["sides"].items():
            st = dict(st)
            st["fitness"] = pack_array(st["fitness"], "<f8")
            st["records"] = pack_flat(*st["records"])
            sides[name] = st
        return {**snapshot, "sides": sides}

    def load_state(self, state: dict) -> None:
        """Continue from :meth:`state` (the packed form, or the nested lists of records and
        fitness a checkpoint of an earlier version holds)."""
        for side in self.sides:
            st = state["sides"][side.name]
            dec = side.species.decode
            side.pool = Pool(key=side.pool.key)
            fitness = st["fitness"]
            fitness = (unpack_array(fitness, "<f8").tolist() if isinstance(fitness, str)
                       else [float(f) for f in fitness])
            records, _ = unpack_records(st["records"])
            side.store, side.slot_of = Records(), {}
            side.slot_by_id = np.full(16, -1, np.int64)
            for g, i, f, rec in zip(st["genomes"], st["ids"], fitness, records, strict=True):
                side.add(dec(g), int(i), rec, f)
            side.hof = [dict(h) for h in st["hof"]]
            side.hof_genomes = [dec(g) for g in st["hof_genomes"]]
            side.next_id, side.births = int(st["next_id"]), int(st["births"])
        self.epochs_done = int(state["epochs_done"])
        self.encounters.count = int(state["encounter_count"])
        for k, r in self.rng.items():
            r.bit_generator.state = state["rng"][k]
        self.encounters.forget()


def pack_array(a, dtype: str) -> str:
    """``a`` as ``dtype`` (little-endian, e.g. ``"<f8"``), its bytes in base64: exact."""
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def unpack_array(text: str, dtype: str) -> np.ndarray:
    """The array :func:`pack_array` packed as ``dtype`` (read-only)."""
    return np.frombuffer(base64.b64decode(text, validate=True), dtype=dtype)


def pack_flat(lengths, opponents, scores) -> dict:
    """Members' records, one after another (``lengths``: each member's), as
    ``{"lengths", "opponents", "scores"}``: int64, int64 and float64 (:func:`pack_array`)."""
    return {"lengths": pack_array(lengths, "<i8"), "opponents": pack_array(opponents, "<i8"),
            "scores": pack_array(scores, "<f8")}


def pack_records(records: list[list[tuple[int, float]]]) -> dict:
    """:func:`pack_flat` of members' records given as lists of ``(opponent id, score)``."""
    lengths = np.fromiter(map(len, records), dtype=np.int64, count=len(records))
    flat = list(chain.from_iterable(records))
    opponents, scores = zip(*flat, strict=True) if flat else ((), ())
    return pack_flat(lengths, np.array(opponents, dtype=np.int64),
                     np.array(scores, dtype=np.float64))


def unpack_records(data) -> tuple[list[list[tuple[int, float]]], list[list[float]]]:
    """The records and their scores alone, from :func:`pack_records`'s form or from a list
    per member of ``[opponent, score]`` pairs (the checkpoint of an earlier version)."""
    if not isinstance(data, dict):
        records = [[(int(o), float(s)) for o, s in rec] for rec in data]
        return records, [[s for _, s in rec] for rec in records]
    lengths = unpack_array(data["lengths"], "<i8")
    opponents = unpack_array(data["opponents"], "<i8").tolist()
    scores = unpack_array(data["scores"], "<f8").tolist()
    if len(opponents) != len(scores) or int(lengths.sum()) != len(scores) \
            or (lengths < 0).any():
        raise ValueError(f"records: {len(opponents)} opponents, {len(scores)} scores and "
                         f"lengths summing to {int(lengths.sum())} do not agree")
    ends = np.cumsum(lengths).tolist()
    starts = [0, *ends[:-1]] if ends else []
    values = [scores[a:b] for a, b in zip(starts, ends, strict=True)]
    records = [list(zip(opponents[a:b], v, strict=True))
               for a, b, v in zip(starts, ends, values, strict=True)]
    return records, values
