"""The noise study's table (experiments/studies/noise.toml): per condition, the final best
fitness over the seeds (median, mean, min, max), and a Mann-Whitney U test of each noisy
condition against its noiseless run.

    python analysis/noise_study.py results/studies/noise
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
from scipy.stats import mannwhitneyu

from coevo.runs.tables import read_table


def final_best(study: Path) -> pd.DataFrame:
    man = pd.read_parquet(study / "manifest.parquet")
    rows = []
    for r in man.itertuples():
        s = read_table(study / r.run, "summary")
        rows.append({"experiment": r.experiment, "seed": r.seed,
                     "individuals": int(s["individuals"].iloc[-1]),
                     "best": float(s["best_fitness"].iloc[-1]),
                     "median_pool": float(s["median_fitness"].iloc[-1])})
    return pd.DataFrame(rows)


def table(df: pd.DataFrame) -> pd.DataFrame:
    out = df.groupby("experiment", sort=False)["best"].agg(
        ["count", "median", "mean", "min", "max"])
    out["median_pool"] = df.groupby("experiment", sort=False)["median_pool"].median()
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
