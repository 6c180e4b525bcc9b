"""Single-pool experiments (the paper's runs): configuration, run folder, resume, replay."""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from coevo import limits
from coevo.compile_clock import compile_seconds
from coevo.critters.diversity import (
    POOLS,
    MapElitesConfig,
    MapElitesGP,
    NoveltyConfig,
    NoveltyGP,
)
from coevo.critters.gp import Births, GPConfig, SteadyStateGP
from coevo.driver.diverse import diverse_pool
from coevo.driver.fixed import single_pool
from coevo.engine.trial import CAUSES
from coevo.lang.program import Printer
from coevo.runs.config import ConfigError, dump_toml, from_dict, to_dict
from coevo.runs.folder import RunFolder, write_checkpoint
from coevo.runs.io import OrderedWriter, read_json, write_json, write_parquet, write_text
from coevo.runs.memory import BASELINE
from coevo.runs.protocol import RUN_KINDS
from coevo.runs.provenance import now, provenance
from coevo.runs.replay import format_replay, noise_note, read_program, replay
from coevo.runs.schema import table
from coevo.runs.tables import drop_parts_after, part_path, write_rows
from coevo.world.course import Course, CourseError, check_pose, course

BIRTHS = table("evolve", "births")
SUMMARY = table("evolve", "summary")
ARCHIVE = table("evolve", "archive")
ARCHIVE_HISTORY = table("evolve", "archive_history")


@dataclass(frozen=True)
class CaseSpec:
    """One fitness case: a course (shipped name or JSON path) and a start pose."""

    course: str = "bilateral"
    start: tuple[float, float, float] = (12.0, 0.984, 0.25)  # bilat-pool-1's single start


#: how a run's fitness cases come from the train bank (``off``: the listed ``cases``)
TRAIN_DRAWS = ("off", "per_run", "per_birth")


@dataclass(frozen=True)
class TrainConfig:
    """Fitness cases drawn from a bank of cases (the benchmark's train bank,
    :mod:`coevo.bench.bank`, unless ``source`` names another) instead
    of the listed ``cases``: ``draw = "per_run"`` draws ``k`` distinct cases (course and
    start) once, from the run's seed, and keeps them (the generalists study's fixed-many
    arm); ``"per_birth"`` draws ``k`` for every newborn, the initial pool included
    (randomised training: no two newborns need meet the same courses). ``bank``: how many
    of the bank's courses to draw from (three starts each)."""

    draw: str = "off"
    k: int = 5
    bank: int = 192  # three copies of the test split's family mix (coevo.bench.bank)
    #: ``module:function`` giving the bank's cases, ``function(bank)`` -> ``[(Course,
    #: start), ...]``; the benchmark's train bank by default (it lives above this layer, so
    #: it is named, not imported: a source of your own plugs in the same way)
    source: str = "coevo.bench.bank:bank_cases"

    def __post_init__(self) -> None:
        if self.draw not in TRAIN_DRAWS:
            raise ValueError(f"train.draw must be one of {', '.join(TRAIN_DRAWS)}, not "
                             f"{self.draw!r}")
        if self.k < 1:
            raise ValueError("train.k must be at least 1")
        limits.check_max("train.k", self.k, limits.MAX_CASES)
        if self.bank < 1:
            raise ValueError("train.bank must be at least 1")

    @property
    def on(self) -> bool:
        return self.draw != "off"


def case_stream(seed: int) -> np.random.Generator:
    """The stream that draws a run's fitness cases from the train bank: the fourth child of
    the run's ``SeedSequence`` (the GP's own three come first, unchanged)."""
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(4)[3])


def pool_stream(seed: int) -> np.random.Generator:
    """The stream of a novelty or MAP-Elites pool's own draws (the archive's): the fifth
    child of the run's ``SeedSequence`` (the GP's three and the case stream come first)."""
    return np.random.default_rng(np.random.SeedSequence(seed).spawn(5)[4])


@dataclass(frozen=True)
class EvolveConfig(GPConfig):
    """A named single-pool experiment: the GP settings plus its fitness cases and seed."""

    experiment: str = "unnamed"
    kind: str = "evolve"
    description: str = ""
    seed: int = 1
    cases: tuple[CaseSpec, ...] = (CaseSpec(),)
    train: TrainConfig = field(default_factory=TrainConfig)
    summary_every: int = 1000
    #: the pool: the paper's steady-state GP, novelty search (``[novelty]``) or MAP-Elites
    #: (``[map_elites]``): docs/diversity.md
    pool: str = "steady_state"
    novelty: NoveltyConfig = field(default_factory=NoveltyConfig)
    map_elites: MapElitesConfig = field(default_factory=MapElitesConfig)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.kind != "evolve":
            raise ValueError(f"kind must be 'evolve' here, got {self.kind!r}")
        if self.pool not in POOLS:
            raise ValueError(f"pool must be one of {', '.join(POOLS)}, not {self.pool!r}")
        if self.summary_every < 1:
            raise ValueError("summary_every must be at least 1")
        if not self.cases:
            raise ValueError("cases: at least one fitness case is needed")
        limits.check_max("seed", self.seed, limits.MAX_SEED, low=0)
        limits.check_max("cases", len(self.cases), limits.MAX_CASES)


def load_evolve_config(data: dict, where: str) -> tuple[EvolveConfig, list]:
    """The config and its resolved fitness cases ``[(Course, start), ...]``; errors name
    ``where`` (the file) and the key."""
    cfg = from_dict(EvolveConfig, data, where)
    return cfg, resolve_cases(cfg, where)


def load_run(run_dir: str | Path) -> tuple[EvolveConfig, list]:
    """``(config, cases)`` of a single-pool run folder, from its resolved ``config.toml``."""
    folder = RunFolder(run_dir)
    return load_evolve_config(folder.read_config(), str(folder.config))


def train_source(train: TrainConfig, where: str):
    """The function ``train.source`` (``module:function``) names; ConfigError if none."""
    mod, _, fn = train.source.partition(":")
    try:
        return getattr(importlib.import_module(mod), fn)
    except (ImportError, AttributeError, ValueError):
        raise ConfigError(f"{where}: train.source: cannot load {train.source!r} (expected "
                          "'module:function')") from None


def check_evolve_config(data: dict, where: str) -> EvolveConfig:
    """The config, checked as a run would check it before any work: the listed cases'
    courses resolved, a train bank's source loaded (its courses are made only when a run
    starts: a bank can take minutes to make the first time on a machine)."""
    cfg = from_dict(EvolveConfig, data, where)
    if cfg.train.on:
        train_source(cfg.train, where)
    else:
        resolve_cases(cfg, where)
    return cfg


def train_bank(train: TrainConfig, where: str) -> list[tuple[Course, tuple]]:
    """The cases of ``train.source`` (``module:function``) for ``train.bank`` courses."""
    cases = list(train_source(train, where)(train.bank))
    if train.draw == "per_run" and train.k > len(cases):
        raise ConfigError(f"{where}: train.k: {train.k} distinct cases asked of a bank of "
                          f"{len(cases)}")
    return cases


def resolve_cases(cfg: EvolveConfig, where: str) -> list[tuple[Course, tuple]]:
    """The run's fitness cases ``[(Course, start), ...]``: the listed ``cases``; with
    ``train.draw = "per_run"`` the ``k`` drawn from the train bank by the run's seed; with
    ``"per_birth"`` every case of the bank (each newborn draws ``k`` of them)."""
    if cfg.train.on:
        bank = train_bank(cfg.train, where)
        if cfg.train.draw == "per_run":
            pick = case_stream(cfg.seed).choice(len(bank), size=cfg.train.k, replace=False)
            return [bank[int(j)] for j in pick]
        return bank
    cache: dict[str, Course] = {}
    cases = []
    for i, spec in enumerate(cfg.cases):
        try:
            c = cache.get(spec.course) or course(spec.course)
            cache[spec.course] = c
            cases.append((c, check_pose(spec.start, "start")))
        except CourseError as e:
            raise ConfigError(f"{where}: cases[{i}].course: {e}") from None
    return cases


def _draws(cfg: EvolveConfig) -> dict:
    per_birth = cfg.train.draw == "per_birth"
    return {"draw": cfg.train.k if per_birth else 0,
            "draw_rng": case_stream(cfg.seed) if per_birth else None}


def make_gp(cfg: EvolveConfig, cases: list) -> SteadyStateGP:
    """The run's pool on ``cases`` (``[(Course, start), ...]``), as ``cfg.pool`` says."""
    packed = [(c.segments, s) for c, s in cases]
    if cfg.pool == "novelty":
        return NoveltyGP(cfg, packed, cfg.seed, novelty=cfg.novelty,
                         pool_rng=pool_stream(cfg.seed), **_draws(cfg))
    if cfg.pool == "map_elites":
        return MapElitesGP(cfg, packed, cfg.seed, elites=cfg.map_elites,
                           pool_rng=pool_stream(cfg.seed), **_draws(cfg))
    return SteadyStateGP(cfg, packed, cfg.seed, **_draws(cfg))


def make_driver(cfg: EvolveConfig, cases: list):
    """The driver of the run's one pool (:func:`make_gp`'s) on ``cases``."""
    if cfg.pool == "steady_state":
        return single_pool(cfg, [(c.segments, s) for c, s in cases], cfg.seed, **_draws(cfg))
    return diverse_pool(make_gp(cfg, cases))


class EvolveRun:
    """Drives a one-pool driver (a :class:`~coevo.critters.gp.SteadyStateGP` on fixed
    cases: :mod:`coevo.driver.fixed`) and keeps its run folder up to date.

    Every ``summary_every`` individuals it writes the births since the last summary as one
    more part of the births table (``births.parquet/part-NNNNN.parquet``, as a coevolution
    writes its tables: the cost of a flush does not grow with the run), rewrites the small
    summary table, and then the checkpoint (all atomically), so a killed run resumes from
    the last checkpoint, dropping the parts written after it, to the same tables.
    """

    unit = "ind"

    def __init__(self, cfg: EvolveConfig, folder: RunFolder, cases: list | None = None):
        self.cfg, self.folder = cfg, folder
        self.cases = resolve_cases(cfg, str(folder.config)) if cases is None else cases
        # the driver of one pool on fixed cases (coevo.driver.fixed), its pool the GP's; a
        # novelty or MAP-Elites pool behind the same contract (coevo.driver.diverse)
        self.driver = make_driver(cfg, self.cases)
        self.gp = self.driver.pool.gp
        #: the archive every summary (novelty and MAP-Elites pools)
        self.history: list[dict] = []
        #: fitness cases per individual: the births table's case columns
        self.n_case_columns = cfg.train.k if cfg.train.draw == "per_birth" else len(self.cases)
        self._parts = 0  # births parts written (one per flush)
        self._pending: list[Births] = []  # batches since the last flush
        self.summary: list[dict] = []
        self.critter_steps = 0
        self.elapsed = 0.0
        self.compile_seconds = 0.0
        self.started = now()  # by this process (a resumed run: its resumption)
        self._next_summary = cfg.summary_every
        # the files of a flush (its births rows built and printed, the checkpoint encoded)
        # are written by a background thread while the compiled loop runs on (it holds no
        # lock): 5.7 s against 6.6 s for bilat-pool-1 on a quiet 2-core machine
        self._writer = OrderedWriter()
        self._printer = Printer()  # the writer thread's own (a printer is one thread's)

    # -- progress --------------------------------------------------------------------
    @property
    def done(self) -> bool:
        return self.gp.done

    @property
    def position(self) -> int:
        return self.gp.born

    @property
    def total(self) -> int:
        return self.cfg.individuals

    # -- folder ----------------------------------------------------------------------
    def start(self) -> None:
        self.folder.path.mkdir(parents=True, exist_ok=True)
        write_text(self.folder.config, dump_toml(to_dict(self.cfg)))

    def load_checkpoint(self) -> None:
        """Continue from the checkpoint (none: the run was killed before it, start over)."""
        ck = self.folder.checkpoint
        births = self.folder.table("births")
        one_file = births.with_name(births.name + ".old")  # the one-file layout, moved aside
        if births.is_file():
            births.replace(one_file)
        if not ck.exists():  # start over: no births part is kept
            one_file.unlink(missing_ok=True)
            drop_parts_after(self.folder.path, "births", -1)
            return
        state = read_json(ck)
        self.gp.load_state(state["gp"])
        self.summary = state["summary"]
        self.history = state.get("archive_history", [])
        self.critter_steps = state["critter_steps"]
        self.elapsed = state["elapsed"]
        self._next_summary = state["next_summary"]
        if one_file.is_file():  # its rows become part 0 (again, if a kill cut this short)
            rows = pd.read_parquet(one_file)
            rows = rows[rows["id"] < self.gp.born].reset_index(drop=True)
            drop_parts_after(self.folder.path, "births", -1)
            write_parquet(part_path(self.folder.path, "births", 0), rows)
            one_file.unlink()
            self._parts = 1
        else:
            self._parts = int(state["births_parts"])
            drop_parts_after(self.folder.path, "births", self._parts - 1)

    def _births_columns(self, batches: list[Births]) -> dict:
        """The births table rows of several batches as columns, built in one go (a
        DataFrame per batch of one cost more than the whole evolution), by the writer's
        thread: the compiled loop's children are printed here, with the writer's own
        printer."""
        def cat(f):
            return np.concatenate([f(b) for b in batches])

        ids = cat(lambda b: b.ids).astype(np.int64)
        parents = cat(lambda b: b.parents).astype(np.int64)
        case_score, case_steps, case_cause, case_cells = (
            cat(lambda b: b.case_score), cat(lambda b: b.case_steps),
            cat(lambda b: b.case_cause), cat(lambda b: b.case_cells))
        texts = [t for b in batches for t in b.texts(self._printer)]
        cols: dict = {"id": ids, "parent_a": parents[:, 0], "parent_b": parents[:, 1],
                      "birth": ids.copy(),
                      "size": cat(lambda b: b.sizes),
                      "program": texts}
        if any(b.code is not None for b in batches):
            # the compiled loop's children inserted: the next checkpoint's pool, printed here
            ins = np.flatnonzero(cat(lambda b: b.inserted))
            self.gp.printed.add(ids[ins].tolist(), [texts[k] for k in ins.tolist()])
        for k in range(case_score.shape[1]):
            cols[f"case{k}_score"] = case_score[:, k]
            cols[f"case{k}_steps"] = case_steps[:, k].astype(np.int64)
            cols[f"case{k}_cause"] = np.asarray(CAUSES, dtype=object)[case_cause[:, k]]
            cols[f"case{k}_cells"] = case_cells[:, k].astype(np.int64)
        cols["fitness"] = cat(lambda b: b.fitness)
        cols["inserted"] = cat(lambda b: b.inserted)
        cols["replaced"] = cat(lambda b: b.replaced).astype(np.int64)
        return cols

    def _summary_row(self) -> dict:
        gp = self.gp  # read without settling its pool (see SteadyStateGP.pool)
        f = gp.fitness
        best = gp.best_slot()
        sizes = gp.member_sizes()
        return {"individuals": self.gp.born, "best_fitness": float(f[best]),
                "mean_fitness": float(f.mean()), "median_fitness": float(np.median(f)),
                "best_id": int(gp.member_id(best)), "best_size": int(sizes[best]),
                "mean_size": float(np.mean(sizes)),
                "best_program": gp.member_text(best),
                **{f"best_case{k}_score": float(v)
                   for k, v in enumerate(self.gp.case_score[best])}}

    def _flush(self) -> None:
        self._writer.wait()  # the last flush's files are written: its frames are free
        batches, self._pending = self._pending, []
        part = part_path(self.folder.path, "births", self._parts)
        self._parts += 1
        summary = list(self.summary)
        n_cases = self.n_case_columns
        best = self.gp.member_text(self.gp.best_slot()) + "\n"
        state = {"gp": self.gp.snapshot(), "summary": summary,
                 "critter_steps": self.critter_steps, "elapsed": self.elapsed,
                 "next_summary": self._next_summary, "births_parts": self._parts}
        history = list(self.history)
        elites = self.gp.elites() if isinstance(self.gp, MapElitesGP) else None
        if self.cfg.pool != "steady_state":
            state["archive_history"] = history
        folder = self.folder

        def write() -> None:  # snapshots: nothing here changes after this flush
            write_rows(part, BIRTHS, self._births_columns(batches), n_cases)
            write_rows(folder.table("summary"), SUMMARY, summary, n_cases)
            if history:
                write_rows(folder.table("archive_history"), ARCHIVE_HISTORY, history)
            if elites is not None:
                write_rows(folder.table("archive"), ARCHIVE, elites)
            write_text(folder.best, best)
            state["gp"] = state["gp"].state(self._printer)  # the programs printed here
            write_checkpoint(folder.checkpoint, state)

        self._writer.submit(write)  # in order, atomically, the checkpoint last

    def run(self, progress: Callable[[dict], None] | None = None,
            stop_after: int | None = None) -> None:
        """Run to the configured number of individuals (or ``stop_after`` more batches)."""
        try:
            self._run(progress, stop_after)
        finally:
            self._writer.close()  # its files written, its thread ended

    def _run(self, progress: Callable[[dict], None] | None, stop_after: int | None) -> None:
        batches = 0
        while not self.gp.done:
            t0, c0 = time.perf_counter(), compile_seconds()
            # up to the next summary in the pool's compiled loop where the run allows it
            # (the same births); batch by batch (ask, evaluate, tell) when asked to stop
            # after a number of batches
            step = self.driver.run_batch if stop_after is not None else self.driver.run_many
            b = step(limit=self._next_summary - self.gp.born)
            compiling = compile_seconds() - c0  # left out of the run's clock
            self.compile_seconds += compiling
            self.elapsed += time.perf_counter() - t0 - compiling
            self.critter_steps += b.critter_steps
            self._pending.append(b)
            due = self.gp.born >= self._next_summary or self.gp.done
            if due:
                self.summary.append(self._summary_row())
                if self.cfg.pool != "steady_state":
                    self.history.append(self.gp.history_row())
                while self._next_summary <= self.gp.born:
                    self._next_summary += self.cfg.summary_every
                self._flush()
            if progress is not None:
                f = self.gp.fitness
                progress({"done": self.gp.born, "total": self.cfg.individuals,
                          "best": float(f.max()), "mean": float(f.mean()),
                          "steps_per_s": self.critter_steps / max(self.elapsed, 1e-9)})
            batches += 1
            if stop_after is not None and batches >= stop_after:
                return
        self._writer.wait()  # run.json after every other file
        write_json(self.folder.run_json, {
            "experiment": self.cfg.experiment, "seed": self.cfg.seed, "kind": "evolve",
            "individuals": self.gp.born, "critter_steps": self.critter_steps,
            "compute_seconds": round(self.elapsed, 3),
            "compile_seconds": round(self.compile_seconds, 3), "status": "complete",
            "provenance": provenance(self.folder.config, self.started)})

    def report(self) -> str:
        rate = self.critter_steps / max(self.elapsed, 1e-9)
        last = self.summary[-1]
        return (f"{self.cfg.experiment}: {last['individuals']} individuals, best fitness "
                f"{last['best_fitness']:.4f} (id {last['best_id']}, size {last['best_size']}), "
                f"pool mean {last['mean_fitness']:.4f}; {rate:.3g} critter-steps/s"
                + (f" (compiling {self.compile_seconds:.0f} s left out)"
                   if self.compile_seconds >= 0.5 else ""))


@RUN_KINDS.register("evolve")
class EvolveKind:
    """The paper's runs: one pool of critters on fixed fitness cases."""

    name = "evolve"
    tables = ("births", "summary", "archive", "archive_history")

    @staticmethod
    def load(data: dict, where: str) -> EvolveConfig:
        return check_evolve_config(data, where)

    @staticmethod
    def memory(cfg: EvolveConfig) -> tuple[int, str]:
        """Rough peak bytes: the births since the last summary (a row each, a program's
        text at half the size limit), held three times while a flush builds and writes its
        part, plus the pool and one batch's trials."""
        n_cases = cfg.train.k if cfg.train.on else len(cfg.cases)
        row = 150 + 60 * n_cases + 3 * cfg.variation.max_size + 60
        births = 3 * min(cfg.individuals, cfg.summary_every + cfg.batch_size) * row
        pool = cfg.pool_size * (40 * cfg.variation.max_size + 600)
        batch = cfg.batch_size * n_cases * 64 + 24 * (cfg.step_limit + 1)
        return BASELINE + births + pool + batch, "lower individuals or pool_size"

    @staticmethod
    def new(cfg: EvolveConfig, folder: RunFolder) -> EvolveRun:
        return EvolveRun(cfg, folder)

    @staticmethod
    def resume(cfg: EvolveConfig, folder: RunFolder) -> EvolveRun:
        run = EvolveRun(cfg, folder)
        run.load_checkpoint()
        return run

    @staticmethod
    def replay(folder: RunFolder, program: str | Path | None = None) -> str:
        """The run's best program (or ``program``) on each of its fitness cases."""
        cfg, cases = load_evolve_config(folder.read_config(), str(folder.config))
        prog = read_program(folder.best if program is None else program)
        trials, value = replay(prog, cases, step_limit=cfg.step_limit,
                               aggregate=cfg.aggregate, score=cfg.score,
                               cell=cfg.cell)
        return format_replay(prog, cases, trials, cfg.aggregate, value, cfg.score,
                             cfg.cell) + noise_note(cfg.noise)

    @staticmethod
    def replay_program(cfg: EvolveConfig | None, program: str | Path) -> str:
        """A program file on the fitness cases of ``cfg`` (default: an unnamed
        experiment's)."""
        cfg = EvolveConfig() if cfg is None else cfg
        cases = resolve_cases(cfg, "defaults" if cfg.experiment == "unnamed" else
                              cfg.experiment)
        prog = read_program(program)
        trials, value = replay(prog, cases, step_limit=cfg.step_limit,
                               aggregate=cfg.aggregate, score=cfg.score,
                               cell=cfg.cell)
        return format_replay(prog, cases, trials, cfg.aggregate, value, cfg.score,
                             cfg.cell)
