"""Steady-state genetic programming (the paper's SSGP): select, breed, evaluate, insert.

Offspring are bred and evaluated in batches of ``batch_size`` through the engine's batch
entry point (both cores); ``batch_size = 1`` is the paper's algorithm exactly. Every random
draw comes from streams spawned off the run's ``SeedSequence``.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from coevo import limits
from coevo.critters import compiled
from coevo.critters.config import CritterConfig
from coevo.critters.species import CritterSpecies, kept_store, program_store
from coevo.engine.noise import NoiseConfig
from coevo.engine.prepared import PreparedCases
from coevo.engine.scores import CODE_PAPER, SCORES, check_score, score_of
from coevo.engine.trial import CELL, STEP_LIMIT
from coevo.lang.program import Printer, Program, parse, print_texts
from coevo.limits import TriesExhaustedError
from coevo.pools import kernels
from coevo.pools.aggregators import AGGREGATORS, aggregate_rows
from coevo.pools.pool import Pool
from coevo.pools.selection import REPLACEMENT, SELECTION

#: nodes at most in the compiled loop's program store (pool size times size limit) and in
#: one call's children (births times size limit): larger runs go batch by batch
_STORE_NODES = 1 << 22



@dataclass(frozen=True)
class GPConfig(CritterConfig):
    """The steady-state GP of one pool on fixed fitness cases (defaults: the paper's).

    ``individuals`` counts every individual evaluated, the initial pool included;
    ``insertion`` ``"if_better"`` inserts a newborn only where it beats the one it would
    replace; ``aggregate`` names how case scores make a fitness; ``score`` names what one
    trial is worth (:data:`~coevo.engine.scores.SCORES`: ``paper``, ``coverage``,
    ``paper_x_coverage``), ``cell`` the side of the coverage grid's cells; ``noise`` the
    sensor and motor noise of every trial (off by default), keyed by the individual's id
    and the case index.
    """

    individuals: int = 40000
    insertion: str = "always"
    aggregate: str = "mean"
    step_limit: int = STEP_LIMIT
    score: str = "paper"
    cell: float = CELL
    noise: NoiseConfig = field(default_factory=NoiseConfig)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.individuals < self.pool_size:
            raise ValueError(f"individuals ({self.individuals}) counts the initial pool, so it "
                             f"must be at least pool_size ({self.pool_size})")
        if self.aggregate not in AGGREGATORS:
            raise ValueError(f"aggregate: unknown aggregate {self.aggregate!r}; known: "
                             f"{', '.join(AGGREGATORS.names())}")
        if self.insertion not in ("always", "if_better"):
            raise ValueError(f"insertion must be 'always' or 'if_better', not {self.insertion!r}")
        if self.step_limit < 1:
            raise ValueError("step_limit must be at least 1")
        check_score(self.score, self.cell)
        limits.check_max("individuals", self.individuals, limits.MAX_INDIVIDUALS)
        limits.check_max("step_limit", self.step_limit, limits.MAX_STEP_LIMIT)


class Births:
    """The individuals of one batch, as evaluated, in birth order.

    The programs are given as :class:`Program` objects, or (what the compiled loop makes)
    as prefix arrays stored back to back, ``code = (op, arity, value, offsets)``: then the
    objects are made only when :attr:`programs` is read, and :meth:`texts` prints them all
    in one compiled call (a run's log needs their text, not the objects)."""

    __slots__ = ("ids", "parents", "case_score", "case_steps", "case_cause", "case_cells",
                 "fitness", "inserted", "replaced", "critter_steps", "code", "_programs")

    def __init__(self, ids: np.ndarray, parents: np.ndarray, programs: list[Program] | None,
                 case_score: np.ndarray, case_steps: np.ndarray, case_cause: np.ndarray,
                 case_cells: np.ndarray, fitness: np.ndarray, inserted: np.ndarray,
                 replaced: np.ndarray, critter_steps: int, code: tuple | None = None) -> None:
        if (programs is None) == (code is None):
            raise ValueError("give the programs as objects or as code, not both or neither")
        self.ids, self.parents = ids, parents  # parents (n, 2), -1 for the initial pool
        self.case_score, self.case_steps = case_score, case_steps  # (n, n_cases)
        self.case_cause, self.case_cells = case_cause, case_cells
        self.fitness, self.inserted = fitness, inserted
        self.replaced = replaced  # id of the individual replaced, -1 if none
        self.critter_steps = critter_steps
        self.code = code
        self._programs = programs

    def __len__(self) -> int:
        return len(self.ids)

    @property
    def programs(self) -> list[Program]:
        if self._programs is None:
            op, ar, val, off = self.code
            self._programs = Program.many(op, ar, val, off)
        return self._programs

    @property
    def sizes(self) -> np.ndarray:
        if self.code is not None:
            return np.diff(self.code[3]).astype(np.int64)
        return np.array([len(p) for p in self._programs], dtype=np.int64)

    def texts(self, printer: Printer | None = None) -> list[str]:
        """The programs' texts; ``printer``: the :class:`Printer` to print code with (one
        per thread: a printer is not shared between threads)."""
        printer = printer or Printer()
        if self.code is None:  # printed already where bred (their key), else by ``printer``
            return [p.__dict__.get("text") or printer.text(p.op, p.arity, p.value)
                    for p in self._programs]
        op, ar, val, off = self.code
        return printer.texts(op, ar, val, off)


def gather_rows(store: tuple[np.ndarray, ...], slots: list[int]) -> tuple[np.ndarray, ...]:
    """Rows ``slots`` of a program store's ``(ops, ars, vals, lens)``, back to back:
    ``(op, arity, value, offsets)`` (copies)."""
    ops, ars, vals, all_lens = store
    lens = all_lens[slots]
    off = np.zeros(len(slots) + 1, np.int64)
    np.cumsum(lens, out=off[1:])
    rows = np.repeat(slots, lens)
    cols = np.arange(off[-1]) - np.repeat(off[:-1], lens)
    return ops[rows, cols], ars[rows, cols], vals[rows, cols], off


def _used_copy(store) -> tuple[np.ndarray, ...]:
    """A program store's ``(ops, ars, vals, lens)``, copied as wide as its longest row
    (its rows are twice the size limit wide, for the children to come)."""
    w = max(int(store.lens.max(initial=0)), 1)
    return (store.ops[:, :w].copy(), store.ars[:, :w].copy(), store.vals[:, :w].copy(),
            store.lens.copy())


class PrintedTexts:
    """Texts of programs by birth id, printed once: what the checkpoints of a compiled run
    print (its pool's programs are rows of the program store until read), kept for the next
    checkpoint and filled from the births table's texts of the same flush, so that a child
    is printed once, not at every checkpoint it stays in the pool for. A birth id names one
    program for good, so a text kept is never stale. Used by writer threads (a lock)."""

    def __init__(self) -> None:
        self._texts: dict[int, str] = {}
        self._lock = threading.Lock()

    def add(self, ids, texts) -> None:
        """Remember ``texts[k]`` as the text of birth ``ids[k]``."""
        with self._lock:
            self._texts.update(zip(ids, texts, strict=True))

    def take(self, ids: list[int]) -> list[str | None]:
        """The texts of ``ids`` (None where not kept); only these are kept afterwards."""
        with self._lock:
            got = [self._texts.get(i) for i in ids]
            self._texts = {i: t for i, t in zip(ids, got, strict=True) if t is not None}
        return got


class GPSnapshot:
    """A :meth:`SteadyStateGP.state` whose programs ``slots`` are still rows of a copy of
    the program store (``store``: ``(ops, ars, vals, lens)``; copying the whole arrays is
    cheaper in the run's thread than gathering the rows), and whose case scores are the
    slots' arrays (made lists by :meth:`state`, off the run's thread)."""

    def __init__(self, state: dict, slots: list[int], store: tuple | None,
                 printed: PrintedTexts | None = None):
        self._state, self._slots, self._store = state, slots, store
        self._printed = printed
        self._listed = False  # the case scores are still arrays

    def add(self, key: str, value) -> None:
        """One more entry of the state (a subclass's own, JSON-serialisable)."""
        self._state[key] = value

    def state(self, printer: Printer | None = None) -> dict:
        """The state, every program as its text (printed by ``printer``, default the
        calling thread's shared one: a printer belongs to one thread; a text the
        :class:`PrintedTexts` given keeps is not printed again)."""
        st = self._state
        if not self._listed:
            st["case_score"] = [c.tolist() for c in st["case_score"]]
            self._listed = True
        if self._store is not None:
            programs, ids = st["programs"], st["ids"]
            kept = self._printed.take([ids[s_] for s_ in self._slots]) \
                if self._printed is not None else [None] * len(self._slots)
            todo = []
            for s_, t in zip(self._slots, kept, strict=True):
                if t is None:
                    todo.append(s_)
                else:
                    programs[s_] = t
            if todo:
                rows = gather_rows(self._store, todo)
                texts = printer.texts(*rows) if printer is not None else print_texts(*rows)
                for s_, t in zip(todo, texts, strict=True):
                    programs[s_] = t
                if self._printed is not None:
                    self._printed.add([ids[s_] for s_ in todo], texts)
            self._store = None
        return st


class SteadyStateGP:
    """One steady-state GP run over fixed fitness cases; ``step()`` does one batch."""

    #: how the fitness cases are packed for the engine (a subclass may need more of a trial)
    cases_type: type[PreparedCases] = PreparedCases

    def __init__(self, cfg: GPConfig, cases: Sequence, seed: int | np.random.SeedSequence,
                 *, draw: int = 0, draw_rng: np.random.Generator | None = None):
        """``draw`` > 0: each newborn (the initial pool included) is evaluated on ``draw``
        of the ``cases`` drawn for it, uniformly with replacement, by ``draw_rng`` (its own
        stream); 0: every newborn on every case."""
        self.cfg = cfg
        if draw < 0 or (draw > 0) != (draw_rng is not None):
            raise ValueError("draw > 0 needs its own draw_rng, and draw 0 none")
        self.draw, self.rng_draw = int(draw), draw_rng
        self.species = CritterSpecies(cfg)
        self.cases = list(cases)
        self.n_cases = len(self.cases)
        if self.n_cases == 0:
            raise ValueError("no fitness cases")
        ss = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
        init_ss, breed_ss, replace_ss = ss.spawn(3)
        self.rng_init = np.random.default_rng(init_ss)
        self.rng_breed = np.random.default_rng(breed_ss)
        self.rng_replace = np.random.default_rng(replace_ss)
        self._pool: Pool[Program] = Pool(key=self.species.key)
        #: slots whose genome and key the compiled loop changed but the pool does not hold
        #: yet (their programs are the program store's rows): see :attr:`pool`
        self._stale: set[int] = set()
        self.case_score: list[np.ndarray] = []  # per slot
        self.born = 0
        self._aggregate = AGGREGATORS[cfg.aggregate]
        self._score = SCORES[cfg.score]
        self._replace = REPLACEMENT[cfg.replacement]
        self._replace_code = self._replace.code  # None: no compiled twin
        self._exhausted = False  # the compiled loop's last birth found no new child
        #: texts of the compiled loop's children already printed (for the checkpoints)
        self.printed = PrintedTexts()
        # the noise is keyed by the run's seed (a SeedSequence's entropy, if given one)
        noise_seed = seed.entropy if isinstance(seed, np.random.SeedSequence) else seed
        if not isinstance(noise_seed, int | np.integer):
            noise_seed = 0
        self._prepared = self.cases_type(self.cases, cfg.step_limit, cfg.cell,
                                       sensor_noise=cfg.noise.sensor,
                                       motor_noise=cfg.noise.motor, seed=int(noise_seed))

    @property
    def done(self) -> bool:
        return self.born >= self.cfg.individuals

    @property
    def prepared(self) -> PreparedCases:
        """The fitness cases as packed for the engine (a :attr:`cases_type`)."""
        return self._prepared

    @property
    def pool(self) -> Pool[Program]:
        """The pool, every slot's genome and key up to date. The compiled loop leaves the
        slots it filled as rows of the program store only (their ids and fitness are
        set at once): they become Programs, printed, when the pool is read."""
        if self._stale:
            self._settle()
        return self._pool

    @pool.setter
    def pool(self, pool: Pool[Program]) -> None:
        self._pool, self._stale = pool, set()

    @property
    def fitness(self) -> np.ndarray:
        """The pool's fitness by slot (a live read-only view), without settling the pool."""
        return self._pool.fitness

    def _settle(self) -> None:
        slots = sorted(self._stale)
        self._stale = set()
        op, ar, val, off = self._rows(slots)
        for a in (op, ar, val):
            a.setflags(write=False)
        texts = print_texts(op, ar, val, off)  # what Program.text prints
        pool = self._pool
        pool.replace_many(slots, Program.many(op, ar, val, off, texts),
                          [pool.ids[s_] for s_ in slots], pool.fitness[slots].tolist(), texts)
        pool.changed.difference_update(slots)  # the store holds them already

    def _rows(self, slots: list[int]) -> tuple[np.ndarray, ...]:
        """The program store's rows ``slots``, back to back (copies)."""
        store = kept_store(self._pool)
        return gather_rows((store.ops, store.ars, store.vals, store.lens), slots)

    def member_sizes(self) -> np.ndarray:
        """Every slot's program size (nodes), without settling the pool."""
        if self._stale:
            return kept_store(self._pool).lens[:len(self._pool)].copy()
        return np.fromiter((len(g) for g in self._pool.genomes), np.int64, len(self._pool))

    def best_slot(self) -> int:
        """:meth:`Pool.best` without settling the pool (it reads fitness and ids only)."""
        return self._pool.best()

    def member_id(self, slot: int) -> int:
        return int(self._pool.ids[slot])

    def member_text(self, slot: int) -> str:
        """Slot ``slot``'s program text, without settling the pool."""
        if slot not in self._stale:
            return self._pool.keys[slot]
        op, ar, val, off = self._rows([slot])
        return print_texts(op, ar, val, off)[0]

    def _evaluate(self, programs: list[Program], first_id: int):
        """Every program on every case (the cases packed once: one offspring at a time is
        the paper's algorithm, and packing per call cost more than small trials); the
        programs are the individuals ``first_id, first_id + 1, ...`` (the noise's key)."""
        ids = np.arange(first_id, first_id + len(programs)) if self.cfg.noise.on else None
        drawn = None
        if self.draw:
            drawn = self.rng_draw.integers(self.n_cases, size=(len(programs), self.draw))
            self.last_drawn = drawn
        res, paper = self._prepared.run(programs, ids, drawn)
        # the paper's score comes out of the compiled trials; any other rule is applied here
        score = paper if self._score.code == CODE_PAPER else score_of(self.cfg.score, res,
                                                                      self.cfg.cell)
        return res, score, aggregate_rows(self._aggregate, score)

    def evaluate(self, programs: list[Program], first_id: int):
        """``(trials, case scores, fitness)`` of ``programs`` on the run's fitness cases
        (the evaluator of the single-pool driver: ``coevo.driver.fixed``)."""
        return self._evaluate(programs, first_id)

    def batch(self, limit: int | None = None) -> int:
        """How many the next batch breeds: ``batch_size``, fewer at the run's end, or
        ``limit`` when smaller (a caller's log then lands on round numbers), at least 1."""
        n = min(self.cfg.batch_size, self.cfg.individuals - self.born)
        return n if limit is None else max(1, min(n, limit))

    def step(self, limit: int | None = None) -> Births:
        """Evaluate the initial pool (first call) or breed, evaluate and insert one batch of
        ``batch_size`` (or fewer: ``limit``, so that a caller's log lands on round numbers)."""
        if self.done:
            raise RuntimeError("the run is complete")
        if self.born == 0:
            return self._initial()
        n = self.batch(limit)
        kids, parents, _ = self.species.breed(self.rng_breed, self.pool, n)
        res, case_score, fit = self._evaluate(kids, self.born)
        ids = np.arange(self.born, self.born + n)
        inserted, replaced = self.insert(kids, ids, fit, case_score)
        self.born += n
        return Births(ids, parents, kids, case_score, res.steps, res.cause, res.cells, fit,
                      inserted, replaced, res.critter_steps)

    def insert(self, kids: list[Program], ids, fit: np.ndarray, case_score: np.ndarray,
               selection: np.ndarray | None = None, value: np.ndarray | None = None,
               placed: Callable[[int, int], None] | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
        """Insert evaluated newborns one after another (the one insertion loop of this
        GP, the driver's single pool and the novelty pool): each replaces the slot the
        replacement rule draws on ``selection`` (default: the pool's fitness, a live view),
        unless ``insertion = "if_better"`` and its ``value`` (default: its fitness) does
        not beat that slot's; an inserted newborn's value is in ``selection`` before the
        next draw, and ``placed(slot, k)`` is called for it. Returns ``(inserted,
        replaced)`` per newborn (the id replaced, -1 for none)."""
        n = len(kids)
        pool = self.pool
        live = selection is None
        sel = pool.fitness if live else selection  # the view follows the replacements
        value = fit if value is None else value
        inserted = np.zeros(n, dtype=bool)
        replaced = np.full(n, -1, dtype=np.int64)
        if_better = self.cfg.insertion == "if_better"
        size, code = self.cfg.replacement_size, self._replace_code
        for k in range(n):
            if code is None:
                slot = self._replace(self.rng_replace, sel, size)
            else:  # the same draws, compiled
                slot = kernels.replace_slot(self.rng_replace, sel, size, code)
            if if_better and not value[k] > sel[slot]:
                continue
            replaced[k] = pool.ids[slot]
            pool.replace(slot, kids[k], int(ids[k]), float(fit[k]))
            self.case_score[slot] = case_score[k]
            if not live:
                sel[slot] = value[k]
            if placed is not None:
                placed(slot, k)
            inserted[k] = True
        return inserted, replaced

    def _compiled_loop(self) -> bool:
        """Whether :meth:`step_many` can run births in one compiled call: batches of one,
        no mutation, one fitness case scored by the paper's score with a built-in
        aggregate, and selection and replacement rules with compiled twins."""
        c = self.cfg
        return (c.batch_size == 1 and not c.variation.mutation_rate > 0.0
                and c.variation.max_size * max(len(self._pool), 1) <= _STORE_NODES
                and self.n_cases == 1 and not self.draw and self._score.code == CODE_PAPER
                and self._aggregate.one_case_is_identity
                and self._replace_code is not None
                and SELECTION[c.selection].code is not None and len(self._pool) > 0)

    def step_many(self, limit: int | None = None) -> Births:
        """Up to ``limit`` births (default: the rest of the run) as :meth:`step` would make
        them one batch after another, the same births bit for bit, in one compiled call
        where the configuration allows (:mod:`coevo.critters.compiled`); otherwise one
        :meth:`step`."""
        if self.done:
            raise RuntimeError("the run is complete")
        if self._exhausted:
            self._raise_exhausted()
        if self.born == 0 or not self._compiled_loop():
            return self.step(limit)
        n = self.cfg.individuals - self.born
        if limit is not None:
            n = max(1, min(n, limit))
        return self._births_compiled(min(n, max(1, _STORE_NODES // self.cfg.variation.max_size)))

    def _raise_exhausted(self) -> None:
        self._exhausted = False
        raise TriesExhaustedError(f"no new unique offspring within {self.cfg.max_breed_tries} "
                                  "tries: the pool has converged")

    def _births_compiled(self, n: int) -> Births:
        c, v, pool = self.cfg, self.cfg.variation, self._pool
        store = program_store(pool, v.max_size)
        fitness = np.array(pool.fitness, dtype=np.float64)
        ids = np.asarray(pool.ids, dtype=np.int64)
        prep = self._prepared
        nc = prep.n_cases
        o_op = np.empty(n * v.max_size, np.int8)
        o_ar = np.empty(n * v.max_size, np.int32)
        o_val = np.empty(n * v.max_size, np.float64)
        o_off = np.zeros(n + 1, np.int64)
        outs = (o_op, o_ar, o_val, o_off, np.empty((n, 2), np.int64),
                np.zeros((n, nc), np.int64), np.zeros((n, nc), np.int8),
                np.zeros((n, nc), np.float64), np.zeros((n, nc), np.float64),
                np.zeros((n, nc), np.int64), np.zeros((n, nc), np.int64),
                np.zeros((n, nc), np.int64), np.zeros((n, nc), np.float64),
                np.zeros(n, np.float64), np.zeros(n, np.bool_), np.full(n, -1, np.int64),
                np.full(n, -1, np.int64))
        motion, moving, _, sig_s, sig_m, seed = prep.dyn
        cases = (prep.segs, prep.seg_off, prep.grid, prep.course, prep.pose, prep.origin,
                 prep.step_limit, max(prep.max_segs, 1), prep.cell, motion, moving, sig_s,
                 sig_m, seed)
        breed = (SELECTION[c.selection].code, c.tournament_size, v.crossover_rate,
                 v.p_internal, v.max_size, c.max_breed_tries, self._replace_code,
                 c.replacement_size, c.insertion == "if_better")
        made = compiled.births_loop(
            compiled.addresses(), self.rng_breed, self.rng_replace, n, self.born,
            (fitness, ids, store.hash_rows(), store.ops, store.ars, store.vals, store.lens),
            breed, cases, outs)
        (_, _, _, _, parents, steps, cause, _, _, _, _, cells, score, fit, inserted,
         replaced, slots) = (o[:made] if i != 3 else o for i, o in enumerate(outs))
        off = o_off[:made + 1]
        for a in (o_op, o_ar, o_val, off):
            a.setflags(write=False)  # the children's arrays: their Programs take views
        first = self.born
        # the pool as the births left it: the last child inserted in each slot (one after
        # another, each insertion replaces the slot's occupant, so the others are gone);
        # its program is the store's row (the loop wrote it), made a Program when read
        ins = np.flatnonzero(inserted)
        if ins.size:
            rev = ins[::-1]
            slot_of, where = np.unique(slots[rev], return_index=True)
            last = rev[where]
            pool.set_fitness_many(slot_of, fit[last])
            pool_ids = pool.ids
            for s_, k in zip(slot_of.tolist(), last.tolist(), strict=True):
                pool_ids[s_] = first + k
                self.case_score[s_] = score[k]
            self._stale.update(slot_of.tolist())
        pool.changed.clear()  # the compiled loop wrote the store's rows itself
        self.born += made
        if made < n:  # birth ``made`` failed: raise now, or at the next call (as step does)
            self._exhausted = made > 0
            if not made:
                self._raise_exhausted()
        return Births(np.arange(first, first + made), parents, None, score, steps, cause,
                      cells, fit, inserted, replaced,
                      int(steps.sum() + (cause != 0).sum()), code=(o_op, o_ar, o_val, off))

    def _initial(self) -> Births:
        progs, _ = self.species.initial(self.rng_init, self.cfg.pool_size)
        res, case_score, fit = self._evaluate(progs, 0)
        for k, p in enumerate(progs):
            self.pool.add(p, k, float(fit[k]))
            self.case_score.append(case_score[k])
        n = len(progs)
        self.born = n
        return Births(np.arange(n), np.full((n, 2), -1), progs, case_score, res.steps,
                      res.cause, res.cells, fit, np.ones(n, dtype=bool), np.full(n, -1),
                      res.critter_steps)

    # -- state, for checkpoints ------------------------------------------------------
    def state(self) -> dict:
        """Everything needed to continue this run exactly (JSON-serialisable)."""
        return self.snapshot().state()

    def snapshot(self) -> GPSnapshot:
        """:meth:`state` as it is now, with the programs the pool does not hold as
        Programs yet left as copies of their arrays: :meth:`GPSnapshot.state` prints them,
        in any thread (with that thread's printer), while this run goes on."""
        pool = self._pool
        slots = sorted(self._stale)
        store = kept_store(pool)
        return GPSnapshot({
            "born": self.born,
            "programs": list(pool.keys),
            "ids": list(pool.ids),
            "fitness": pool.fitness.tolist(),
            "case_score": list(self.case_score),  # the arrays: never written in place
            "rng": [r.bit_generator.state for r in self._streams()],
        }, slots, _used_copy(store) if slots else None, self.printed)

    def load_state(self, state: dict) -> None:
        self.born = int(state["born"])
        self.pool = Pool(key=self.species.key)
        for text, ident, f in zip(state["programs"], state["ids"], state["fitness"],
                                  strict=True):
            self.pool.add(parse(text), int(ident), float(f), key=text)
        self.case_score = [np.asarray(c, dtype=np.float64) for c in state["case_score"]]
        for r, s in zip(self._streams(), state["rng"], strict=True):
            r.bit_generator.state = s

    def _streams(self) -> tuple[np.random.Generator, ...]:
        """The run's random streams, in the checkpoint's order."""
        base = (self.rng_init, self.rng_breed, self.rng_replace)
        return base if self.rng_draw is None else (*base, self.rng_draw)
