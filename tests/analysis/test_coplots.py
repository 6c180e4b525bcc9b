"""Host-parasite figures: ``plot_coevolution`` on a tiny run, its panels, missing pieces."""

from __future__ import annotations

import shutil
from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

import coevo
from coevo.analysis.coplots import (
    champion_files,
    champion_panels,
    champions_figure,
    fitness_figure,
    is_coevolution_run,
    pick_epochs,
    plot_coevolution,
    plot_pool_fitness,
)
from coevo.analysis.plots import new_figure
from coevo.cli import main
from coevo.runs.config import ConfigError
from coevo.runs.tables import read_table

REPO = Path(__file__).resolve().parents[2]
FIGURES = ("fitness.pdf", "fitness.png", "champions.pdf", "champions.png")


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("coplots") / "run"
    rc = main(["run", str(REPO / "coevo" / "experiments" / "hosts-parasites-mean.toml"),
               "--set", "critters.pool_size=30", "--set", "layouts.pool_size=10",
               "--set", "epochs=2", "--out", str(out)])
    assert rc == 0
    return out


@pytest.fixture(scope="module")
def figures(run_dir) -> list[Path]:
    return plot_coevolution(run_dir)


def _copy(run_dir: Path, to: Path) -> Path:
    shutil.copytree(run_dir, to, ignore=shutil.ignore_patterns("figures", "checkpoint"))
    return to


def test_is_coevolution_run(run_dir, tmp_path):
    assert is_coevolution_run(run_dir)
    assert not is_coevolution_run(tmp_path)  # no config.toml
    (tmp_path / "config.toml").write_text('experiment = "x"\nkind = "evolve"\n')
    assert not is_coevolution_run(tmp_path)
    (tmp_path / "config.toml").write_text("not = [valid")
    assert not is_coevolution_run(tmp_path)


def test_plot_coevolution_writes_the_four_figures(run_dir, figures):
    assert [p.name for p in figures] == list(FIGURES)
    assert all(p.parent == run_dir / "figures" and p.stat().st_size > 0 for p in figures)
    for p in figures:
        if p.suffix == ".pdf":
            assert p.read_bytes()[:5] == b"%PDF-"
        else:
            img = mpimg.imread(p)
            assert img.ndim == 3 and img.shape[2] == 4
            assert img.shape[0] > 200 and img.shape[1] > 200
            assert img[..., :3].min() < 0.5  # something dark was drawn


def test_plot_pool_fitness_three_lines_on_the_epochs(run_dir):
    epochs = read_table(run_dir, "epochs")
    for pool in ("critter", "layout"):
        rows = epochs[epochs["pool"] == pool].sort_values("epoch")
        fig, axes = new_figure()
        ax = axes[0, 0]
        assert plot_pool_fitness(ax, epochs, pool) is ax
        assert [line.get_label() for line in ax.lines] == ["best", "median", "mean"]
        for line, col in zip(ax.lines, ["best", "median", "mean"], strict=True):
            assert np.array_equal(line.get_xdata(), [0, 1, 2])
            assert np.allclose(line.get_ydata(), rows[col].to_numpy())
        assert ax.get_ylim() == (0.0, 1.0)
        assert ax.get_xlabel() == "epoch"
    with pytest.raises(ValueError, match="nobody"):
        plot_pool_fitness(ax, epochs, "nobody")


def test_fitness_figure_two_panels_critters_then_layouts(run_dir):
    fig = fitness_figure(read_table(run_dir, "epochs"), "t")
    assert [ax.get_title() for ax in fig.axes] == ["critters", "layouts"]
    for ax in fig.axes:
        assert len(ax.lines) == 3
        assert all(np.array_equal(line.get_xdata(), [0, 1, 2]) for line in ax.lines)
        assert ax.get_ylim() == (0.0, 1.0)
    assert len(fig.legends) == 1 and len(fig.legends[0].get_texts()) == 3


def test_pick_epochs_spread_and_always_the_last():
    assert pick_epochs([0, 1, 2]) == [0, 1, 2]
    assert pick_epochs(range(11)) == [0, 2, 4, 6, 8, 10]
    picked = pick_epochs(range(100))
    assert len(picked) == 6 and picked[0] == 0 and picked[-1] == 99
    assert pick_epochs(range(5), n=1) == [4]
    assert pick_epochs([3, 7, 9, 12], n=2) == [3, 12]


def test_champions_one_panel_per_epoch_with_the_champions_trail(run_dir):
    files = champion_files(run_dir)
    assert sorted(files) == [0, 1, 2]
    panels = []
    for e, (crit, lay) in files.items():
        course = coevo.course(lay)
        prog = coevo.parse("\n".join(line for line in crit.read_text().splitlines()
                                     if not line.startswith(";;")))
        trials = [coevo.simulate(prog, course.segments, start=tuple(s), step_limit=300)
                  for s in course.starts]
        panels.append((e, course, trials))
    fig = champions_figure(panels, "t")
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 3
    for ax, (e, _, trials) in zip(visible, panels, strict=True):
        title = ax.get_title()
        assert title.startswith(f"epoch {e}\n")
        assert f"score {trials[0].score:.3f}" in title
        assert np.allclose(ax.lines[0].get_xdata(), trials[0].trail[:, 0])


def test_champions_figure_legend_per_start_with_several():
    course = coevo.course("open-40")
    starts = [(20.0, 4.0, 0.25), (20.0, 36.0, 0.75)]
    trials = [coevo.simulate("(turn 0.02)", course.segments, start=s, step_limit=20)
              for s in starts]
    fig = champions_figure([(0, course, trials), (5, course, trials)])
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 2
    assert [len(ax.get_legend().get_texts()) for ax in visible] == [2, 2]
    assert "mean score" in visible[1].get_title() and "over 2 starts" in visible[1].get_title()


def test_plot_coevolution_champions_grid_one_panel_per_chosen_epoch(run_dir, monkeypatch):
    import coevo.analysis.coplots as coplots

    drawn = {}
    real = coplots.save_figure

    def spy(fig, base):
        drawn[Path(base).name] = fig
        return real(fig, base)

    monkeypatch.setattr(coplots, "save_figure", spy)
    plot_coevolution(run_dir)
    visible = [ax for ax in drawn["champions"].axes if ax.get_visible()]
    assert [ax.get_title().split("\n")[0] for ax in visible] == ["epoch 0", "epoch 1",
                                                                  "epoch 2"]
    assert all(len(ax.lines) >= 1 for ax in visible)  # each with a trail
    fit = drawn["fitness"].axes
    assert [len(ax.lines) for ax in fit] == [3, 3]
    img = mpimg.imread(run_dir / "figures" / "champions.png")
    assert img.shape[1] > img.shape[0]  # one row of three panels, page wide


def test_champion_panels_picks_first_and_last(run_dir):
    panels = champion_panels(run_dir, step_limit=50, n=2)
    assert [e for e, _, _ in panels] == [0, 2]
    assert all(len(trials) == 1 and trials[0].step_limit == 50 for _, _, trials in panels)


@pytest.mark.parametrize("what, match", [
    ("epochs", "epochs table"),
    ("champions", "no champions"),
    ("config", "config.toml"),
])
def test_missing_pieces_are_named(run_dir, tmp_path, what, match, capsys):
    broken = _copy(run_dir, tmp_path / "broken")
    if what == "epochs":
        shutil.rmtree(broken / "epochs.parquet")
    elif what == "champions":
        shutil.rmtree(broken / "champions")
    else:
        (broken / "config.toml").unlink()
    with pytest.raises(ConfigError, match=match) as e:
        plot_coevolution(broken)
    assert str(broken) in str(e.value)
    assert not (broken / "figures").exists()


def test_champions_need_both_files_of_an_epoch(run_dir, tmp_path):
    broken = _copy(run_dir, tmp_path / "broken")
    for f in (broken / "champions").glob("layout-*.json"):
        f.unlink()
    assert champion_files(broken) == {}
    with pytest.raises(ConfigError, match="no champions"):
        plot_coevolution(broken)


def test_not_a_coevolution_run_is_refused(tmp_path):
    (tmp_path / "config.toml").write_text('experiment = "x"\n')
    with pytest.raises(ConfigError, match="not a host-parasite run"):
        plot_coevolution(tmp_path)


def test_coevo_analysis_exports_the_coevolution_functions():
    import coevo.analysis as mod

    for name in ("plot_pool_fitness", "fitness_figure", "champions_figure", "pick_epochs",
                 "champion_files", "champion_panels"):
        assert getattr(mod, name) is globals()[name]


def test_champions_figure_explains_its_markers():
    course = coevo.course("open-40")
    trials = [coevo.simulate("(turn 0.02)", course.segments, start=tuple(course.starts[0]),
                             step_limit=20)]
    fig = champions_figure([(0, course, trials), (7, course, trials)], "t")
    labels = [t.get_text() for leg in fig.legends for t in leg.get_texts()]
    assert labels == ["start pose", "pose every few steps",
                      "death (collision, whiplash or error)"]
    assert [a.get_title().split("\n")[0] for a in fig.axes[:2]] == ["epoch 0", "epoch 7"]
