"""Issue 13's studies: engagement, progress and generalisation of host-parasite runs.

    coevo sweep experiments/studies/engagement-screening.toml --out DIR
    python analysis/engagement.py DIR --out results/studies/engagement-screening \
        --baseline zero-sum

For every run of a study folder (read from its run folders, never its births):

* engagement, over the last fifth of epochs: the median encounter length (steps) and the
  share of encounters the critter survived;
* progress, from the champions of every epoch (:mod:`coevo.analysis.tournaments`): the mean
  score of the last fifth's critter champions against the first fifth's layout champions
  (``late_vs_early``), beside the first fifth's critters against them (``early_vs_early``),
  and the Spearman correlation of the critters' master tournament with the epoch;
* generalisation: the final champion critter on the held-out suite, mean and min over its
  trials (``heldout_mean``, ``heldout_min``) and the share of them it survived.

Writes ``runs.csv`` (one row per run), ``summary.{md,tex,csv}`` (median, IQR and bootstrap
interval per condition and measure), ``tests.{md,tex,csv}`` (Mann-Whitney U with Holm over
the family, A12) and ``measures.{pdf,png}``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd
from scipy import stats as st

from coevo.analysis import suite
from coevo.analysis.analyze import final_champion
from coevo.analysis.compare import end_measures, plot_strip
from coevo.analysis.plots import PAGE_WIDTH, STYLE, new_figure, save_figure
from coevo.analysis.stats import compare, describe, write_tables
from coevo.analysis.tournaments import run_champion_encounters, score_matrix
from coevo.runs.folder import RunFolder
from coevo.runs.io import write_text

MEASURES = ("median_steps_last_fifth", "survived_last_fifth", "late_vs_early",
            "early_vs_early", "master_trend", "heldout_mean", "heldout_min")


def run_measures(folder: RunFolder, courses) -> dict:
    out = end_measures(folder, "coevolve")
    m = score_matrix(run_champion_encounters(folder.path))
    epochs = m.index.to_numpy()
    fifth = max(1, round(len(epochs) / 5))
    early, late = epochs[:fifth], epochs[-fifth:]
    out["late_vs_early"] = float(m.loc[late, early].to_numpy().mean())
    out["early_vs_early"] = float(m.loc[early, early].to_numpy().mean())
    master = m.mean(axis=1)
    out["master_trend"] = float(st.spearmanr(master.index, master.to_numpy()).statistic) \
        if master.nunique() > 1 else 0.0
    _, champion = final_champion(folder)
    ev = suite.evaluate({"c": champion}, courses).summary
    whole = ev[ev["course"] == "(suite)"].iloc[0]
    out["heldout_mean"], out["heldout_min"] = float(whole["mean"]), float(whole["min"])
    out["heldout_survived"] = float(whole["survived"])
    return out


def study_runs(study: Path) -> list[tuple[str, int, RunFolder]]:
    definition = json.loads((study / "study" / "resolved.json").read_text())
    return [(r["condition"], r["seed"], RunFolder(study / r["run"]))
            for r in definition["runs"] if (study / r["run"] / "run.json").is_file()]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--baseline", help="compare every condition with this one only")
    args = ap.parse_args(argv)
    courses = suite.suite_courses("heldout")
    rows = [{"condition": c, "seed": s, **run_measures(f, courses)}
            for c, s, f in study_runs(args.study)]
    runs = pd.DataFrame(rows)
    write_text(args.out / "runs.csv", runs.to_csv(index=False))
    paths = [args.out / "runs.csv"]
    summary = []
    tests = []
    conds = sorted(runs["condition"].unique())
    pairs = None if not args.baseline else [(c, args.baseline) for c in conds
                                           if c != args.baseline]
    for k, m in enumerate(MEASURES):
        d = describe(runs, m, seed=np.random.SeedSequence([13, k]))
        d.insert(0, "measure", m)
        summary.append(d)
        c = compare(runs, m, pairs=pairs)
        c.insert(0, "measure", m)
        tests.append(c)
    summary = pd.concat(summary, ignore_index=True)
    tests = pd.concat(tests, ignore_index=True)
    # one family: every comparison of every measure (Holm over all of them)
    from coevo.analysis.stats import holm

    tests["p_holm"] = holm(tests["p"].to_numpy())
    tests["reject"] = tests["p_holm"] <= 0.05
    paths += write_tables(summary, args.out / "summary")
    paths += write_tables(tests, args.out / "tests")
    wide = summary.pivot(index="condition", columns="measure", values="median")[list(MEASURES)]
    paths += write_tables(wide.reset_index(), args.out / "medians")
    shown = ("median_steps_last_fifth", "survived_last_fifth", "late_vs_early",
             "heldout_mean")
    fig, axes = new_figure(PAGE_WIDTH, 2.8, 1, len(shown))
    with mpl.rc_context(STYLE):
        for ax, m in zip(axes[0], shown, strict=True):
            plot_strip(ax, runs, m)
    paths += save_figure(fig, args.out / "measures")
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
