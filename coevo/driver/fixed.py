"""The single-pool GP (the paper's runs) as a configuration of the driver: one pool on
fixed fitness cases.

:class:`GPPool` puts a :class:`~coevo.critters.gp.SteadyStateGP` behind the ask/tell
contract (breed, then insert by the replacement rule), :class:`FixedCases` scores newborns on
the run's cases. The driver runs a batch as ask, evaluate, tell (:meth:`Driver.run_batch`),
or hands the pool up to a summary's worth of births at once (:meth:`Driver.run_many`): the
pool's own compiled loop of births (:mod:`coevo.critters.compiled`), which gives the same
births bit for bit where the configuration allows it and is what keeps the paper's runs
fast (a Python call per birth would cost more than the birth).
"""

from __future__ import annotations

import numpy as np

from coevo.coevolution.encounters import ROLES
from coevo.critters.gp import Births, GPConfig, SteadyStateGP
from coevo.pools.aggregators import AGGREGATORS, aggregate_rows
from coevo.pools.contract import Asked, Told


class FixedCases:
    """The evaluator of a single pool: every newborn on the run's fitness cases (the cases,
    packed once, are the GP's: all of them, or ``draw`` of them drawn for each newborn)."""

    def __init__(self, gp: SteadyStateGP):
        self.gp = gp

    def evaluate(self, pools, me, asked: Asked, log=None) -> Told:
        gp = self.gp
        res, case_score, _ = gp.evaluate(asked.genomes, asked.ids[0])
        n, c = case_score.shape
        cases = (np.asarray(gp.last_drawn, dtype=np.int64) if gp.draw  # drawn per newborn
                 else np.tile(np.arange(c, dtype=np.int64), (n, 1)))
        return Told(cases, case_score, res.steps == gp.cfg.step_limit, detail=res)


class GPPool:
    """A steady-state GP pool behind the ask/tell contract (its state:
    :meth:`SteadyStateGP.snapshot`, the single-pool checkpoint's own format)."""

    role = ROLES[0]  # programs that run

    def __init__(self, gp: SteadyStateGP, name: str | None = None):
        self.gp = gp
        self.name = gp.species.name if name is None else name
        self._aggregate = AGGREGATORS[gp.cfg.aggregate]

    def batch_size(self, limit: int | None) -> int:
        """Births of the next batch: the GP's own rule (:meth:`SteadyStateGP.batch`)."""
        return self.gp.batch(limit)

    def ask(self, n: int) -> Asked:
        gp = self.gp
        kids, parents, rej = gp.species.breed(gp.rng_breed, gp.pool, n)
        return Asked(list(range(gp.born, gp.born + n)), kids, parents, rej)

    def tell(self, asked: Asked, told: Told) -> tuple[list[int], np.ndarray]:
        """Each newborn in turn replaces the slot its replacement rule draws (each draw
        reads the fitness the earlier insertions left), if admitted (``insertion =
        "if_better"``: only where fitter): the GP's own insertion
        (:meth:`SteadyStateGP.insert`)."""
        gp = self.gp
        fit = aggregate_rows(self._aggregate, told.scores)
        _, replaced = gp.insert(asked.genomes, asked.ids, fit, told.scores)
        gp.born += len(asked)
        return replaced.tolist(), fit

    def births(self, asked: Asked, told: Told, replaced: list[int],
               fit: np.ndarray) -> Births:
        """The batch as the run's log takes it."""
        res, rep = told.detail, np.asarray(replaced, dtype=np.int64)
        return Births(np.asarray(asked.ids), asked.parents, asked.genomes, told.scores,
                      res.steps, res.cause, res.cells, fit, rep >= 0, rep, res.critter_steps)

    def state(self):
        """The GP's snapshot (:meth:`SteadyStateGP.snapshot`: its own format, the fitness
        cases' scores rather than records of opponents)."""
        return self.gp.snapshot()

    def load(self, state: dict) -> None:
        self.gp.load_state(state)

    def run_many(self, limit: int | None = None) -> Births:
        """Up to ``limit`` births in the GP's compiled loop (one batch where the
        configuration does not allow it): :meth:`SteadyStateGP.step_many`."""
        return self.gp.step_many(limit)

    def initial(self) -> Births:
        """The initial pool, evaluated."""
        return self.gp.step()


class SinglePool:
    """The driver of one pool on fixed cases: ask, evaluate, tell, batch by batch
    (:meth:`run_batch`), or the pool's own many births at once (:meth:`run_many`)."""

    def __init__(self, pool: GPPool, evaluator: FixedCases):
        self.pools, self.evaluator = [pool], evaluator

    @property
    def pool(self) -> GPPool:
        return self.pools[0]

    def run_batch(self, limit: int | None = None) -> Births:
        me = self.pool
        if me.gp.born == 0:
            return me.initial()
        if me.gp.done:
            raise RuntimeError("the run is complete")
        asked = me.ask(me.batch_size(limit))
        told = self.evaluator.evaluate(self.pools, me, asked)
        replaced, fit = me.tell(asked, told)
        return me.births(asked, told, replaced, fit)

    def run_many(self, limit: int | None = None) -> Births:
        return self.pool.run_many(limit)


def single_pool(cfg: GPConfig, cases, seed, **draws) -> SinglePool:
    """The paper's run: one GP pool (``cfg``) on ``cases`` (``[(segments, start)]``);
    ``draws``: how each newborn draws its cases from them (``draw``, ``draw_rng``:
    :class:`SteadyStateGP`)."""
    gp = SteadyStateGP(cfg, cases, seed, **draws)
    return SinglePool(GPPool(gp), FixedCases(gp))
