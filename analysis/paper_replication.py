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
from coevo.engine.trial import penalties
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
    s = with_penalties(s, study)
    last = s.sort_values("individuals").groupby(["experiment", "seed"]).tail(1)
    bests = last[["experiment", "seed", "best_fitness", "best_program"]].sort_values(
        ["experiment", "seed"]).reset_index(drop=True)
    return s, bests


def with_penalties(s: pd.DataFrame, study: Path) -> pd.DataFrame:
    """``s`` with the penalties of each row's best program (their mean over the run's
    fitness cases), replayed on the run's cases: ``best_excess_penalty``,
    ``best_unbalance_penalty``, ``best_raw``."""
    s = s.copy()
    for col in ("best_excess_penalty", "best_unbalance_penalty", "best_raw"):
        s[col] = np.nan
    for (exp, seed), idx in s.groupby(["experiment", "seed"]).groups.items():
        _, cases = load_run(study / f"experiment={exp}" / f"seed-{seed}")
        progs = s.loc[idx, "best_program"].tolist()
        uniq = sorted(set(progs))
        res = coevo.simulate_batch(uniq, cases)
        ex, un = penalties(res.steps, res.sum_abs_turn, res.sum_turn)
        at = {p: k for k, p in enumerate(uniq)}
        rows = [at[p] for p in progs]
        s.loc[idx, "best_excess_penalty"] = ex.mean(axis=1)[rows]
        s.loc[idx, "best_unbalance_penalty"] = un.mean(axis=1)[rows]
        s.loc[idx, "best_raw"] = (res.steps / 300).mean(axis=1)[rows]
    return s


def penalty_table(s: pd.DataFrame, at: int) -> pd.DataFrame:
    """The champions' penalties after ``at`` individuals: median (IQR) per experiment."""
    rows = []
    for exp in EXPERIMENTS:
        x = s[(s["experiment"] == exp) & (s["individuals"] == at)]
        if x.empty:
            continue
        row = {"experiment": exp, "individuals": at, "n": len(x)}
        for col in ("best_raw", "best_excess_penalty", "best_unbalance_penalty"):
            q1, med, q3 = np.quantile(x[col].to_numpy(), [0.25, 0.5, 0.75])
            row.update({f"{col}_median": med, f"{col}_q1": q1, f"{col}_q3": q3})
        rows.append(row)
    return pd.DataFrame(rows)


def spread_table(s: pd.DataFrame, at: int) -> pd.DataFrame:
    """Across the three repeat starts: each bilat-repeat-1 champion's case scores after
    ``at`` individuals, sorted (best, middle, worst), and their spread (best - worst)."""
    x = s[(s["experiment"] == "bilat-repeat-1") & (s["individuals"] == at)]
    cases = np.sort(x[[f"best_case{k}_score" for k in range(3)]].to_numpy(), axis=1)[:, ::-1]
    rows = []
    for name, v in (("best case", cases[:, 0]), ("middle case", cases[:, 1]),
                    ("worst case", cases[:, 2]), ("spread (best - worst)",
                                                  cases[:, 0] - cases[:, 2])):
        q1, med, q3 = np.quantile(v, [0.25, 0.5, 0.75])
        rows.append({"measure": name, "individuals": at, "n": len(v), "median": med,
                     "q1": q1, "q3": q3})
    rows.append({"measure": "paper's spread (0.46, 0.19, 0.02)", "individuals": 31000, "n": 1,
                 "median": 0.44, "q1": np.nan, "q3": np.nan})
    return pd.DataFrame(rows)


def checkpoint_table(s: pd.DataFrame, checkpoints=CHECKPOINTS) -> pd.DataFrame:
    rows = []
    present = [e for e in EXPERIMENTS if (s["experiment"] == e).any()]
    for k, (exp, at) in enumerate((e, c) for e in present for c in checkpoints):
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

    paths += write_tables(pd.concat([penalty_table(s, at) for at in checkpoints],
                                    ignore_index=True), out / "penalties")
    # the paper's comparison: pool-1 after 22000 individuals against repeat-1 after 31000
    if {22000, 31000} <= set(checkpoints):
        x = pd.concat([s[(s["experiment"] == "bilat-pool-1") & (s["individuals"] == 22000)],
                       s[(s["experiment"] == "bilat-repeat-1") & (s["individuals"] == 31000)]])
        x = x.assign(condition=x["experiment"] + "@" + x["individuals"].astype(str))
        c = compare(x, "best_fitness")
        a = x.loc[x["experiment"] == "bilat-pool-1", "best_fitness"].to_numpy()
        b = x.loc[x["experiment"] == "bilat-repeat-1", "best_fitness"].to_numpy()
        r, lo, hi = ratio_of_medians(a, b)
        c["ratio_of_medians"], c["ratio_ci_low"], c["ratio_ci_high"] = r, lo, hi
        paths += write_tables(c, out / "pool22000_vs_repeat31000")
    paths += write_tables(spread_table(s, checkpoints[-1]), out / "spread")
    if not (bests["experiment"] == "bilat-repeat-min").any():  # a study of the two runs
        return _figures(args, s, bests, out, paths)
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
    return _figures(args, s, bests, out, paths)


def _figures(args, s: pd.DataFrame, bests: pd.DataFrame, out: Path, paths: list) -> int:
    # the paper's Figures 2-5 from the median seed, and the same curves over all seeds
    for exp, fig_trail, fig_curve in (("bilat-pool-1", 2, 3), ("bilat-repeat-1", 4, 5)):
        seed = median_seed(bests, exp)
        run = args.study / f"experiment={exp}" / f"seed-{seed}"
        cfg, cases = load_run(run)
        prog = read_program(run / "best.txt")
        trials, value = replay(prog, cases, cfg.step_limit, cfg.aggregate)
        n = int((bests["experiment"] == exp).sum())
        fig = trails_figure(cases, trials, f"{exp}, seed {seed} (median of {n}): best, "
                            f"fitness {value:.3f}")
        paths += save_figure(fig, out / f"figure{fig_trail}-trail-{exp}")
        fig, axes = new_figure(COLUMN_WIDTH, 2.3)
        with mpl.rc_context(STYLE):
            plot_fitness(axes[0, 0], s[(s["experiment"] == exp) & (s["seed"] == seed)])
            axes[0, 0].set_title(f"{exp}, seed {seed} (median of {n})",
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
