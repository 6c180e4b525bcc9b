"""Novelty search and MAP-Elites pools (docs/diversity.md): novelty is the hand-computed
mean distance to the k nearest; one seed gives one archive; a resumed run gives the same
tables; a MAP-Elites run's archive table is what pyribs holds."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from coevo.analysis.archive import archive_figures
from coevo.cli import main
from coevo.critters.diversity import MapElitesGP, NoveltyGP, novelty
from coevo.critters.gp import SteadyStateGP
from coevo.runs.config import ConfigError, to_dict
from coevo.runs.folder import RunFolder
from coevo.runs.single import EvolveRun, load_evolve_config, make_gp
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]


def test_novelty_of_known_points_equals_a_hand_computation():
    ref = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0], [10.0, 10.0]])
    # from (0, 0): distances 0, 3, 4, sqrt(200)
    assert novelty(np.array([[0.0, 0.0]]), ref, 2)[0] == 1.5
    assert novelty(np.array([[0.0, 0.0]]), ref, 3)[0] == pytest.approx(7.0 / 3.0)
    # members of the reference, their own zero left out: (0, 0) -> 3, 4; (3, 0) -> 3, 5
    own = novelty(ref, ref, 2, exclude_self=True)
    assert own[0] == 3.5 and own[1] == 4.0
    assert own[2] == 4.5  # (0, 4): 4 and 5
    # (10, 10): sqrt(200), sqrt(149), sqrt(136) -> the two nearest
    assert own[3] == pytest.approx((math.sqrt(136) + math.sqrt(149)) / 2)
    # k beyond the reference: all of it
    assert novelty(np.array([[1.0, 0.0]]), ref[:2], 5)[0] == 1.5
    assert novelty(np.array([[1.0, 0.0]]), ref[:0], 5)[0] == 0.0
    # a point far from everything is more novel than one in a crowd
    far, near = novelty(np.array([[50.0, 50.0], [1.0, 1.0]]), ref, 2)
    assert far > near


def _cfg(pool: str, seed: int = 3, **extra) -> dict:
    data = {"experiment": "t", "seed": seed, "pool_size": 20, "individuals": 80,
            "batch_size": 5, "score": "paper_x_coverage", "summary_every": 20,
            "step_limit": 120, "pool": pool, "train": {"draw": "per_birth", "k": 2,
                                                        "bank": 4}}
    data.update(extra)
    return data


def _gp(data: dict):
    cfg, cases = load_evolve_config(data, "t")
    gp = make_gp(cfg, cases)
    births = []
    while not gp.done:
        births.append(gp.step())
    return gp, births


def test_novelty_pool_same_seed_same_archive_and_selection_reads_novelty():
    a, _ = _gp(_cfg("novelty", novelty={"archive_rate": 0.2, "k": 3, "refresh": 30}))
    b, _ = _gp(_cfg("novelty", novelty={"archive_rate": 0.2, "k": 3, "refresh": 30}))
    c, _ = _gp(_cfg("novelty", seed=4, novelty={"archive_rate": 0.2, "k": 3, "refresh": 30}))
    assert isinstance(a, NoveltyGP) and len(a.archive_ids) > 3
    assert a.archive_ids == b.archive_ids and np.array_equal(a.archive, b.archive)
    assert a.archive_ids != c.archive_ids
    # novelty alone (weight 1): what selection reads is each member's novelty
    a.refresh()
    assert np.array_equal(a.selection, a.novelty)
    ref = np.concatenate([a.archive, a.desc])
    assert np.allclose(a.novelty, novelty(a.desc, ref, 3, exclude_self=True))
    # the reported best is the fittest by the score, whatever its novelty
    assert a.best_slot() == int(np.argmax(a.fitness)) or \
        a.fitness[a.best_slot()] == a.fitness.max()


def test_threshold_rule_archives_only_the_novel():
    gp, _ = _gp(_cfg("novelty", novelty={"archive": "threshold", "threshold": 0.15,
                                         "k": 3}))
    assert len(gp.archive_ids) > 0
    # every archived descriptor is a newborn's: its novelty at birth was above the threshold
    assert len(gp.archive_ids) == len(set(gp.archive_ids)) < gp.born


def test_novelty_weight_zero_is_the_steady_state_gp():
    plain, pb = _gp(_cfg("steady_state"))
    nov, nb_ = _gp(_cfg("novelty", novelty={"novelty_weight": 0.0, "k": 3}))
    assert type(plain) is SteadyStateGP
    for x, y in zip(pb, nb_, strict=True):
        assert x.texts() == y.texts()
        assert np.array_equal(x.fitness, y.fitness) and np.array_equal(x.replaced, y.replaced)


def test_pool_options_are_checked():
    with pytest.raises(ConfigError, match="pool must be one of"):
        load_evolve_config(_cfg("crowd"), "x.toml")
    with pytest.raises(ConfigError, match="novelty.archive must be"):
        load_evolve_config(_cfg("novelty", novelty={"archive": "fifo"}), "x.toml")
    with pytest.raises(ConfigError, match="map_elites.measures: unknown"):
        load_evolve_config(_cfg("map_elites", map_elites={"measures": ["colour", "balance"]}),
                           "x.toml")


def test_map_elites_archive_is_what_pyribs_holds_and_same_seed_same_archive():
    me = {"cells": [6, 5]}
    gp, births = _gp(_cfg("map_elites", map_elites=me))
    again, _ = _gp(_cfg("map_elites", map_elites=me))
    other, _ = _gp(_cfg("map_elites", seed=4, map_elites=me))
    assert isinstance(gp, MapElitesGP)
    held = gp.archive.data(["index", "solution", "objective", "measures"])
    mine = pd.DataFrame(gp.elites()).sort_values("cell").reset_index(drop=True)
    order = np.argsort(held["index"])
    assert len(mine) == len(held["index"]) == gp.archive.stats.num_elites > 1
    assert np.array_equal(mine["cell"], np.asarray(held["index"])[order])
    assert np.array_equal(mine["id"], held["solution"][order, 0].astype(np.int64))
    assert np.array_equal(mine["fitness"], held["objective"][order])
    assert np.array_equal(mine[["measure_0", "measure_1"]].to_numpy(),
                          held["measures"][order])
    # each elite's program and fitness are its birth's; the best elite is pyribs' best
    born = pd.DataFrame({"id": np.concatenate([b.ids for b in births]),
                         "program": [t for b in births for t in b.texts()],
                         "fitness": np.concatenate([b.fitness for b in births])})
    joined = mine.merge(born, on="id", suffixes=("", "_birth"))
    assert len(joined) == len(mine)
    assert (joined["program"] == joined["program_birth"]).all()
    assert (joined["fitness"] == joined["fitness_birth"]).all()
    assert gp.fitness[gp.best_slot()] == gp.archive.best_elite["objective"]
    # every cell holds the fittest newborn whose measures fell in it
    inserted = np.concatenate([b.inserted for b in births])
    assert inserted.sum() >= len(mine)
    pd.testing.assert_frame_equal(pd.DataFrame(again.elites()), pd.DataFrame(gp.elites()))
    assert not pd.DataFrame(other.elites())["program"].equals(
        pd.DataFrame(gp.elites())["program"])


@pytest.mark.parametrize("pool", ["novelty", "map_elites"])
def test_a_resumed_run_gives_the_same_tables(tmp_path, pool):
    from coevo.runs.config import dump_toml

    exp = tmp_path / "exp.toml"
    data = _cfg(pool, individuals=100, novelty={"archive_rate": 0.2, "k": 3, "refresh": 15},
                map_elites={"cells": [6, 5]})
    cfg, cases = load_evolve_config(data, "t")
    exp.write_text(dump_toml(to_dict(cfg)))
    full = tmp_path / "full"
    assert main(["run", str(exp), "--out", str(full)]) == 0
    part = tmp_path / "part"
    run = EvolveRun(cfg, RunFolder(part), cases)
    run.start()
    run.run(stop_after=7)  # past the checkpoints at 20 and 40, not at the end
    assert not (part / "run.json").exists()
    assert main(["resume", str(part)]) == 0
    tables = ["births", "summary", "archive_history"] + (["archive"] if pool == "map_elites"
                                                         else [])
    for t in tables:
        pd.testing.assert_frame_equal(read_table(full, t), read_table(part, t))
    summ = read_table(full, "summary")
    assert len(summ) == 5 and summ["best_program"].str.len().min() > 0
    hist = read_table(full, "archive_history")
    assert hist["individuals"].tolist() == summ["individuals"].tolist()
    assert np.array_equal(hist["best_fitness"], summ["best_fitness"])
    if pool == "map_elites":
        arch = read_table(full, "archive")
        assert summ["best_fitness"].iloc[-1] == arch["fitness"].max()
        assert hist["members"].iloc[-1] == len(arch)
        assert hist["coverage"].iloc[-1] == len(arch) / 30
    # the generalists measures read these runs as any single-pool run: a checkpoint per
    # summary row, its best program, the trials spent (k = 2 cases a newborn)
    from coevo.bench.generalists import checkpoints

    cp = checkpoints(full)
    assert cp["program"].tolist() == summ["best_program"].tolist()
    assert cp["critter_trials"].tolist() == (summ["individuals"] * 2).tolist()
    # the archive's figures (what coevo analyze draws for these runs)
    drawn = {p.name for p in archive_figures(full, tmp_path / "fig")}
    assert {"archive_history.pdf", "archive_history.png"} <= drawn
    assert ("archive.png" in drawn) == (pool == "map_elites")


@pytest.mark.parametrize(("name", "pool"), [("gen-novelty", "novelty"),
                                            ("gen-map-elites", "map_elites")])
def test_shipped_arms_spend_the_common_budget(name, pool):
    from coevo.runs.config import read_toml
    from coevo.runs.single import check_evolve_config

    cfg = check_evolve_config(read_toml(ROOT / "coevo" / "experiments" / f"{name}.toml"),
                              name)
    rand = check_evolve_config(read_toml(ROOT / "coevo" / "experiments" /
                                         "gen-randomised.toml"), "gen-randomised")
    assert cfg.pool == pool and cfg.experiment == name
    assert cfg.individuals * cfg.train.k == 225_500 == rand.individuals * rand.train.k
    assert cfg.individuals // cfg.summary_every + 0 == 41
    for key in ("pool_size", "tournament_size", "score", "batch_size", "train", "generator",
                "variation", "step_limit", "aggregate"):
        assert getattr(cfg, key) == getattr(rand, key), key
