"""The registry of trial scores: the paper's, coverage, and their product."""

from __future__ import annotations

import numpy as np
import pytest

import coevo
from coevo.engine.scores import SCORES, score_of
from coevo.world.course import box_walls

BOX = box_walls(0, 0, 400, 400)


def test_registry_holds_the_named_scores():
    assert set(SCORES.names()) == {"paper", "coverage", "paper_x_coverage"}


def test_paper_score_is_the_trials():
    res = coevo.simulate_batch(["(turn 0.05)", "(turn 0)"], [(BOX, (100, 100, 0))])
    assert np.array_equal(score_of("paper", res), res.score)


def test_coverage_of_a_straight_run_is_one_and_of_a_circler_small():
    res = coevo.simulate_batch(["(turn 0)", "(turn 0.05)"], [(BOX, (50.5, 200.5, 0.0))])
    cov = score_of("coverage", res)
    # straight along +x from the middle of a cell: 300 steps of 0.5 enter 150 new cells
    assert res.cells[0, 0] == 151 and cov[0, 0] == 1.0
    assert res.cells[1, 0] < 20 and cov[1, 0] == pytest.approx((res.cells[1, 0] - 1) / 150)
    prod = score_of("paper_x_coverage", res)
    assert prod[1, 0] == pytest.approx(0.25 * cov[1, 0])
    assert prod[0, 0] == 1.0


def test_coverage_scales_with_the_cell():
    res = coevo.simulate_batch(["(turn 0)"], [(BOX, (50.25, 200.25, 0.0))], cell=0.5)
    assert res.cells[0, 0] == 301 and score_of("coverage", res, 0.5)[0, 0] == 1.0


def test_a_dead_critter_covers_nothing():
    res = coevo.simulate_batch(["(turn 0)"], [(box_walls(0, 0, 1.6, 1.6), (0.8, 0.8, 0.0))])
    assert res.steps[0, 0] == 0 and score_of("coverage", res)[0, 0] == 0.0


@pytest.mark.parametrize("name", ["paper", "coverage", "paper_x_coverage"])
def test_each_score_drives_both_run_kinds(tmp_path, name):
    from pathlib import Path

    from coevo.cli import main
    from coevo.runs.tables import read_table

    exp = Path(__file__).resolve().parents[2] / "coevo" / "experiments"
    a = tmp_path / "a"
    assert main(["run", str(exp / "bilat-pool-1.toml"), "--out", str(a), "--set",
                 "pool_size=20", "--set", "individuals=40", "--set", "summary_every=20",
                 "--set", f'score="{name}"']) == 0
    b = read_table(a, "births")
    res = coevo.simulate_batch(b["program"].tolist()[:5], coevo.course("bilateral").cases[:1])
    assert np.allclose(b["case0_score"].to_numpy()[:5], score_of(name, res)[:, 0])
    c = tmp_path / "c"
    assert main(["run", str(exp / "hosts-parasites-mean.toml"), "--out", str(c), "--set",
                 "critters.pool_size=16", "--set", "layouts.pool_size=5", "--set", "epochs=1",
                 "--set", f'score="{name}"']) == 0
    enc = read_table(c, "encounters")
    assert (enc["cells"] >= 1).all()
    if name == "coverage":
        assert np.allclose(enc["score"], np.minimum(1, (enc["cells"] - 1) / 150))
