"""Issue 12's replication study: the paper's two runs (and the min variant) over 30 seeds.

    coevo sweep experiments/studies/paper-replication.toml --out DIR
    python analysis/paper_replication.py DIR [--out results/studies/paper-replication]

Reads the study folder's summaries and best programs only (never the births tables) and
writes the tables (Markdown, LaTeX, CSV), the figures (PDF, PNG) and ``summary.parquet`` /
``bests.csv`` (every run's summary rows and final best program) into ``--out``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd

import coevo
from coevo.analysis import suite
from coevo.analysis.compare import plot_bands
from coevo.analysis.plots import (
    COLUMN_WIDTH,
    STYLE,
    new_figure,
    plot_fitness,
    save_figure,
    trails_figure,
)
from coevo.analysis.stats import compare, describe, write_tables
from coevo.runs.io import write_parquet, write_text
from coevo.runs.replay import read_program, replay
from coevo.runs.single import load_run
from coevo.studies.read import read_study

EXPERIMENTS = ("bilat-pool-1", "bilat-repeat-1", "bilat-repeat-min")
#: The paper's best fitness after 40000 individuals (no value for the min variant).
PAPER = {"bilat-pool-1": 0.64, "bilat-repeat-1": 0.22, "bilat-repeat-min": np.nan}
CHECKPOINTS = (22000, 31000, 40000)


def load(study: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    s = read_study(study, "summary")
    s["experiment"] = s["experiment"].map(lambda p: Path(str(p)).stem)
    last = s.sort_values("individuals").groupby(["experiment", "seed"]).tail(1)
    bests = last[["experiment", "seed", "best_fitness", "best_program"]].sort_values(
        ["experiment", "seed"]).reset_index(drop=True)
    return s, bests


def checkpoint_table(s: pd.DataFrame, checkpoints=CHECKPOINTS) -> pd.DataFrame:
    rows = []
    for k, (exp, at) in enumerate((e, c) for e in EXPERIMENTS for c in checkpoints):
        x = s[(s["experiment"] == exp) & (s["individuals"] == at)].copy()
        x["condition"] = exp
        d = describe(x, "best_fitness", seed=np.random.SeedSequence([12, k]))
        row = d.iloc[0].to_dict()
        paper = PAPER[exp]
        row.update(individuals=at, paper=paper,
                   share_at_or_above_paper=(float((x["best_fitness"] >= paper).mean())
                                            if paper == paper else np.nan))
        rows.append(row)
    t = pd.DataFrame(rows)
    return t[["condition", "individuals", "n", "median", "q1", "q3", "ci_low", "ci_high",
              "paper", "share_at_or_above_paper"]].rename(columns={"condition": "experiment"})


def ratio_of_medians(a: np.ndarray, b: np.ndarray, seed: int = 12, n: int = 10000):
    """median(a) / median(b) and a percentile bootstrap 95 % interval (seeds resampled
    within each experiment)."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 99]))
    ra = np.median(rng.choice(a, (n, len(a))), axis=1)
    rb = np.median(rng.choice(b, (n, len(b))), axis=1)
    r = ra / rb
    return float(np.median(a) / np.median(b)), *map(float, np.quantile(r, [0.025, 0.975]))


def mean_against_min(bests: pd.DataFrame) -> pd.DataFrame:
    """Every repeat champion scored on the three repeat starts with both aggregates, and
    on the held-out suite (mean and min over its trials)."""
    bil = coevo.course("bilateral")
    cases = [(bil, tuple(map(float, s))) for s in bil.starts[1:4]]
    courses = suite.suite_courses("heldout")
    rows = []
    for r in bests.itertuples():
        if r.experiment == "bilat-pool-1":
            continue
        prog = coevo.parse(r.best_program)
        res = coevo.simulate_batch([prog], cases)
        s = res.score[0]
        ev = suite.evaluate({"p": prog}, courses).summary
        whole = ev[ev["course"] == "(suite)"].iloc[0]
        rows.append({"experiment": r.experiment, "seed": r.seed, "repeat_mean": float(s.mean()),
                     "repeat_min": float(s.min()), "heldout_mean": float(whole["mean"]),
                     "heldout_min": float(whole["min"]),
                     "heldout_survived": float(whole["survived"])})
    return pd.DataFrame(rows)


def median_seed(bests: pd.DataFrame, exp: str) -> int:
    b = bests[bests["experiment"] == exp].sort_values(["best_fitness", "seed"])
    return int(b.iloc[(len(b) - 1) // 2]["seed"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study", type=Path)
    ap.add_argument("--out", type=Path, default=Path("results/studies/paper-replication"))
    ap.add_argument("--checkpoints", default=",".join(map(str, CHECKPOINTS)),
                    help="individuals at which the table reports the best fitness")
    args = ap.parse_args(argv)
    checkpoints = tuple(int(c) for c in args.checkpoints.split(","))
    out = args.out
    s, bests = load(args.study)
    write_parquet(out / "summary.parquet", s)
    write_text(out / "bests.csv", bests.to_csv(index=False))
    paths = write_tables(checkpoint_table(s, checkpoints), out / "best_fitness")

    final = s[s["individuals"] == checkpoints[-1]].copy()
    final["condition"] = final["experiment"]
    paths += write_tables(compare(final, "best_fitness"), out / "tests_40000")
    a = final.loc[final["experiment"] == "bilat-pool-1", "best_fitness"].to_numpy()
    b = final.loc[final["experiment"] == "bilat-repeat-1", "best_fitness"].to_numpy()
    ratio, lo, hi = ratio_of_medians(a, b)
    paths += write_tables(pd.DataFrame([{"ratio": "median pool-1 / median repeat-1",
                                         "value": ratio, "ci_low": lo, "ci_high": hi,
                                         "paper": "almost three times"}]),
                          out / "harder_ratio")

    mm = mean_against_min(bests)
    write_text(out / "mean_against_min_runs.csv", mm.to_csv(index=False))
    tabs = []
    for k, m in enumerate(("repeat_mean", "repeat_min", "heldout_mean", "heldout_min",
                           "heldout_survived")):
        d = describe(mm.rename(columns={"experiment": "condition"}), m,
                     seed=np.random.SeedSequence([12, 50 + k]))
        d.insert(0, "measure", m)
        c = compare(mm.rename(columns={"experiment": "condition"}), m)
        d["p_mann_whitney"] = float(c["p"].iloc[0])
        d["A12_repeat1_over_min"] = float(c["A12"].iloc[0])
        tabs.append(d)
    paths += write_tables(pd.concat(tabs, ignore_index=True), out / "mean_against_min")

    # the paper's Figures 2-5 from the median seed, and the same curves over all seeds
    for exp, fig_trail, fig_curve in (("bilat-pool-1", 2, 3), ("bilat-repeat-1", 4, 5)):
        seed = median_seed(bests, exp)
        run = args.study / f"experiment={exp}" / f"seed-{seed}"
        cfg, cases = load_run(run)
        prog = read_program(run / "best.txt")
        trials, value = replay(prog, cases, cfg.step_limit, cfg.aggregate)
        fig = trails_figure(cases, trials, f"{exp}, seed {seed} (median of 30): best, "
                            f"fitness {value:.3f}")
        paths += save_figure(fig, out / f"figure{fig_trail}-trail-{exp}")
        fig, axes = new_figure(COLUMN_WIDTH, 2.3)
        with mpl.rc_context(STYLE):
            plot_fitness(axes[0, 0], s[(s["experiment"] == exp) & (s["seed"] == seed)])
            axes[0, 0].set_title(f"{exp}, seed {seed} (median of 30)",
                                 fontsize=STYLE["axes.labelsize"])
        paths += save_figure(fig, out / f"figure{fig_curve}-fitness-{exp}")
    bands = s.drop(columns=["condition"]).rename(columns={"experiment": "condition",
                                                          "individuals": "x"})
    for col, label in (("best_fitness", "best fitness"), ("mean_fitness", "pool mean fitness")):
        fig, axes = new_figure(COLUMN_WIDTH, 2.4)
        with mpl.rc_context(STYLE):
            plot_bands(axes[0, 0], bands.assign(y=bands[col]), "individuals", label)
            axes[0, 0].set_ylim(0, 1)
        paths += save_figure(fig, out / f"bands-{col}")
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
