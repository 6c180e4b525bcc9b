"""The generalists study's tables and figures (docs/generalists.md).

    coevo sweep experiments/studies/generalists.toml --out DIR
    python analysis/generalists.py DIR [DIR ...] --out results/studies/generalists

For every complete run of the study folder (any arm, either kind): every checkpoint's best
critter scored on ``bench-v1/validation`` (the curve), the champion chosen among the last
fifth of checkpoints on that split, and (``--split test``, the default) the champion scored
once on ``bench-v1/test``. ``--split validation`` (a screening) reports the validation
headline instead and never reads the test split.

Writes ``headline.csv`` (one row per run: arm, seed, generalisation, survival,
critter_trials, critter_steps, champion: the path of the run's champion program inside the
output folder, and the champion's epoch, validation headline, worst family and seconds),
``champions/<arm>/seed-<n>.lisp``, ``summary.{md,tex,csv}`` (per arm and per reference
critter: median, IQR and bootstrap CI of the headline, median survival, per-family means,
the worst family), ``tests.{md,tex,csv}`` (Mann-Whitney U, Holm over the family of every
arm against ``randomised`` and against ``fixed``, A12), ``cost.{md,csv}`` (per arm:
critter trials, critter-steps, compute and wall seconds), ``race.{md,csv}`` (per coevolving
arm: the critters' survival and steps in the race's last fifth of epochs, the layouts'
segments and material, the share of newborn layouts refused), ``deaths.{md,csv}`` (per arm
and test family: how the champions' trials end), ``validation_curves.csv`` with
``curves.{pdf,png}`` and ``headline.{pdf,png}``; and the champion rule's sensitivity,
``pool_top.csv`` with ``pool_top_summary`` and ``pool_top_tests`` (the champion chosen on
validation among the 20 fittest of each run's final pool instead); for the diversity
arms, ``archive_coverage.csv`` (cells filled per checkpoint) and ``archive_cells.csv`` with
``archive.{pdf,png}`` (the MAP-Elites archives over all runs).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd

from coevo.analysis.plots import COLUMN_WIDTH, STYLE, apply_style, new_figure, save_figure
from coevo.analysis.stats import compare, describe, write_tables
from coevo.bench.critters import bench_critters
from coevo.bench.generalists import (
    champion,
    cost,
    final_pool,
    race,
    scores_on,
    split_evaluation,
    split_scores,
    validation_curve,
)
from coevo.bench.splits import CURRENT, load_split
from coevo.bench.studies import study_runs

#: Reference critters reported as rows beside the arms.
REFERENCES = ("wall-follower", "circler-0.05", "straight")
#: The arms every other arm is tested against.
BASELINES = ("randomised", "fixed")
#: Does a diverse pool make better generalists? Each diversity arm against the same arm
#: without it (its own Holm family: ``diversity.*``).
DIVERSITY = (("novelty", "randomised"), ("map-elites", "randomised"),
             ("coevolution-novelty", "coevolution"), ("coevolution-map-elites", "coevolution"))


def measure(folders: list[Path], split: str
            ) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame | None]:
    """``(runs, curves, trials)``: one row per run of the study folders (its champion,
    scores and cost), one per run and checkpoint (its validation headline), and the test
    split's trials of the champions (None on the validation split)."""
    val = load_split(f"{CURRENT}/validation")
    wall, found = {}, []
    for folder in folders:
        manifest = folder / "manifest.csv"
        if manifest.is_file():
            m = pd.read_csv(manifest)
            wall.update(zip(m["run"], m["wall_seconds"], strict=True))
        found += study_runs(folder)
    if len({(a, s) for a, s, _ in found}) != len(found):
        raise SystemExit("two study folders hold the same arm and seed")
    rows, curves = [], []
    for arm, seed, path in found:
        cv = validation_curve(path, val)
        best = champion(cv)
        curves.append(cv.drop(columns="program").assign(arm=arm, seed=seed))
        rows.append({"arm": arm, "seed": seed, "champion_epoch": int(best["epoch"]),
                     "validation": float(best["generalisation"]),
                     "validation_survival": float(best["survival"]),
                     "program": best["program"], **cost(path),
                     "wall_seconds": wall.get(f"{arm}/seed-{seed}", np.nan),
                     **{f"race_{k}": v for k, v in (race(path) or {}).items()}})
    runs = pd.DataFrame(rows)
    trials = None
    if split == "test":
        scores, trials = split_evaluation(
            {f"{r.arm}/{r.seed}": r.program for r in runs.itertuples()}, f"{CURRENT}/test")
        keys = [f"{a}/{s}" for a, s in zip(runs["arm"], runs["seed"], strict=True)]
        runs = pd.concat([runs, scores.loc[keys].reset_index(drop=True)], axis=1)
    else:
        runs["generalisation"] = runs["validation"]
        runs["survival"] = runs["validation_survival"]
    return runs, pd.concat(curves, ignore_index=True), trials


def pool_top(folders: list[Path], split: str, top: int, val) -> pd.DataFrame:
    """The sensitivity of the champion rule: per run, the champion chosen on validation
    among the ``top`` fittest of the final pool instead of the last checkpoints' bests,
    scored on ``split``."""
    rows = []
    for folder in folders:
        for arm, seed, path in study_runs(folder):
            progs = final_pool(path, top)
            sc = scores_on(progs, val)
            best = sc.iloc[::-1]["generalisation"].idxmax()
            rows.append({"arm": arm, "seed": seed, "validation": sc.loc[best, "generalisation"],
                         "program": progs[best]})
    out = pd.DataFrame(rows)
    if split == "test":
        scores = split_scores({f"{r.arm}/{r.seed}": r.program for r in out.itertuples()},
                              f"{CURRENT}/test")
        keys = [f"{a}/{s}" for a, s in zip(out["arm"], out["seed"], strict=True)]
        out["generalisation"] = scores.loc[keys, "generalisation"].to_numpy()
        out["survival"] = scores.loc[keys, "survival"].to_numpy()
    else:
        out["generalisation"] = out["validation"]
    return out


def archives(folders: list[Path], out: Path) -> None:
    """The MAP-Elites arms' archives over all their runs: per checkpoint the median and IQR
    of the share of cells filled (``archive_coverage.csv``), per arm and cell how many runs
    filled it and the median elite fitness there (``archive_cells.csv``, drawn as
    ``archive-<arm>.{pdf,png}``); the novelty arms' archive sizes per checkpoint beside.
    A coevolution's critter pool says its kind in ``critters.pool``."""
    from coevo.analysis.archive import archive_figure
    from coevo.runs.folder import RunFolder
    from coevo.runs.tables import read_table

    hist, cells, grids = [], [], {}
    for folder in folders:
        for arm, seed, path in study_runs(folder):
            cfg = RunFolder(path).read_config()
            side = cfg.get("critters", {}) if cfg.get("kind") == "coevolve" else cfg
            pool = side.get("pool", "steady_state")
            if pool == "steady_state":
                continue
            h = read_table(path, "archive_history").assign(arm=arm, seed=seed)
            hist.append(h)
            if pool == "map_elites":
                me = side.get("map_elites", {})
                grids[arm] = (tuple(me.get("measures", ("coverage", "balance"))),
                              tuple(int(c) for c in me.get("cells", (20, 20))))
                a = read_table(path, "archive")
                if "epoch" in a.columns:  # a coevolution's: the last epoch written
                    a = a[a["epoch"] == a["epoch"].max()]
                cells.append(a.assign(arm=arm, seed=seed))
    if not hist:
        return
    h = pd.concat(hist, ignore_index=True)
    g = h.groupby(["arm", "individuals"])
    pd.DataFrame({"coverage_median": g["coverage"].median(),
                  "coverage_q25": g["coverage"].quantile(0.25),
                  "coverage_q75": g["coverage"].quantile(0.75),
                  "members_median": g["members"].median(),
                  "best_fitness_median": g["best_fitness"].median(),
                  "runs": g.size()}).reset_index().to_csv(out / "archive_coverage.csv",
                                                           index=False)
    if cells:
        c = pd.concat(cells, ignore_index=True)
        per = c.groupby(["arm", "index_0", "index_1"]).agg(runs=("seed", "size"),
                                                           fitness=("fitness", "median"))
        per = per.reset_index()
        per.to_csv(out / "archive_cells.csv", index=False)
        for arm, part in per.groupby("arm"):
            n = c.loc[c["arm"] == arm, "seed"].nunique()
            measures, shape = grids[arm]
            save_figure(archive_figure(part, measures, shape,
                                       f"{arm}, median over {n} runs"), out / f"archive-{arm}")


def references(split: str) -> pd.DataFrame:
    refs = {k: str(v) for k, v in bench_critters(random=0).items() if k in REFERENCES}
    return split_scores(refs, f"{CURRENT}/{split}").reset_index(names="critter")


def summary(runs: pd.DataFrame, refs: pd.DataFrame, seed: int) -> pd.DataFrame:
    d = describe(runs, "generalisation", "arm", seed=seed)
    fams = [c for c in runs.columns if c.startswith("family:")]
    extra = []
    for arm, g in runs.groupby("arm", sort=True):
        means = g[fams].mean() if fams else pd.Series(dtype=float)
        worst = means.idxmin() if len(means) else ""
        extra.append({"arm": arm, "survival": float(g["survival"].median()),
                      "worst family": worst.removeprefix("family:"),
                      "worst": float(means.min()) if len(means) else np.nan,
                      **{f.removeprefix("family:"): float(means[f]) for f in fams}})
    out = d.merge(pd.DataFrame(extra), on="arm")
    ref_rows = []
    for r in refs.to_dict("records"):  # not itertuples: "family:ring" is no identifier
        ref_rows.append({"arm": f"({r['critter']})", "n": 1,
                         "median": r["generalisation"], "survival": r["survival"],
                         "worst family": r.get("worst_family", ""),
                         "worst": r.get("worst", np.nan),
                         **{f.removeprefix("family:"): r[f] for f in r
                            if f.startswith("family:")}})
    return pd.concat([out, pd.DataFrame(ref_rows)], ignore_index=True)


def tests(runs: pd.DataFrame) -> pd.DataFrame:
    arms = sorted(runs["arm"].unique())
    pairs = []
    for base in BASELINES:
        if base in arms:
            pairs += [(a, base) for a in arms if a != base and (base, a) not in pairs]
    if not pairs:
        return pd.DataFrame()
    return compare(runs, "generalisation", "arm", pairs=pairs)


def diversity_tests(runs: pd.DataFrame) -> pd.DataFrame:
    """:data:`DIVERSITY`'s pairs present in ``runs``, Holm-corrected among themselves."""
    arms = set(runs["arm"])
    pairs = [(a, b) for a, b in DIVERSITY if a in arms and b in arms]
    return compare(runs, "generalisation", "arm", pairs=pairs) if pairs else pd.DataFrame()


def deaths_table(trials: pd.DataFrame) -> pd.DataFrame:
    """Per arm and family: the share of the champions' test trials that end each way, and
    their median steps (where and how the champions die)."""
    t = trials.assign(arm=trials["program"].str.rsplit("/", n=1).str[0])
    rows = []
    for (arm, fam), g in t.groupby(["arm", "family"], sort=True):
        shares = g["cause"].value_counts(normalize=True)
        rows.append({"arm": arm, "family": fam, "trials": len(g),
                     **{c: float(shares.get(c, 0.0)) for c in
                        ("survived", "collision", "whiplash", "error")},
                     "median_steps": float(g["steps"].median()),
                     "coverage": float(g["coverage"].mean())})
    return pd.DataFrame(rows)


def race_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Per coevolving arm, medians over its runs of :func:`coevo.bench.generalists.race`."""
    cols = [c for c in runs.columns if c.startswith("race_")]
    if not cols:
        return pd.DataFrame()
    r = runs.dropna(subset=cols, how="all")
    out = r.groupby("arm", sort=True)[cols].median().reset_index()
    return out.rename(columns={c: c.removeprefix("race_") for c in cols})


def cost_table(runs: pd.DataFrame) -> pd.DataFrame:
    g = runs.groupby("arm", sort=True)
    return pd.DataFrame({"runs": g.size(), "critter_trials": g["critter_trials"].median(),
                         "critter_steps": g["critter_steps"].median(),
                         "compute_s": g["seconds"].median(),
                         "wall_s": g["wall_seconds"].median()}).reset_index()


def curve_table(curves: pd.DataFrame) -> pd.DataFrame:
    g = curves.groupby(["arm", "epoch"])
    return pd.DataFrame({"critter_trials": g["critter_trials"].median(),
                         "median": g["generalisation"].median(),
                         "q25": g["generalisation"].quantile(0.25),
                         "q75": g["generalisation"].quantile(0.75),
                         "n": g.size()}).reset_index()


def _colors(arms: list[str]) -> dict[str, tuple]:
    return {a: mpl.colormaps["tab10"](i % 10) for i, a in enumerate(arms)}


def plot_curves(ax, cv: pd.DataFrame, colors: dict) -> None:
    """Median and IQR over seeds of each checkpoint's validation headline, per arm,
    against the critter trials spent."""
    for arm, g in cv.groupby("arm", sort=True):
        x = g["critter_trials"] / 1000.0
        ax.plot(x, g["median"], color=colors[arm], linewidth=1.0, label=arm)
        ax.fill_between(x, g["q25"], g["q75"], color=colors[arm], alpha=0.15, linewidth=0)
    ax.set_xlabel("critter trials (thousands)", fontsize=STYLE["axes.labelsize"])
    ax.set_ylabel("checkpoint's best on validation\n(generalisation)",
                  fontsize=STYLE["axes.labelsize"])
    ax.legend(fontsize=STYLE["legend.fontsize"], frameon=False, loc="upper center",
              bbox_to_anchor=(0.5, -0.22), ncol=3)  # below the axes: the curves stay clear


def plot_headline(ax, runs: pd.DataFrame, refs: pd.DataFrame, split: str) -> None:
    """Each run's champion headline by arm (median in red), references as dotted lines."""
    arms = sorted(runs["arm"].unique())
    rng = np.random.default_rng(0)  # jitter only
    for i, a in enumerate(arms):
        y = runs.loc[runs["arm"] == a, "generalisation"].to_numpy()
        ax.scatter(i + rng.uniform(-0.15, 0.15, len(y)), y, s=6, color="black", zorder=3)
        ax.hlines(np.median(y), i - 0.3, i + 0.3, color="tab:red", linewidth=1.5)
    shown: list[tuple[float, str]] = []  # references close together share one label
    for r in refs.sort_values("generalisation").itertuples():
        ax.axhline(r.generalisation, color="grey", linewidth=0.6, linestyle=":")
        if shown and r.generalisation - shown[-1][0] < 0.03:
            shown[-1] = (shown[-1][0], f"{shown[-1][1]}, {r.critter}")
        else:
            shown.append((r.generalisation, r.critter))
    for y, text in shown:
        ax.text(len(arms) - 0.5, y, text, fontsize=5, va="bottom", ha="right", color="grey")
    ax.set_xticks(range(len(arms)), arms, fontsize=STYLE["xtick.labelsize"], rotation=35,
                  ha="right", rotation_mode="anchor")
    ax.set_ylabel(f"champion on {CURRENT}/{split}\n(generalisation)",
                  fontsize=STYLE["axes.labelsize"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study_dir", nargs="+", help="study folders (their arms are pooled)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--split", choices=("test", "validation"), default="test")
    ap.add_argument("--seed", type=int, default=0, help="the bootstrap's seed")
    ap.add_argument("--pool-top", type=int, default=20,
                    help="candidates of the champion rule's sensitivity table: the N fittest "
                         "of each run's final pool (0: skip)")
    ap.add_argument("--redraw", action="store_true",
                    help="only redraw the figures from the tables already in --out")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if a.redraw:
        summ = pd.read_csv(out / "summary.csv")
        ref = summ[summ["arm"].str.startswith("(")]
        refs = pd.DataFrame({"critter": ref["arm"].str.strip("()"),
                             "generalisation": ref["median"]})
        head = pd.read_csv(out / "headline.csv")
        figures(head, refs, pd.read_csv(out / "validation_curves.csv"), a.split, out)
        d = diversity_tests(head)
        if len(d):
            write_tables(d, out / "diversity")
        return
    runs, curves, trials = measure([Path(d) for d in a.study_dir], a.split)
    paths = []
    for r in runs.itertuples():
        p = Path("champions") / r.arm / f"seed-{r.seed}.lisp"
        (out / p).parent.mkdir(parents=True, exist_ok=True)
        (out / p).write_text(f"; {r.arm} seed {r.seed}: champion chosen on validation "
                             f"(checkpoint {r.champion_epoch})\n{r.program}\n")
        paths.append(p.as_posix())
    runs["champion"] = paths
    first = ["arm", "seed", "generalisation", "survival", "critter_trials", "critter_steps",
             "champion", "champion_epoch", "validation", "seconds", "wall_seconds"]
    rest = [c for c in runs.columns if c not in first and c not in
            ("program", "validation_survival") and not c.startswith("race_")]
    runs[first + rest].to_csv(out / "headline.csv", index=False)
    refs = references(a.split)
    write_tables(summary(runs, refs, a.seed), out / "summary")
    t = tests(runs)
    if len(t):
        write_tables(t, out / "tests")
    d = diversity_tests(runs)
    if len(d):
        write_tables(d, out / "diversity")
    write_tables(cost_table(runs), out / "cost")
    rt = race_table(runs)
    if len(rt):
        write_tables(rt, out / "race")
    if trials is not None:
        write_tables(deaths_table(trials), out / "deaths")
    if a.pool_top:
        pt = pool_top([Path(d) for d in a.study_dir], a.split, a.pool_top,
                      load_split(f"{CURRENT}/validation"))
        pt.drop(columns="program").to_csv(out / "pool_top.csv", index=False)
        write_tables(describe(pt, "generalisation", "arm", seed=a.seed), out / "pool_top_summary")
        t2 = tests(pt)
        if len(t2):
            write_tables(t2, out / "pool_top_tests")
    archives([Path(d) for d in a.study_dir], out)
    cv = curve_table(curves)
    cv.to_csv(out / "validation_curves.csv", index=False)
    figures(runs, refs, cv, a.split, out)


def figures(runs: pd.DataFrame, refs: pd.DataFrame, cv: pd.DataFrame, split: str,
            out: Path) -> None:
    """``curves`` and ``headline``, PDF and PNG, one column wide."""
    colors = _colors(sorted(runs["arm"].unique()))
    with mpl.rc_context(STYLE):
        fig, axes = new_figure(COLUMN_WIDTH, 3.4)
        plot_curves(axes[0, 0], cv, colors)
        apply_style(axes[0, 0])
        save_figure(fig, out / "curves")
        fig, axes = new_figure(COLUMN_WIDTH, 2.6)
        plot_headline(axes[0, 0], runs, refs, split)
        apply_style(axes[0, 0])
        save_figure(fig, out / "headline")


if __name__ == "__main__":
    main()
