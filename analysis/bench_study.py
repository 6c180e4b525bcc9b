"""A study scored on the generalisation benchmark (docs/benchmark.md, "Studies").

    coevo sweep experiments/studies/mean-vs-min-bench.toml --out DIR
    python analysis/bench_study.py DIR --out results/studies/mean-vs-min-bench

For every complete run of the study folder: its champion chosen on ``bench-v1/validation``
from the champions of its last fifth of epochs, scored on ``bench-v1/test``; and every
epoch's champion on the validation split (the curve of where a run would have stopped).
Writes ``headline.csv`` (one row per run: condition, seed, champion epoch, validation and
test headline, survival, and the champion's path inside the output folder),
``champions/<condition>/seed-<n>.lisp`` (each run's reported champion, so that anyone can
score it elsewhere), ``summary.{md,tex,csv}`` (median, IQR and bootstrap interval of the
test headline per condition), ``tests.{md,tex,csv}`` (Mann-Whitney U with Holm over every
pair of conditions, A12), ``references.{md,csv}`` (the reference critters on the test split),
``validation_curves.csv`` with ``curves.{pdf,png}`` (median and IQR over seeds of each
epoch's champion on the validation split; runs that keep per-epoch champions only) and
``headline.{pdf,png}`` (each run's test headline by condition, the reference critters as
lines).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd

from coevo.analysis.plots import COLUMN_WIDTH, STYLE, apply_style, new_figure, save_figure
from coevo.analysis.stats import write_tables
from coevo.bench.champions import validation_curve
from coevo.bench.studies import study_report, study_runs
from coevo.runs.folder import RunFolder


def curves(folder: Path) -> pd.DataFrame:
    """Per condition and epoch: median and quartiles over seeds of the validation headline
    of that epoch's champion."""
    rows = []
    for condition, seed, path in study_runs(folder):
        c = validation_curve(RunFolder(path))
        for r in c.itertuples():
            if pd.isna(r.epoch):  # a single-pool run keeps only its best: no curve
                continue
            rows.append({"condition": condition, "seed": seed, "epoch": int(r.epoch),
                         "generalisation": r.generalisation})
    df = pd.DataFrame(rows, columns=["condition", "seed", "epoch", "generalisation"])
    if df.empty:
        return pd.DataFrame(columns=["condition", "epoch", "median", "q25", "q75", "n"])
    g = df.groupby(["condition", "epoch"])["generalisation"]
    return pd.DataFrame({"median": g.median(), "q25": g.quantile(0.25),
                         "q75": g.quantile(0.75), "n": g.size()}).reset_index()


def curves_figure(cv: pd.DataFrame):
    fig, axes = new_figure(COLUMN_WIDTH, 2.4)
    ax = axes[0, 0]
    with mpl.rc_context(STYLE):
        for i, (name, g) in enumerate(cv.groupby("condition", sort=True)):
            color = mpl.colormaps["tab10"](i)
            ax.plot(g["epoch"], g["median"], color=color, linewidth=1.0, label=name)
            ax.fill_between(g["epoch"], g["q25"], g["q75"], color=color, alpha=0.2,
                            linewidth=0)
        ax.set_xlabel("epoch", fontsize=STYLE["axes.labelsize"])
        ax.set_ylabel("epoch's champion on bench-v1/validation\n(generalisation)",
                      fontsize=STYLE["axes.labelsize"])
        ax.legend(fontsize=STYLE["legend.fontsize"], frameon=False, loc="best")
        apply_style(ax)
    return fig


def headline_figure(runs: pd.DataFrame, refs: pd.DataFrame):
    conds = sorted(runs["condition"].unique())
    fig, axes = new_figure(COLUMN_WIDTH, 2.6)
    ax = axes[0, 0]
    rng = np.random.default_rng(0)  # jitter only
    with mpl.rc_context(STYLE):
        for i, c in enumerate(conds):
            y = runs.loc[runs["condition"] == c, "generalisation"].to_numpy()
            ax.scatter(i + rng.uniform(-0.15, 0.15, len(y)), y, s=8, color="black",
                       zorder=3)
            ax.hlines(np.median(y), i - 0.3, i + 0.3, color="tab:red", linewidth=1.5)
        shown = -1.0
        for r in refs.sort_values("generalisation", ascending=False).itertuples():
            ax.axhline(r.generalisation, color="grey", linewidth=0.6, linestyle=":")
            if shown < 0 or shown - r.generalisation > 0.03:  # labels that do not collide
                ax.text(len(conds) - 0.5, r.generalisation, r.critter, fontsize=5,
                        va="bottom", ha="right", color="grey")
                shown = r.generalisation
        ax.set_xticks(range(len(conds)), [c.replace("aggregate=", "").replace(",", "\n")
                                          for c in conds], fontsize=STYLE["xtick.labelsize"])
        ax.set_ylabel("champion on bench-v1/test\n(generalisation)",
                      fontsize=STYLE["axes.labelsize"])
        apply_style(ax)
    return fig


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study_dir")
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=0, help="the bootstrap's seed")
    a = ap.parse_args()
    folder, out = Path(a.study_dir), Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rep = study_report(folder, seed=a.seed)
    runs = rep.runs.copy()
    paths = []
    for (condition, seed), program in zip(runs[["condition", "seed"]].itertuples(index=False),
                                          _programs(folder, runs), strict=True):
        p = Path("champions") / condition / f"seed-{seed}.lisp"
        (out / p).parent.mkdir(parents=True, exist_ok=True)
        (out / p).write_text(f"; {condition} seed {seed}: validation-chosen champion\n"
                             f"{program}\n")
        paths.append(p.as_posix())
    runs["champion_file"] = paths
    runs.to_csv(out / "headline.csv", index=False)
    write_tables(rep.conditions, out / "summary")
    if len(rep.tests):
        write_tables(rep.tests, out / "tests")
    write_tables(rep.references, out / "references")
    cv = curves(folder)
    if len(cv):
        cv.to_csv(out / "validation_curves.csv", index=False)
        save_figure(curves_figure(cv), out / "curves")
    save_figure(headline_figure(runs, rep.references), out / "headline")


def _programs(folder: Path, runs: pd.DataFrame) -> list[str]:
    """Each run's chosen champion's text (the file it was read from)."""
    from coevo.runs.replay import read_program

    out = []
    for condition, seed, champion in runs[["condition", "seed", "champion"]].itertuples(
            index=False):
        run = RunFolder(folder / condition / f"seed-{seed}")
        path = run.best if champion == "best" else run.champions / f"{champion}.lisp"
        out.append(str(read_program(path)))
    return out


if __name__ == "__main__":
    main()
