"""``coevo sweep --check``: a study's plan, every condition checked, nothing started
(:mod:`coevo.runs.dryrun` for one run's)."""

from __future__ import annotations

import json
from pathlib import Path

from coevo.runs.config import ConfigError
from coevo.runs.dryrun import CALIBRATION_SECONDS, Calibration, Plan, PlannedRun, calibrate, trials
from coevo.runs.kinds import check_run_memory, load_experiment
from coevo.studies.study import Study, check_runs
from coevo.studies.sweep import DEFINITION, LOCKS, RESOLVED, default_out, definition, run_state


def plan_study(study: Study, out: str | Path | None, workers: int | None = None,
               calibration: float = CALIBRATION_SECONDS) -> Plan:
    """The plan of ``coevo sweep STUDY``: every condition loaded and checked (the sweep's
    own check, naming the study file, condition and key), the study folder checked against
    the study (a folder of another study, or of this one defined differently, is refused),
    and each run's folder looked at (complete: skipped; started: resumed; else new)."""
    check_runs(study)
    folder = Path(out if out is not None else default_out(study))
    _check_folder(study, folder)
    runs, steps, cals, kinds = [], {}, {}, set()
    for spec in study.runs():
        cond = spec.condition
        kind, cfg = load_experiment(cond.experiment.path, spec.seed, list(spec.sets))
        kinds.add(kind.name)
        check_run_memory(kind, cfg, f"{study.path}: condition {cond.name}")
        state = run_state(folder / spec.run_id)
        action = {"complete": "skip", "interrupted": "resume"}.get(state, "new")
        runs.append(PlannedRun(str(folder / spec.run_id), cond.name, spec.seed, action,
                               trials(kind.name, cfg)))
        steps[cond.name] = cfg.step_limit
        if calibration > 0 and cond.name not in cals and action != "skip":
            cals[cond.name] = calibrate(kind, cfg, calibration)
    for r in runs:  # a condition all of whose runs are complete: no time to estimate
        if r.condition not in cals and r.action == "skip":
            cals[r.condition] = Calibration(0, 0, 0.0)
    if workers is None:
        from dask.system import CPU_COUNT

        workers = CPU_COUNT
    conditions = list(dict.fromkeys(c.name for c in study.conditions()))
    return Plan(study.name, "/".join(sorted(kinds)), runs, conditions, list(study.seeds),
                steps, cals if calibration > 0 else {}, workers)


def _check_folder(study: Study, folder: Path) -> None:
    """:func:`coevo.studies.sweep.prepare_folder`'s refusals, without writing."""
    if folder.exists() and not folder.is_dir():
        raise ConfigError(f"{folder}: is a file, not a study folder; give another --out")
    old_path = folder / DEFINITION / RESOLVED
    if old_path.exists():
        old = json.loads(old_path.read_text())
        if old["study"] != study.name:
            raise ConfigError(f"{folder}: holds study {old['study']!r}, not {study.name!r}; "
                              "give another --out")
        runs = {r["run"]: r for r in definition(study, folder)["runs"]}
        for r in old["runs"]:
            now = runs.get(r["run"])
            if now is None or now["sets"] != r["sets"] or \
                    now["experiment_sha256"] != r["experiment_sha256"]:
                raise ConfigError(f"{study.path}: differs from the study in {folder}: run "
                                  f"{r['run']} is defined differently; restore the study "
                                  "file or give another --out")
    elif folder.is_dir() and any(p.name not in (DEFINITION, LOCKS) for p in folder.iterdir()):
        raise ConfigError(f"{folder}: exists and is not a study folder; give another --out")
