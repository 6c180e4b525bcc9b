"""The generalists study's measures read every arm alike: checkpoints with the critter
trials spent, the champion among the last fifth on validation, the cost."""

from __future__ import annotations

import pandas as pd
import pytest

from coevo.bench.generalists import champion, checkpoints, cost
from coevo.cli import main
from coevo.runs.tables import read_table


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("gen")
    assert main(["run", "gen-randomised", "--out", str(d / "rand"), "--set", "pool_size=40",
                 "--set", "individuals=240", "--set", "summary_every=50",
                 "--set", "train.bank=4", "--set", "train.k=2"]) == 0
    assert main(["run", "gen-curriculum-band", "--out", str(d / "band"), "--set", "epochs=2",
                 "--set", "critters.pool_size=30", "--set", "critters.batch_size=10",
                 "--set", "layouts.pool_size=6", "--set", "layouts.batch_size=2"]) == 0
    return d


def test_single_pool_checkpoints_are_the_summary_rows_at_their_trials(runs):
    cp = checkpoints(runs / "rand")
    summ = read_table(runs / "rand", "summary")
    assert cp["program"].tolist() == summ["best_program"].tolist()
    assert cp["critter_trials"].tolist() == (summ["individuals"] * 2).tolist()
    assert cost(runs / "rand")["critter_trials"] == 480


def test_coevolution_checkpoints_are_the_epochs_champions(runs):
    cp = checkpoints(runs / "band")
    assert cp["epoch"].tolist() == [0, 1, 2]
    enc = read_table(runs / "band", "encounters")
    per_epoch = enc.groupby("epoch").size().cumsum().tolist()
    assert cp["critter_trials"].tolist() == per_epoch  # every encounter is a critter trial
    assert cost(runs / "band")["critter_trials"] == len(enc)


def test_the_champion_is_the_best_of_the_last_fifth_the_later_on_ties():
    curve = pd.DataFrame({"epoch": range(10), "generalisation":
                          [0.9, 0.1, 0.2, 0.3, 0.1, 0.2, 0.1, 0.2, 0.5, 0.5]})
    assert champion(curve)["epoch"] == 9  # last 2 of 10; the early 0.9 is not a candidate
    curve.loc[8, "generalisation"] = 0.6
    assert champion(curve)["epoch"] == 8
    assert champion(curve.iloc[:3])["epoch"] == 2  # at least one candidate: the last


def test_final_pool_gives_the_fittest_of_the_last_checkpoint(runs):
    from coevo.bench.generalists import final_pool
    from coevo.runs.folder import RunFolder
    from coevo.runs.io import read_json

    top = final_pool(runs / "rand", 5)
    gp = read_json(RunFolder(runs / "rand").checkpoint)["gp"]
    best = max(range(len(gp["fitness"])), key=lambda i: (gp["fitness"][i], -i))
    assert len(top) == 5 and top[0] == gp["programs"][best]
    race = final_pool(runs / "band", 3)
    assert len(race) == 3 and all(isinstance(p, str) and p for p in race)
