"""Host-parasite runs: configuration, the run folder, per-epoch checkpoints and resume."""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable
from pathlib import Path

from coevo.coevolution.config import CoevolveConfig
from coevo.coevolution.engine import Coevolution, EpochLog
from coevo.runs.config import dump_toml, from_dict, to_dict
from coevo.runs.io import read_json, write_json, write_text
from coevo.runs.tables import drop_parts_after, write_part

TABLES = ("births", "encounters", "epochs", "rejections")
REJECTION_COLUMNS = ["epoch", "reason", "count"]


def load_coevolve_config(data: dict, where: str) -> CoevolveConfig:
    return from_dict(CoevolveConfig, data, where)



class CoevolveRun:
    """Drives a :class:`Coevolution` and writes its folder.

    After each epoch: that epoch's part of every table, its champions, then the checkpoint
    (each file atomically, the checkpoint last). A run killed at any moment resumes from its
    last checkpoint, dropping table parts written after it, to the same tables.
    """

    def __init__(self, cfg: CoevolveConfig, out: Path):
        self.cfg, self.out = cfg, Path(out)
        self.engine = Coevolution(cfg)
        self.critter_steps = 0
        self.elapsed = 0.0

    def start(self) -> None:
        self.out.mkdir(parents=True, exist_ok=True)
        write_text(self.out / "config.toml", dump_toml(to_dict(self.cfg)))

    @classmethod
    def resume(cls, out: Path, cfg: CoevolveConfig) -> CoevolveRun:
        run = cls(cfg, out)
        ck = out / "checkpoint" / "state.json"
        last = -1
        if ck.exists():
            state = read_json(ck)
            run.engine.load_state(state["engine"])
            run.critter_steps = state["critter_steps"]
            run.elapsed = state["elapsed"]
            last = run.engine.epochs_done
        for name in TABLES:
            drop_parts_after(out, name, last)
        champions = out / "champions"
        if champions.is_dir():
            for f in champions.iterdir():
                if f.name.startswith(".") or int(f.stem.rsplit("epoch", 1)[1]) > last:
                    f.unlink()
        return run

    def _write_epoch(self, log: EpochLog) -> None:
        e = log.epoch
        write_part(self.out, "births", e, log.births)
        write_part(self.out, "encounters", e, log.encounters)
        write_part(self.out, "epochs", e, log.stats)
        write_part(self.out, "rejections", e,
                   [{"epoch": e, "reason": r, "count": int(c)}
                    for r, c in sorted(log.rejections.items())], columns=REJECTION_COLUMNS)
        cid, critter = log.champions["critter"]
        lid, layout = log.champions["layout"]
        ch = self.out / "champions"
        write_text(ch / f"critter-epoch{e:04d}.lisp", f";; critter {cid}, epoch {e}\n"
                   f"{critter.text}\n")
        write_text(ch / f"layout-epoch{e:04d}.json",
                   layout.to_json(self.cfg.layouts.genome, f"{self.cfg.experiment} layout {lid} "
                                  f"epoch {e}"))
        write_json(self.out / "checkpoint" / "state.json", {
            "engine": self.engine.state(), "critter_steps": self.critter_steps,
            "elapsed": self.elapsed})

    def run(self, progress: Callable[[dict], None] | None = None,
            stop_after: int | None = None) -> None:
        epochs = 0
        while not self.engine.done:
            t0 = time.perf_counter()
            log = self.engine.step()
            self.elapsed += time.perf_counter() - t0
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
        write_json(self.out / "run.json", {
            "experiment": self.cfg.experiment, "seed": self.cfg.seed, "kind": "coevolve",
            "epochs": self.engine.epochs_done, "births": self.engine.births,
            "encounters": self.engine.encounter_count, "critter_steps": self.critter_steps,
            "compute_seconds": round(self.elapsed, 3), "status": "complete"})


def reset(out: Path) -> None:
    """Remove a run folder's outputs (for ``--force``)."""
    for name in (*TABLES, "champions", "checkpoint", "figures"):
        p = out / (f"{name}.parquet" if name in TABLES else name)
        if p.is_dir():
            shutil.rmtree(p)
