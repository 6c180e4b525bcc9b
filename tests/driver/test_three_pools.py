"""A run of three pools, written as configuration only: critters against two layout pools
that differ in their replacement rule (``inverse_tournament`` and ``worst``)."""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pytest

from coevo.cli import main
from coevo.driver.compose import Coevolution
from coevo.driver.driver import EpochLog
from coevo.pools.contract import AskTellPool
from coevo.runs.checkpoint import pack_driver, unpack_driver
from coevo.runs.coevolve import load_coevolve_config
from coevo.runs.config import ConfigError, dump_toml, parse_toml, to_dict
from coevo.runs.tables import read_table

THREE = """
experiment = "three-pools"
kind = "coevolve"
seed = 3
epochs = 2
encounters = 2
step_limit = 60

[critters]
pool_size = 16
batch_size = 4

[critters.generator]
max_size = 20

[layouts]
pool_size = 6
batch_size = 2
replacement = "inverse_tournament"
replacement_size = 3

[layouts.genome]
arena = [0.0, 0.0, 40.0, 40.0]
starts = [[20.0, 4.0, 0.25]]
max_segments = 4

[pools.hard]
species = "layout"
pool_size = 5
batch_size = 1
replacement = "worst"

[pools.hard.genome]
arena = [0.0, 0.0, 40.0, 40.0]
starts = [[20.0, 4.0, 0.25]]
max_segments = 6
"""


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    path = tmp_path_factory.mktemp("three") / "three.toml"
    path.write_text(THREE)
    out = path.parent / "run"
    assert main(["run", str(path), "--out", str(out)]) == 0
    return out


def test_the_tables_name_three_pools(run_dir):
    births, epochs = read_table(run_dir, "births"), read_table(run_dir, "epochs")
    assert list(dict.fromkeys(births["pool"])) == ["critter", "layout", "hard"]
    assert sorted(set(epochs["pool"])) == ["critter", "hard", "layout"]
    assert (epochs.groupby("pool")["epoch"].max() == 2).all()
    # each pool breeds its own births per epoch (its pool size), in batches of its own
    per = births[births["epoch"] > 0].groupby(["pool", "epoch"]).size()
    assert per.loc["critter"].tolist() == [16, 16]
    assert per.loc["layout"].tolist() == [6, 6] and per.loc["hard"].tolist() == [5, 5]
    # a critter newborn meets two layouts of each layout pool; a layout newborn two critters
    born = births[births["epoch"] > 0]
    assert (born.loc[born["pool"] == "critter", "encounters"] == 4).all()
    assert (born.loc[born["pool"] != "critter", "encounters"] == 2).all()


def test_each_layout_pool_meets_critters(run_dir):
    enc = read_table(run_dir, "encounters")
    births = read_table(run_dir, "births")
    assert set(enc["critter_pool"]) == {"critter"}
    assert set(enc["layout_pool"]) == {"layout", "hard"}
    for pool in ("layout", "hard"):
        mine = enc[enc["layout_pool"] == pool]
        ids = set(births.loc[births["pool"] == pool, "id"])
        # every layout of the pool met critters, and only its own ids are named
        assert set(mine["layout_id"]) == ids
        assert set(mine["critter_id"]) <= set(births.loc[births["pool"] == "critter", "id"])
    for pool, size in (("layout", 6), ("hard", 5)):
        newborn = enc[(enc["initiator"] == pool)]
        assert len(newborn) == 2 * 2 * size  # 2 epochs, 2 critters per newborn
        assert set(newborn["layout_pool"]) == {pool}
    # a critter newborn's encounters go to both layout pools
    crit = enc[enc["initiator"] == "critter"]
    assert (crit.groupby("layout_pool").size() == 2 * 16 * 2).all()


def test_the_worst_replacement_replaces_the_worst():
    """The ``hard`` pool's rule is ``worst``: its newborn takes the slot of the member of
    lowest fitness at its insertion."""
    cfg = load_coevolve_config(parse_toml(THREE.encode(), "three"), "three")
    run = Coevolution(cfg)
    run.step()
    hard = run.pool("hard")
    log = EpochLog(epoch=1)
    log.rejections["hard"] = Counter()
    for _ in range(4):
        before = dict(zip(hard.pool.ids, hard.pool.fitness.tolist(), strict=True))
        run.batch(log, hard, 1)
        gone = int(log.births.columns()["replaced"][-1])
        # the critters' credit lands before the insertion; the newborn's batch credits
        # only critters, so the layouts' fitness read is the one before the batch
        assert before[gone] == min(before.values())


def test_three_pools_resume_exactly():
    cfg = load_coevolve_config(parse_toml(THREE.encode(), "three"), "three")
    straight = Coevolution(cfg)
    while not straight.done:
        straight.step()
    half = Coevolution(cfg)
    half.step()
    half.step()
    state = json.loads(json.dumps(pack_driver(half.snapshot())))
    again = Coevolution(cfg)
    again.load(unpack_driver(state))
    while not again.done:
        again.step()
    assert all(isinstance(p, AskTellPool) for p in again.pools)
    for a, b in zip(straight.pools, again.pools, strict=True):
        assert a.name == b.name and a.pool.ids == b.pool.ids
        assert np.array_equal(a.pool.fitness, b.pool.fitness)
        assert a.records == b.records


def test_record_keys_keep_two_layout_pools_apart():
    """A critter's record names its opponents by key ``id * 2 + j`` (``j``: the layout
    pool, 0 or 1), so the layout 0 of each pool stays two opponents."""
    cfg = load_coevolve_config(parse_toml(THREE.encode(), "three"), "three")
    run = Coevolution(cfg)
    run.step()
    crit = run.pool("critter")
    keys = {o for rec in crit.records for o, _ in rec}
    assert {k % 2 for k in keys} == {0, 1}
    assert max(k // 2 for k in keys if k % 2 == 1) < 5  # ids of the 5 hard layouts


def test_a_bad_pool_table_names_its_key(tmp_path):
    bad = THREE.replace('species = "layout"', 'species = "plant"')
    with pytest.raises(ConfigError, match=r"three: pools\.hard: species"):
        load_coevolve_config(parse_toml(bad.encode(), "three"), "three")
    bad = THREE.replace("pool_size = 5", "pool_size = -5")
    with pytest.raises(ConfigError, match=r"pools\.hard"):
        load_coevolve_config(parse_toml(bad.encode(), "three"), "three")


def test_the_written_config_reads_back_the_same(run_dir):
    """``config.toml`` (what a resume reads) holds the third pool, its species included."""
    cfg = load_coevolve_config(parse_toml(THREE.encode(), "three"), "three")
    again = load_coevolve_config(parse_toml((run_dir / "config.toml").read_bytes(), "c"), "c")
    assert again == cfg and again.pools["hard"].species == "layout"
    assert dump_toml(to_dict(again)) == (run_dir / "config.toml").read_text()
