"""Figures of a novelty or MAP-Elites run's archive (docs/diversity.md), read back from its
run folder's ``archive`` and ``archive_history`` tables: ``coevo analyze`` draws them.

* ``archive.pdf/.png`` (MAP-Elites): the elites' fitness over the grid of the two measures,
  empty cells left blank;
* ``archive_history.pdf/.png``: per checkpoint, the share of the grid's cells filled
  (MAP-Elites) or the archive's size and the pool's mean novelty (novelty search), beside
  the best and mean fitness.

A coevolution whose critter pool is one of these (``critters.pool``) gets the same two, per
epoch (its x axis: the pool's births so far).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd

from coevo.analysis.plots import COLUMN_WIDTH, STYLE, apply_style, new_figure, save_figure
from coevo.engine.described import DESCRIPTOR_RANGES
from coevo.runs.folder import RunFolder
from coevo.runs.tables import read_table


def elite_grid(arch: pd.DataFrame, cells: tuple[int, int]) -> np.ndarray:
    """``(cells[1], cells[0])``: each cell's elite fitness (NaN where empty), rows the
    second measure, as an image shows them."""
    grid = np.full((cells[1], cells[0]), np.nan)
    grid[arch["index_1"].to_numpy(), arch["index_0"].to_numpy()] = arch["fitness"].to_numpy()
    return grid


def archive_figure(arch: pd.DataFrame, measures: tuple[str, str], cells: tuple[int, int],
                   title: str = ""):
    """Heat map of the elites' fitness over the two measures."""
    fig, axes = new_figure(COLUMN_WIDTH, COLUMN_WIDTH * 0.85)
    ax = axes[0, 0]
    (x0, x1), (y0, y1) = DESCRIPTOR_RANGES[measures[0]], DESCRIPTOR_RANGES[measures[1]]
    with mpl.rc_context(STYLE):
        im = ax.imshow(elite_grid(arch, cells), origin="lower", aspect="auto",
                       extent=(x0, x1, y0, y1), cmap="viridis", interpolation="nearest")
        bar = fig.colorbar(im, ax=ax, shrink=0.9)
        bar.set_label("elite's fitness", fontsize=STYLE["axes.labelsize"])
        bar.ax.tick_params(labelsize=STYLE["xtick.labelsize"])
        ax.set_xlabel(measures[0], fontsize=STYLE["axes.labelsize"])
        ax.set_ylabel(measures[1], fontsize=STYLE["axes.labelsize"])
        filled = len(arch)
        ax.set_title(f"{title}{': ' if title else ''}{filled} of {cells[0] * cells[1]} cells",
                     fontsize=STYLE["axes.labelsize"])
        apply_style(ax)
    return fig


def history_figure(hist: pd.DataFrame, pool: str, title: str = ""):
    """Per checkpoint: the archive (cells filled, or members and mean novelty) and the
    pool's best and mean fitness."""
    fig, axes = new_figure(COLUMN_WIDTH * 2, 2.2, 1, 2)
    x = hist["individuals"].to_numpy() / 1000.0  # a coevolution's: its pool's births
    with mpl.rc_context(STYLE):
        ax = axes[0, 0]
        if pool == "map_elites":
            ax.plot(x, hist["coverage"], color="#0072B2")
            ax.set_ylabel("archive coverage\n(share of cells filled)",
                          fontsize=STYLE["axes.labelsize"])
            ax.set_ylim(0, 1)
        else:
            ax.plot(x, hist["members"], color="#0072B2", label="archive size")
            ax.set_ylabel("archive size", fontsize=STYLE["axes.labelsize"])
            twin = ax.twinx()
            twin.plot(x, hist["mean_novelty"], color="#D55E00", linestyle="--")
            twin.set_ylabel("pool's mean novelty", fontsize=STYLE["axes.labelsize"],
                            color="#D55E00")
            apply_style(twin)
        ax.set_xlabel("individuals (thousands)", fontsize=STYLE["axes.labelsize"])
        apply_style(ax)
        ax = axes[0, 1]
        ax.plot(x, hist["best_fitness"], color="#009E73", label="best")
        ax.plot(x, hist["mean_fitness"], color="#009E73", linestyle=":", label="mean")
        ax.set_xlabel("individuals (thousands)", fontsize=STYLE["axes.labelsize"])
        ax.set_ylabel("fitness" + (" of the elites" if pool == "map_elites" else ""),
                      fontsize=STYLE["axes.labelsize"])
        ax.legend(fontsize=STYLE["legend.fontsize"], frameon=False)
        apply_style(ax)
        if title:
            fig.suptitle(title, fontsize=STYLE["axes.labelsize"])
    return fig


def diverse_pools(cfg: dict) -> list[tuple[str, str, dict]]:
    """``(pool name, kind, its configuration table)`` of every novelty or MAP-Elites pool
    of a run's configuration: a single-pool run's ``pool``, or a coevolution's critter
    pools' (``critters.pool``, ``pools.NAME.pool``)."""
    if cfg.get("kind", "evolve") != "coevolve":
        tables = [("", cfg)]
    else:
        tables = [("critter", cfg.get("critters", {})),
                  *((n, t) for n, t in cfg.get("pools", {}).items()
                    if t.get("species") == "critter")]
    return [(name, t["pool"], t) for name, t in tables
            if t.get("pool", "steady_state") != "steady_state"]


def archive_figures(run_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Draw a novelty or MAP-Elites run's archive figures into ``out`` (default: the run's
    ``analysis/``); nothing for another run. A coevolution's: the history over epochs
    (each epoch's end), the archive at the last epoch written; a pool other than
    ``critter`` adds its name to the files' (``archive_history-NAME``). Returns the files
    written."""
    folder = RunFolder(run_dir)
    cfg = folder.read_config()
    pools = diverse_pools(cfg)
    if not pools:
        return []
    out = folder.analysis if out is None else Path(out)
    name = cfg.get("experiment", "")
    hist, arch = read_table(folder.path, "archive_history"), None
    paths = []
    for pool_name, pool, tab in pools:
        suffix = "" if pool_name in ("", "critter") else f"-{pool_name}"
        title = name if not suffix else f"{name} {pool_name}"
        mine = hist if not pool_name else hist[hist["pool"] == pool_name]
        paths += save_figure(history_figure(mine, pool, title), out / f"archive_history{suffix}")
        if pool == "map_elites":
            me = tab.get("map_elites", {})
            measures = tuple(me.get("measures", ("coverage", "balance")))
            cells = tuple(int(c) for c in me.get("cells", (20, 20)))
            if arch is None:
                arch = read_table(folder.path, "archive")
            elites = arch if not pool_name else arch[arch["pool"] == pool_name]
            paths += save_figure(archive_figure(elites, measures, cells, title),
                                 out / f"archive{suffix}")
    return paths
