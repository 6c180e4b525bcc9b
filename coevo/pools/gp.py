"""Steady-state genetic programming (the paper's SSGP): select, breed, evaluate, insert.

Offspring are bred and evaluated in batches of ``batch_size`` through the engine's batch
entry point (both cores); ``batch_size = 1`` is the paper's algorithm exactly. Every random
draw comes from streams spawned off the run's ``SeedSequence``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from coevo.engine.batch import simulate_batch
from coevo.lang.generate import GeneratorConfig, ramped_programs
from coevo.lang.program import Program, parse
from coevo.lang.variation import VariationConfig, breed
from coevo.pools.aggregators import AGGREGATORS
from coevo.pools.pool import Pool
from coevo.pools.selection import REPLACEMENT, SELECTION


@dataclass(frozen=True)
class GPConfig:
    """The steady-state GP of one pool (defaults: the paper's, where it says)."""

    pool_size: int = 1000
    individuals: int = 40000
    batch_size: int = 1
    selection: str = "tournament"
    tournament_size: int = 7
    replacement: str = "inverse_tournament"
    replacement_size: int = 7
    insertion: str = "always"  # or "if_better": the newborn must beat the one it replaces
    aggregate: str = "mean"
    steps: int = 300
    max_breed_tries: int = 10_000
    generator: GeneratorConfig = field(default_factory=GeneratorConfig)
    variation: VariationConfig = field(default_factory=VariationConfig)

    def __post_init__(self) -> None:
        if self.pool_size < 2:
            raise ValueError("pool_size must be at least 2")
        if self.individuals < self.pool_size:
            raise ValueError(f"individuals ({self.individuals}) counts the initial pool, so it "
                             f"must be at least pool_size ({self.pool_size})")
        if not self.batch_size >= 1:
            raise ValueError("batch_size must be at least 1")
        for name, reg in (("selection", SELECTION), ("replacement", REPLACEMENT),
                          ("aggregate", AGGREGATORS)):
            if getattr(self, name) not in reg:
                raise ValueError(f"{name}: unknown {name} {getattr(self, name)!r}; known: "
                                 f"{', '.join(reg.names())}")
        if self.insertion not in ("always", "if_better"):
            raise ValueError(f"insertion must be 'always' or 'if_better', not {self.insertion!r}")
        if self.tournament_size < 1 or self.replacement_size < 1:
            raise ValueError("tournament sizes must be at least 1")


@dataclass
class Births:
    """The individuals of one batch, as evaluated, in birth order."""

    ids: np.ndarray
    parents: np.ndarray  # (n, 2), -1 for the initial pool
    programs: list[Program]
    case_fitness: np.ndarray  # (n, n_cases)
    case_steps: np.ndarray
    case_cause: np.ndarray
    fitness: np.ndarray
    inserted: np.ndarray
    replaced: np.ndarray  # id of the individual replaced, -1 if none
    critter_steps: int


class SteadyStateGP:
    """One steady-state GP run over fixed fitness cases; ``step()`` does one batch."""

    def __init__(self, cfg: GPConfig, cases: Sequence, seed: int | np.random.SeedSequence):
        self.cfg = cfg
        self.cases = list(cases)
        self.n_cases = len(self.cases)
        if self.n_cases == 0:
            raise ValueError("no fitness cases")
        ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        init_ss, breed_ss, replace_ss = ss.spawn(3)
        self.rng_init = np.random.default_rng(init_ss)
        self.rng_breed = np.random.default_rng(breed_ss)
        self.rng_replace = np.random.default_rng(replace_ss)
        self.pool: Pool[Program] = Pool(key=str)
        self.case_fitness: list[np.ndarray] = []  # per slot
        self.born = 0
        self._aggregate = AGGREGATORS[cfg.aggregate]
        self._select = SELECTION[cfg.selection]
        self._replace = REPLACEMENT[cfg.replacement]

    @property
    def done(self) -> bool:
        return self.born >= self.cfg.individuals

    def _evaluate(self, programs: list[Program]):
        res = simulate_batch(programs, self.cases, steps=self.cfg.steps)
        fit = res.fitness
        return res, fit, self._aggregate(fit)

    def step(self, limit: int | None = None) -> Births:
        """Evaluate the initial pool (first call) or breed, evaluate and insert one batch of
        ``batch_size`` (or fewer: ``limit``, so that a caller's log lands on round numbers)."""
        if self.done:
            raise RuntimeError("the run is complete")
        if self.born == 0:
            return self._initial()
        n = min(self.cfg.batch_size, self.cfg.individuals - self.born)
        if limit is not None:
            n = max(1, min(n, limit))
        kids, parents = self._breed(n)
        res, case_fit, fit = self._evaluate(kids)
        ids = np.arange(self.born, self.born + n)
        inserted = np.zeros(n, dtype=bool)
        replaced = np.full(n, -1, dtype=np.int64)
        pf = self.pool.fitness
        for k in range(n):
            slot = self._replace(self.rng_replace, pf, self.cfg.replacement_size)
            if self.cfg.insertion == "if_better" and not fit[k] > pf[slot]:
                continue
            replaced[k] = self.pool.ids[slot]
            self.pool.replace(slot, kids[k], int(ids[k]), float(fit[k]))
            self.case_fitness[slot] = case_fit[k]
            pf[slot] = fit[k]
            inserted[k] = True
        self.born += n
        return Births(ids, parents, kids, case_fit, res.steps, res.cause, fit, inserted, replaced,
                      res.critter_steps)

    def _initial(self) -> Births:
        cfg = self.cfg
        progs = ramped_programs(self.rng_init, cfg.pool_size, cfg.generator)
        res, case_fit, fit = self._evaluate(progs)
        for k, p in enumerate(progs):
            self.pool.add(p, k, float(fit[k]))
            self.case_fitness.append(case_fit[k])
        n = len(progs)
        self.born = n
        return Births(np.arange(n), np.full((n, 2), -1), progs, case_fit, res.steps, res.cause,
                      fit, np.ones(n, dtype=bool), np.full(n, -1), res.critter_steps)

    def _breed(self, n: int) -> tuple[list[Program], np.ndarray]:
        cfg = self.cfg
        return breed_unique(self.rng_breed, self.pool, n, self._select, cfg.tournament_size,
                            cfg.variation, cfg.generator, cfg.max_breed_tries)

    # -- state, for checkpoints ------------------------------------------------------
    def state(self) -> dict:
        """Everything needed to continue this run exactly (JSON-serialisable)."""
        return {
            "born": self.born,
            "programs": list(self.pool.keys),
            "ids": list(self.pool.ids),
            "fitness": self.pool.fitness.tolist(),
            "case_fitness": [c.tolist() for c in self.case_fitness],
            "rng": [r.bit_generator.state for r in
                    (self.rng_init, self.rng_breed, self.rng_replace)],
        }

    def load_state(self, state: dict) -> None:
        self.born = int(state["born"])
        self.pool = Pool(key=str)
        for text, ident, f in zip(state["programs"], state["ids"], state["fitness"],
                                  strict=True):
            self.pool.add(parse(text), int(ident), float(f), key=text)
        self.case_fitness = [np.asarray(c, dtype=np.float64) for c in state["case_fitness"]]
        for r, s in zip((self.rng_init, self.rng_breed, self.rng_replace), state["rng"],
                        strict=True):
            r.bit_generator.state = s


def breed_unique(rng: np.random.Generator, pool: Pool[Program], n: int, select, tsize: int,
                 variation: VariationConfig, generator: GeneratorConfig,
                 max_tries: int) -> tuple[list[Program], np.ndarray]:
    """``n`` offspring of tournament-selected parents, each new to the pool and to the
    batch and within the size limit (bred again otherwise); returns them and their parents'
    ids ``(n, 2)``."""
    pf = pool.fitness
    kids: list[Program] = []
    parents = np.empty((n, 2), dtype=np.int64)
    pending: set[str] = set()
    for k in range(n):
        for _ in range(max_tries):
            a = select(rng, pf, tsize)
            b = select(rng, pf, tsize)
            child = breed(rng, pool.genomes[a], pool.genomes[b], variation, generator)
            if len(child) > variation.max_size:
                continue
            key = child.text
            if key in pool or key in pending:
                continue
            pending.add(key)
            kids.append(child)
            parents[k] = (pool.ids[a], pool.ids[b])
            break
        else:
            raise RuntimeError(f"no new unique offspring within {max_tries} tries: the pool "
                               "has converged")
    return kids, parents
