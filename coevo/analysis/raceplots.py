"""Figures of the arms race: CIAO heat maps, master tournament curves with the dominant
champions, coverage maps. Each ``plot_*`` takes an ``ax`` and plain data, draws, returns
the ``ax``; each ``*_figure`` builds a house-style figure from them."""

from __future__ import annotations

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from coevo.analysis.plots import (
    CASE_COLORS,
    COLUMN_WIDTH,
    STYLE,
    apply_style,
    draw_course,
    new_figure,
)

#: Colour map of scores in [0, 1]: perceptually uniform and safe for colour-blind readers.
SCORE_CMAP = "viridis"
SIDE_COLORS = {"critter": CASE_COLORS[0], "layout": CASE_COLORS[1]}
SIDE_LABELS = {"critter": "critter champions", "layout": "layout champions"}


def plot_matrix(ax, m: pd.DataFrame, own: str, other: str, vmin: float = 0.0,
                vmax: float = 1.0):
    """A champions-against-champions matrix as a heat map: rows of ``m`` (this side's
    epochs) up the y axis, columns (the opponents' epochs) along x; NaN cells blank.
    Returns the ``AxesImage`` on ``ax.images[-1]``; the caller adds the colour bar."""
    data = m.to_numpy(dtype=np.float64)
    x, y = m.columns.to_numpy(), m.index.to_numpy()
    extent = (x.min() - 0.5, x.max() + 0.5, y.min() - 0.5, y.max() + 0.5) if len(x) and \
        len(y) else None
    cmap = mpl.colormaps[SCORE_CMAP].with_extremes(bad="white")
    ax.imshow(np.ma.masked_invalid(data), origin="lower", aspect="auto", cmap=cmap,
              vmin=vmin, vmax=vmax, extent=extent, interpolation="nearest")
    ax.set_xlabel(f"{other} champion of epoch", fontsize=STYLE["axes.labelsize"])
    ax.set_ylabel(f"{own} champion of epoch", fontsize=STYLE["axes.labelsize"])
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))
    ax.yaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))
    return apply_style(ax)


def ciao_figure(critter_ciao: pd.DataFrame, layout_ciao: pd.DataFrame,
                title: str | None = None) -> Figure:
    """Both sides' CIAO heat maps side by side, one colour bar (the side's score, from 0 to
    1), page width."""
    fig, axes = new_figure(2 * COLUMN_WIDTH, 2.6, 1, 2)
    with mpl.rc_context(STYLE):
        plot_matrix(axes[0, 0], critter_ciao, "critter", "layout")
        axes[0, 0].set_title("critters against earlier layouts", fontsize=STYLE["axes.labelsize"])
        plot_matrix(axes[0, 1], layout_ciao, "layout", "critter")
        axes[0, 1].set_title("layouts against earlier critters", fontsize=STYLE["axes.labelsize"])
        bar = fig.colorbar(axes[0, 1].images[-1], ax=axes[0, :], shrink=0.9)
        bar.set_label("score of the row's champion (mean over starts)",
                      fontsize=STYLE["axes.labelsize"])
        bar.ax.tick_params(labelsize=STYLE["xtick.labelsize"])
        if title:
            fig.suptitle(title, fontsize=STYLE["axes.titlesize"])
    return fig


def plot_master(ax, curve: pd.Series, side: str, scale: str,
                dominant: list[int] | None = None):
    """Master tournament of one side: its champions' mean score over all the other side's
    champions, against epoch, on that side's own scale (``scale`` names it: a critter's
    score, or what a layout gains, which reduced virulence puts on another curve); the
    dominant champions (dominance tournament) as filled markers."""
    color = SIDE_COLORS.get(side, "black")
    ax.plot(curve.index.to_numpy(), curve.to_numpy(), color=color, linewidth=1.0,
            label=SIDE_LABELS.get(side, side))
    handles, labels = ax.get_legend_handles_labels()
    if dominant:
        d = [e for e in dominant if e in curve.index]
        ax.plot(d, curve.loc[d].to_numpy(), linestyle="none", marker="o", markersize=3.2,
                color=color)
        handles.append(Line2D([], [], linestyle="none", marker="o", markersize=3.2,
                              color=color))
        labels.append("dominant champion")
    ax.set_xlabel("epoch", fontsize=STYLE["axes.labelsize"])
    ax.set_ylabel(scale, fontsize=STYLE["axes.labelsize"])
    ax.set_ylim(0.0, 1.0)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5, integer=True))
    ax.legend(handles, labels, loc="best", fontsize=STYLE["legend.fontsize"], frameon=False)
    return apply_style(ax)


def side_scales(score: str = "paper", virulence: float = 1.0) -> dict[str, str]:
    """The y-axis label of each side's master tournament: what its numbers measure."""
    gain = "1 - s" if virulence >= 1.0 else f"reduced virulence {virulence:g} of 1 - s"
    return {"critter": f"critter's mean {score} score\nagainst all layout champions",
            "layout": f"layout's mean gain ({gain})\nagainst all critter champions"}


def master_figure(curves: dict[str, pd.Series], dominant: dict[str, list[int]] | None = None,
                  title: str | None = None,
                  scales: dict[str, str] | None = None) -> Figure:
    """Both sides' master tournaments, one panel each (their scales differ), one column
    wide."""
    scales = scales or side_scales()
    sides = list(curves)
    fig, axes = new_figure(COLUMN_WIDTH, 1.6 * len(sides) + 0.4, len(sides), 1,
                           sharex=True)
    with mpl.rc_context(STYLE):
        for ax, side in zip(axes[:, 0], sides, strict=True):
            plot_master(ax, curves[side], side, scales.get(side, f"{side} mean score"),
                        (dominant or {}).get(side))
        for ax in axes[:-1, 0]:
            ax.set_xlabel("")
        if title:
            axes[0, 0].set_title(title, fontsize=STYLE["axes.labelsize"])
    return fig


def coverage_grid(trails, arena, cell: float = 1.0) -> np.ndarray:
    """Visits per cell ``(ny, nx)`` of the pinned coverage grid (square cells of side
    ``cell`` from the arena's lower-left corner) over the poses of ``trails``; poses outside
    the arena are not counted. A trail visits a cell once however many of its poses fall
    in it, so the map counts trails, like the ``cells`` of a trial."""
    x0, y0, x1, y1 = (float(v) for v in arena)
    nx, ny = int(np.ceil((x1 - x0) / cell)), int(np.ceil((y1 - y0) / cell))
    grid = np.zeros((ny, nx), dtype=np.int64)
    for t in trails:
        t = np.asarray(t, dtype=np.float64).reshape(-1, 3)
        ix = np.floor((t[:, 0] - x0) / cell).astype(np.int64)
        iy = np.floor((t[:, 1] - y0) / cell).astype(np.int64)
        ok = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        for a, b in set(zip(iy[ok].tolist(), ix[ok].tolist(), strict=True)):
            grid[a, b] += 1
    return grid


def plot_coverage(ax, grid: np.ndarray, arena, segments=None, vmax: int | None = None):
    """A coverage map: trails visiting each cell, as a heat map under the course (cells no
    trail visits are white), one colour per count 1..``vmax`` (a discrete scale: a count is
    a number of trails). The image is ``ax.images[-1]``, for a colour bar."""
    x0, y0, x1, y1 = (float(v) for v in arena)
    top = max(1, int(grid.max()) if vmax is None else int(vmax))
    cmap = mpl.colormaps["cividis"].resampled(top).with_extremes(under="white")
    norm = mpl.colors.BoundaryNorm(np.arange(0.5, top + 1.0), cmap.N)
    ax.imshow(grid, origin="lower", extent=(x0, x1, y0, y1), cmap=cmap, norm=norm,
              interpolation="nearest", zorder=0)
    if segments is not None:
        draw_course(ax, segments, arena)
    ax.set_aspect("equal")
    return ax
