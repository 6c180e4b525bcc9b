"""Pools that keep many ways of surviving: novelty search and MAP-Elites (docs/diversity.md).

Both are :class:`~coevo.critters.gp.SteadyStateGP` runs whose trials also give behaviour
descriptors (:mod:`coevo.engine.described`): an individual's descriptor is the mean of its
trials' vectors over its fitness cases. Variation is the GP's own (the configured selection,
crossover and size limit); what differs is who breeds and who stays.

* :class:`NoveltyGP` (Lehman and Stanley): an individual's novelty is the mean distance from
  its descriptor to the ``k`` nearest among the archive and the current pool (itself left
  out); selection and replacement read ``(1 - novelty_weight) * fitness + novelty_weight *
  novelty``. Every newborn may enter the archive by the configured rule (``random``: with
  probability ``archive_rate``; ``threshold``: when its novelty exceeds ``threshold``). The
  pool members' novelty is computed again every ``refresh`` births (the archive and the pool
  have moved on since they were born). The pool's ``fitness`` stays the score's aggregate,
  so the reported best is the fittest, not the most novel.
* :class:`MapElitesGP` (Mouret and Clune): a pyribs ``GridArchive`` over two descriptors
  holds the elites (one per cell: the fittest seen there); the pool is the archive's elites,
  parents are drawn from them (by the configured tournament on their fitness, or uniformly),
  and every newborn is offered to the archive. pyribs keeps each elite's id as its (one
  float) solution; the programs are the pool's. The best elite is the reported best.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from coevo.critters.gp import Births, GPConfig, GPSnapshot, SteadyStateGP
from coevo.critters.species import breed_unique
from coevo.engine.described import DESCRIPTOR_RANGES, DESCRIPTORS, DescribedCases
from coevo.engine.scores import CODE_PAPER, SCORES, score_of
from coevo.lang.program import Program
from coevo.pools.aggregators import AGGREGATORS, aggregate_rows
from coevo.pools.selection import SELECTION

#: what a run's pool is: the paper's steady-state GP, or one of this module's
POOLS = ("steady_state", "novelty", "map_elites")
ARCHIVE_RULES = ("random", "threshold")
PARENTS = ("tournament", "uniform")


def _check_descriptors(names: Sequence[str], key: str) -> None:
    unknown = [d for d in names if d not in DESCRIPTORS]
    if unknown or not names:
        raise ValueError(f"{key}: unknown descriptor(s) {unknown or '(none given)'}; known: "
                         f"{', '.join(DESCRIPTORS)}")
    if len(set(names)) != len(names):
        raise ValueError(f"{key}: a descriptor is named twice")


@dataclass(frozen=True)
class NoveltyConfig:
    """Novelty search's settings (used with ``pool = "novelty"``)."""

    k: int = 15
    descriptors: tuple[str, ...] = DESCRIPTORS
    archive: str = "random"
    archive_rate: float = 0.02
    threshold: float = 0.2
    archive_max: int = 20000
    novelty_weight: float = 1.0
    refresh: int = 1000

    def __post_init__(self) -> None:
        if self.k < 1:
            raise ValueError("novelty.k must be at least 1")
        _check_descriptors(self.descriptors, "novelty.descriptors")
        if self.archive not in ARCHIVE_RULES:
            raise ValueError(f"novelty.archive must be one of {', '.join(ARCHIVE_RULES)}, "
                             f"not {self.archive!r}")
        if not 0.0 <= self.archive_rate <= 1.0:
            raise ValueError("novelty.archive_rate must lie in [0, 1]")
        if not self.threshold >= 0.0:
            raise ValueError("novelty.threshold must be at least 0")
        if self.archive_max < 0:
            raise ValueError("novelty.archive_max must be at least 0")
        if not 0.0 <= self.novelty_weight <= 1.0:
            raise ValueError("novelty.novelty_weight must lie in [0, 1]")
        if self.refresh < 1:
            raise ValueError("novelty.refresh must be at least 1")


@dataclass(frozen=True)
class MapElitesConfig:
    """MAP-Elites' settings (used with ``pool = "map_elites"``): the two descriptors of the
    grid (each over its full range, :data:`~coevo.engine.described.DESCRIPTOR_RANGES`), its
    cells per descriptor, and how parents are drawn from the elites."""

    measures: tuple[str, str] = ("coverage", "balance")
    cells: tuple[int, int] = (20, 20)
    parents: str = "tournament"

    def __post_init__(self) -> None:
        _check_descriptors(self.measures, "map_elites.measures")
        if min(self.cells) < 1 or max(self.cells) > 1000:
            raise ValueError("map_elites.cells must each lie in [1, 1000]")
        if self.parents not in PARENTS:
            raise ValueError(f"map_elites.parents must be one of {', '.join(PARENTS)}, not "
                             f"{self.parents!r}")


def offer(cfg: NoveltyConfig, rng: np.random.Generator, archive: np.ndarray,
          archive_ids: list[int], desc: np.ndarray, nov: np.ndarray, ids: np.ndarray
          ) -> np.ndarray:
    """The novelty archive's insertion rule for newborns ``ids`` (descriptors ``desc``,
    novelty ``nov``): ``random`` takes each with probability ``archive_rate`` (one draw of
    ``rng`` each, taken or not, so the stream does not depend on the outcomes),
    ``threshold`` those more novel than ``threshold``; at most ``archive_max`` in all.
    Returns the archive with the taken rows appended, their ids appended to
    ``archive_ids``."""
    if cfg.archive == "random":
        take = rng.random(len(ids)) < cfg.archive_rate
    else:
        take = nov > cfg.threshold
    room = max(cfg.archive_max - len(archive_ids), 0)
    pick = np.flatnonzero(take)[:room]
    if not pick.size:
        return archive
    archive_ids += [int(i) for i in ids[pick]]
    return np.concatenate([archive, desc[pick]])


def offer_elites(archive, slot_of_cell: dict[int, int], pool_ids, ids: np.ndarray,
                 fit: np.ndarray, meas: np.ndarray) -> list[tuple[int, int, int]]:
    """Add newborns ``ids`` (fitness ``fit``, measures ``meas``) to a pyribs ``archive``
    whose cells ``slot_of_cell`` maps to the pool's slots (``pool_ids`` the pool's ids);
    returns, cell by cell of those the batch touched, ``(cell, k, displaced)`` for each
    newborn ``k`` that holds its cell now (``displaced``: the elite's id it replaced, -1
    for a new cell). What the pool then does with them is the caller's."""
    cells = np.asarray(archive.index_of(meas), dtype=np.int64)
    touched = np.unique(cells).tolist()
    before = {c: int(pool_ids[slot_of_cell[c]]) for c in touched if c in slot_of_cell}
    archive.add(solution=ids.astype(np.float64).reshape(-1, 1), objective=fit,
                measures=meas)
    held = archive.data(["index", "solution"])
    now = dict(zip(np.asarray(held["index"]).tolist(),
                   np.asarray(held["solution"])[:, 0].astype(np.int64).tolist(), strict=True))
    where = {int(i): k for k, i in enumerate(ids.tolist())}
    out = []
    for c in touched:
        ident = now[c]
        if before.get(c) == ident or ident not in where:
            continue
        out.append((c, where[ident], before.get(c, -1)))
    return out


def novelty_history(births: int, members: int, fitness: np.ndarray, nov: np.ndarray) -> dict:
    """A novelty pool's row of the ``archive_history`` table: births so far, archived
    descriptors, and the pool's best and mean fitness and mean novelty."""
    f = np.asarray(fitness, dtype=np.float64)
    return {"individuals": births, "members": members, "coverage": float("nan"),
            "qd_score": float("nan"), "best_fitness": float(f.max()),
            "mean_fitness": float(f.mean()), "mean_novelty": float(np.mean(nov))}


def novelty(points: np.ndarray, reference: np.ndarray, k: int, exclude_self: bool = False
            ) -> np.ndarray:
    """The mean Euclidean distance from each of ``points`` ``(n, D)`` to its ``k`` nearest
    among ``reference`` ``(m, D)`` (fewer if ``m`` is smaller; 0 with none). With
    ``exclude_self`` each point is one of ``reference`` and its own zero distance is left
    out (the ``k + 1`` nearest, less one zero)."""
    from scipy.spatial.distance import cdist  # half a second to import: novelty runs only
    points = np.asarray(points, dtype=np.float64)
    reference = np.asarray(reference, dtype=np.float64)
    n, m = points.shape[0], reference.shape[0]
    take = min(k + int(exclude_self), m)
    count = take - int(exclude_self)
    if n == 0 or count <= 0:
        return np.zeros(n)
    out = np.empty(n)
    for lo in range(0, n, 512):  # rows in blocks: the distance matrix stays small
        d = cdist(points[lo:lo + 512], reference)
        near = np.sort(np.partition(d, take - 1, axis=1)[:, :take], axis=1)
        out[lo:lo + 512] = near.sum(axis=1) / count
    return out


class _Described(SteadyStateGP):
    """A steady-state GP whose evaluations also keep each newborn's descriptor vector
    (:attr:`last_descriptors`, the mean of its trials' over its cases)."""

    cases_type = DescribedCases

    def __init__(self, cfg: GPConfig, cases: Sequence, seed, *, descriptors: Sequence[str],
                 draw: int = 0, draw_rng: np.random.Generator | None = None):
        super().__init__(cfg, cases, seed, draw=draw, draw_rng=draw_rng)
        self._cols = np.array([DESCRIPTORS.index(d) for d in descriptors], dtype=np.int64)
        self._agg = AGGREGATORS[cfg.aggregate]
        self._score_code = SCORES[cfg.score].code
        self.last_descriptors = np.zeros((0, len(self._cols)))

    def _compiled_loop(self) -> bool:
        return False  # the compiled births loop keeps no descriptors

    def _evaluate(self, programs: list[Program], first_id: int):
        """:meth:`SteadyStateGP._evaluate` through the described runner (the same trials)."""
        ids = np.arange(first_id, first_id + len(programs)) if self.cfg.noise.on else None
        drawn = None
        if self.draw:
            drawn = self.rng_draw.integers(self.n_cases, size=(len(programs), self.draw))
            self.last_drawn = drawn
        res, paper, _, desc = self.prepared.run_described(programs, ids, drawn)
        self.last_descriptors = desc[:, :, self._cols].mean(axis=1)
        score = paper if self._score_code == CODE_PAPER else score_of(self.cfg.score, res,
                                                                      self.cfg.cell)
        return res, score, aggregate_rows(self._agg, score)

    def step(self, limit: int | None = None) -> Births:
        """One batch: ``ask`` for children (each pool its own parents), evaluate and
        describe them, ``tell`` the pool (each pool its own insertion rule)."""
        if self.done:
            raise RuntimeError("the run is complete")
        if self.born == 0:
            return self._initial()
        n = self.batch(limit)
        kids, parents = self.ask(n)
        res, case_score, fit = self._evaluate(kids, self.born)
        return self.tell(kids, parents, res, case_score, fit, self.last_descriptors)


class NoveltyGP(_Described):
    """Novelty search in a steady-state pool (see the module's note); ``pool_rng`` is its
    own stream (the archive's random insertions)."""

    def __init__(self, cfg: GPConfig, cases: Sequence, seed, *, novelty: NoveltyConfig,
                 pool_rng: np.random.Generator, draw: int = 0,
                 draw_rng: np.random.Generator | None = None):
        super().__init__(cfg, cases, seed, descriptors=novelty.descriptors, draw=draw,
                         draw_rng=draw_rng)
        self.ncfg = novelty
        self.rng_pool = pool_rng
        dim = len(novelty.descriptors)
        self.desc = np.zeros((0, dim))  # per slot
        self.novelty = np.zeros(0)  # per slot, as last computed
        self.selection = np.zeros(0)  # per slot: what selection and replacement read
        self.archive = np.zeros((0, dim))
        self.archive_ids: list[int] = []
        self.since_refresh = 0

    def _value(self, fitness: np.ndarray, nov: np.ndarray) -> np.ndarray:
        w = self.ncfg.novelty_weight
        return (1.0 - w) * fitness + w * nov

    def _reference(self) -> np.ndarray:
        return np.concatenate([self.archive, self.desc])

    def refresh(self) -> None:
        """Every member's novelty against the archive and the pool as they are now."""
        self.novelty = novelty(self.desc, self._reference(), self.ncfg.k, exclude_self=True)
        self.selection = self._value(np.array(self.pool.fitness), self.novelty)
        self.since_refresh = 0

    def _offer(self, desc: np.ndarray, nov: np.ndarray, ids: np.ndarray) -> None:
        """The archive's insertion rule (:func:`offer`), on the pool's own stream."""
        self.archive = offer(self.ncfg, self.rng_pool, self.archive, self.archive_ids, desc,
                             nov, ids)

    def _initial(self) -> Births:
        b = super()._initial()
        self.desc = self.last_descriptors.copy()
        self.refresh()
        self._offer(self.desc, self.novelty, b.ids)
        return b

    def ask(self, n: int) -> tuple[list[Program], np.ndarray]:
        """``n`` children (new to the pool) and their parents' ids, parents chosen on the
        selection value."""
        kids, parents, _ = self.species.breed(self.rng_breed, self.pool, n,
                                              fitness=self.selection)
        return kids, parents

    def tell(self, kids: list[Program], parents: np.ndarray, res, case_score: np.ndarray,
             fit: np.ndarray, kd: np.ndarray) -> Births:
        """Insert evaluated children (``res``: their trials, ``kd``: their descriptors):
        their novelty, the archive's rule, then the replacement rule on the selection
        value."""
        n = len(kids)
        kn = novelty(kd, self._reference(), self.ncfg.k)
        kv = self._value(fit, kn)
        ids = np.arange(self.born, self.born + n)
        self._offer(kd, kn, ids)

        def placed(slot: int, k: int) -> None:
            self.desc[slot] = kd[k]
            self.novelty[slot] = kn[k]

        inserted, replaced = self.insert(kids, ids, fit, case_score, self.selection, kv,
                                         placed)
        self.born += n
        self.since_refresh += n
        if self.since_refresh >= self.ncfg.refresh:
            self.refresh()
        return Births(ids, parents, kids, case_score, res.steps, res.cause, res.cells, fit,
                      inserted, replaced, res.critter_steps)

    def history_row(self) -> dict:
        """The archive and the pool now (a row of the ``archive_history`` table)."""
        return novelty_history(self.born, len(self.archive_ids), self.pool.fitness,
                               self.novelty)

    # -- state -------------------------------------------------------------------------
    def snapshot(self) -> GPSnapshot:
        snap = super().snapshot()
        snap.add("novelty", {
            "desc": self.desc.tolist(), "novelty": self.novelty.tolist(),
            "selection": self.selection.tolist(), "archive": self.archive.tolist(),
            "archive_ids": list(self.archive_ids), "since_refresh": self.since_refresh})
        return snap

    def load_state(self, state: dict) -> None:
        super().load_state(state)
        s = state["novelty"]
        dim = len(self.ncfg.descriptors)
        self.desc = np.asarray(s["desc"], dtype=np.float64).reshape(-1, dim)
        self.novelty = np.asarray(s["novelty"], dtype=np.float64)
        self.selection = np.asarray(s["selection"], dtype=np.float64)
        self.archive = np.asarray(s["archive"], dtype=np.float64).reshape(-1, dim)
        self.archive_ids = [int(i) for i in s["archive_ids"]]
        self.since_refresh = int(s["since_refresh"])

    def _streams(self) -> tuple[np.random.Generator, ...]:
        return (*super()._streams(), self.rng_pool)


def elite_archive(elites: MapElitesConfig, rng: np.random.Generator):
    """``(seed, archive)``: a MAP-Elites pool's pyribs ``GridArchive`` over ``elites``'
    measures, its own generator's seed drawn once from ``rng`` (its sampling, which the
    pools do not use: parents are drawn by the breeding stream). For the single pool and
    the coevolution's critter pool alike."""
    from ribs.archives import GridArchive  # pyribs is imported by its runs only

    seed = int(rng.integers(2**31))
    return seed, GridArchive(solution_dim=1, dims=tuple(elites.cells),
                             ranges=[DESCRIPTOR_RANGES[m] for m in elites.measures],
                             seed=seed)


class MapElitesGP(_Described):
    """MAP-Elites on a pyribs ``GridArchive`` (see the module's note). ``pool_size`` is the
    initial pool's size; the pool is then the archive's elites, one slot per filled cell."""

    def __init__(self, cfg: GPConfig, cases: Sequence, seed, *, elites: MapElitesConfig,
                 pool_rng: np.random.Generator, draw: int = 0,
                 draw_rng: np.random.Generator | None = None):
        super().__init__(cfg, cases, seed, descriptors=elites.measures, draw=draw,
                         draw_rng=draw_rng)
        self.mcfg = elites
        self.rng_pool = pool_rng
        self._archive_seed, self.archive = elite_archive(elites, pool_rng)
        self.slot_of_cell: dict[int, int] = {}
        self.cell_of_slot: list[int] = []
        self.measures = np.zeros((0, 2))  # per slot
        self._select = SELECTION["tournament" if elites.parents == "tournament" else "random"]

    def _offer(self, kids: list[Program], ids: np.ndarray, fit: np.ndarray, meas: np.ndarray,
               case_score: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Add a batch to the pyribs archive, then make the pool its elites: for every
        cell the batch touched, the occupant pyribs holds now. Returns ``(inserted,
        replaced)`` per newborn (the elite it displaced, -1 for a new cell)."""
        n = len(ids)
        inserted = np.zeros(n, dtype=bool)
        replaced = np.full(n, -1, dtype=np.int64)
        for c, k, displaced in offer_elites(self.archive, self.slot_of_cell, self.pool.ids,
                                            ids, fit, meas):
            ident = int(ids[k])
            inserted[k] = True
            if c in self.slot_of_cell:
                slot = self.slot_of_cell[c]
                replaced[k] = displaced
                self.pool.replace(slot, kids[k], ident, float(fit[k]))
                self.case_score[slot] = case_score[k]
                self.measures[slot] = meas[k]
            else:
                self.slot_of_cell[c] = len(self.pool)
                self.cell_of_slot.append(c)
                self.pool.add(kids[k], ident, float(fit[k]))
                self.case_score.append(case_score[k])
                self.measures = np.concatenate([self.measures, meas[k:k + 1]])
        return inserted, replaced

    def _initial(self) -> Births:
        progs, _ = self.species.initial(self.rng_init, self.cfg.pool_size)
        res, case_score, fit = self._evaluate(progs, 0)
        n = len(progs)
        ids = np.arange(n)
        inserted, replaced = self._offer(progs, ids, fit, self.last_descriptors, case_score)
        self.born = n
        return Births(ids, np.full((n, 2), -1), progs, case_score, res.steps, res.cause,
                      res.cells, fit, inserted, replaced, res.critter_steps)

    def ask(self, n: int) -> tuple[list[Program], np.ndarray]:
        """``n`` children (new to the pool) of parents drawn from the elites, and the
        parents' ids."""
        c = self.cfg
        return breed_unique(self.rng_breed, self.pool, n, self._select, c.tournament_size,
                            c.variation, c.generator, c.max_breed_tries)

    def tell(self, kids: list[Program], parents: np.ndarray, res, case_score: np.ndarray,
             fit: np.ndarray, meas: np.ndarray) -> Births:
        """Offer evaluated children (``meas``: their two measures) to the archive."""
        n = len(kids)
        ids = np.arange(self.born, self.born + n)
        inserted, replaced = self._offer(kids, ids, fit, meas, case_score)
        self.born += n
        return Births(ids, parents, kids, case_score, res.steps, res.cause, res.cells, fit,
                      inserted, replaced, res.critter_steps)

    def elites(self) -> dict:
        """The archive as columns (a row per elite, in the pool's slot order): cell, its
        grid indices, the two measures, fitness, id, program."""
        cells = np.asarray(self.cell_of_slot, dtype=np.int64)
        grid = np.asarray(self.archive.int_to_grid_index(cells), dtype=np.int64).reshape(-1, 2)
        return {"cell": cells, "index_0": grid[:, 0].copy(), "index_1": grid[:, 1].copy(),
                "measure_0": self.measures[:, 0].copy(), "measure_1": self.measures[:, 1].copy(),
                "fitness": np.array(self.pool.fitness), "id": np.asarray(self.pool.ids,
                                                                          dtype=np.int64),
                "program": [self.member_text(s) for s in range(len(self.pool))]}

    def history_row(self) -> dict:
        st = self.archive.stats
        f = self.pool.fitness
        return {"individuals": self.born, "members": int(st.num_elites),
                "coverage": float(st.coverage), "qd_score": float(f.sum()),
                "best_fitness": float(f.max()), "mean_fitness": float(f.mean()),
                "mean_novelty": float("nan")}

    # -- state -------------------------------------------------------------------------
    def snapshot(self) -> GPSnapshot:
        snap = super().snapshot()
        snap.add("map_elites", {"cells": list(self.cell_of_slot),
                                "measures": self.measures.tolist()})
        return snap

    def load_state(self, state: dict) -> None:
        super().load_state(state)
        s = state["map_elites"]
        self.cell_of_slot = [int(c) for c in s["cells"]]
        self.slot_of_cell = {c: k for k, c in enumerate(self.cell_of_slot)}
        self.measures = np.asarray(s["measures"], dtype=np.float64).reshape(-1, 2)
        self.archive.clear()
        if self.cell_of_slot:  # one elite per cell: pyribs holds what it held
            self.archive.add(solution=np.asarray(self.pool.ids, np.float64).reshape(-1, 1),
                             objective=np.array(self.pool.fitness), measures=self.measures)

    def _streams(self) -> tuple[np.random.Generator, ...]:
        return (*super()._streams(), self.rng_pool)
