"""The noise study's table (experiments/studies/noise.toml): per condition, the final best
fitness over the seeds (median, mean, min, max), and a Mann-Whitney U test of each noisy
condition against its noiseless run.

With noise, a run's best fitness is one noisy evaluation of each individual (keyed by its id),
the maximum over many: partly luck. Each run's final best program is therefore also
re-evaluated on ``REDRAWS`` fresh draws of its run's noise (program keys from 10**12 up, not
ids of the run) and without noise: ``redrawn`` and ``noiseless`` (medians over seeds).

    python analysis/noise_study.py results/studies/noise
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import mannwhitneyu

from coevo.engine.batch import simulate_batch
from coevo.lang.program import parse
from coevo.pools.aggregators import AGGREGATORS, aggregate_rows
from coevo.runs.single import load_run
from coevo.runs.tables import read_table

REDRAWS = 100


def reevaluate(run_dir: Path) -> tuple[float, float]:
    """``(mean fitness over REDRAWS fresh noise draws, noiseless fitness)`` of the run's
    final best program."""
    cfg, cases = load_run(run_dir)
    best = parse(read_table(run_dir, "summary")["best_program"].iloc[-1])
    agg = AGGREGATORS[cfg.aggregate]
    flat = [(c, s) for c, s in cases]
    quiet = simulate_batch([best], flat, step_limit=cfg.step_limit)
    if not cfg.noise.on:
        f = float(aggregate_rows(agg, quiet.score)[0])
        return f, f
    res = simulate_batch([best] * REDRAWS, flat, step_limit=cfg.step_limit,
                         sensor_noise=cfg.noise.sensor, motor_noise=cfg.noise.motor,
                         seed=cfg.seed, program_keys=10**12 + np.arange(REDRAWS))
    return float(aggregate_rows(agg, res.score).mean()), float(aggregate_rows(agg, quiet.score)[0])


def final_best(study: Path) -> pd.DataFrame:
    man = pd.read_parquet(study / "manifest.parquet")
    rows = []
    for r in man.itertuples():
        s = read_table(study / r.run, "summary")
        redrawn, noiseless = reevaluate(study / r.run)
        rows.append({"experiment": r.experiment, "seed": r.seed,
                     "individuals": int(s["individuals"].iloc[-1]),
                     "best": float(s["best_fitness"].iloc[-1]),
                     "median_pool": float(s["median_fitness"].iloc[-1]),
                     "redrawn": redrawn, "noiseless": noiseless})
    return pd.DataFrame(rows)


def table(df: pd.DataFrame) -> pd.DataFrame:
    out = df.groupby("experiment", sort=False)["best"].agg(
        ["count", "median", "mean", "min", "max"])
    for col in ("median_pool", "redrawn", "noiseless"):
        out[col] = df.groupby("experiment", sort=False)[col].median()
    base = {"bilat-noise-low": "bilat-pool-1", "bilat-noise-high": "bilat-pool-1",
            "bilat-repeat-noise-low": "bilat-repeat-1", "bilat-repeat-noise-high": "bilat-repeat-1"}
    p = {}
    for e, b in base.items():
        if e in out.index and b in out.index:
            p[e] = mannwhitneyu(df.loc[df.experiment == e, "best"],
                                df.loc[df.experiment == b, "best"]).pvalue
    out["p_vs_noiseless"] = pd.Series(p)
    return out


if __name__ == "__main__":
    d = final_best(Path(sys.argv[1]))
    print(f"individuals per run: {sorted(d['individuals'].unique())}")
    print(table(d).to_string(float_format=lambda v: f"{v:.3f}"))
