"""A host-parasite run folder's figures (``coevo plot RUN_DIR`` on a ``kind = "coevolve"`` run).

``plot_coevolution`` writes, under ``RUN_DIR/figures/``:

- ``fitness.pdf`` / ``fitness.png``: two panels side by side, critters and layouts, each with
  its pool's best, median and mean fitness against epoch (from the ``epochs`` table);
- ``champions.pdf`` / ``champions.png``: a grid of up to six epochs' champion layouts (spread
  evenly from epoch 0 to the last, the last always among them), each drawn as a course with
  the trail of that epoch's champion critter from each start, titled with the epoch and the
  critter's score, steps and end on that layout.

The drawing uses the house style and helpers of :mod:`coevo.analysis.plots` (``new_figure``,
``draw_course``, ``draw_trail``, ``save_figure``); like them, ``plot_pool_fitness`` takes an
``Axes`` and data, draws, and returns the ``Axes``. Nothing here prints.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

import coevo
from coevo.analysis.plots import (
    CASE_COLORS,
    COLUMN_WIDTH,
    PAGE_WIDTH,
    STYLE,
    apply_style,
    draw_course,
    draw_trail,
    new_figure,
    save_figure,
)
from coevo.runs.config import ConfigError, read_toml
from coevo.runs.folder import CHAMPION_NAMES, RunFolder
from coevo.runs.replay import read_program
from coevo.runs.tables import read_table

#: The pools of the ``epochs`` table, in panel order, and their panel titles.
POOLS: tuple[str, ...] = ("critter", "layout")
POOL_TITLES = {"critter": "critters", "layout": "layouts"}

#: How each statistic of a pool is drawn: (column, label, colour, line style).
FITNESS_LINES: tuple[tuple[str, str, str, str], ...] = (
    ("best", "best", "black", "-"),
    ("median", "median", CASE_COLORS[1], "-."),
    ("mean", "mean", CASE_COLORS[0], "--"),
)

#: Most champion epochs drawn in ``champions.pdf``, and the grid's most columns.
MAX_CHAMPION_PANELS = 6
CHAMPION_COLUMNS = 3


def is_coevolution_run(run_dir: str | Path) -> bool:
    """Whether ``run_dir/config.toml`` says ``kind = "coevolve"`` (False without one, or
    with one that is not valid TOML)."""
    path = RunFolder(run_dir).config
    if not path.is_file():
        return False
    try:
        data = read_toml(path)
    except ConfigError:
        return False
    return data.get("kind") == "coevolve"


def plot_pool_fitness(ax, epochs_df: pd.DataFrame, pool: str, legend: bool = True):
    """Best, median and mean fitness of ``pool`` (``"critter"`` or ``"layout"``) against
    epoch: three lines, y in [0, 1]. ``epochs_df`` is a run's ``epochs`` table (a row per
    pool and epoch). Raises ValueError if it has no rows of ``pool``."""
    df = epochs_df[epochs_df["pool"] == pool].sort_values("epoch")
    if df.empty:
        raise ValueError(f"the epochs table has no rows of pool {pool!r}")
    x = df["epoch"].to_numpy()
    marker = "o" if len(df) <= 40 else None
    for col, label, color, style in FITNESS_LINES:
        ax.plot(x, df[col].to_numpy(), color=color, linestyle=style, linewidth=1.0,
                marker=marker, markersize=2.2, label=label)
    ax.set_xlabel("epoch", fontsize=STYLE["axes.labelsize"])
    ax.set_ylabel("fitness", fontsize=STYLE["axes.labelsize"])
    ax.set_ylim(0.0, 1.0)
    lo, hi = float(x.min()), max(float(x.max()), float(x.min()) + 1.0)
    pad = 0.03 * (hi - lo)  # so the end markers are not clipped
    ax.set_xlim(lo - pad, hi + pad)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))
    if legend:
        ax.legend(loc="best", fontsize=STYLE["legend.fontsize"], frameon=False)
    return apply_style(ax)


def fitness_figure(epochs_df: pd.DataFrame, title: str | None = None) -> Figure:
    """Critters' and layouts' best/median/mean fitness against epoch, side by side, in one
    column's width (shared y axis, one legend under both)."""
    fig, axes = new_figure(COLUMN_WIDTH, 2.1, 1, len(POOLS), sharey=True)
    with mpl.rc_context(STYLE):
        for k, (ax, pool) in enumerate(zip(axes[0], POOLS, strict=True)):
            plot_pool_fitness(ax, epochs_df, pool, legend=False)
            ax.set_title(POOL_TITLES[pool], fontsize=STYLE["axes.labelsize"])
            if k:
                ax.set_ylabel("")
                ax.tick_params(labelleft=False)
        handles, labels = axes[0, 0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=len(handles),
                   fontsize=STYLE["legend.fontsize"], frameon=False, columnspacing=1.5)
        if title:
            fig.suptitle(title, fontsize=STYLE["axes.labelsize"])
    return fig


def pick_epochs(epochs, n: int = MAX_CHAMPION_PANELS) -> list[int]:
    """Up to ``n`` of ``epochs`` spread evenly from the first to the last, both included."""
    avail = sorted(set(int(e) for e in epochs))
    if n < 1:
        raise ValueError(f"n must be at least 1, got {n}")
    if len(avail) <= n:
        return avail
    if n == 1:
        return avail[-1:]
    idx = np.round(np.linspace(0, len(avail) - 1, n)).astype(int)
    return [avail[i] for i in sorted(set(idx.tolist()))]


def champion_files(run_dir: str | Path) -> dict[int, tuple[Path, Path]]:
    """``{epoch: (critter .lisp, layout .json)}`` for each epoch with both champions (the
    names are :class:`~coevo.runs.folder.RunFolder`'s)."""
    folder = RunFolder(run_dir)
    critters, layouts = folder.champion_files("critter"), folder.champion_files("layout")
    return {e: (critters[e], layouts[e]) for e in critters if e in layouts}


def champion_panels(run_dir: str | Path, step_limit: int = 300,
                    n: int = MAX_CHAMPION_PANELS) -> list[tuple[int, object, list]]:
    """``(epoch, course, trials)`` of up to ``n`` epochs (``pick_epochs``): the epoch's
    champion layout as a Course and its champion critter's trial from each of the course's
    starts (``step_limit`` long). Raises ConfigError if the run folder has no champions."""
    files = champion_files(run_dir)
    if not files:
        raise ConfigError(f"{run_dir}: no champions ({CHAMPION_NAMES})")
    panels = []
    for e in pick_epochs(files, n):
        critter_path, layout_path = files[e]
        program = read_program(critter_path)
        course = coevo.course(layout_path)
        trials = [coevo.simulate(program, course,
                                 start=tuple(float(v) for v in s),
                                 step_limit=step_limit)
                  for s in course.starts]
        panels.append((e, course, trials))
    return panels


def _ending(trial) -> str:
    died = trial.cause != "survived"
    return f"{trial.cause} at step {trial.steps + 1}" if died else f"{trial.steps} steps"


def champions_figure(panels: list[tuple[int, object, list]], title: str | None = None,
                     every: int = 3) -> Figure:
    """A grid of champion layouts, one panel per ``(epoch, course, trials)``: the course,
    and the champion critter's trail from each start (``trials``, one per start of the
    course, one colour each). With one start the panel's title gives that trial's score
    and end; with several, the title gives the mean score and a legend under the panel
    each start's score and end (starts numbered from 1; the filled triangles)."""
    n = len(panels)
    ncols = min(n, CHAMPION_COLUMNS)
    nrows = -(-n // ncols)
    width = COLUMN_WIDTH if ncols == 1 else PAGE_WIDTH
    panel = min(width / ncols, 2.6)
    most = max(len(p[2]) for p in panels)
    legend_h = 0.13 * most + 0.05 if most > 1 else 0.0
    height = nrows * (panel + 0.32 + legend_h) + (0.2 if title else 0.0)
    fig, axes = new_figure(width, height, nrows, ncols)
    with mpl.rc_context(STYLE):
        for ax, (epoch, course, trials) in zip(axes.flat, panels, strict=False):
            draw_course(ax, course.segments, course.arena,
                        motion=getattr(course, "motion", None))
            for k, t in enumerate(trials):
                draw_trail(ax, t.trail, every=every, color=CASE_COLORS[k % len(CASE_COLORS)],
                           died=t.cause != "survived",
                           label=f"start {k + 1}: score {t.score:.3f}, {_ending(t)}")
            if len(trials) == 1:
                t = trials[0]
                head = f"epoch {epoch}\nscore {t.score:.3f}, {_ending(t)}"
            else:
                mean = float(np.mean([t.score for t in trials]))
                head = f"epoch {epoch}\nmean score {mean:.3f} over {len(trials)} starts"
                leg = ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=1,
                                borderaxespad=0.2, handlelength=1.5)
                for line in leg.get_lines():
                    line.set_linewidth(1.5)
            ax.set_title(head, fontsize=STYLE["axes.labelsize"], linespacing=1.2)
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
        fig.legend(*marker_legend(), loc="outside lower center", ncol=3,
                   fontsize=STYLE["legend.fontsize"], frameon=False)
        if title:
            fig.suptitle(title, fontsize=STYLE["axes.titlesize"])
    return fig


def marker_legend() -> tuple[list, list[str]]:
    """Proxy handles and labels for the markers of every trail: the filled start triangle,
    the open triangles of the poses, the ``x`` of a death."""
    from matplotlib.lines import Line2D

    return ([Line2D([], [], linestyle="none", marker="^", markersize=5, color="grey"),
             Line2D([], [], linestyle="none", marker="^", markersize=5, color="grey",
                    markerfacecolor="none"),
             Line2D([], [], linestyle="none", marker="x", markersize=5, color="grey")],
            ["start pose", "pose every few steps", "death (collision, whiplash or error)"])


def plot_coevolution(run_dir: Path, out: Path | None = None) -> list[Path]:
    """Draw a host-parasite run folder's figures into ``out`` (default ``run_dir/figures``);
    returns the files
    written (``fitness.pdf``, ``fitness.png``, ``champions.pdf``, ``champions.png``).

    Raises ConfigError naming the run folder and what is missing (``config.toml``, the
    ``epochs`` table or a pool's rows in it, the champions)."""
    run_dir = Path(run_dir)
    cfg_path = RunFolder(run_dir).config
    if not cfg_path.is_file():
        raise ConfigError(f"{run_dir}: not a run folder (no config.toml)")
    data = read_toml(cfg_path)
    if data.get("kind") != "coevolve":
        raise ConfigError(f"{run_dir}: not a host-parasite run (config.toml kind is "
                          f"{data.get('kind', 'evolve')!r}, not 'coevolve')")
    from coevo.runs.coevolve import load_coevolve_config

    cfg = load_coevolve_config(data, str(cfg_path))
    try:
        epochs = read_table(run_dir, "epochs")
    except FileNotFoundError:
        raise ConfigError(f"{run_dir}: no epochs table (epochs.parquet/part-*.parquet)") \
            from None
    if epochs.empty or "pool" not in epochs.columns:
        raise ConfigError(f"{run_dir}: the epochs table has no rows")
    missing = [p for p in POOLS if not (epochs["pool"] == p).any()]
    if missing:
        raise ConfigError(f"{run_dir}: the epochs table has no rows of pool "
                          f"{', '.join(missing)}")
    panels = champion_panels(run_dir, cfg.step_limit)  # read everything before writing anything

    out = RunFolder(run_dir).figures if out is None else Path(out)
    paths = save_figure(fitness_figure(epochs, cfg.experiment), out / "fitness")
    shown = ", ".join(str(e) for e, _, _ in panels)
    title = (f"{cfg.experiment}: champion critter on champion layout, epochs {shown} "
             f"(of 0-{int(epochs['epoch'].max())})")
    paths += save_figure(champions_figure(panels, title), out / "champions")
    return paths
