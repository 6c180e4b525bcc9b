"""``coevo analyze RUN_DIR``: everything a paper needs from one run folder, into
``RUN_DIR/analysis/``.

For every run: the final champion (a single-pool run's ``best.txt``, a coevolution's last
champion critter) scored on the held-out suite (``heldout.csv`` / ``.md``), and its coverage
maps on the suite's courses (``coverage.pdf/.png``). For a coevolution also: the champion
encounters (``champion_encounters.parquet``, cached), both sides' CIAO matrices
(``ciao.pdf/.png``, ``ciao_critter.csv``, ``ciao_layout.csv``), the master tournament with the
dominant champions (``master.pdf/.png``, ``master.csv``, ``dominance.csv``), and every
epoch's champion critter on the held-out suite (``heldout_by_epoch.csv``,
``heldout_by_epoch.pdf/.png``). For every run, the benchmark (docs/benchmark.md): the
champion chosen on the validation split, on the test split (``bench.csv/.md/.tex``), and
each candidate epoch's champion on the validation split (``bench_validation_by_epoch.csv``).
For a novelty or MAP-Elites run, its archive (:mod:`coevo.analysis.archive`:
``archive.pdf/.png``, the elites' fitness over the grid; ``archive_history.pdf/.png``).
"""

from __future__ import annotations

import logging
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd

from coevo.analysis import suite
from coevo.analysis.archive import archive_figures
from coevo.analysis.plots import PAGE_WIDTH, STYLE, new_figure, save_figure
from coevo.analysis.raceplots import (
    ciao_figure,
    coverage_grid,
    master_figure,
    plot_coverage,
    side_scales,
)
from coevo.analysis.stats import write_tables
from coevo.analysis.tournaments import (
    CACHE,
    arms_race,
    read_champions,
    run_champion_encounters,
)
from coevo.engine.batch import simulate
from coevo.runs.config import ConfigError
from coevo.runs.folder import RunFolder
from coevo.runs.io import write_text
from coevo.runs.replay import read_program

log = logging.getLogger("coevo.analysis")


def final_champion(folder: RunFolder):
    """``(name, Program)`` of the run's final champion critter."""
    if folder.best.is_file():
        return "best", read_program(folder.best)
    critters = list(folder.champion_files("critter").values())
    if not critters:
        raise ConfigError(f"{folder}: neither best.txt nor champion critters to analyse")
    return critters[-1].stem, read_program(critters[-1])


#: How a start and a death are marked on a coverage map.
START_COLOR, DEATH_COLOR = "#D55E00", "#CC0000"


def coverage_figure(program, courses, step_limit: int = 300, cell: float = 1.0,
                    title: str | None = None):
    """One panel per course, all at one scale (the largest arena's): the program's trails
    from every start as a coverage map, each start a filled triangle along its heading,
    each death an ``x``; the panel's title gives the mean score over its starts and the
    trials survived. Two columns wide (a page)."""
    from matplotlib.collections import PolyCollection

    from coevo.analysis.plots import critter_triangles

    n = len(courses)
    ncols = min(n, 4)
    nrows = -(-n // ncols)
    width = max(c.arena[2] - c.arena[0] for c in courses)
    height = max(c.arena[3] - c.arena[1] for c in courses)
    panel = PAGE_WIDTH / ncols
    fig, axes = new_figure(PAGE_WIDTH, nrows * (panel * height / width + 0.5) + 0.75,
                           nrows, ncols)
    most = max(len(c.starts) for c in courses)
    with mpl.rc_context(STYLE):
        for ax, c in zip(axes.flat, courses, strict=False):
            trials = [simulate(program, c.segments, start=tuple(map(float, s)),
                               step_limit=step_limit) for s in c.starts]
            grid = coverage_grid([t.trail for t in trials], c.arena, cell)
            plot_coverage(ax, grid, c.arena, c.segments, vmax=most)
            ax.add_collection(PolyCollection(
                critter_triangles(c.starts, 2.4, 1.5), facecolors=START_COLOR,
                edgecolors="white", linewidths=0.3, zorder=6))
            dead = np.asarray([t.trail[-1, :2] for t in trials if t.cause != "survived"])
            if len(dead):
                ax.plot(dead[:, 0], dead[:, 1], linestyle="none", marker="x", markersize=4,
                        markeredgewidth=1.0, color=DEATH_COLOR, zorder=7)
            cx, cy = (c.arena[0] + c.arena[2]) / 2, (c.arena[1] + c.arena[3]) / 2
            ax.set_xlim(cx - width / 2 - 0.5, cx + width / 2 + 0.5)
            ax.set_ylim(cy - height / 2 - 0.5, cy + height / 2 + 0.5)
            ax.set_axis_off()
            mean = float(np.mean([t.score for t in trials]))
            lived = sum(t.cause == "survived" for t in trials)
            ax.set_title(f"{c.name}\nscore {mean:.2f}, {lived}/{len(trials)} lived\n"
                         f"{int((grid > 0).sum())} cells visited",
                         fontsize=STYLE["legend.fontsize"], pad=2)
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
        bar = fig.colorbar(axes.flat[0].images[-1], ax=axes, location="bottom", shrink=0.35,
                           aspect=25, ticks=range(1, most + 1), pad=0.02)
        bar.set_label(f"starts whose trail visits the {cell:g} x {cell:g} cell "
                      "(triangle: a start and its heading; x: a death)",
                      fontsize=STYLE["legend.fontsize"])
        bar.ax.tick_params(labelsize=STYLE["xtick.labelsize"])
        if title:
            fig.suptitle(title, fontsize=STYLE["axes.labelsize"])
    return fig


def analyze_run(run_dir: str | Path, suite_name: str = "heldout",
                out: str | Path | None = None) -> list[Path]:
    """Write the analysis of one run folder into ``out`` (default ``run_dir/analysis``;
    the champion encounters' cache stays in the run's ``analysis/``); returns the files
    written."""
    from coevo.runs.consistency import check_analysis
    from coevo.runs.kinds import folder_run

    folder = RunFolder(run_dir)
    kind, cfg = folder_run(folder)
    for warning in check_analysis(folder.path):
        log.warning("%s", warning)
    out = folder.analysis if out is None else Path(out)
    paths: list[Path] = []
    step_limit = cfg.step_limit
    courses = suite.suite_courses(suite_name)

    name, champion = final_champion(folder)
    ev = suite.evaluate({name: champion}, courses, step_limit=step_limit)
    paths += write_tables(ev.summary, out / "heldout")
    paths += save_figure(coverage_figure(champion, courses, step_limit,
                                         title=f"{cfg.experiment}: {name} on the "
                                         f"{suite_name} suite (coverage)"),
                         out / "coverage")

    paths += _bench(folder, out)
    paths += archive_figures(folder.path, out)  # novelty and MAP-Elites runs only

    if kind.name == "coevolve":
        enc = run_champion_encounters(folder.path)  # by the run's own rules
        paths.append(folder.analysis / CACHE)
        race = arms_race(enc)
        for side in ("critter", "layout"):
            p = out / f"ciao_{side}.csv"
            write_text(p, race[f"{side}_ciao"].to_csv())
            paths.append(p)
        paths += save_figure(ciao_figure(race["critter_ciao"], race["layout_ciao"],
                                         f"{cfg.experiment}: CIAO"), out / "ciao")
        curves = {"critter": race["critter_master"], "layout": race["layout_master"]}
        dominant = {"critter": race["critter_dominance"], "layout": race["layout_dominance"]}
        master = pd.DataFrame({"epoch": curves["critter"].index.to_numpy(),
                               "critter": curves["critter"].to_numpy(),
                               "layout": curves["layout"].reindex(
                                   curves["critter"].index).to_numpy()})
        write_text(out / "master.csv", master.to_csv(index=False))
        dom = pd.DataFrame([{"side": s, "rank": r, "epoch": e}
                            for s, seq in dominant.items() for r, e in enumerate(seq)])
        write_text(out / "dominance.csv", dom.to_csv(index=False))
        paths += [out / "master.csv", out / "dominance.csv"]
        paths += save_figure(master_figure(curves, dominant,
                                           f"{cfg.experiment}: master tournament",
                                           side_scales(cfg.score, cfg.virulence)),
                             out / "master")
        critters, _ = read_champions(folder.path)
        by_epoch = suite.evaluate({f"epoch {e}": p for e, p in critters.items()}, courses,
                                  step_limit=step_limit).summary
        by_epoch = by_epoch[by_epoch["course"] == "(suite)"].copy()
        by_epoch.insert(0, "epoch", [int(s.split()[1]) for s in by_epoch["program"]])
        write_text(out / "heldout_by_epoch.csv", by_epoch.to_csv(index=False))
        paths.append(out / "heldout_by_epoch.csv")
        paths += save_figure(heldout_epoch_figure(by_epoch, cfg.experiment),
                             out / "heldout_by_epoch")
    return paths


def _bench(folder: RunFolder, out: Path) -> list[Path]:
    """The benchmark (docs/benchmark.md): the champion chosen on the validation split among
    the last fifth of epochs' champions, scored on the test split (``bench.csv/.md/.tex``:
    one row), and every epoch's champion on the validation split
    (``bench_validation_by_epoch.csv``)."""
    from coevo.bench.champions import validation_champion, validation_curve
    from coevo.bench.evaluate import evaluate_bench
    from coevo.bench.splits import CURRENT

    choice = validation_champion(folder)
    h = evaluate_bench({choice.name: choice.program}, f"{CURRENT}/test").headlines[choice.name]
    row = pd.DataFrame([{"champion": choice.name, "epoch": choice.epoch,
                         "validation": choice.generalisation,
                         "generalisation": h["generalisation"], "survival": h["survival"],
                         "worst family": h["worst_family"],
                         **{f: v["generalisation"] for f, v in h["families"].items()}}])
    paths = write_tables(row, out / "bench")
    curve = validation_curve(folder)
    write_text(out / "bench_validation_by_epoch.csv", curve.to_csv(index=False))
    return [*paths, out / "bench_validation_by_epoch.csv"]


def heldout_epoch_figure(by_epoch: pd.DataFrame, title: str):
    """Each epoch's champion critter on the held-out suite: mean and min score over the
    suite's trials."""
    from coevo.analysis.plots import COLUMN_WIDTH, apply_style

    fig, axes = new_figure(COLUMN_WIDTH, 2.2)
    ax = axes[0, 0]
    with mpl.rc_context(STYLE):
        x = by_epoch["epoch"].to_numpy()
        ax.plot(x, by_epoch["mean"].to_numpy(), color="#0072B2", label="mean over trials")
        if "min" in by_epoch:
            ax.plot(x, by_epoch["min"].to_numpy(), color="#D55E00", linestyle="--",
                    label="min over trials")
        ax.plot(x, by_epoch["survived"].to_numpy(), color="#009E73", linestyle=":",
                label="share of trials survived")
        ax.set_xlabel("epoch of the champion critter", fontsize=STYLE["axes.labelsize"])
        ax.set_ylabel("held-out score", fontsize=STYLE["axes.labelsize"])
        ax.set_ylim(0, 1)
        ax.legend(loc="best", fontsize=STYLE["legend.fontsize"], frameon=False)
        ax.set_title(f"{title}: champions on the held-out suite",
                     fontsize=STYLE["axes.labelsize"])
        apply_style(ax)
    return fig
