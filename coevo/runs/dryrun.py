"""Check a run or a study before it starts: ``coevo run --dry-run``, ``coevo sweep --check``.

Everything a launch would refuse is refused here, with the same one-line errors (every
``--set``, every condition of a study, the output folder, the memory estimate), and nothing
is started: no run folder, no study folder, no worker. What would run is described as a
:class:`Plan`: the folders, the conditions times the seeds, the budget in critter trials (a
trial is one critter run once from one start), and an estimate of the time.

The estimate comes from a short calibration: the configuration itself (not a shrunk copy:
the time of a trial depends on the courses, the step limit and the pools) run for about
``calibrate`` seconds in a temporary folder, which is then deleted. Early trials are the
short ones (young critters crash soon), so the calibrated rate gives the low end; the high
end assumes every remaining trial runs its whole ``step_limit`` at the calibrated cost of a
critter step.
"""

from __future__ import annotations

import math
import tempfile
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from coevo.runs.folder import RunFolder, RunFolderError

#: Seconds of calibration per coevolution configuration (by default).
CALIBRATION_SECONDS = 2.0
#: Individuals a single-pool calibration breeds after its initial pool.
EVOLVE_CALIBRATION = 3000


def check_calibration(seconds: float | None, checking: bool, flag: str) -> float:
    """``--calibrate SECONDS``: finite and >= 0 (0: no time estimate), only with ``flag``."""
    import math

    from coevo.runs.config import ConfigError

    if seconds is None:
        return CALIBRATION_SECONDS
    if not checking:
        raise ConfigError(f"--calibrate: only with {flag} (it times the plan's estimate)")
    if not (math.isfinite(seconds) and 0 <= seconds <= 600):
        raise ConfigError(f"--calibrate {seconds}: seconds of calibration, 0 (no time "
                          "estimate) to 600")
    return seconds


def trials(kind: str, cfg: Any) -> int:
    """The critter trials a complete run of ``cfg`` plays.

    Single pool: every individual (the initial pool included) on every fitness case. A
    coevolution: the initial pools each meet ``encounters`` members of the other, then each
    epoch every newborn of either pool meets ``encounters`` opponents, one trial each
    (docs/coevolution.md, "Encounters").
    """
    if kind == "evolve":
        return int(cfg.individuals) * len(cfg.cases)
    if kind == "coevolve":
        k, c, lay = cfg.encounters, cfg.critters, cfg.layouts
        initial = c.pool_size * min(k, lay.pool_size) + lay.pool_size * min(k, c.pool_size)
        return initial + cfg.epochs * k * (c.epoch_births + lay.epoch_births)
    raise ValueError(f"no trial count for runs of kind {kind!r}")


def _done_trials(kind: str, cfg: Any, position: int) -> int:
    """Trials played once a run of ``cfg`` stands at ``position`` (its unit)."""
    if kind == "evolve":
        return position * len(cfg.cases)
    return trials(kind, replace(cfg, epochs=position))


@dataclass(frozen=True)
class Calibration:
    """A short stretch of the run: trials played, the critter steps they took, and the
    seconds they took (compilation left out)."""

    trials: int
    critter_steps: int
    seconds: float

    def estimate(self, budget: int, step_limit: int) -> tuple[float, float]:
        """``(low, high)`` seconds for ``budget`` trials: at the calibrated seconds per
        trial, and with every trial after the calibrated ones at ``step_limit`` steps at
        the calibrated seconds per step."""
        if self.trials <= 0 or self.seconds <= 0:
            return math.nan, math.nan
        per_trial = self.seconds / self.trials
        per_step = self.seconds / max(self.critter_steps, 1)
        rest = max(budget - self.trials, 0)
        low = budget * per_trial
        return low, max(low, self.seconds + rest * step_limit * per_step)


def calibrate(kind: Any, cfg: Any, seconds: float = CALIBRATION_SECONDS) -> Calibration:
    """Run the start of ``cfg`` in a temporary folder, deleted afterwards: a coevolution
    epoch by epoch for about ``seconds`` (at least its initial epoch); a single pool, its
    initial pool and :data:`EVOLVE_CALIBRATION` more individuals in one go (batch by batch
    a run of batches of one costs several times its real speed)."""
    from coevo.runs.kinds import close_run, new_run

    if kind.name == "evolve":
        cfg = replace(cfg, individuals=min(cfg.individuals,
                                           cfg.pool_size + EVOLVE_CALIBRATION),
                      summary_every=cfg.individuals)
    with tempfile.TemporaryDirectory(prefix="coevo-calibrate-") as tmp:
        run = new_run(kind, cfg, RunFolder(Path(tmp) / "run"))
        try:
            if kind.name == "evolve":
                run.run()
            else:
                t0 = time.perf_counter()
                while not run.done:
                    run.run(stop_after=1)
                    if time.perf_counter() - t0 >= seconds and run.elapsed > 0:
                        break
            return Calibration(_done_trials(kind.name, cfg, run.position),
                               int(run.critter_steps), float(run.elapsed))
        finally:
            close_run(run)


def check_out(folder: RunFolder, force: bool = False) -> str:
    """What a run would do to ``folder`` (``new``, or ``replace`` with ``force``), or the
    one-line error it would stop with; nothing is created or locked."""
    from coevo.runs.kinds import foreign_files

    p = folder.path
    if p.exists() and not p.is_dir():
        raise RunFolderError(f"{folder}: is a file, not a folder; give --out a folder path")
    if p.is_dir() and not folder.is_run():
        other = foreign_files(folder)
        if other:
            raise RunFolderError(
                f"{folder}: holds files that are not a run's ({', '.join(other[:3])}"
                f"{', ...' if len(other) > 3 else ''}); give --out an empty or new folder")
    if folder.is_run():
        if not force:
            raise RunFolderError(f"{folder} already holds a run; use `coevo resume "
                                 f"{folder}`, another --out, or --force")
        return "replace"
    parent = next((a for a in p.absolute().parents if a.exists()), None)
    if parent is not None and not parent.is_dir():
        raise RunFolderError(f"{parent}: a file stands where a folder is needed; check "
                             "the path given to --out")
    return "new"


@dataclass
class PlannedRun:
    """One run of a plan: its folder, condition, seed and what would happen to it."""

    folder: str
    condition: str
    seed: int
    action: str  # new | replace | resume | skip (complete)
    trials: int


@dataclass
class Plan:
    """What a launch would run, and how long it should take."""

    what: str  # the experiment or the study
    kind: str
    runs: list[PlannedRun]
    conditions: list[str]
    seeds: list[int]
    step_limits: dict[str, int] = field(default_factory=dict)  # per condition
    calibrations: dict[str, Calibration] = field(default_factory=dict)  # per condition
    workers: int = 1

    @property
    def budget(self) -> int:
        """Critter trials still to play (complete runs are not run again)."""
        return sum(r.trials for r in self.runs if r.action != "skip")

    def seconds(self) -> tuple[float, float] | None:
        """``(low, high)`` compute seconds of the runs still to play (one core each)."""
        if not self.calibrations:
            return None
        low = high = 0.0
        for r in self.runs:
            if r.action == "skip":
                continue
            a, b = self.calibrations[r.condition].estimate(r.trials,
                                                           self.step_limits[r.condition])
            low, high = low + a, high + b
        return low, high

    def lines(self) -> list[str]:
        """The plan as text, one fact a line."""
        todo = [r for r in self.runs if r.action != "skip"]
        out = [f"{self.what}: {len(self.conditions)} condition(s) x {len(self.seeds)} "
               f"seed(s) = {len(self.runs)} {self.kind} run(s), {len(todo)} to run"]
        for r in self.runs:
            out.append(f"  {r.action:<8} {r.folder}  (condition {r.condition}, seed "
                       f"{r.seed}, {r.trials:_} trials)")
        out.append(f"budget: {self.budget:_} critter trials")
        est = self.seconds()
        if est is not None:
            cal = ", ".join(f"{c.trials:_} trials in {c.seconds:.2f} s"
                            for c in self.calibrations.values())
            low, high = est
            span = f"{_duration(low)} to {_duration(high)}"
            if self.workers > 1:
                span += (f" of compute; on {self.workers} workers about "
                         f"{_duration(low / self.workers)} to "
                         f"{_duration(high / self.workers)}")
            out.append(f"time: {span} (calibrated on {cal}; the low end at the "
                       "calibrated rate, the high end if every later trial lasts its "
                       "step_limit)")
        out.append("nothing was started (a check)")
        return out


def _duration(s: float) -> str:
    if not math.isfinite(s):
        return "unknown"
    if s < 90:
        return f"{s:.0f} s"
    if s < 5400:
        return f"{s / 60:.1f} min"
    return f"{s / 3600:.1f} h"


def plan_run(config: str | Path, seed: int | None, sets: list[str], out: str | Path | None,
             force: bool = False, calibration: float = CALIBRATION_SECONDS) -> Plan:
    """The plan of ``coevo run CONFIG``: checked as the run would be, nothing started."""
    from coevo.runs.kinds import check_run_memory, load_experiment

    kind, cfg = load_experiment(config, seed, sets)
    folder = RunFolder(out or Path("results") / f"{cfg.experiment}-seed{cfg.seed}")
    check_run_memory(kind, cfg, cfg.experiment)
    action = check_out(folder, force)
    name = cfg.experiment
    plan = Plan(name, kind.name, [PlannedRun(str(folder), name, cfg.seed, action,
                                             trials(kind.name, cfg))],
                [name], [cfg.seed], {name: cfg.step_limit})
    if calibration > 0:
        plan.calibrations[name] = calibrate(kind, cfg, calibration)
    return plan
