"""The driver: N named pools, an evaluator, and the schedule of their batches.

An epoch gives every pool its births per epoch, in batches: the pool furthest behind its
share of the epoch goes next (ties to the earlier pool), so pools of different sizes and
batch sizes interleave at the ratio of their births. A batch is ask, evaluate, tell: the
pool breeds ``n`` newborns (:meth:`~coevo.pools.contract.AskTellPool.ask`), the evaluator
scores them (here against opponents from the other pools:
:class:`~coevo.driver.encounters.EncounterEvaluator`), the pool admits and inserts them
(:meth:`~coevo.pools.contract.AskTellPool.tell`). The driver logs every table row and
holds the run's random streams, so that :meth:`Driver.snapshot` captures everything and a
run resumed from a checkpoint continues exactly. See ``docs/driver.md``.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from coevo.coevolution.encounters import ColumnRows
from coevo.driver.encounters import EncounterEvaluator
from coevo.driver.pool import EncounterPool


def fitness_entropy(fitness: np.ndarray, bins: int = 100) -> float:
    """Rosca's (1995) phenotypic entropy: Shannon entropy (bits) of the pool over fitness
    classes (here ``bins`` equal classes of [0, 1])."""
    counts = np.bincount(np.clip((np.asarray(fitness) * bins).astype(int), 0, bins - 1),
                         minlength=bins)
    p = counts[counts > 0] / counts.sum()
    return float(-(p * np.log2(p)).sum())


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


def next_pool(done: list[int], want: list[int]) -> int:
    """The pool whose batch goes next: the one furthest behind its share of the epoch
    (``done / want``; a pool with nothing to do counts as done), ties to the earlier."""
    frac = [d / w if w else 1.0 for d, w in zip(done, want, strict=True)]
    return min(range(len(frac)), key=frac.__getitem__)


def stream_names(names: list[str]) -> list[str]:
    """The run's random streams, in the order they are spawned off its seed: each pool's
    initial and breeding streams, then the opponents', the starts' and the replacements'
    (two pools ``critter``, ``layout``: the streams of the two-pool loop, in its order)."""
    return ([f"{n}_init" for n in names] + [f"{n}_breed" for n in names]
            + ["opponents", "starts", "replace"])


class Driver:
    """Runs ``pools`` (in their order: the order of tables, schedule ties and draws) with
    ``evaluator`` for ``epochs`` epochs. ``initial()`` makes epoch 0, then ``epoch()`` one
    epoch at a time; ``rng`` are the run's streams (:func:`stream_names`)."""

    def __init__(self, pools: list[EncounterPool], evaluator: EncounterEvaluator,
                 epochs: int, rng: dict[str, np.random.Generator]):
        names = [p.name for p in pools]
        if len(set(names)) != len(names):
            raise ValueError(f"pool names must differ, got {names}")
        self.pools = list(pools)
        self.evaluator = evaluator
        self.epochs = epochs
        self.rng = rng
        self.epochs_done = -1  # -1: not even the initial pools

    @property
    def sides(self) -> list[EncounterPool]:
        """The pools (the two-pool loop's name for them)."""
        return self.pools

    def pool(self, name: str) -> EncounterPool:
        for p in self.pools:
            if p.name == name:
                return p
        raise KeyError(name)

    # -- epoch 0 ---------------------------------------------------------------------
    def initial(self) -> EpochLog:
        log = EpochLog(epoch=0)
        members = []
        for p in self.pools:
            genomes, rej = p.species.initial(self.rng[f"{p.name}_init"], p.cfg.pool_size)
            log.rejections[p.name] = rej
            members.append(list(enumerate(genomes)))
        records = self.evaluator.initial(self.pools, members, log)
        described = getattr(self.evaluator, "initial_descriptors", {})
        for p, mem, recs in zip(self.pools, members, records, strict=True):
            fits = [p.fitness_of([s for _, s in rec]) for rec in recs]
            p.add_initial([g for _, g in mem], [i for i, _ in mem], recs, fits,
                          described.get(p.name), log.rejections[p.name])
            n = len(mem)
            log.births.extend(self._birth_rows(
                p, [i for i, _ in mem], 0, 0, np.full((n, 2), -1), [g for _, g in mem],
                [len(rec) for rec in recs], fits, [-1] * n))
            p.next_id = p.births = n
        self._close_epoch(log)
        return log

    # -- one epoch of births -----------------------------------------------------------
    def epoch(self) -> EpochLog:
        if self.epochs_done < 0:
            raise RuntimeError("call initial() first")
        log = EpochLog(epoch=self.epochs_done + 1)
        for p in self.pools:
            log.rejections[p.name] = Counter()
        want = [p.cfg.epoch_births for p in self.pools]
        done = [0] * len(self.pools)
        while any(d < w for d, w in zip(done, want, strict=True)):
            r = next_pool(done, want)
            n = min(self.pools[r].cfg.batch_size, want[r] - done[r])
            self.batch(log, self.pools[r], n)
            done[r] += n
        self._close_epoch(log)
        return log

    def batch(self, log: EpochLog, me: EncounterPool, n: int) -> None:
        """One batch of ``n`` newborns of ``me``: ask, evaluate, tell, and its rows."""
        asked = me.ask(n)
        told = self.evaluator.evaluate(self.pools, me, asked, log)
        first_birth = me.births
        replaced, fits = me.tell(asked, told)
        log.rejections[me.name].update(asked.rejections)
        log.births.extend(self._birth_rows(me, asked.ids, log.epoch, first_birth,
                                           asked.parents, asked.genomes,
                                           [told.scores.shape[1]] * n, fits, replaced))

    @staticmethod
    def _birth_rows(pool: EncounterPool, ids, epoch: int, first_birth: int, parents,
                    genomes, encounters, fitness, replaced) -> dict[str, np.ndarray]:
        """Rows of the births table, as columns, for newborns born one after another from
        birth number ``first_birth``; ``fitness`` is the aggregate of each newborn's own
        first encounters (it changes later, as opponents meet it: see the encounters)."""
        n = len(ids)
        many = getattr(pool.species, "describe_many", None)
        if many is not None:  # the same columns, without a dict per genome
            text, size, material = many(genomes)
        else:
            desc = [pool.species.describe(g) for g in genomes]
            text, size, material = ([d["genome"] for d in desc], [d["size"] for d in desc],
                                    [d["material"] for d in desc])
        par = np.asarray(parents, dtype=np.int64).reshape(n, 2)
        return {"pool": np.full(n, pool.name, dtype=object),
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
        for p in self.pools:
            pool = p.pool
            f = pool.fitness
            best = pool.best()
            genome = pool.genomes[best]
            p.hof.append({"epoch": log.epoch, "id": int(pool.ids[best]),
                          "fitness": float(f[best])})
            p.hof_genomes.append(genome)
            log.champions[p.name] = (int(pool.ids[best]), genome)
            log.stats.append({
                "pool": p.name, "epoch": log.epoch, "best": float(f[best]),
                "median": float(np.median(f)), "mean": float(f.mean()),
                "diversity": fitness_entropy(f), "champion_id": int(pool.ids[best]),
                "births": p.births,
                "mean_encounters": float(np.mean(p.store.n)),
                **p.species.stats(pool.genomes),
                "rejections": int(sum(log.rejections[p.name].values()))})

    @property
    def done(self) -> bool:
        return self.epochs_done >= self.epochs

    def step(self) -> EpochLog:
        return self.initial() if self.epochs_done < 0 else self.epoch()

    @property
    def births(self) -> dict[str, int]:
        return {p.name: p.births for p in self.pools}

    # -- checkpoints -------------------------------------------------------------------
    def snapshot(self) -> dict:
        """The state as it is now, cheaply (the main thread's part of a checkpoint): each
        pool's :class:`~coevo.pools.contract.PoolState` (copies), the counters and the
        random streams' states; :func:`coevo.runs.checkpoint.pack_driver` (the writer
        thread's part) makes it the checkpoint's JSON-ready data. Nothing in it changes as
        the run goes on."""
        return {"epochs_done": self.epochs_done, "encounter_count": self.evaluator.count,
                "sides": {p.name: p.state() for p in self.pools},
                "rng": {k: r.bit_generator.state for k, r in self.rng.items()}}

    def load(self, snapshot: dict) -> None:
        """Continue from a :meth:`snapshot` (a checkpoint's:
        :func:`coevo.runs.checkpoint.unpack_driver`)."""
        for p in self.pools:
            p.load(snapshot["sides"][p.name])
        self.epochs_done = int(snapshot["epochs_done"])
        self.evaluator.count = int(snapshot["encounter_count"])
        for k, r in self.rng.items():
            r.bit_generator.state = snapshot["rng"][k]
        self.evaluator.forget()
