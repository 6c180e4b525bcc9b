"""Critters as a species: GP programs, unique by their printed form."""

from __future__ import annotations

from collections import Counter

import numpy as np

from coevo.critters import compiled
from coevo.critters.config import CritterConfig
from coevo.lang.generate import GeneratorConfig, ramped_programs
from coevo.lang.program import Program, parse
from coevo.lang.variation import VariationConfig, breed_fast
from coevo.limits import TriesExhaustedError
from coevo.pools import kernels
from coevo.pools.pool import Pool
from coevo.pools.selection import SELECTION
from coevo.pools.species import SPECIES


class ProgramStore:
    """A pool's programs as 2-d arrays (row ``s``: slot ``s``, ``lens[s]`` nodes), what the
    compiled breeding reads; :meth:`sync` brings it up to date from the pool's changed
    slots."""

    def __init__(self) -> None:
        self.ops = np.zeros((0, 0), np.int8)
        self.ars = np.zeros((0, 0), np.int32)
        self.vals = np.zeros((0, 0), np.float64)
        self.lens = np.zeros(0, np.int64)
        self.hashes = np.zeros(0, np.uint64)  # per row, as of the last hash_rows()

    def _rebuild(self, genomes: list[Program], min_width: int = 0) -> None:
        n = len(genomes)
        width = max(64, min_width, 2 * max((len(g) for g in genomes), default=1))
        self.ops = np.zeros((max(n, 1), width), np.int8)
        self.ars = np.zeros((max(n, 1), width), np.int32)
        self.vals = np.zeros((max(n, 1), width), np.float64)
        self.lens = np.zeros(max(n, 1), np.int64)
        self.hashes = np.zeros(max(n, 1), np.uint64)
        for s in range(n):
            self._put(s, genomes[s])

    def _put(self, s: int, g: Program) -> None:
        m = len(g)
        self.ops[s, :m] = g.op
        self.ars[s, :m] = g.arity
        self.vals[s, :m] = g.value
        self.lens[s] = m

    def hash_rows(self) -> np.ndarray:
        """:attr:`hashes` brought up to date (``compiled.program_hash`` of every row), for
        the compiled loop's uniqueness test."""
        compiled.hash_rows(self.ops, self.ars, self.vals.view(np.int64), self.lens,
                           self.hashes)
        return self.hashes

    def sync(self, pool: Pool[Program], min_width: int = 0) -> None:
        genomes, changed = pool.genomes, pool.changed
        if len(genomes) != self.lens.shape[0] or self.ops.shape[1] < min_width or any(
                len(genomes[s]) > self.ops.shape[1] for s in changed):
            self._rebuild(genomes, min_width)
        else:
            for s in changed:
                self._put(s, genomes[s])
        changed.clear()


def _store(pool: Pool[Program], min_width: int = 0) -> ProgramStore:
    """The pool's :class:`ProgramStore`, rows at least ``min_width`` wide (made on first
    use, kept on the pool)."""
    store = getattr(pool, "_program_store", None)
    if store is None:
        store = pool._program_store = ProgramStore()
        store._rebuild(pool.genomes, min_width)
        pool.changed.clear()
    else:
        store.sync(pool, min_width)
    return store


def breed_unique(rng: np.random.Generator, pool: Pool[Program], n: int, select, tsize: int,
                 variation: VariationConfig, generator: GeneratorConfig,
                 max_tries: int, fitness: np.ndarray | None = None
                 ) -> tuple[list[Program], np.ndarray]:
    """``n`` offspring of tournament-selected parents, each new to the pool and to the
    batch and within the size limit (bred again otherwise); returns them and their parents'
    ids ``(n, 2)``. Parents are selected on ``fitness`` (default: the pool's)."""
    pf = pool.fitness if fitness is None else fitness
    pf = np.ascontiguousarray(pf, dtype=np.float64)
    code = _SELECT_CODE.get(select)
    genomes = pool.genomes
    max_size = variation.max_size
    kids: list[Program] = []
    parents = np.empty((n, 2), dtype=np.int64)
    pending: set[str] = set()
    if code is not None and not variation.mutation_rate > 0.0 and len(genomes):
        # one compiled call per child within the size limit: the same draws (tested)
        store = _store(pool)
        for k in range(n):
            left, found = max_tries, False
            while left > 0 and not found:
                tries, a, b, crossed, op, ar, val = kernels.breed_child(
                    rng, pf, tsize, code, variation.crossover_rate, variation.p_internal,
                    store.ops, store.ars, store.vals, store.lens, max_size, left)
                left -= tries
                if a < 0:
                    break
                child = Program.trusted(op, ar, val) if crossed else genomes[a]
                key = child.text
                if key in pool or key in pending:
                    continue
                pending.add(key)
                kids.append(child)
                parents[k] = (pool.ids[a], pool.ids[b])
                found = True
            if not found:
                raise TriesExhaustedError(f"no new unique offspring within {max_tries} tries: "
                                          "the pool has converged")
        return kids, parents
    for k in range(n):
        for _ in range(max_tries):
            if code is None:
                a = select(rng, pf, tsize)
                b = select(rng, pf, tsize)
            else:  # the same draws, one compiled call
                a, b = kernels.select_pair(rng, pf, tsize, code)
            child = breed_fast(rng, genomes[a], genomes[b], variation, generator)
            if child.op.shape[0] > max_size:
                continue
            key = child.text
            if key in pool or key in pending:
                continue
            pending.add(key)
            kids.append(child)
            parents[k] = (pool.ids[a], pool.ids[b])
            break
        else:
            raise TriesExhaustedError(f"no new unique offspring within {max_tries} tries: "
                                      "the pool has converged")
    return kids, parents


#: the registered selection rules that have a compiled twin
_SELECT_CODE = {SELECTION[name]: code for name, code in kernels.SELECT_CODES.items()}


@SPECIES.register("critter")
class CritterSpecies:
    """GP programs (flat prefix arrays), keyed by their Lisp text."""

    name = "critter"

    def __init__(self, cfg: CritterConfig):
        self.cfg = cfg
        self._select = SELECTION[cfg.selection]

    def key(self, genome: Program) -> str:
        return genome.text

    def initial(self, rng: np.random.Generator, n: int) -> tuple[list[Program], Counter]:
        return ramped_programs(rng, n, self.cfg.generator), Counter()

    def breed(self, rng: np.random.Generator, pool: Pool[Program], n: int,
              fitness: np.ndarray | None = None) -> tuple[list[Program], np.ndarray, Counter]:
        c = self.cfg
        kids, parents = breed_unique(rng, pool, n, self._select, c.tournament_size,
                                     c.variation, c.generator, c.max_breed_tries, fitness)
        return kids, parents, Counter()

    def describe(self, genome: Program) -> dict:
        return {"genome": genome.text, "size": len(genome), "material": float("nan")}

    def stats(self, genomes: list[Program]) -> dict[str, float]:
        return {"mean_size": float(np.mean([len(g) for g in genomes])),
                "mean_material": float("nan")}

    def encode(self, genome: Program) -> str:
        return genome.text

    def decode(self, data: str) -> Program:
        return parse(data)

    def champion_file(self, genome: Program, ident: int, epoch: int, run_name: str
                      ) -> tuple[str, str]:
        return "lisp", f";; critter {ident}, epoch {epoch}\n{genome.text}\n"
