"""Host-parasite runs: configuration, the run folder, per-epoch checkpoints, resume, replay."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from coevo.coevolution.config import CoevolveConfig
from coevo.compile_clock import compile_seconds
from coevo.driver.compose import Coevolution
from coevo.driver.driver import EpochLog
from coevo.runs.checkpoint import pack_driver, unpack_driver
from coevo.runs.config import ConfigError, dump_toml, from_dict, to_dict
from coevo.runs.folder import RunFolder, write_checkpoint
from coevo.runs.io import OrderedWriter, read_json, write_json, write_text
from coevo.runs.memory import BASELINE
from coevo.runs.protocol import RUN_KINDS
from coevo.runs.provenance import now, provenance
from coevo.runs.replay import format_replay, noise_note, read_program, replay
from coevo.runs.schema import ENCOUNTERS_OF_POOLS, table
from coevo.runs.tables import drop_parts_after, read_table, write_part, write_rows

TABLES = ("births", "encounters", "epochs", "rejections")
#: the tables of a run with a novelty or MAP-Elites critter pool (docs/diversity.md): the
#: archive's history in parts, one per epoch; the MAP-Elites archive as one file, rewritten
#: every epoch before the checkpoint
ARCHIVE_TABLES = ("archive_history", "archive")


def load_coevolve_config(data: dict, where: str) -> CoevolveConfig:
    return from_dict(CoevolveConfig, data, where)


class CoevolveRun:
    """Drives a :class:`Coevolution` (the driver configured with the run's pools and the
    encounters evaluator) and writes its folder.

    After each epoch: that epoch's part of every table, its champions, then the checkpoint
    (each file atomically, the checkpoint last). A run killed at any moment resumes from its
    last checkpoint, dropping table parts written after it, to the same tables.
    """

    unit = "epoch"

    def __init__(self, cfg: CoevolveConfig, folder: RunFolder):
        self.cfg, self.folder = cfg, folder
        self.loop = Coevolution(cfg)
        self.critter_steps = 0
        self.elapsed = 0.0
        self.compile_seconds = 0.0
        self.started = now()  # by this process (a resumed run: its resumption)
        self._writer = OrderedWriter()

    @property
    def done(self) -> bool:
        return self.loop.done

    @property
    def position(self) -> int:
        return max(self.loop.epochs_done, 0)

    @property
    def total(self) -> int:
        return self.cfg.epochs

    def start(self) -> None:
        self.folder.path.mkdir(parents=True, exist_ok=True)
        write_text(self.folder.config, dump_toml(to_dict(self.cfg)))

    def load_checkpoint(self) -> None:
        """Continue from the checkpoint, dropping what was written after it."""
        ck = self.folder.checkpoint
        last = -1
        if ck.exists():
            state = read_json(ck)
            self.loop.load(unpack_driver(state["loop"]))
            self.critter_steps = state["critter_steps"]
            self.elapsed = state["elapsed"]
            last = self.loop.epochs_done
        for name in (*TABLES, "archive_history"):
            drop_parts_after(self.folder.path, name, last)
        if last < 0:  # no checkpoint: no archive either
            self.folder.table("archive").unlink(missing_ok=True)
        champions = self.folder.champions
        if champions.is_dir():
            for f in champions.iterdir():
                if f.name.startswith(".") or int(f.stem.rsplit("epoch", 1)[1]) > last:
                    f.unlink()

    def _write_epoch(self, log: EpochLog) -> None:
        """The epoch's table parts, champions and checkpoint, written in the background
        (in that order, each atomically) while the next epoch runs; built here, from
        snapshots."""
        self._writer.wait()
        e, out = log.epoch, self.folder.path
        encounters = (ENCOUNTERS_OF_POOLS if self.loop.encounters.pool_columns
                      else table("coevolve", "encounters"))
        parts = [(table("coevolve", "births"), log.births.columns()),
                 (encounters, log.encounters.columns()),
                 (table("coevolve", "epochs"), log.stats),
                 (table("coevolve", "rejections"),
                  [{"pool": pool, "epoch": e, "reason": r, "count": int(c)}
                   for pool, counts in log.rejections.items()
                   for r, c in sorted(counts.items())])]
        # a novelty or MAP-Elites critter pool's archive (pools that keep one)
        history = [{"pool": p.name, "epoch": e, **p.history_row()}
                   for p in self.loop.pools if hasattr(p, "history_row")]
        if history:
            parts.append((table("coevolve", "archive_history"), history))
        elites = [(p.name, p.elites()) for p in self.loop.pools if hasattr(p, "elites")]
        archive = None
        if elites:  # every MAP-Elites pool's elites, one table
            cols = list(elites[0][1])
            archive = {
                "pool": np.concatenate([np.full(len(x["id"]), n, dtype=object)
                                        for n, x in elites]),
                "epoch": np.full(sum(len(x["id"]) for _, x in elites), e, dtype=np.int64),
                **{k: np.concatenate([np.asarray(x[k], dtype=object if k == "program"
                                                 else None) for _, x in elites])
                   for k in cols}}
        champions = []
        for side in self.loop.pools:
            ident, genome = log.champions[side.name]
            suffix, text = side.species.champion_file(genome, ident, e, self.cfg.experiment)
            champions.append((self.folder.champion(side.name, e, suffix), text))
        snapshot = self.loop.snapshot()  # cheap, here; packed (encoded) by the writer
        critter_steps, elapsed = self.critter_steps, self.elapsed
        checkpoint = self.folder.checkpoint
        archive_file = self.folder.table("archive")

        def write() -> None:
            for tab, rows in parts:
                write_part(out, tab, e, rows)
            if archive is not None:
                write_rows(archive_file, table("coevolve", "archive"), archive)
            for path, text in champions:
                write_text(path, text)
            write_checkpoint(checkpoint, {"loop": pack_driver(snapshot),
                                          "critter_steps": critter_steps, "elapsed": elapsed})

        self._writer.submit(write)

    def run(self, progress: Callable[[dict], None] | None = None,
            stop_after: int | None = None) -> None:
        try:
            self._run(progress, stop_after)
        finally:
            self._writer.close()  # its files written, its thread ended

    def _run(self, progress: Callable[[dict], None] | None, stop_after: int | None) -> None:
        epochs = 0
        while not self.loop.done:
            t0, c0 = time.perf_counter(), compile_seconds()
            log = self.loop.step()
            compiling = compile_seconds() - c0  # left out of the run's clock
            self.compile_seconds += compiling
            self.elapsed += time.perf_counter() - t0 - compiling
            self.critter_steps += log.critter_steps
            self._write_epoch(log)
            if progress is not None:
                stats = {r["pool"]: r for r in log.stats}
                progress({"done": log.epoch, "total": self.cfg.epochs,
                          "best": stats["critter"]["best"], "mean": stats["critter"]["mean"],
                          "layout_best": stats["layout"]["best"],
                          "steps_per_s": self.critter_steps / max(self.elapsed, 1e-9)})
            epochs += 1
            if stop_after is not None and epochs >= stop_after:
                return
        self._writer.wait()  # run.json after every other file
        write_json(self.folder.run_json, {
            "experiment": self.cfg.experiment, "seed": self.cfg.seed, "kind": "coevolve",
            "epochs": self.loop.epochs_done, "births": self.loop.births,
            "encounters": self.loop.encounters.count, "critter_steps": self.critter_steps,
            "compute_seconds": round(self.elapsed, 3),
            "compile_seconds": round(self.compile_seconds, 3), "status": "complete",
            "provenance": provenance(self.folder.config, self.started)})

    def report(self) -> str:
        rate = self.critter_steps / max(self.elapsed, 1e-9)
        ep = read_table(self.folder.path, "epochs")
        last = ep[ep["epoch"] == ep["epoch"].max()].set_index("pool")
        return (f"{self.cfg.experiment}: {int(ep['epoch'].max())} epochs, "
                f"{self.loop.encounters.count} encounters; critters best "
                f"{last.loc['critter', 'best']:.4f} mean {last.loc['critter', 'mean']:.4f}; "
                f"layouts best {last.loc['layout', 'best']:.4f} mean "
                f"{last.loc['layout', 'mean']:.4f}; {rate:.3g} critter-steps/s"
                + (f" (compiling {self.compile_seconds:.0f} s left out)"
                   if self.compile_seconds >= 0.5 else ""))


@RUN_KINDS.register("coevolve")
class CoevolveKind:
    """Host-parasite coevolution: critters against obstacle layouts."""

    name = "coevolve"
    tables = TABLES + ARCHIVE_TABLES

    @staticmethod
    def load(data: dict, where: str) -> CoevolveConfig:
        return load_coevolve_config(data, where)

    @staticmethod
    def memory(cfg: CoevolveConfig) -> tuple[int, str]:
        """Rough peak bytes: one epoch's table rows as Python dicts (about 1.2 KB per
        encounter, 1 KB plus the genome per birth), the encounters recorded on living
        members (about 10 epochs' worth, both sides), twice while the checkpoint is written,
        and the pools (every pool of the run)."""
        c = cfg.critters
        named = [p for _, _, p in cfg.named_pools()]
        hosts = [hasattr(p, "variation") for p in named]  # critter pools (programs)
        births = sum(p.epoch_births for p in named)
        # a newborn meets ``encounters`` opponents of every pool of the other role
        played = cfg.encounters * sum(
            p.epoch_births * (hosts.count(not h)) for p, h in zip(named, hosts, strict=True))
        epoch = played * 1200 + births * (1000 + 6 * c.variation.max_size)
        records = 3 * 2 * played * min(cfg.epochs + 1, 10) * 110
        pools = sum(p.pool_size * (40 * p.variation.max_size + 600) if hasattr(p, "variation")
                    else p.pool_size * (200 * p.genome.max_segments + 2000) for p in named)
        return (BASELINE + epoch + records + pools,
                "lower critters.pool_size, layouts.pool_size, births_per_epoch or encounters")

    @staticmethod
    def new(cfg: CoevolveConfig, folder: RunFolder) -> CoevolveRun:
        return CoevolveRun(cfg, folder)

    @staticmethod
    def resume(cfg: CoevolveConfig, folder: RunFolder) -> CoevolveRun:
        run = CoevolveRun(cfg, folder)
        run.load_checkpoint()
        return run

    @staticmethod
    def replay(folder: RunFolder, program: str | Path | None = None) -> str:
        """The last epoch's champion critter (or ``program``) on the last champion layout,
        from each start."""
        from coevo.world.course import course

        cfg = load_coevolve_config(folder.read_config(), str(folder.config))
        layouts = list(folder.champion_files("layout").values())
        critters = list(folder.champion_files("critter").values())
        if not layouts or not critters:
            raise ConfigError(f"{folder}: no champions to replay")
        prog = read_program(program or critters[-1])
        lay = course(layouts[-1])
        trials, value = replay(prog, lay.cases, step_limit=cfg.step_limit,
                               aggregate=cfg.aggregate, score=cfg.score,
                               cell=cfg.cell)
        return f"champion layout: {layouts[-1]}\n" + format_replay(
            prog, lay.cases, trials, cfg.aggregate, value, cfg.score, cfg.cell) \
            + noise_note(cfg.noise)

    @staticmethod
    def replay_program(cfg: CoevolveConfig, program: str | Path) -> str:
        raise ConfigError(f"{cfg.experiment}: a host-parasite experiment has no fixed fitness "
                          "cases to replay a program on; replay one of its run folders "
                          "(`coevo replay RUN_DIR --program FILE`)")
