"""Hillis-style host-parasite coevolution: critters against obstacle layouts.

Two steady-state pools. Every newborn meets ``k`` opponents of the other pool; every
encounter (one critter, one layout, one start: a trial) is recorded for both sides, and an
individual's fitness is the configured aggregate of its recorded scores. Batches of births
alternate between the pools at the ratio of their births per epoch; each batch's encounters
run in one call of the engine's batch entry point. All randomness comes from named streams
spawned off the run's ``SeedSequence``, and :meth:`Coevolution.state` captures everything,
so a run resumed from a checkpoint continues exactly.
"""

from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from coevo.coevolution.config import CoevolveConfig, layout_score
from coevo.coevolution.sampling import Sampler
from coevo.engine.batch import simulate_batch
from coevo.engine.trial import CAUSES
from coevo.lang.generate import ramped_programs
from coevo.lang.program import Program, parse
from coevo.layouts.genome import Layout
from coevo.layouts.operators import breed_layout, random_layout
from coevo.pools.aggregators import AGGREGATORS
from coevo.pools.gp import breed_unique
from coevo.pools.pool import Pool
from coevo.pools.selection import REPLACEMENT, SELECTION

STREAMS = ("critter_init", "layout_init", "critter_breed", "layout_breed", "opponents",
           "starts", "replace")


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


@dataclass
class Side:
    """One pool of the arms race, with every member's recorded encounter scores."""

    name: str
    pool: Pool
    records: list[list[float]] = field(default_factory=list)
    slot_of: dict[int, int] = field(default_factory=dict)
    hof: list[dict] = field(default_factory=list)  # epoch, id, genome, fitness
    hof_genomes: list = field(default_factory=list)
    next_id: int = 0

    def add(self, genome, ident: int, scores: list[float], fitness: float) -> None:
        self.pool.add(genome, ident, fitness)
        self.records.append(list(scores))
        self.slot_of[ident] = len(self.pool) - 1

    def replace(self, slot: int, genome, ident: int, scores: list[float], fitness: float) -> int:
        old = self.pool.ids[slot]
        del self.slot_of[old]
        self.pool.replace(slot, genome, ident, fitness)
        self.records[slot] = list(scores)
        self.slot_of[ident] = slot
        return old


@dataclass
class EpochLog:
    """Rows produced by one epoch (epoch 0: the initial pools), column lists per table."""

    epoch: int
    births: list[dict] = field(default_factory=list)
    encounters: list[dict] = field(default_factory=list)
    rejections: Counter = field(default_factory=Counter)
    stats: list[dict] = field(default_factory=list)
    champions: dict = field(default_factory=dict)
    critter_steps: int = 0


class Coevolution:
    """The two-pool loop. ``initial()`` makes epoch 0, then ``epoch()`` one epoch at a time."""

    def __init__(self, cfg: CoevolveConfig, seed: int | np.random.SeedSequence | None = None):
        self.cfg = cfg
        if not isinstance(seed, np.random.SeedSequence):
            seed = np.random.SeedSequence(cfg.seed if seed is None else seed)
        self.rng = {name: np.random.default_rng(s)
                    for name, s in zip(STREAMS, seed.spawn(len(STREAMS)), strict=True)}
        self.critters = Side("critter", Pool(key=str))
        self.layouts = Side("layout", Pool(key=lambda g: g.key))
        self.epochs_done = -1  # -1: not even the initial pools
        self.encounter_count = 0
        self.births = {"critter": 0, "layout": 0}
        self._agg = AGGREGATORS[cfg.aggregate]
        self._samplers = {
            "critter": Sampler(cfg.critters.sampling, cfg.critters.sampling_size),
            "layout": Sampler(cfg.layouts.sampling, cfg.layouts.sampling_size)}
        self._walled: dict[int, np.ndarray] = {}
        gcfg = cfg.layouts.genome
        self._starts = np.asarray(gcfg.starts, dtype=np.float64).reshape(-1, 3)

    # -- encounters --------------------------------------------------------------------
    def _segments(self, ident: int, layout: Layout) -> np.ndarray:
        segs = self._walled.get(ident)
        if segs is None:
            segs = self._walled[ident] = layout.with_walls(self.cfg.layouts.genome.arena)
        return segs

    def _play(self, log: EpochLog, programs: list[tuple[int, Program]],
              layouts: list[tuple[int, Layout]], pairs: list[tuple[int, int]],
              initiator: str) -> np.ndarray:
        """Run every (critter index, layout index) pair from a drawn start; log each
        encounter; return the critters' scores."""
        starts = self.rng["starts"].integers(len(self._starts), size=len(pairs))
        cases = []
        case_of: dict[tuple[int, int], int] = {}
        task = np.empty((len(pairs), 2), dtype=np.int64)
        for t, ((ci, li), si) in enumerate(zip(pairs, starts, strict=True)):
            key = (li, int(si))
            if key not in case_of:
                lid, lay = layouts[li]
                case_of[key] = len(cases)
                cases.append((self._segments(lid, lay), tuple(self._starts[si])))
            task[t] = (ci, case_of[key])
        res = simulate_batch([p for _, p in programs], cases, pairs=task, steps=self.cfg.steps)
        log.critter_steps += res.critter_steps
        scores = res.fitness
        lscores = layout_score(scores, self.cfg.virulence)
        for t, (ci, li) in enumerate(pairs):
            st = self._starts[starts[t]]
            log.encounters.append({
                "encounter": self.encounter_count, "epoch": log.epoch, "initiator": initiator,
                "critter_id": programs[ci][0], "layout_id": layouts[li][0],
                "start_x": float(st[0]), "start_y": float(st[1]), "start_heading": float(st[2]),
                "steps": int(res.steps[t]), "cause": CAUSES[res.cause[t]],
                "score": float(scores[t]), "layout_score": float(lscores[t])})
            self.encounter_count += 1
        return scores

    def _credit(self, side: Side, ident: int, score: float) -> None:
        """Record an encounter on an opponent, if it is still in its pool."""
        slot = side.slot_of.get(ident)
        if slot is not None:
            side.records[slot].append(float(score))
            side.pool.set_fitness(slot, float(self._agg(np.asarray(side.records[slot]))))

    # -- epoch 0 ---------------------------------------------------------------------
    def initial(self) -> EpochLog:
        cfg = self.cfg
        log = EpochLog(epoch=0)
        progs = ramped_programs(self.rng["critter_init"], cfg.critters.pool_size,
                                cfg.critters.generator)
        lays: list[Layout] = []
        keys: set[str] = set()
        while len(lays) < cfg.layouts.pool_size:
            lay, rej = random_layout(self.rng["layout_init"], cfg.layouts.genome)
            log.rejections.update(rej)
            if lay.key not in keys:
                keys.add(lay.key)
                lays.append(lay)
        crit = [(i, p) for i, p in enumerate(progs)]
        lay_ids = [(i, g) for i, g in enumerate(lays)]
        k = cfg.encounters
        opp = self.rng["opponents"]
        # each initial critter meets k initial layouts, and each initial layout k critters
        pairs = [(c, int(j)) for c in range(len(crit))
                 for j in opp.choice(len(lay_ids), size=min(k, len(lay_ids)), replace=False)]
        pairs += [(int(j), l_) for l_ in range(len(lay_ids))
                  for j in opp.choice(len(crit), size=min(k, len(crit)), replace=False)]
        scores = self._play(log, crit, lay_ids, pairs, "initial")
        cs: list[list[float]] = [[] for _ in crit]
        ls: list[list[float]] = [[] for _ in lay_ids]
        lsc = layout_score(scores, cfg.virulence)
        for t, (c, l_) in enumerate(pairs):
            cs[c].append(float(scores[t]))
            ls[l_].append(float(lsc[t]))
        for (i, p), sc in zip(crit, cs, strict=True):
            self.critters.add(p, i, sc, float(self._agg(np.asarray(sc))))
            log.births.append(self._birth_row("critter", i, 0, i, (-1, -1), p, sc, -1))
        for (i, g), sc in zip(lay_ids, ls, strict=True):
            self.layouts.add(g, i, sc, float(self._agg(np.asarray(sc))))
            log.births.append(self._birth_row("layout", i, 0, i, (-1, -1), g, sc, -1))
        self.critters.next_id, self.layouts.next_id = len(crit), len(lay_ids)
        self.births = {"critter": len(crit), "layout": len(lay_ids)}
        self._close_epoch(log)
        return log

    # -- one epoch of births -----------------------------------------------------------
    def epoch(self) -> EpochLog:
        if self.epochs_done < 0:
            raise RuntimeError("call initial() first")
        log = EpochLog(epoch=self.epochs_done + 1)
        cfg = self.cfg
        want = {"critter": cfg.critters.epoch_births, "layout": cfg.layouts.epoch_births}
        done = {"critter": 0, "layout": 0}
        while done["critter"] < want["critter"] or done["layout"] < want["layout"]:
            # the pool further behind its share of the epoch goes next (critters on ties)
            frac = {s: done[s] / want[s] if want[s] else 1.0 for s in done}
            side = "critter" if frac["critter"] <= frac["layout"] else "layout"
            size = cfg.critters.batch_size if side == "critter" else cfg.layouts.batch_size
            n = min(size, want[side] - done[side])
            if side == "critter":
                self._critter_batch(log, n)
            else:
                self._layout_batch(log, n)
            done[side] += n
        self._close_epoch(log)
        return log

    def _opponents(self, side: str, n: int) -> list[list[tuple[int, object]]]:
        """For ``n`` newborns of ``side``: k opponents ``(id, genome)`` from the other pool."""
        other = self.layouts if side == "critter" else self.critters
        fit = other.pool.fitness
        out = []
        for _ in range(n):
            picks = self._samplers[side].draw(self.rng["opponents"], fit, len(other.hof),
                                              self.cfg.encounters)
            row = []
            for where, idx in picks:
                if where == "pool":
                    row.append((other.pool.ids[idx], other.pool.genomes[idx]))
                else:
                    row.append((other.hof[idx]["id"], other.hof_genomes[idx]))
            out.append(row)
        return out

    def _critter_batch(self, log: EpochLog, n: int) -> None:
        cfg = self.cfg.critters
        side = self.critters
        kids, parents = breed_unique(self.rng["critter_breed"], side.pool, n,
                                     SELECTION[cfg.selection], cfg.tournament_size,
                                     cfg.variation, cfg.generator, cfg.max_breed_tries)
        ids = list(range(side.next_id, side.next_id + n))
        side.next_id += n
        opps = self._opponents("critter", n)
        lays, pairs = _distinct(opps)
        scores = self._play(log, list(zip(ids, kids, strict=True)), lays, pairs, "critter")
        k = self.cfg.encounters
        for i in range(n):
            s = scores[i * k:(i + 1) * k]
            for (lid, _), v in zip(opps[i], layout_score(s, self.cfg.virulence), strict=True):
                self._credit(self.layouts, lid, v)
            self._insert(log, side, cfg, kids[i], ids[i], parents[i], list(map(float, s)))

    def _layout_batch(self, log: EpochLog, n: int) -> None:
        cfg = self.cfg.layouts
        side = self.layouts
        rng = self.rng["layout_breed"]
        pf = side.pool.fitness
        select = SELECTION[cfg.selection]
        kids: list[Layout] = []
        parents = np.empty((n, 2), dtype=np.int64)
        forbidden = set(side.pool.keys)
        for i in range(n):
            a = select(rng, pf, cfg.tournament_size)
            b = select(rng, pf, cfg.tournament_size)
            kid, rej = breed_layout(rng, side.pool.genomes[a], side.pool.genomes[b], cfg.genome,
                                    forbidden)
            log.rejections.update(rej)
            forbidden.add(kid.key)
            kids.append(kid)
            parents[i] = (side.pool.ids[a], side.pool.ids[b])
        ids = list(range(side.next_id, side.next_id + n))
        side.next_id += n
        opps = self._opponents("layout", n)
        progs, which = _distinct(opps)
        pairs = [(j, i) for i, j in which]
        scores = self._play(log, progs, list(zip(ids, kids, strict=True)), pairs, "layout")
        k = self.cfg.encounters
        for i in range(n):
            s = scores[i * k:(i + 1) * k]
            for (cid, _), v in zip(opps[i], s, strict=True):
                self._credit(self.critters, cid, v)
            mine = list(map(float, layout_score(s, self.cfg.virulence)))
            self._insert(log, side, cfg, kids[i], ids[i], parents[i], mine)

    def _insert(self, log: EpochLog, side: Side, cfg, genome, ident: int, parents, scores):
        fit = float(self._agg(np.asarray(scores)))
        slot = REPLACEMENT[cfg.replacement](self.rng["replace"], side.pool.fitness,
                                            cfg.replacement_size)
        old = side.replace(slot, genome, ident, scores, fit)
        log.births.append(self._birth_row(side.name, ident, log.epoch, self.births[side.name],
                                          parents, genome, scores, old))
        self.births[side.name] += 1

    def _birth_row(self, pool: str, ident: int, epoch: int, birth: int, parents, genome, scores,
                   replaced: int) -> dict:
        """One row of the births table; ``fitness`` is the aggregate of the newborn's own
        first encounters (it changes later, as opponents meet it: see the encounters)."""
        if pool == "critter":
            text, size, material = genome.text, len(genome), float("nan")
        else:
            text = json.dumps(genome.segments.tolist())
            size, material = genome.count, genome.material
        return {"pool": pool, "id": int(ident), "epoch": epoch, "birth": int(birth),
                "parent_a": int(parents[0]), "parent_b": int(parents[1]), "genome": text,
                "size": int(size), "material": material, "encounters": len(scores),
                "fitness": float(self._agg(np.asarray(scores))), "replaced": int(replaced)}

    # -- epoch end -------------------------------------------------------------------
    def _close_epoch(self, log: EpochLog) -> None:
        self.epochs_done = log.epoch
        for side in (self.critters, self.layouts):
            pool = side.pool
            f = pool.fitness
            best = pool.best()
            genome = pool.genomes[best]
            side.hof.append({"epoch": log.epoch, "id": int(pool.ids[best]),
                             "fitness": float(f[best])})
            side.hof_genomes.append(genome)
            log.champions[side.name] = (int(pool.ids[best]), genome)
            row = {"pool": side.name, "epoch": log.epoch, "best": float(f[best]),
                   "median": float(np.median(f)), "mean": float(f.mean()),
                   "diversity": fitness_entropy(f), "champion_id": int(pool.ids[best]),
                   "births": self.births[side.name],
                   "mean_encounters": float(np.mean([len(r) for r in side.records]))}
            if side.name == "critter":
                row.update(mean_size=float(np.mean([len(g) for g in pool.genomes])),
                           mean_segments=float("nan"), mean_material=float("nan"))
            else:
                row.update(mean_size=float(np.mean([g.count for g in pool.genomes])),
                           mean_segments=float(np.mean([g.count for g in pool.genomes])),
                           mean_material=float(np.mean([g.material for g in pool.genomes])))
            row["rejections"] = int(sum(log.rejections.values())) if side.name == "layout" else 0
            log.stats.append(row)

    @property
    def done(self) -> bool:
        return self.epochs_done >= self.cfg.epochs

    def step(self) -> EpochLog:
        return self.initial() if self.epochs_done < 0 else self.epoch()

    # -- checkpoints -------------------------------------------------------------------
    def state(self) -> dict:
        def side_state(side: Side, enc) -> dict:
            return {"genomes": [enc(g) for g in side.pool.genomes], "ids": list(side.pool.ids),
                    "fitness": side.pool.fitness.tolist(), "records": side.records,
                    "hof": side.hof, "hof_genomes": [enc(g) for g in side.hof_genomes],
                    "next_id": side.next_id}
        return {"epochs_done": self.epochs_done, "encounter_count": self.encounter_count,
                "births": dict(self.births),
                "critters": side_state(self.critters, lambda g: g.text),
                "layouts": side_state(self.layouts, lambda g: g.segments.tolist()),
                "rng": {k: r.bit_generator.state for k, r in self.rng.items()}}

    def load_state(self, state: dict) -> None:
        def restore(side: Side, st: dict, dec) -> None:
            side.pool = Pool(key=side.pool.key)
            side.records, side.slot_of = [], {}
            for g, i, f, rec in zip(st["genomes"], st["ids"], st["fitness"], st["records"],
                                    strict=True):
                side.pool.add(dec(g), int(i), float(f))
                side.records.append([float(v) for v in rec])
                side.slot_of[int(i)] = len(side.pool) - 1
            side.hof = [dict(h) for h in st["hof"]]
            side.hof_genomes = [dec(g) for g in st["hof_genomes"]]
            side.next_id = int(st["next_id"])
        restore(self.critters, state["critters"], parse)
        restore(self.layouts, state["layouts"],
                lambda s: Layout(np.asarray(s, dtype=np.float64).reshape(-1, 4)))
        self.epochs_done = int(state["epochs_done"])
        self.encounter_count = int(state["encounter_count"])
        self.births = {k: int(v) for k, v in state["births"].items()}
        for k, r in self.rng.items():
            r.bit_generator.state = state["rng"][k]
        self._walled.clear()
