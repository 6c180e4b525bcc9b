"""A run folder's figures (``coevo plot RUN_DIR``), and the house-style drawing functions.

``plot_single`` replays the run's ``best.txt`` on each of its fitness cases and writes, under
``RUN_DIR/figures/``:

- ``trails.pdf`` / ``trails.png``: the best program's trail on the course, one colour per
  case (the paper's Figures 2 and 4);
- ``fitness.pdf`` / ``fitness.png``: best and pool-average fitness against individuals
  processed (the paper's Figures 3 and 5).

The drawing functions (``draw_course``, ``draw_trail``, ``plot_fitness``, ``save_figure``,
``new_figure``) are the public plot functions of :mod:`coevo.analysis`. Each
drawing function takes a Matplotlib ``Axes`` and data, draws, and returns the ``Axes``; none
shows or saves anything. Everything uses the ``matplotlib.figure.Figure`` API, so no
backend (and no display) is needed.

Style: figures sized for one column of a two-column paper (3.4 in wide), 8-9 pt text,
lines 0.8-1 pt.
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Sequence
from pathlib import Path

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from coevo.runs.config import ConfigError

log = logging.getLogger(__name__)

#: Width of one column of a two-column paper, and of the whole page, in inches.
COLUMN_WIDTH = 3.4
PAGE_WIDTH = 7.0

#: Matplotlib settings of the house style; ``new_figure`` applies them.
STYLE: dict = {
    "font.size": 8,
    "axes.titlesize": 9,
    "axes.labelsize": 8,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "legend.fontsize": 7.5,
    "legend.frameon": False,
    "legend.handlelength": 1.8,
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.0,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.major.size": 2.5,
    "ytick.major.size": 2.5,
    "pdf.fonttype": 42,  # embed TrueType, so the PDF's text stays text
}

#: Colours of the fitness cases, in order (Okabe-Ito, safe for colour-blind readers).
CASE_COLORS: tuple[str, ...] = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                "#56B4E9", "#000000")

#: The critter's triangle: length along the heading and width across it (body lengths).
TRIANGLE_LENGTH = 0.8
TRIANGLE_WIDTH = 0.5


def new_figure(width: float = COLUMN_WIDTH, height: float | None = None, nrows: int = 1,
               ncols: int = 1, **subplot_kw) -> tuple[Figure, np.ndarray]:
    """A house-style ``Figure`` and its axes (always a 2-D array ``(nrows, ncols)``)."""
    height = width * 0.75 if height is None else height
    with mpl.rc_context(STYLE):
        fig = Figure(figsize=(width, height), layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=False, subplot_kw=subplot_kw or None)
    return fig, axes


def apply_style(ax):
    """Apply the house style's tick and font settings to an ``ax`` made elsewhere."""
    ax.tick_params(labelsize=STYLE["xtick.labelsize"], width=STYLE["xtick.major.width"],
                   length=STYLE["xtick.major.size"])
    for side in ax.spines.values():
        side.set_linewidth(STYLE["axes.linewidth"])
    return ax


MOVING_FILL = "0.85"  # the band swept by an oscillating segment


def draw_course(ax, segments, arena: Sequence[float] | None = None, color: str = "black",
                linewidth: float = 1.0, motion=None):
    """The course's segments (walls included) as black lines, to scale, without ticks.

    ``segments`` is ``(n, 4)``: ``x1, y1, x2, y2``. The view is the ``arena``
    ``(x0, y0, x1, y1)`` where given, else the segments' bounding box, with a small margin
    so the walls are not clipped. Adds one ``LineCollection``. With ``motion`` (``(n, 8)``,
    docs/dynamics.md), an oscillating segment is drawn as the light band it sweeps (a
    ``PolyCollection`` under the lines) around its middle position, and a blinking one
    dashed, over the whole trial (the static figure of a moving course).
    """
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    if motion is None:
        ax.add_collection(LineCollection(segs.reshape(-1, 2, 2), colors=color,
                                         linewidths=linewidth, capstyle="round", zorder=1))
    else:
        mot = np.asarray(motion, dtype=np.float64).reshape(-1, 8)
        osc = mot[:, 3] > 0
        o = mot[:, 0:2] * mot[:, 2:3]
        bands = [[s[0:2] - d, s[2:4] - d, s[2:4] + d, s[0:2] + d]
                 for s, d in zip(segs[osc], o[osc], strict=True)]
        if bands:
            ax.add_collection(PolyCollection(bands, facecolors=MOVING_FILL, edgecolors="none",
                                             zorder=0))
        blink = mot[:, 5] > 0
        styles = ["--" if b else "-" for b in blink]
        ax.add_collection(LineCollection(segs.reshape(-1, 2, 2), colors=color,
                                         linewidths=linewidth, linestyles=styles,
                                         capstyle="round", zorder=1))
    if arena is not None:
        x0, y0, x1, y1 = (float(v) for v in arena)
    elif len(segs):
        x0, x1 = float(segs[:, [0, 2]].min()), float(segs[:, [0, 2]].max())
        y0, y1 = float(segs[:, [1, 3]].min()), float(segs[:, [1, 3]].max())
    else:
        x0, y0, x1, y1 = 0.0, 0.0, 1.0, 1.0
    pad = 0.01 * max(x1 - x0, y1 - y0, 1e-9)
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)
    return ax


def critter_triangles(poses, length: float = TRIANGLE_LENGTH,
                      width: float = TRIANGLE_WIDTH) -> np.ndarray:
    """``(n, 3, 2)`` vertices of the isosceles triangle of each pose ``(x, y, heading)``.

    The heading is in revolutions, counter-clockwise from +x; the apex points along it and
    the triangle is centred on the critter's position (half its length ahead, half behind).
    """
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    xy = poses[:, :2]
    a = 2.0 * np.pi * poses[:, 2]
    fwd = np.stack([np.cos(a), np.sin(a)], axis=1)
    side = np.stack([-fwd[:, 1], fwd[:, 0]], axis=1)
    tip = xy + 0.5 * length * fwd
    back = xy - 0.5 * length * fwd
    return np.stack([tip, back + 0.5 * width * side, back - 0.5 * width * side], axis=1)


def draw_trail(ax, trail, every: int = 1, color: str = CASE_COLORS[0],
               label: str | None = None, died: bool = False,
               length: float = TRIANGLE_LENGTH, width: float = TRIANGLE_WIDTH,
               linewidth: float = 0.5):
    """A critter's trail: a thin line through its positions and its body drawn as an
    outlined triangle pointing along its heading at every ``every``-th pose.

    ``trail`` is ``(n, 3)``: ``x, y, heading`` (revolutions) from the start pose on. The
    first pose is drawn filled; the last gets an ``x`` if the critter ``died`` (the fatal
    step itself is not in the trail). ``label`` goes on the line, for a legend. Adds one
    line, one ``PolyCollection`` of triangles, a filled start triangle and, if ``died``, one
    more line (the ``x`` marker).
    """
    if every < 1:
        raise ValueError(f"every must be at least 1, got {every}")
    trail = np.asarray(trail, dtype=np.float64).reshape(-1, 3)
    ax.plot(trail[:, 0], trail[:, 1], color=color, linewidth=linewidth, label=label,
            solid_joinstyle="round", zorder=2)
    if len(trail) == 0:
        return ax
    tri = critter_triangles(trail[::every], length, width)
    ax.add_collection(PolyCollection(tri, facecolors="none", edgecolors=color,
                                     linewidths=0.4, zorder=3))
    ax.add_collection(PolyCollection(critter_triangles(trail[:1], length * 1.4, width * 1.4),
                                     facecolors=color, edgecolors=color, linewidths=0.4,
                                     zorder=4))
    if died:
        ax.plot(trail[-1, 0], trail[-1, 1], linestyle="none", marker="x", markersize=5,
                markeredgewidth=1.0, color=color, zorder=5)
    return ax


def plot_fitness(ax, summary_df: pd.DataFrame, x: str = "individuals",
                 best: str = "best_fitness", mean: str = "mean_fitness"):
    """Best and pool-average fitness against individuals processed (the paper's Figures 3
    and 5): two lines, y in [0, 1]. ``summary_df`` is a run's ``summary.parquet``."""
    df = summary_df.sort_values(x)
    marker = "o" if len(df) <= 60 else None
    ax.plot(df[x].to_numpy(), df[best].to_numpy(), color="black", linewidth=1.0,
            marker=marker, markersize=2.5, label="best")
    ax.plot(df[x].to_numpy(), df[mean].to_numpy(), color=CASE_COLORS[0], linewidth=1.0,
            linestyle="--", marker=marker, markersize=2.5, label="pool average")
    ax.set_xlabel("individuals processed", fontsize=STYLE["axes.labelsize"])
    ax.set_ylabel("fitness", fontsize=STYLE["axes.labelsize"])
    ax.set_ylim(0.0, 1.0)
    ax.set_xlim(0, max(float(df[x].max()) if len(df) else 1.0, 1.0))
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))
    ax.legend(loc="best", fontsize=STYLE["legend.fontsize"], frameon=False)
    return apply_style(ax)


def save_figure(fig, path_without_suffix: str | Path, dpi: int = 200) -> list[Path]:
    """Write ``fig`` as ``<path>.pdf`` and ``<path>.png`` (``dpi``), tight bounding box;
    makes the folder. Returns the two paths."""
    base = Path(path_without_suffix)
    base.parent.mkdir(parents=True, exist_ok=True)
    paths = []
    for suffix in (".pdf", ".png"):
        p = base.parent / (base.name + suffix)  # not with_suffix: names may hold dots
        with warnings.catch_warnings():
            # panels too small for their labels: the figure is still written (tight box),
            # and the warning names matplotlib's internals, nothing a user can change
            warnings.filterwarnings("ignore", message=r"(?i)constrained.?layout not applied")
            fig.savefig(p, dpi=dpi, bbox_inches="tight", pad_inches=0.02)
        paths.append(p)
    return paths


def _fmt_pose(start) -> str:
    return "(" + ", ".join(f"{float(v):g}" for v in start) + ")"


def _course_key(course) -> tuple:
    return (course.name, np.asarray(course.segments).tobytes(), tuple(course.arena))


def trails_figure(cases: list, trials: list, title: str, every: int = 2) -> Figure:
    """The trails of ``trials`` (one per case ``(Course, start)``), overlaid per course:
    one panel per distinct course, a legend of each case's start and fitness below it."""
    groups: dict[tuple, list[int]] = {}
    for k, (c, _) in enumerate(cases):
        groups.setdefault(_course_key(c), []).append(k)
    n = len(groups)
    ncols = min(n, 3)
    nrows = -(-n // ncols)
    width = COLUMN_WIDTH if ncols == 1 else PAGE_WIDTH
    panel = width / ncols
    height = nrows * (panel + 0.2 + 0.13 * max(len(g) for g in groups.values())) + 0.25
    fig, axes = new_figure(width, height, nrows, ncols)
    with mpl.rc_context(STYLE):
        for ax, ks in zip(axes.flat, groups.values(), strict=False):
            course = cases[ks[0]][0]
            draw_course(ax, course.segments, course.arena,
                        motion=getattr(course, "motion", None))
            for k in ks:
                t = trials[k]
                died = t.cause != "survived"
                end = f"{t.cause} at step {t.steps + 1}" if died else f"{t.steps} steps"
                draw_trail(ax, t.trail, every=every, color=CASE_COLORS[k % len(CASE_COLORS)],
                           died=died,
                           label=f"start {_fmt_pose(cases[k][1])}: score {t.score:.3f} ({end})")
            leg = ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=1,
                            borderaxespad=0.2, handlelength=1.5)
            for line in leg.get_lines():
                line.set_linewidth(1.5)
            if n > 1:
                ax.set_title(course.name, fontsize=STYLE["axes.labelsize"])
        for ax in list(axes.flat)[n:]:
            ax.set_visible(False)
        if n == 1:  # on the axes, so the tight bounding box leaves no gap under it
            axes[0, 0].set_title(title, fontsize=STYLE["axes.titlesize"])
        else:
            fig.suptitle(title, fontsize=STYLE["axes.titlesize"])
    return fig


def plot_single(run_dir: Path, out: Path | None = None) -> list[Path]:
    """Draw a run folder's figures into ``out`` (default ``run_dir/figures``); returns the
    files written (``trails.pdf``, ``trails.png``, ``fitness.pdf``, ``fitness.png``)."""
    from coevo.runs.folder import RunFolder
    from coevo.runs.replay import read_program, replay
    from coevo.runs.single import load_run

    run_dir = Path(run_dir)
    folder = RunFolder(run_dir)
    missing = [f.name for f in (folder.config, folder.table("summary"), folder.best)
               if not f.exists()]
    if missing:
        raise ConfigError(f"{run_dir}: not a complete run folder, missing "
                          f"{', '.join(missing)}")
    cfg, cases = load_run(run_dir)
    summary = pd.read_parquet(folder.table("summary"))
    if summary.empty:
        raise ConfigError(f"{folder.table('summary')}: no rows")
    program = read_program(folder.best)
    trials, value = replay(program, cases, step_limit=cfg.step_limit,
                           aggregate=cfg.aggregate)
    logged = float(summary.sort_values("individuals")["best_fitness"].iloc[-1])
    if abs(logged - value) > 1e-9:
        log.warning("%s: best.txt replays to %s fitness %.10g, the summary's last row "
                    "logged %.10g", run_dir, cfg.aggregate, value, logged)
    out = folder.figures if out is None else Path(out)
    paths: list[Path] = []

    how = f"{cfg.aggregate} fitness" if len(cases) > 1 else "fitness"
    fig = trails_figure(cases, trials, f"{cfg.experiment}: best program, {how} {value:.3f}")
    paths += save_figure(fig, out / "trails")

    fig, axes = new_figure(COLUMN_WIDTH, 2.3)
    with mpl.rc_context(STYLE):
        ax = plot_fitness(axes[0, 0], summary)
        ax.set_title(cfg.experiment, fontsize=STYLE["axes.titlesize"])
    paths += save_figure(fig, out / "fitness")
    return paths
