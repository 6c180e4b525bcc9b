"""``coevo compare DIR...``: conditions compared over replicate runs.

The runs are run folders, or folders holding them (a sweep's study folder, any tree of run
folders). Runs are grouped into conditions by the configuration keys whose values differ
between them (the seed excepted), so no study file is needed: two folders of
``hosts-parasites-mean`` and ``-min`` runs become the conditions ``aggregate=mean`` and
``aggregate=min`` (with ``experiment=`` when the names differ). For each end-of-run measure
(:func:`end_measures`), the statistics of :mod:`coevo.analysis.stats` are written as
Markdown, LaTeX and CSV, and the figures as PDF and PNG: curves over the run (median and
IQR band per condition) and strip plots of the end measures.
"""

from __future__ import annotations

import logging
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd

from coevo.analysis.plots import (
    CASE_COLORS,
    COLUMN_WIDTH,
    PAGE_WIDTH,
    STYLE,
    apply_style,
    new_figure,
    save_figure,
)
from coevo.analysis.stats import compare, describe, write_tables
from coevo.runs.config import ConfigError, to_dict
from coevo.runs.folder import RunFolder
from coevo.runs.tables import read_table

log = logging.getLogger("coevo.analysis")

#: Runs a condition needs before a spread, an interval or a test says anything about it.
MIN_REPLICATES = 2


def find_runs(paths: list[str | Path]) -> list[RunFolder]:
    """Every run folder at or under ``paths``, in sorted order."""
    found: list[RunFolder] = []
    for p in map(Path, paths):
        if not p.exists():
            raise ConfigError(f"{p}: no such folder")
        if RunFolder(p).is_run():
            found.append(RunFolder(p))
        else:
            config, checkpoint = RunFolder(p).config.name, RunFolder(p).checkpoint.parent.name
            found += [RunFolder(c.parent) for c in sorted(p.rglob(config))
                      if checkpoint not in c.relative_to(p).parts]
    if not found:
        raise ConfigError(f"no run folders (with a config.toml) under {', '.join(map(str, paths))}")
    return found


def default_out(paths: list[str | Path]) -> Path:
    """Where ``coevo compare`` writes by default: never inside a run folder. One folder
    holding runs (a study): its ``compare/``; else beside the runs, in their common folder,
    ``compare-A+B+C`` (``+N-more`` after three)."""
    dirs = [Path(p) for p in paths]
    if len(dirs) == 1 and not RunFolder(dirs[0]).is_run():
        return dirs[0] / "compare"
    import contextlib
    import os

    common = Path(os.path.commonpath([str(d.absolute()) for d in dirs]))
    while RunFolder(common).is_run() and common.parent != common:
        common = common.parent
    names = [d.absolute().name for d in dirs]
    name = "+".join(names[:3]) + (f"+{len(names) - 3}-more" if len(names) > 3 else "")
    base = common
    if not Path(paths[0]).is_absolute():  # relative, as the runs were given
        with contextlib.suppress(ValueError):
            base = common.relative_to(Path.cwd().absolute())
    return base / f"compare-{name}"


def _flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        else:
            out[key] = repr(v) if isinstance(v, list) else v
    return out


def conditions(runs: list[RunFolder]) -> pd.DataFrame:
    """One row per run: folder, seed, kind, and ``condition`` named by the differing keys."""
    from coevo.runs.kinds import folder_run

    flat = []
    for r in runs:
        kind, cfg = folder_run(r)
        flat.append({"kind": kind.name, **_flatten(to_dict(cfg))})
    keys = sorted({k for f in flat for k in f})
    differing = [k for k in keys if k not in ("seed", "description")
                 and len({repr(f.get(k)) for f in flat}) > 1]
    rows = []
    for r, f in zip(runs, flat, strict=True):
        name = ",".join(f"{k}={f.get(k)}" for k in differing) or "all"
        rows.append({"run": str(r), "seed": f.get("seed"), "kind": f["kind"],
                     "condition": name, **{k: f.get(k) for k in differing}})
    return pd.DataFrame(rows)


def end_measures(folder: RunFolder, kind: str) -> dict[str, float]:
    """What a run ends with. Single pool: the best fitness at the end. Coevolution: the
    critters' best and median fitness and the layouts' mean at the last epoch, and the
    engagement over the last fifth of epochs (median encounter steps, share survived, median
    coverage cells)."""
    if kind == "evolve":
        s = read_table(folder.path, "summary")
        return {"best_fitness": float(s["best_fitness"].iloc[-1]),
                "mean_fitness": float(s["mean_fitness"].iloc[-1])}
    ep = read_table(folder.path, "epochs")
    last = ep[ep["epoch"] == ep["epoch"].max()].set_index("pool")
    out = {"critter_best": float(last.loc["critter", "best"]),
           "critter_median": float(last.loc["critter", "median"]),
           "layout_mean": float(last.loc["layout", "mean"])}
    enc = read_table(folder.path, "encounters")
    top = int(enc["epoch"].max())
    tail = enc[enc["epoch"] > top - max(1, round(top / 5))]
    out["median_steps_last_fifth"] = float(tail["steps"].median())
    out["survived_last_fifth"] = float((tail["cause"] == "survived").mean())
    # long encounters are not engagement when the critters circle: a circle at or near the
    # turn limit covers 10-20 cells in a whole trial, a straight run 151
    out["median_cells_last_fifth"] = float(tail["cells"].median())
    return out


def curves(folder: RunFolder, kind: str) -> pd.DataFrame:
    """The run's progress curve: ``x`` (individuals or epoch) and ``y`` (best fitness, or
    the critters' best)."""
    if kind == "evolve":
        s = read_table(folder.path, "summary")
        return pd.DataFrame({"x": s["individuals"], "y": s["best_fitness"]})
    ep = read_table(folder.path, "epochs")
    c = ep[ep["pool"] == "critter"]
    return pd.DataFrame({"x": c["epoch"], "y": c["best"]})


#: Keys a condition label leaves out when another key varies too: they vary with it
#: (each shipped experiment's name says its aggregate) and only make the labels long.
DERIVED_KEYS = ("experiment",)


def condition_labels(cond: pd.DataFrame) -> tuple[str, dict[str, str]]:
    """Short labels of the conditions of a :func:`conditions` table, by what varies
    between them: ``("aggregate", {"aggregate=mean,experiment=...": "mean", ...})``. The
    keys in :data:`DERIVED_KEYS` are left out when another key varies; with one key left,
    a label is its value and the key is the title; with several, ``key=value`` pairs."""
    fixed = {"run", "seed", "kind", "condition"}
    keys = [k for k in cond.columns if k not in fixed]
    kept = [k for k in keys if k not in DERIVED_KEYS] or keys
    labels = {}
    for rec in cond.to_dict("records"):
        if len(kept) == 1:
            labels[rec["condition"]] = str(rec[kept[0]])
        else:
            labels[rec["condition"]] = ", ".join(f"{k}={rec[k]}" for k in kept) or "all"
    title = kept[0] if len(kept) == 1 else ""
    return title, labels


def plot_bands(ax, df: pd.DataFrame, xlabel: str, ylabel: str,
               labels: dict[str, str] | None = None, title: str = "",
               legend: str = "inside"):
    """Median line and IQR band per condition of a tidy ``condition, seed, x, y`` frame.

    ``labels`` renames the conditions in the legend (default: their names), ``title``
    heads it. ``legend``: ``"inside"`` (the best corner), ``"below"`` (under the axes, as
    wide as the figure: long labels take no room from the plot), or ``"auto"``: below when
    any label is longer than 18 characters or there are more than three conditions."""
    labels = labels or {}
    for k, (cond, g) in enumerate(df.groupby("condition", sort=True)):
        q = g.groupby("x")["y"].quantile([0.25, 0.5, 0.75]).unstack()
        color = CASE_COLORS[k % len(CASE_COLORS)]
        dash = ("-", "--", ":")[(k // len(CASE_COLORS)) % 3]  # more conditions than colours
        ax.fill_between(q.index.to_numpy(), q[0.25].to_numpy(), q[0.75].to_numpy(),
                        color=color, alpha=0.25, linewidth=0)
        ax.plot(q.index.to_numpy(), q[0.5].to_numpy(), color=color, linestyle=dash,
                label=f"{labels.get(cond, cond)} (n={g['seed'].nunique()})")
    ax.set_xlabel(xlabel, fontsize=STYLE["axes.labelsize"])
    ax.set_ylabel(ylabel, fontsize=STYLE["axes.labelsize"])
    names = [h.get_label() for h in ax.get_lines()]
    if legend == "auto":
        legend = "below" if len(names) > 3 or max(map(len, names), default=0) > 24 \
            else "inside"
    head = f"{title}: median, IQR band" if title else "median and IQR band"
    if legend == "below":
        ax.figure.legend(loc="outside lower center", fontsize=STYLE["legend.fontsize"],
                         frameon=False, ncol=min(len(names), 2), title=head,
                         title_fontsize=STYLE["legend.fontsize"])
    else:
        ax.legend(loc="best", fontsize=STYLE["legend.fontsize"], frameon=False,
                  title=head, title_fontsize=STYLE["legend.fontsize"])
    return apply_style(ax)


def plot_strip(ax, df: pd.DataFrame, value: str, seed: int = 0,
               labels: dict[str, str] | None = None, title: str | None = None):
    """End-of-run values per condition: a box (median, IQR) with every run as a point.
    ``labels`` names the conditions under the boxes (default: their names); the measure
    is the panel's title (``title``, default the measure's name), not a y label, so that
    panels side by side do not run into each other."""
    labels = labels or {}
    conds = sorted(df["condition"].unique())
    data = [df.loc[df["condition"] == c, value].to_numpy(dtype=float) for c in conds]
    ax.boxplot(data, positions=range(len(conds)), widths=0.5, showfliers=False,
               medianprops={"color": "black"})
    rng = np.random.default_rng(seed)
    for k, d in enumerate(data):
        ax.plot(k + rng.uniform(-0.12, 0.12, len(d)), d, linestyle="none", marker="o",
                markersize=2.5, color=CASE_COLORS[k % len(CASE_COLORS)], alpha=0.8)
    names = [labels.get(c, c) for c in conds]
    long = max(map(len, names), default=0) > 8
    ax.set_xticks(range(len(conds)), names, rotation=30 if long else 0,
                  ha="right" if long else "center")
    ax.set_title(value.replace("_", " ") if title is None else title,
                 fontsize=STYLE["axes.labelsize"])
    ax.yaxis.set_major_locator(mpl.ticker.MaxNLocator(4))
    return apply_style(ax)


def compare_runs(paths: list[str | Path], out: str | Path, seed: int = 0) -> list[Path]:
    """The statistics and figures of the runs under ``paths``, into ``out``."""
    from coevo.runs.consistency import check_combined, provenance_columns

    runs = find_runs(paths)
    for warning in check_combined([r.path for r in runs]):
        log.warning("%s", warning)
    cond = conditions(runs)
    kinds = set(cond["kind"])
    if len(kinds) > 1:
        raise ConfigError(f"cannot compare runs of different kinds ({', '.join(sorted(kinds))})")
    kind = kinds.pop()
    rows, curve_rows = [], []
    for r, (_, c) in zip(runs, cond.iterrows(), strict=True):
        rows.append({"condition": c["condition"], "seed": c["seed"], **end_measures(r, kind)})
        cv = curves(r, kind)
        cv.insert(0, "seed", c["seed"])
        cv.insert(0, "condition", c["condition"])
        curve_rows.append(cv)
    ends = pd.DataFrame(rows)
    out = Path(out)
    paths_out: list[Path] = []
    prov = pd.DataFrame([provenance_columns(r.path) for r in runs])
    paths_out += write_tables(pd.concat([cond.drop(columns=["run"]), prov], axis=1)
                              .assign(run=[str(r) for r in runs]), out / "runs")
    measures = [c for c in ends.columns if c not in ("condition", "seed")]
    per = ends.groupby("condition")["seed"].count()
    few = per[per < MIN_REPLICATES]
    if len(few):
        log.warning("%s: %s run(s) only; the IQR, the bootstrap intervals and the "
                    "Mann-Whitney tests need at least %d runs of each condition (more seeds), "
                    "so only the values are written", ", ".join(few.index),
                    "/".join(map(str, few)), MIN_REPLICATES)
    for k, m in enumerate(measures):
        summary = describe(ends, m, seed=np.random.SeedSequence([seed, k]))
        lone = summary["n"] < MIN_REPLICATES
        summary.loc[lone, ["q1", "q3", "iqr", "ci_low", "ci_high"]] = np.nan
        paths_out += write_tables(summary, out / f"{m}_summary")
        if ends["condition"].nunique() > 1 and not len(few):
            paths_out += write_tables(compare(ends, m), out / f"{m}_tests")
    title, labels = condition_labels(cond)
    paths_out += save_figure(curves_figure(pd.concat(curve_rows, ignore_index=True), kind,
                                           labels, title), out / "curves")
    paths_out += save_figure(end_measures_figure(ends, measures, labels, title, seed),
                             out / "end_measures")
    if kind == "coevolve":
        paths_out += mean_ciao_figures(runs, cond, out)
    return paths_out


def curves_figure(curves: pd.DataFrame, kind: str, labels: dict[str, str] | None = None,
                  title: str = ""):
    """The runs' progress curves, median and IQR band per condition, one column wide."""
    fig, axes = new_figure(COLUMN_WIDTH, 2.6)
    with mpl.rc_context(STYLE):
        plot_bands(axes[0, 0], curves, "individuals" if kind == "evolve" else "epoch",
                   "best fitness" if kind == "evolve" else "critters' best fitness",
                   labels, title, legend="auto")
    return fig


def end_measures_figure(ends: pd.DataFrame, measures: list[str],
                        labels: dict[str, str] | None = None, title: str = "",
                        seed: int = 0):
    """Each end measure's box and points per condition, two columns wide, at most three
    panels a row; the conditions' key under the last row."""
    ncols = min(3, len(measures))
    nrows = -(-len(measures) // ncols)
    fig, axes = new_figure(PAGE_WIDTH, 1.75 * nrows + 0.3, nrows, ncols)
    with mpl.rc_context(STYLE):
        for ax, m in zip(axes.flat, measures, strict=False):
            plot_strip(ax, ends, m, seed, labels)
        for ax in list(axes.flat)[len(measures):]:
            ax.set_visible(False)
        if title:
            fig.supxlabel(title, fontsize=STYLE["axes.labelsize"])
    return fig


def mean_ciao_figures(runs: list[RunFolder], cond: pd.DataFrame, out: Path) -> list[Path]:
    """Per condition, both sides' CIAO matrices averaged over its runs (cell by cell, over
    the runs that have that pair of epochs), from every epoch's champions."""
    from coevo.analysis.raceplots import ciao_figure
    from coevo.analysis.tournaments import (
        ciao,
        layout_matrix,
        run_champion_encounters,
        score_matrix,
    )
    paths: list[Path] = []
    for name, g in cond.groupby("condition", sort=True):
        mats, lays = [], []
        for i in g.index:
            enc = run_champion_encounters(runs[i].path)  # each run by its own rules
            mats.append(score_matrix(enc))
            lays.append(layout_matrix(enc))
        mean = pd.concat(mats).groupby(level=0).mean().sort_index(axis=1)
        lay = pd.concat(lays).groupby(level=0).mean().sort_index(axis=1)
        safe = str(name).replace("/", "_")
        fig = ciao_figure(ciao(mean), ciao(lay), f"{name}: CIAO, mean of {len(mats)} runs")
        paths += save_figure(fig, out / f"ciao-{safe}")
    return paths
