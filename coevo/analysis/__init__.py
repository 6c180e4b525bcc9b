"""Figures and analysis of run folders: the house-style plot functions (each takes an
``ax`` and plain objects, draws and returns the ``ax``), and the figures of ``coevo plot``.

    from coevo.analysis import new_figure, draw_course, draw_trail, save_figure

    fig, axes = new_figure()
    draw_course(axes[0, 0], course.segments, course.arena)
    draw_trail(axes[0, 0], trial.trail, every=2, died=trial.cause != "survived")
    save_figure(fig, "results/figures/trail")     # PDF and PNG
"""

from __future__ import annotations

from pathlib import Path

from coevo.analysis.coplots import (
    champion_files,
    champion_panels,
    champions_figure,
    fitness_figure,
    pick_epochs,
    plot_coevolution,
    plot_pool_fitness,
)
from coevo.analysis.plots import (
    CASE_COLORS,
    COLUMN_WIDTH,
    PAGE_WIDTH,
    STYLE,
    critter_triangles,
    draw_course,
    draw_trail,
    new_figure,
    plot_fitness,
    plot_single,
    save_figure,
    trails_figure,
)

#: run kind -> the function that draws a run folder's figures (``coevo plot``).
RUN_FIGURES = {"evolve": plot_single, "coevolve": plot_coevolution}


def plot_run(run_dir: str | Path, out: str | Path | None = None) -> list[Path]:
    """Draw a run folder's figures into ``out`` (default ``run_dir/figures``); returns the
    files written."""
    from coevo.runs.config import ConfigError
    from coevo.runs.folder import RunFolder

    kind = RunFolder(run_dir).kind()
    if kind not in RUN_FIGURES:
        raise ConfigError(f"{run_dir}: no figures for runs of kind {kind!r}")
    return RUN_FIGURES[kind](Path(run_dir), None if out is None else Path(out))


__all__ = [
    "CASE_COLORS",
    "COLUMN_WIDTH",
    "PAGE_WIDTH",
    "RUN_FIGURES",
    "STYLE",
    "champion_files",
    "champion_panels",
    "champions_figure",
    "critter_triangles",
    "draw_course",
    "draw_trail",
    "fitness_figure",
    "new_figure",
    "pick_epochs",
    "plot_coevolution",
    "plot_fitness",
    "plot_pool_fitness",
    "plot_run",
    "plot_single",
    "save_figure",
    "trails_figure",
]
