"""Scoring critters on a benchmark split: per trial the paper's score, coverage, their
product and survival; per critter the headline ``generalisation`` (the mean of the product
over all trials), the survival share, the per-family means and the worst family
(docs/benchmark.md, "Measures").

Coverage of a trial is ``min(1, cells / coverage_max)``: the distinct unit cells its trail
visits (start included, as the engines count them) over the course's ``coverage_max`` (the
cells of the free region connected to the starts, at most :data:`COVERAGE_CAP`). A critter
that survives by circling in place visits a dozen cells and keeps about a tenth of its
paper score; one that travels and does not retrace keeps all of it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import NamedTuple

import numpy as np
import pandas as pd

from coevo.bench.splits import COVERAGE_CAP, BenchCourse, load_split
from coevo.engine.batch import programs_by_name, simulate_batch
from coevo.engine.trial import CAUSES, STEP_LIMIT
from coevo.lang.program import Program

__all__ = ["COVERAGE_CAP", "BenchEvaluation", "evaluate_bench", "headline", "summary_table"]

TRIAL_COLUMNS = ["program", "course", "family", "start", "score", "cells", "coverage",
                 "generalisation", "steps", "cause", "survived"]


class BenchEvaluation(NamedTuple):
    """``trials``: one row per program, course and start (:data:`TRIAL_COLUMNS`);
    ``headlines``: per program, the :func:`headline` object."""

    trials: pd.DataFrame
    headlines: dict[str, dict]


def evaluate_bench(programs: Mapping[str, Program | str] | Sequence[Program | str],
                   split: str | Sequence[BenchCourse] = "bench-v1/test",
                   threads: int | None = None) -> BenchEvaluation:
    """Every program from every start of every course of ``split`` (a published split's
    name or a list of courses), 300 steps, in one :func:`coevo.simulate_batch` call."""
    courses = load_split(split) if isinstance(split, str) else list(split)
    progs = programs_by_name(programs)
    cases = [(bc, i) for bc in courses for i in range(len(bc.course.starts))]
    res = simulate_batch(list(progs.values()),
                         [(bc.course, tuple(map(float, bc.course.starts[i]))) for bc, i in cases],
                         step_limit=STEP_LIMIT, threads=threads)
    cmax = np.array([bc.coverage_max for bc, _ in cases], dtype=np.float64)
    rows = []
    for p, name in enumerate(progs):
        cov = np.minimum(1.0, res.cells[p] / cmax)
        for k, (bc, i) in enumerate(cases):
            s = float(res.score[p, k])
            cause = CAUSES[int(res.cause[p, k])]
            rows.append((name, bc.name, bc.family, i, s, int(res.cells[p, k]), float(cov[k]),
                         s * float(cov[k]), int(res.steps[p, k]), cause, cause == "survived"))
    trials = pd.DataFrame(rows, columns=TRIAL_COLUMNS)
    return BenchEvaluation(trials, {name: headline(g) for name, g in
                                    trials.groupby("program", sort=False)})


def headline(trials: pd.DataFrame) -> dict:
    """``{generalisation, survival, trials, families: {family: {generalisation,
    survival}}, worst_family}`` of one program's trials."""
    fams = {f: {"generalisation": float(g["generalisation"].mean()),
                "survival": float(g["survived"].mean())}
            for f, g in trials.groupby("family", sort=False)}
    worst = min(fams, key=lambda f: fams[f]["generalisation"]) if fams else None
    return {"generalisation": float(trials["generalisation"].mean()),
            "survival": float(trials["survived"].mean()), "trials": int(len(trials)),
            "families": fams, "worst_family": worst}


def summary_table(ev: BenchEvaluation) -> pd.DataFrame:
    """One row per program: generalisation, survival, the worst family and its mean, then
    one column per family's generalisation."""
    rows = []
    for name, h in ev.headlines.items():
        w = h["worst_family"]
        rows.append({"program": name, "generalisation": h["generalisation"],
                     "survival": h["survival"], "worst family": w,
                     "worst": h["families"][w]["generalisation"] if w else float("nan"),
                     **{f: v["generalisation"] for f, v in h["families"].items()}})
    return pd.DataFrame(rows)
