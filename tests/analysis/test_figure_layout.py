"""The three redrawn figures, checked at the sizes a paper uses (one column, 3.4 in; two
columns, 7 in): ``compare``'s curves (the legend takes no room from the plot), its end
measures (no label runs into a neighbouring panel; conditions labelled by what varies)
and ``analyze``'s coverage maps (one scale, starts and deaths marked, a score per panel,
a colour bar of whole counts from 1)."""

from __future__ import annotations

import itertools

import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection

from coevo.analysis.analyze import coverage_figure
from coevo.analysis.compare import condition_labels, curves_figure, end_measures_figure
from coevo.analysis.plots import COLUMN_WIDTH, PAGE_WIDTH
from coevo.analysis.suite import suite_courses
from coevo.engine.batch import simulate
from coevo.lang.program import parse


def _drawn(fig):
    FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _overlap(a, b) -> bool:
    return a.x0 < b.x1 - 0.5 and b.x0 < a.x1 - 0.5 and a.y0 < b.y1 - 0.5 and b.y0 < a.y1 - 0.5


def _cond(names: dict[str, list]) -> pd.DataFrame:
    keys = list(names)
    rows = []
    for point in zip(*names.values(), strict=True):
        cond = ",".join(f"{k}={v}" for k, v in zip(keys, point, strict=True))
        for seed in (1, 2):
            rows.append({"run": f"{cond}/{seed}", "seed": seed, "kind": "coevolve",
                         "condition": cond, **dict(zip(keys, point, strict=True))})
    return pd.DataFrame(rows)


def test_conditions_are_labelled_by_what_varies():
    cond = _cond({"aggregate": ["mean", "min"],
                  "experiment": ["hosts-parasites-mean", "hosts-parasites-min"]})
    title, labels = condition_labels(cond)
    assert title == "aggregate"
    assert labels == {"aggregate=mean,experiment=hosts-parasites-mean": "mean",
                      "aggregate=min,experiment=hosts-parasites-min": "min"}
    title, labels = condition_labels(_cond({"a": [1, 2], "b": [3, 4]}))
    assert title == "" and labels["a=1,b=3"] == "a=1, b=3"
    assert condition_labels(_cond({"experiment": ["x", "y"]}))[1] == {"experiment=x": "x",
                                                                      "experiment=y": "y"}


def _curves(conds: list[str]) -> pd.DataFrame:
    rng = np.random.default_rng(0)
    return pd.DataFrame([{"condition": c, "seed": s, "x": x, "y": float(rng.random())}
                         for c in conds for s in (1, 2) for x in range(5)])


@pytest.mark.parametrize("conds,labels", [
    (["aggregate=mean,experiment=hosts-parasites-mean",
      "aggregate=min,experiment=hosts-parasites-min"], None),  # the long names: below
    (["c1", "c2"], {"c1": "mean", "c2": "min"}),  # short labels: inside
    ([f"grid.key={v},other=long-value-{v}" for v in range(5)], None)])
def test_curves_keep_the_axes_wide_at_one_column(conds, labels):
    fig = curves_figure(_curves(conds), "coevolve", labels, "aggregate" if labels else "")
    assert tuple(fig.get_size_inches()) == (COLUMN_WIDTH, 2.6)
    r = _drawn(fig)
    ax = fig.axes[0]
    box = ax.get_window_extent(r)
    assert box.width >= 0.7 * fig.bbox.width, (box.width, fig.bbox.width)
    legends = [*fig.legends, *([ax.get_legend()] if ax.get_legend() else [])]
    assert len(legends) == 1
    leg = legends[0].get_window_extent(r)
    if fig.legends:  # below the axes: beside nothing
        assert leg.y1 <= ax.get_tightbbox(r).y0 + 1
    texts = [t.get_text() for t in legends[0].get_texts()]
    if labels:
        assert texts == ["mean (n=2)", "min (n=2)"]


def test_end_measures_panels_do_not_run_into_each_other_at_two_columns():
    measures = ["critter_best", "critter_median", "layout_mean", "median_steps_last_fifth",
                "survived_last_fifth", "median_cells_last_fifth"]
    rng = np.random.default_rng(1)
    conds = ["aggregate=mean,experiment=hosts-parasites-mean",
             "aggregate=min,experiment=hosts-parasites-min"]
    ends = pd.DataFrame([{"condition": c, "seed": s, **{m: float(rng.random()) * 300
                                                         for m in measures}}
                         for c in conds for s in (1, 2, 3)])
    title, labels = condition_labels(_cond({"aggregate": ["mean", "min"],
                                            "experiment": [c.split("=")[-1] for c in conds]}))
    fig = end_measures_figure(ends, measures, labels, title)
    assert fig.get_size_inches()[0] == PAGE_WIDTH
    r = _drawn(fig)
    axes = [a for a in fig.axes if a.get_visible()]
    assert len(axes) == 6
    for a, b in itertools.combinations(axes, 2):
        assert not _overlap(a.get_tightbbox(r), b.get_tightbbox(r)), (a.get_title(),
                                                                      b.get_title())
    for ax, m in zip(axes, measures, strict=True):
        assert [t.get_text() for t in ax.get_xticklabels()] == ["mean", "min"]
        assert ax.get_title() == m.replace("_", " ") and ax.get_ylabel() == ""
        assert ax.get_tightbbox(r).x0 >= -1 and ax.get_tightbbox(r).x1 <= fig.bbox.x1 + 1


def test_coverage_maps_one_scale_starts_deaths_scores_and_a_whole_count_bar():
    courses = suite_courses()[:6]
    prog = parse("(turn (iflte (look-for-obstacle 2) 1 0.05 0))")
    fig = coverage_figure(prog, courses, title="t")
    assert fig.get_size_inches()[0] == PAGE_WIDTH
    r = _drawn(fig)
    panels = [a for a in fig.axes if a.get_visible() and a.images and a.get_title()]
    assert len(panels) == len(courses)
    spans = {(round(np.ptp(a.get_xlim()), 9), round(np.ptp(a.get_ylim()), 9)) for a in panels}
    assert len(spans) == 1  # one scale
    sizes = {round(a.get_window_extent(r).width, 3) for a in panels}
    assert len(sizes) == 1
    for ax, c in zip(panels, courses, strict=True):
        trials = [simulate(prog, c.segments, start=tuple(map(float, s))) for s in c.starts]
        starts = [pc for pc in ax.collections if isinstance(pc, PolyCollection)
                  and len(pc.get_paths()) == len(c.starts)]
        assert starts, c.name
        dead = sum(t.cause != "survived" for t in trials)
        marks = [ln for ln in ax.get_lines() if ln.get_marker() == "x"]
        assert sum(len(ln.get_xdata()) for ln in marks) == dead
        mean = np.mean([t.score for t in trials])
        assert f"score {mean:.2f}, {len(trials) - dead}/{len(trials)} lived" in ax.get_title()
    for a, b in itertools.combinations(panels, 2):
        ta, tb = a.title.get_window_extent(r), b.title.get_window_extent(r)
        assert not _overlap(ta, tb), (a.get_title(), b.get_title())
    bar = next(a for a in fig.axes if not a.get_title() and a.get_xlabel())
    ticks = [float(t) for t in bar.get_xticks()]
    most = max(len(c.starts) for c in courses)
    assert ticks == list(range(1, most + 1))
    assert bar.get_xlim()[0] == pytest.approx(0.5)
