"""Critters as a species: GP programs, unique by their printed form."""

from __future__ import annotations

from collections import Counter

import numpy as np

from coevo.critters import compiled
from coevo.critters.config import CritterConfig
from coevo.lang.generate import GeneratorConfig, ramped_programs
from coevo.lang.program import Program, packed_arrays, parse, print_texts
from coevo.lang.variation import VariationConfig, breed_fast
from coevo.limits import TriesExhaustedError
from coevo.pools import kernels
from coevo.pools.pool import Pool
from coevo.pools.selection import SELECTION
from coevo.pools.species import SPECIES

#: nodes at most in the children's buffers of one compiled breeding call
_BATCH_NODES = 1 << 22


class ProgramStore:
    """A pool's programs as 2-d arrays (row ``s``: slot ``s``, ``lens[s]`` nodes), what the
    compiled breeding reads; :meth:`sync` brings it up to date from the pool's changed
    slots."""

    def __init__(self) -> None:
        self.ops = np.zeros((0, 0), np.int8)
        self.ars = np.zeros((0, 0), np.int32)
        self.vals = np.zeros((0, 0), np.float64)
        self.lens = np.zeros(0, np.int64)
        self.hashes = np.zeros(0, np.uint64)  # per row, kept once hash_rows() was called
        self._hashed = False

    def _rebuild(self, genomes: list[Program], min_width: int = 0) -> None:
        n = len(genomes)
        width = max(64, min_width, 2 * max((len(g) for g in genomes), default=1))
        self.ops = np.zeros((max(n, 1), width), np.int8)
        self.ars = np.zeros((max(n, 1), width), np.int32)
        self.vals = np.zeros((max(n, 1), width), np.float64)
        self.lens = np.zeros(max(n, 1), np.int64)
        self.hashes = np.zeros(max(n, 1), np.uint64)
        self._hashed = False
        for s in range(n):
            self._put(s, genomes[s])

    def _put(self, s: int, g: Program) -> None:
        m = len(g)
        self.ops[s, :m] = g.op
        self.ars[s, :m] = g.arity
        self.vals[s, :m] = g.value
        self.lens[s] = m
        if self._hashed:
            self.hashes[s] = compiled.program_hash(g.op, g.arity, g.value.view(np.int64), m)

    def hash_rows(self) -> np.ndarray:
        """:attr:`hashes` (``compiled.program_hash`` of every row, for the compiled loops'
        uniqueness test), computed on first use, then kept up to date row by row."""
        if not self._hashed:
            compiled.hash_rows(self.ops, self.ars, self.vals.view(np.int64), self.lens,
                               self.hashes)
            self._hashed = True
        return self.hashes

    def sync(self, pool: Pool[Program], min_width: int = 0) -> None:
        genomes, changed = pool.genomes, pool.changed
        if len(genomes) != self.lens.shape[0] or self.ops.shape[1] < min_width or any(
                len(genomes[s]) > self.ops.shape[1] for s in changed):
            self._rebuild(genomes, min_width)
        elif len(changed) == 1:
            for s in changed:
                self._put(s, genomes[s])
        elif changed:  # one compiled call for the lot
            slots = np.fromiter(changed, np.int64, len(changed))
            compiled.put_rows(self.ops, self.ars, self.vals, self.lens, self.hashes,
                              self._hashed, slots,
                              *packed_arrays([genomes[s] for s in slots.tolist()]))
        changed.clear()


def kept_store(pool: Pool[Program]) -> ProgramStore | None:
    """The :class:`ProgramStore` kept on ``pool`` as it is (None before
    :func:`program_store` made one): rows the pool may not hold as Programs yet."""
    return getattr(pool, "_program_store", None)


def program_store(pool: Pool[Program], min_width: int = 0) -> ProgramStore:
    """The pool's :class:`ProgramStore`, rows at least ``min_width`` wide (made on first
    use, kept on the pool)."""
    store = kept_store(pool)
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
    pf = np.require(pf, np.float64, ["C", "W"])  # writable: the kernels' one signature
    code = getattr(select, "code", None)  # None: no compiled twin (or a plain function)
    genomes = pool.genomes
    max_size = variation.max_size
    kids: list[Program] = []
    parents = np.empty((n, 2), dtype=np.int64)
    pending: set[str] = set()
    if (code is not None and not variation.mutation_rate > 0.0 and len(genomes)
            and n * max_size <= _BATCH_NODES):
        # the batch in one compiled call, duplicates found by the programs' arrays (what
        # their texts are equal by; tested): the same draws, the same children
        store = program_store(pool)
        made, op, ar, val, off, par = compiled.breed_batch(
            compiled.breed_addresses(), rng, n,
            (pf, np.asarray(pool.ids, dtype=np.int64), store.hash_rows(), store.ops, store.ars,
             store.vals, store.lens),
            (code, tsize, variation.crossover_rate, variation.p_internal, max_size,
             max_tries))
        if made < n:
            raise TriesExhaustedError(f"no new unique offspring within {max_tries} tries: "
                                      "the pool has converged")
        texts = print_texts(op, ar, val, off)
        # one copy of the children's nodes (the buffers are sized for the longest), whose
        # views the children take: as Program.trusted of each one's own copy
        end = int(off[n])
        op, ar, val = op[:end].copy(), ar[:end].copy(), val[:end].copy()
        for a in (op, ar, val):
            a.setflags(write=False)
        return Program.many(op, ar, val, off, texts), par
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


@SPECIES.register("critter")
class CritterSpecies:
    """GP programs (flat prefix arrays), keyed by their Lisp text."""

    name = "critter"
    #: the side it plays in an encounter: it runs (coevo.coevolution.encounters.ROLES)
    role = "host"

    def __init__(self, cfg: CritterConfig, name: str = "critter"):
        self.cfg, self.name = cfg, name
        self._select = SELECTION[cfg.selection]

    @classmethod
    def of_pool(cls, cfg: CritterConfig, name: str) -> CritterSpecies:
        """The species of the pool ``name`` configured by ``cfg`` (what the driver calls)."""
        return cls(cfg, name)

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

    def describe_many(self, genomes: list[Program]) -> tuple[list, list, np.ndarray]:
        """:meth:`describe` of each, as columns (genome, size, material)."""
        return ([g.text for g in genomes], [len(g) for g in genomes],
                np.full(len(genomes), np.nan))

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
