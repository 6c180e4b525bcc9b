"""Figures: ``coevo plot`` on a tiny run, the house-style drawing functions, errors."""

from __future__ import annotations

import shutil
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection, PolyCollection

import coevo
from coevo.analysis import plot_run
from coevo.analysis.plots import (
    critter_triangles,
    draw_course,
    draw_trail,
    new_figure,
    plot_fitness,
    save_figure,
    trails_figure,
)
from coevo.cli import main
from coevo.runs.config import ConfigError
from coevo.world.course import Course, box_walls

REPO = Path(__file__).resolve().parents[2]
FIGURES = ("trails.pdf", "trails.png", "fitness.pdf", "fitness.png")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("plots") / "run"
    rc = main(["run", str(REPO / "coevo" / "experiments" / "bilat-repeat-1.toml"), "--set",
               "pool_size=30", "--set", "individuals=60", "--set", "summary_every=30",
               "--out", str(out)])
    assert rc == 0
    return out


def test_coevo_plot_writes_the_four_figures(run_dir, capsys):
    capsys.readouterr()
    assert main(["plot", str(run_dir)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(run_dir / "figures" / f) for f in FIGURES]
    for f in FIGURES:
        p = run_dir / "figures" / f
        assert p.stat().st_size > 0
    for f in ("trails.png", "fitness.png"):
        img = mpimg.imread(run_dir / "figures" / f)
        assert img.ndim == 3 and img.shape[2] == 4  # RGBA
        assert img.shape[0] > 200 and img.shape[1] > 200
        assert img[..., :3].min() < 0.5  # something dark was drawn
    for f in ("trails.pdf", "fitness.pdf"):
        assert (run_dir / "figures" / f).read_bytes()[:5] == b"%PDF-"


def test_plot_run_returns_paths_in_figures(run_dir):
    paths = plot_run(run_dir)
    assert [p.name for p in paths] == list(FIGURES)
    assert all(p.parent == run_dir / "figures" and p.exists() for p in paths)


@pytest.mark.parametrize("missing", ["best.txt", "summary.parquet", "config.toml"])
def test_missing_file_is_named(run_dir, tmp_path, missing, capsys):
    broken = tmp_path / "broken"
    shutil.copytree(run_dir, broken, ignore=shutil.ignore_patterns("figures", "checkpoint"))
    (broken / missing).unlink()
    with pytest.raises(ConfigError, match=missing.replace(".", r"\.")) as e:
        plot_run(broken)
    assert str(broken) in str(e.value)
    assert main(["plot", str(broken)]) == 2
    assert missing in capsys.readouterr().err
    assert not (broken / "figures").exists()


def test_draw_course_one_line_collection_of_all_segments():
    course = coevo.course("bilateral")
    fig, axes = new_figure()
    ax = axes[0, 0]
    assert draw_course(ax, course.segments, course.arena) is ax
    cols = [c for c in ax.collections if isinstance(c, LineCollection)]
    assert len(cols) == 1 and len(cols[0].get_segments()) == len(course.segments)
    assert np.allclose(cols[0].get_segments()[0], course.segments[0].reshape(2, 2))
    assert ax.get_aspect() == 1.0
    assert ax.get_xticks().size == 0 and ax.get_yticks().size == 0
    x0, y0, x1, y1 = course.arena
    assert ax.get_xlim()[0] <= x0 < x1 <= ax.get_xlim()[1]
    assert ax.get_ylim()[0] <= y0 < y1 <= ax.get_ylim()[1]
    assert len(ax.lines) == 0


def test_triangles_point_along_the_heading():
    tri = critter_triangles([(0, 0, 0.25), (1, 1, 0.0), (0, 0, 0.5)], length=0.8, width=0.5)
    assert tri.shape == (3, 3, 2)
    assert np.allclose(tri[0, 0], (0, 0.4))  # heading 0.25: apex straight up
    assert np.allclose(tri[1, 0], (1.4, 1))  # heading 0: apex along +x
    assert np.allclose(tri[2, 0], (-0.4, 0))
    base = tri[0, 1:]
    assert np.allclose(base[:, 1], -0.4) and np.isclose(abs(base[0, 0] - base[1, 0]), 0.5)


@pytest.mark.parametrize("died", [False, True])
def test_draw_trail_line_triangles_and_death_mark(died):
    trail = coevo.simulate("(turn 0.01)", coevo.course("open-40").segments,
                           start=(20, 4, 0.25), step_limit=25).trail
    fig, axes = new_figure()
    ax = axes[0, 0]
    assert draw_trail(ax, trail, every=3, color="red", label="case", died=died) is ax
    assert len(ax.lines) == (2 if died else 1)
    assert np.allclose(ax.lines[0].get_xdata(), trail[:, 0])
    assert ax.lines[0].get_label() == "case"
    polys = [c for c in ax.collections if isinstance(c, PolyCollection)]
    assert len(polys) == 2  # outlined poses, filled start
    assert len(polys[0].get_paths()) == len(trail[::3])
    if died:
        assert ax.lines[1].get_marker() == "x"
        assert np.allclose(ax.lines[1].get_xydata(), [trail[-1, :2]])
    with pytest.raises(ValueError, match="every"):
        draw_trail(ax, trail, every=0)


def test_plot_fitness_two_lines_on_the_summary_x(run_dir):
    summary = pd.read_parquet(run_dir / "summary.parquet")
    fig, axes = new_figure()
    ax = axes[0, 0]
    assert plot_fitness(ax, summary) is ax
    assert len(ax.lines) == 2
    for line, col in zip(ax.lines, ["best_fitness", "mean_fitness"], strict=True):
        assert np.array_equal(line.get_xdata(), summary["individuals"].to_numpy())
        assert np.allclose(line.get_ydata(), summary[col].to_numpy())
    assert ax.get_ylim() == (0.0, 1.0)
    assert ax.get_xlabel() == "individuals processed" and ax.get_ylabel() == "fitness"
    assert summary["individuals"].tolist() == [30, 60]


def test_trails_figure_one_panel_per_course():
    bil = coevo.course("open-40")
    box = Course(name="box", segments=box_walls(0, 0, 10, 10), starts=[(5, 5, 0)],
                 arena=(0, 0, 10, 10))
    cases = [(bil, (20.0, 4.0, 0.25)), (box, (5.0, 5.0, 0.0)), (bil, (19.75, 4.0, 0.25))]
    trials = [coevo.simulate("(turn 0.02)", c.segments, start=s, step_limit=20) for c, s in cases]
    fig = trails_figure(cases, trials, "two courses")
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 2
    assert [len(ax.get_legend().get_texts()) for ax in visible] == [2, 1]


def test_save_figure_pdf_and_png_keeps_dots_in_names(tmp_path):
    fig, axes = new_figure()
    axes[0, 0].plot([0, 1], [0, 1])
    paths = save_figure(fig, tmp_path / "sub" / "bilat-1.5")
    assert [p.name for p in paths] == ["bilat-1.5.pdf", "bilat-1.5.png"]
    assert all(p.stat().st_size > 0 for p in paths)


def test_coevo_analysis_exports_the_house_functions():
    import coevo.analysis as mod

    for name in ("draw_course", "draw_trail", "plot_fitness", "save_figure", "new_figure"):
        assert getattr(mod, name) is globals()[name]
