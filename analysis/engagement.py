"""Issue 13's studies: engagement, progress and generalisation of host-parasite runs.

    coevo sweep experiments/studies/engagement-screening.toml --out DIR
    python analysis/engagement.py DIR --out results/studies/engagement-screening \
        --baseline zero-sum

For every run of a study folder (read from its run folders, never its births):

* engagement, over the last fifth of epochs: the median encounter length (steps), the
  share of encounters the critter survived and the median coverage of the encounters' trails
  (grid cells; circling covers 10-20 in a whole trial, a straight run 151);
* progress, from the champions of every epoch (:mod:`coevo.analysis.tournaments`): the mean
  score of the last fifth's critter champions against the first fifth's layout champions
  (``late_vs_early``), beside the first fifth's critters against them (``early_vs_early``),
  and the Spearman correlation of the critters' master tournament with the epoch;
* generalisation: the final champion critter on the held-out suite, mean and min over its
  trials (``heldout_mean``, ``heldout_min``) and the share of them it survived.

Writes ``runs.csv`` (one row per run), ``summary.{md,tex,csv}`` (median, IQR and bootstrap
interval per condition and measure), ``tests.{md,tex,csv}`` (Mann-Whitney U with Holm over
the family, A12), ``medians.{md,tex,csv}``, ``measures.{pdf,png}`` (end measures per run),
``curves.{pdf,png}`` with ``curves.csv`` (per epoch and condition: median and IQR over the
seeds of each run's median encounter steps and cells, share survived, critters' best
fitness, and every epoch's champion critter on the held-out suite, mean and min) and
``times.csv`` (the sweep's wall seconds per run, from its manifest).

Which conditions are compared (one family, Holm over all of its tests):
every pair (default), each with ``--baseline``, or with ``--pairs one-factor`` the pairs
whose names differ in exactly one of their comma-separated parts (in a factorial study such
as ``zero-sum,aggregate=mean`` ... ``engaged,aggregate=min``: each factor at each level of
the other). The figures do not depend on that choice: ``--no-figures`` writes the tables
alone, to try another family of comparisons on a study already drawn.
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
from coevo.analysis.compare import end_measures, plot_bands, plot_strip
from coevo.analysis.plots import PAGE_WIDTH, STYLE, new_figure, save_figure
from coevo.analysis.stats import compare, describe, write_tables
from coevo.analysis.tournaments import read_champions, run_champion_encounters, score_matrix
from coevo.runs.folder import RunFolder
from coevo.runs.io import write_text
from coevo.runs.tables import read_table

MEASURES = ("median_steps_last_fifth", "survived_last_fifth", "median_cells_last_fifth",
            "late_vs_early",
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


def run_curves(folder: RunFolder, courses) -> pd.DataFrame:
    """Per epoch of one run: median encounter steps and cells, share survived, critters'
    best, and that epoch's champion critter on the held-out suite (mean and min)."""
    enc = read_table(folder.path, "encounters")
    g = enc.groupby("epoch")
    out = pd.DataFrame({"median_steps": g["steps"].median(), "median_cells": g["cells"].median(),
                        "survived": g["cause"].agg(lambda c: float((c == "survived").mean()))})
    ep = read_table(folder.path, "epochs")
    best = ep[ep["pool"] == "critter"].set_index("epoch")["best"]
    out["critter_best"] = best.reindex(out.index)
    critters, _ = read_champions(folder.path)
    ev = suite.evaluate({e: p for e, p in critters.items()}, courses).summary
    ev = ev[ev["course"] == "(suite)"].set_index("program")
    ev.index = ev.index.astype(int)  # the names are the epochs as text
    out["heldout_mean"] = ev["mean"].reindex(out.index)
    out["heldout_min"] = ev["min"].reindex(out.index)
    return out.reset_index()


def one_factor_pairs(conds: list[str]) -> list[tuple[str, str]]:
    """Pairs of condition names that differ in exactly one comma-separated part."""
    parts = {c: c.split(",") for c in conds}
    pairs = []
    for i, a in enumerate(conds):
        for b in conds[i + 1:]:
            pa, pb = parts[a], parts[b]
            if len(pa) == len(pb) and sum(x != y for x, y in zip(pa, pb, strict=True)) == 1:
                pairs.append((a, b))
    return pairs


def study_runs(study: Path) -> list[tuple[str, int, RunFolder]]:
    definition = json.loads((study / "study" / "resolved.json").read_text())
    return [(r["condition"], r["seed"], RunFolder(study / r["run"]))
            for r in definition["runs"] if (study / r["run"] / "run.json").is_file()]


CURVES = (("median_steps", "median encounter (steps)"), ("median_cells", "median cells"),
          ("survived", "share survived"), ("critter_best", "critters' best fitness"),
          ("heldout_mean", "champion held-out, mean"), ("heldout_min", "champion held-out, min"))


def write_curves(df: pd.DataFrame, out: Path, figure: bool = True) -> list[Path]:
    """Each measure per epoch: median and IQR over the seeds, per condition (the table, and
    with ``figure`` its figure)."""
    q = (df.melt(id_vars=["condition", "seed", "epoch"], value_vars=[m for m, _ in CURVES],
                 var_name="measure")
         .groupby(["condition", "measure", "epoch"])["value"]
         .quantile([0.25, 0.5, 0.75]).unstack())
    q.columns = ["q25", "median", "q75"]
    write_text(out / "curves.csv", q.reset_index().to_csv(index=False))
    if not figure:
        return [out / "curves.csv"]
    fig, axes = new_figure(PAGE_WIDTH, 4.2, 2, 3)
    with mpl.rc_context(STYLE):
        for ax, (m, label) in zip(axes.flat, CURVES, strict=True):
            tidy = df.rename(columns={"epoch": "x", m: "y"})[["condition", "seed", "x", "y"]]
            plot_bands(ax, tidy, "epoch", label)
            ax.get_legend().remove()
        handles, labels = axes[0][0].get_legend_handles_labels()
        ncol = min(4 if max(map(len, labels)) < 26 else 2, len(labels))
        fig.legend(handles, labels, loc="outside lower center", ncol=ncol,
                   frameon=False, fontsize=STYLE["legend.fontsize"],
                   title="median and IQR over seeds", title_fontsize=STYLE["legend.fontsize"])
    return [out / "curves.csv", *save_figure(fig, out / "curves")]


def measures_figure(runs: pd.DataFrame, shown: tuple[str, ...], stem: Path) -> list[Path]:
    """End measures per run, one panel each; a condition's parts one per line, by value."""
    short = runs.assign(condition=runs["condition"].map(
        lambda c: "\n".join(part.split("=", 1)[-1] for part in c.split(","))))
    many = short["condition"].nunique() > 4
    fig, axes = new_figure(PAGE_WIDTH, 5.2 if many else 4.4, 2, 2)
    with mpl.rc_context(STYLE):
        for ax, m in zip(axes.flat, shown, strict=True):
            plot_strip(ax, short, m)
            for label in ax.get_xticklabels():
                label.set_rotation(40 if many else 0)
                label.set_horizontalalignment("right" if many else "center")
    return save_figure(fig, stem)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study", type=Path)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--baseline", help="compare every condition with this one only")
    ap.add_argument("--pairs", choices=("all", "one-factor"), default="all",
                    help="which pairs of conditions to compare (without --baseline)")
    ap.add_argument("--no-figures", action="store_true",
                    help="write the tables only (the figures do not depend on the pairs)")
    args = ap.parse_args(argv)
    courses = suite.suite_courses("heldout")
    rows, curves = [], []
    for c, s, f in study_runs(args.study):
        rows.append({"condition": c, "seed": s, **run_measures(f, courses)})
        curves.append(run_curves(f, courses).assign(condition=c, seed=s))
    runs = pd.DataFrame(rows)
    write_text(args.out / "runs.csv", runs.to_csv(index=False))
    paths = [args.out / "runs.csv"]
    paths += write_curves(pd.concat(curves, ignore_index=True), args.out,
                          figure=not args.no_figures)
    manifest = args.study / "manifest.parquet"
    if manifest.is_file():
        times = pd.read_parquet(manifest)
        keep = [c for c in ("condition", "seed", "status", "attempts", "resumed",
                            "wall_seconds", "worker") if c in times.columns]
        write_text(args.out / "times.csv", times[keep].to_csv(index=False))
        paths.append(args.out / "times.csv")
    summary = []
    tests = []
    conds = sorted(runs["condition"].unique())
    if args.baseline:
        pairs = [(c, args.baseline) for c in conds if c != args.baseline]
    elif args.pairs == "one-factor":
        pairs = one_factor_pairs(conds)
    else:
        pairs = None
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
    shown = ("median_steps_last_fifth", "median_cells_last_fifth", "late_vs_early",
             "heldout_mean")
    if not args.no_figures:
        paths += measures_figure(runs, shown, args.out / "measures")
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
