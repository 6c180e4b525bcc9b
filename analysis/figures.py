"""House-style plot functions for the paper's figures.

Each drawing function takes a Matplotlib ``ax`` and data, draws, and returns the ``ax``; none
shows or saves (``save_figure`` does, as PDF and PNG). They are defined in
:mod:`coevo.runs.plots`, inside the installed package, so that ``coevo plot`` works from any
directory (``analysis`` is not part of the installed package); this module is the place
analysis scripts import them from::

    from analysis.figures import new_figure, draw_course, draw_trail, save_figure

    fig, axes = new_figure()
    draw_course(axes[0, 0], course.segments, course.arena)
    draw_trail(axes[0, 0], trial.trail, every=2, died=trial.cause != "survived")
    save_figure(fig, "results/figures/trail")

The host-parasite figures' functions (``plot_pool_fitness``, ``fitness_figure``,
``champions_figure``, ``champion_panels``, ``champion_files``, ``pick_epochs``) come from
:mod:`coevo.runs.coplots`.
"""

from coevo.runs.coplots import (
    champion_files,
    champion_panels,
    champions_figure,
    fitness_figure,
    pick_epochs,
    plot_pool_fitness,
)
from coevo.runs.plots import (
    CASE_COLORS,
    COLUMN_WIDTH,
    PAGE_WIDTH,
    STYLE,
    TRIANGLE_LENGTH,
    TRIANGLE_WIDTH,
    critter_triangles,
    draw_course,
    draw_trail,
    new_figure,
    plot_fitness,
    save_figure,
    trails_figure,
)

__all__ = [
    "CASE_COLORS",
    "COLUMN_WIDTH",
    "PAGE_WIDTH",
    "STYLE",
    "TRIANGLE_LENGTH",
    "TRIANGLE_WIDTH",
    "champion_files",
    "champion_panels",
    "champions_figure",
    "critter_triangles",
    "draw_course",
    "draw_trail",
    "fitness_figure",
    "new_figure",
    "pick_epochs",
    "plot_fitness",
    "plot_pool_fitness",
    "save_figure",
    "trails_figure",
]
