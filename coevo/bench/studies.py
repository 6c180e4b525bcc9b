"""A study on the benchmark (docs/benchmark.md, "Studies"): every complete run's champion
chosen on the validation split and scored on the test split, per condition the median, IQR
and bootstrap interval of the test headline, Mann-Whitney U with Holm over the conditions'
pairs and A12, and the reference critters' rows beside."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path
from typing import NamedTuple

import pandas as pd

from coevo.analysis.stats import compare, describe
from coevo.bench.champions import validation_champion
from coevo.bench.critters import bench_critters
from coevo.bench.evaluate import evaluate_bench
from coevo.bench.splits import CURRENT
from coevo.runs.folder import RunFolder

#: Reference critters reported beside a study's conditions.
REFERENCES = ("wall-follower", "wall-follower-v0", "circler-0.05", "straight")


class StudyReport(NamedTuple):
    """``runs``: one row per run (condition, seed, champion, epoch, validation,
    generalisation, survival); ``conditions``: :func:`coevo.analysis.stats.describe` of
    the test headline; ``tests``: :func:`coevo.analysis.stats.compare` of it;
    ``references``: the reference critters' test headline and survival."""

    runs: pd.DataFrame
    conditions: pd.DataFrame
    tests: pd.DataFrame
    references: pd.DataFrame


def study_runs(folder: str | Path) -> list[tuple[str, int, Path]]:
    """``(condition, seed, run folder)`` of every complete run of a study folder, in the
    study's order."""
    folder = Path(folder)
    path = folder / "study" / "resolved.json"
    if not path.is_file():
        raise FileNotFoundError(f"{folder}: not a study folder (no study/resolved.json)")
    runs = json.loads(path.read_text())["runs"]
    return [(r["condition"], int(r["seed"]), folder / r["run"]) for r in runs
            if RunFolder(folder / r["run"]).is_complete()]


def champion_scores(runs: Iterable[tuple[str, int, Path]], split: str = f"{CURRENT}/test"
                    ) -> pd.DataFrame:
    """Per run: its validation champion (:func:`validation_champion`) and that champion's
    headline and survival on ``split``."""
    rows, progs = [], {}
    for condition, seed, path in runs:
        c = validation_champion(path)
        key = f"{condition}/seed-{seed}"
        progs[key] = c.program
        rows.append({"condition": condition, "seed": seed, "champion": c.name,
                     "epoch": c.epoch, "validation": c.generalisation, "key": key})
    if not rows:
        raise ValueError("no complete run to score")
    heads = evaluate_bench(progs, split).headlines
    df = pd.DataFrame(rows)
    df["generalisation"] = [heads[k]["generalisation"] for k in df["key"]]
    df["survival"] = [heads[k]["survival"] for k in df["key"]]
    return df.drop(columns="key")


def study_report(folder: str | Path, *, seed: int = 0, split: str = f"{CURRENT}/test"
                 ) -> StudyReport:
    """The benchmark's report of a study folder (``seed``: the bootstrap's)."""
    runs = champion_scores(study_runs(folder), split)
    refs = {k: v for k, v in bench_critters(random=0).items() if k in REFERENCES}
    heads = evaluate_bench(refs, split).headlines
    references = pd.DataFrame([{"critter": k, "generalisation": h["generalisation"],
                                "survival": h["survival"]} for k, h in heads.items()])
    conds = runs["condition"].nunique()
    tests = (compare(runs, "generalisation") if conds > 1
             else pd.DataFrame(columns=["a", "b"]))
    return StudyReport(runs, describe(runs, "generalisation", seed=seed), tests, references)
