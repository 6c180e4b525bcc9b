"""CIAO, master and dominance tournaments, on a matrix and on a run whose outcome is known by
construction; the analysis commands on quick runs; the figures' labels."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import coevo
from coevo.analysis.raceplots import ciao_figure, coverage_grid, master_figure, side_scales
from coevo.analysis.tournaments import (
    Rules,
    arms_race,
    ciao,
    dominance_sequence,
    dominates,
    layout_matrix,
    master_tournament,
    read_champions,
    run_champion_encounters,
    score_matrix,
)
from coevo.cli import main
from coevo.coevolution.encounters import layout_score
from coevo.engine.batch import simulate_batch
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments"


def test_ciao_masks_later_opponents_and_master_averages_all():
    m = pd.DataFrame([[0.1, 0.2, 0.3], [0.4, 0.5, 0.6], [0.7, 0.8, 0.9]], index=[0, 1, 2],
                     columns=[0, 1, 2])
    c = ciao(m)
    assert np.isnan(c.loc[0, 1]) and np.isnan(c.loc[0, 2]) and np.isnan(c.loc[1, 2])
    assert c.loc[2, 0] == 0.7 and c.loc[1, 1] == 0.5
    assert master_tournament(m).tolist() == pytest.approx([0.2, 0.5, 0.8])


def test_dominance_needs_to_beat_every_earlier_dominant():
    # rows: champions 0..3 of one side; columns: opponents 0..3
    m = pd.DataFrame([[0.5, 0.5, 0.5, 0.5],
                      [0.9, 0.9, 0.1, 0.1],   # beats 0 on opponents 0..1
                      [0.6, 0.4, 0.2, 0.2],   # beats 0 (0.6 > 0.5) but not 1
                      [0.95, 0.95, 0.9, 0.9]],  # beats everyone
                     index=range(4), columns=range(4))
    assert dominates(m, 1, 0) and not dominates(m, 0, 1)
    assert not dominates(m, 2, 1)
    assert dominance_sequence(m) == [0, 1, 3]


def _fake_run(tmp_path: Path) -> Path:
    """Champions known by construction: critter 0 runs straight up, critter 1 circles at the
    turn limit; layout j is a wall across the arena at y = 15 + 2j, beyond the circle."""
    run = tmp_path / "run"
    ch = run / "champions"
    ch.mkdir(parents=True)
    for e, prog in enumerate(["(turn 0)", "(turn 0.05)", "(turn 0.05)"]):
        (ch / f"critter-epoch{e:04d}.lisp").write_text(f";; critter {e}, epoch {e}\n{prog}\n")
        wall = 15.0 + 2 * e
        (ch / f"layout-epoch{e:04d}.json").write_text(json.dumps({
            "name": f"l{e}", "arena": [0, 0, 40, 40],
            "segments": [[1.0, wall, 39.0, wall]], "starts": [[12.0, 12.0, 0.25],
                                                             [20.0, 12.0, 0.25]]}))
    return run


def test_champion_encounters_on_a_run_known_by_construction(tmp_path):
    run = _fake_run(tmp_path)  # champions only, no configuration: the rules are given
    enc = run_champion_encounters(run, rules=Rules())
    assert (run / "analysis" / "champion_encounters.parquet").is_file()
    m = score_matrix(enc)
    # straight up from y = 12: survives while the centre stays 0.5 short of the wall
    for j in range(3):
        wall = 15.0 + 2 * j
        n = int(np.floor(2 * (wall - 12.0 - 0.5)))  # exactly 0.5 away is not a collision
        assert m.loc[0, j] == pytest.approx(n / 300)
        assert m.loc[1, j] == pytest.approx(0.25)   # the circler survives, penalties 1/2
    race = arms_race(enc)
    assert race["critter_dominance"] == [0, 1]
    assert race["critter_master"].loc[1] == pytest.approx(0.25)
    assert race["layout_matrix"].loc[0, 0] == pytest.approx(1 - m.loc[0, 0])
    # the cache is reused, and recomputed when the champions or the rules change
    assert run_champion_encounters(run, rules=Rules()).equals(enc)
    short = run_champion_encounters(run, rules=Rules(step_limit=3))
    assert short["steps"].max() == 3
    (run / "champions" / "critter-epoch0001.lisp").write_text("(turn 0.01)")
    again = run_champion_encounters(run, rules=Rules())
    assert again.loc[again["critter_epoch"] == 1, "score"].tolist() != \
        enc.loc[enc["critter_epoch"] == 1, "score"].tolist()
    (run / "champions" / "critter-epoch0002.lisp").unlink()
    (run / "champions" / "layout-epoch0002.json").unlink()
    assert sorted(run_champion_encounters(run, rules=Rules())["critter_epoch"].unique()) \
        == [0, 1]


def test_a_layouts_value_is_the_mean_of_its_gains_per_trial():
    """Under reduced virulence the gain is a curve of ``1 - s``: the layout's value of two
    starts scored 0.2 and 0.8 is the mean of the two gains, not the gain of 0.5."""
    enc = pd.DataFrame({"critter_epoch": [0, 0], "layout_epoch": [0, 0], "start": [0, 1],
                        "score": [0.2, 0.8]})
    enc["layout_score"] = layout_score(enc["score"].to_numpy(), 0.5)
    want = (layout_score(0.2, 0.5) + layout_score(0.8, 0.5)) / 2
    assert layout_matrix(enc).loc[0, 0] == pytest.approx(want)
    assert want != pytest.approx(layout_score(0.5, 0.5))


def test_a_runs_meetings_follow_its_own_step_limit_score_and_virulence(tmp_path):
    run = tmp_path / "co"
    assert main(["run", str(EXP / "hosts-parasites-mean.toml"), "--out", str(run),
                 "--set", "critters.pool_size=12", "--set", "layouts.pool_size=4",
                 "--set", "epochs=1", "--set", "step_limit=120", "--set",
                 'score="coverage"', "--set", "virulence=0.75"]) == 0
    enc = run_champion_encounters(run)
    assert Rules.of_run(run) == Rules(120, "coverage", 1.0, 0.75)
    assert enc["steps"].max() <= 120
    critters, layouts = read_champions(run)
    lay = layouts[0]
    res = simulate_batch([critters[0]], [(lay, tuple(map(float, s))) for s in lay.starts],
                         step_limit=120)
    want = np.minimum(1.0, (res.cells[0] - 1) / (120 * 0.5))  # the coverage score
    got = enc[(enc["critter_epoch"] == 0) & (enc["layout_epoch"] == 0)].sort_values("start")
    assert got["score"].to_numpy() == pytest.approx(want)
    assert got["layout_score"].to_numpy() == pytest.approx(layout_score(want, 0.75))


def test_coverage_grid_counts_trails_per_cell():
    t1 = np.array([[0.5, 0.5, 0], [0.7, 0.6, 0], [1.5, 0.5, 0]])
    t2 = np.array([[0.2, 0.2, 0], [5.0, 5.0, 0]])  # the second pose is outside the 2 x 2 arena
    g = coverage_grid([t1, t2], (0, 0, 2, 2))
    assert g.tolist() == [[2, 1], [0, 0]]


def test_figures_carry_their_labels():
    m = pd.DataFrame(np.full((3, 3), 0.5), index=range(3), columns=range(3))
    fig = ciao_figure(ciao(m), ciao(m), "t")
    labels = [(a.get_xlabel(), a.get_ylabel()) for a in fig.axes]
    assert ("layout champion of epoch", "critter champion of epoch") in labels
    assert ("critter champion of epoch", "layout champion of epoch") in labels
    assert any("score" in a.get_ylabel() for a in fig.axes)  # the colour bar
    fig = master_figure({"critter": master_tournament(m), "layout": master_tournament(m)},
                        {"critter": [0], "layout": [0, 2]}, scales=side_scales("paper", 0.75))
    crit, lay = fig.axes[0], fig.axes[1]
    assert lay.get_xlabel() == "epoch"
    # each side on its own axis, named by what its numbers are
    assert "paper score" in crit.get_ylabel() and "reduced virulence 0.75" in lay.get_ylabel()
    assert [t.get_text() for t in crit.get_legend().get_texts()] == [
        "critter champions", "dominant champion"]
    assert [t.get_text() for t in lay.get_legend().get_texts()] == [
        "layout champions", "dominant champion"]


@pytest.fixture(scope="module")
def quick_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("analysis")
    co = tmp / "co"
    assert main(["run", str(EXP / "hosts-parasites-mean.toml"), "--out", str(co),
                 "--set", "critters.pool_size=20", "--set", "layouts.pool_size=5",
                 "--set", "epochs=2"]) == 0
    singles = []
    for agg in ("mean", "min"):
        for seed in (1, 2):
            d = tmp / f"single-{agg}-{seed}"
            assert main(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(d), "--seed",
                         str(seed), "--set", "pool_size=20", "--set", "individuals=60",
                         "--set", "summary_every=20", "--set", f'aggregate="{agg}"']) == 0
            singles.append(d)
    return co, singles


def test_analyze_a_coevolution_run(quick_runs):
    co, _ = quick_runs
    assert main(["analyze", str(co)]) == 0
    a = co / "analysis"
    for name in ("ciao.pdf", "ciao.png", "master.pdf", "master.png", "coverage.png",
                 "heldout.md", "heldout.tex", "heldout.csv", "dominance.csv",
                 "heldout_by_epoch.csv", "ciao_critter.csv"):
        assert (a / name).is_file(), name
    master = pd.read_csv(a / "master.csv")
    assert master["epoch"].tolist() == [0, 1, 2]
    held = pd.read_csv(a / "heldout_by_epoch.csv")
    assert held["epoch"].tolist() == [0, 1, 2] and held["mean"].between(0, 1).all()
    # the benchmark: the best of the last fifth (epoch 2 alone) on validation, on test
    curve = pd.read_csv(a / "bench_validation_by_epoch.csv")
    assert curve["epoch"].tolist() == [0, 1, 2]
    bench = pd.read_csv(a / "bench.csv")
    assert bench["epoch"].tolist() == [2] and bench["generalisation"].between(0, 1).all()
    assert bench["validation"].iloc[0] == pytest.approx(curve["generalisation"].iloc[-1])


def test_analyze_and_evaluate_a_single_pool_run(quick_runs, capsys):
    _, singles = quick_runs
    assert main(["analyze", str(singles[0])]) == 0
    assert (singles[0] / "analysis" / "heldout.csv").is_file()
    bench = pd.read_csv(singles[0] / "analysis" / "bench.csv")
    assert bench["champion"].tolist() == ["best"] and bench["epoch"].isna().all()
    assert not (singles[0] / "analysis" / "ciao.png").exists()
    capsys.readouterr()
    assert main(["evaluate", "(turn 0.05)", "--suite", "heldout"]) == 0
    out = capsys.readouterr().out
    assert "empty-box" in out and "| mean" in out.replace("|  mean", "| mean") or "mean" in out
    assert main(["evaluate", str(singles[0])]) == 0
    assert (singles[0] / "analysis" / "evaluate-heldout.md").is_file()
    assert main(["evaluate", "(turn 0)", "--suite", "nope"]) == 2


def test_compare_groups_runs_by_their_differing_keys(quick_runs, tmp_path):
    _, singles = quick_runs
    out = tmp_path / "cmp"
    assert main(["compare", *map(str, singles), "--out", str(out)]) == 0
    summary = pd.read_csv(out / "best_fitness_summary.csv")
    assert summary["condition"].tolist() == ["aggregate=mean", "aggregate=min"]
    assert summary["n"].tolist() == [2, 2]
    tests = pd.read_csv(out / "best_fitness_tests.csv")
    assert len(tests) == 1 and {"p_holm", "A12"} <= set(tests.columns)
    ends = [read_table(d, "summary")["best_fitness"].iloc[-1] for d in singles[:2]]
    assert summary.loc[0, "median"] == pytest.approx(np.median(ends))
    for name in ("curves.pdf", "curves.png", "end_measures.png", "runs.md"):
        assert (out / name).is_file()


def test_compare_averages_ciao_over_a_conditions_runs(quick_runs, tmp_path):
    co, _ = quick_runs
    out = tmp_path / "cmp-co"
    assert main(["compare", str(co), "--out", str(out)]) == 0
    assert (out / "ciao-all.png").is_file() and (out / "ciao-all.pdf").is_file()
    assert (out / "critter_best_summary.csv").is_file()


def test_animate_writes_a_gif(tmp_path):
    out = tmp_path / "a.gif"
    assert main(["animate", "(turn 0.02)", "--course", "empty-box", "--out", str(out),
                 "--every", "30"]) == 0
    from PIL import Image

    with Image.open(out) as im:
        assert im.n_frames >= 10
    assert main(["animate", "(turn 0.02)", "--out", str(tmp_path / "a.avi")]) == 2


def test_public_plot_functions_take_an_ax():
    from coevo.analysis import plots

    fig, axes = plots.new_figure()
    c = coevo.course("empty-box")
    assert plots.draw_course(axes[0, 0], c.segments, c.arena) is axes[0, 0]


def test_replay_gives_the_fitness_the_run_logged_by_its_own_score(tmp_path, capsys):
    run = tmp_path / "cov"
    assert main(["run", str(EXP / "bilat-pool-1.toml"), "--out", str(run), "--set",
                 "pool_size=12", "--set", "individuals=24", "--set", "summary_every=12",
                 "--set", 'score="coverage"', "--set", "step_limit=150"]) == 0
    capsys.readouterr()
    assert main(["replay", str(run)]) == 0
    out = capsys.readouterr().out
    best = read_table(run, "summary")["best_fitness"].iloc[-1]
    line = next(x for x in out.splitlines() if "fitness over" in x)
    assert "coverage score" in line and float(line.split(":")[1].split()[0]) == \
        pytest.approx(best, abs=1e-9)
