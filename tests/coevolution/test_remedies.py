"""The remedies for a disengaged race (docs/coevolution.md, "Keeping the race engaged"): each
changes what it claims, and with every option off the run is the one from before them."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from coevo.cli import main
from coevo.coevolution.config import CoevolveConfig
from coevo.coevolution.sampling import Sampler, shared_sample
from coevo.driver.compose import Coevolution
from coevo.driver.pool import EncounterPool as Side
from coevo.layouts.validity import check_layout
from coevo.pools import AGGREGATORS
from coevo.runs.checkpoint import pack_driver, unpack_driver
from coevo.runs.coevolve import load_coevolve_config
from coevo.runs.config import read_toml
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments"


def config(**kw) -> CoevolveConfig:
    """A tiny run of the shipped experiment, zero-sum with the paper's score unless told
    (the remedies are measured against the race that collapsed)."""
    data = read_toml(EXP / "hosts-parasites-mean.toml")
    data["virulence"], data["score"] = 1.0, "paper"
    data["critters"].update(pool_size=24, batch_size=6)
    data["layouts"].update(pool_size=8, batch_size=2)
    data["epochs"] = 2
    for k, v in kw.items():
        node = data
        *path, last = k.split(".")
        for p in path:
            node = node.setdefault(p, {})
        node[last] = v
    return load_coevolve_config(data, "test")


def run(cfg: CoevolveConfig):
    loop = Coevolution(cfg)
    logs = [loop.step()]
    while not loop.done:
        logs.append(loop.step())
    enc = pd.DataFrame([r for log in logs for r in log.encounters])
    births = pd.DataFrame([r for log in logs for r in log.births])
    return loop, logs, enc, births


def _digest(df: pd.DataFrame, cols: list[str]) -> str:
    return hashlib.sha256(pd.util.hash_pandas_object(df[cols], index=False).values
                          .tobytes()).hexdigest()[:16]


# digests of the tables of two quick runs, written by the code before the remedies existed
# (when zero-sum with the paper's score was the shipped default: the runs pin those)
GOLDEN = {
    "mean": ("c8bd6715534b2b7e", "82547ca1130ed105",
             ["--set", "virulence=1.0", "--set", 'score="paper"']),
    "min": ("4cbea165dcc36684", "21078271823fa497",
            ["--set", "virulence=0.75", "--set", 'score="paper"', "--set",
             'critters.sampling="uniform:0.5,hall_of_fame:0.5"',
             "--set", 'layouts.sampling="tournament"']),
}


@pytest.mark.parametrize("agg", sorted(GOLDEN))
def test_with_every_option_off_the_run_is_the_one_from_before(tmp_path, agg):
    enc_hash, births_hash, extra = GOLDEN[agg]
    out = tmp_path / agg
    assert main(["run", str(EXP / f"hosts-parasites-{agg}.toml"), "--out", str(out),
                 "--set", "epochs=3", "--set", "critters.pool_size=200",
                 "--set", "layouts.pool_size=20", *extra]) == 0
    assert _digest(read_table(out, "encounters"), ["score", "layout_score", "steps"]) \
        == enc_hash
    assert _digest(read_table(out, "births"), ["genome", "fitness", "replaced"]) == births_hash


def test_random_starts_are_the_layouts_own_and_valid():
    cfg = config(**{"layouts.genome.random_starts": 3})
    loop, logs, enc, births = run(cfg)
    genome = cfg.layouts.genome
    lays = loop.sides[1]
    import dataclasses
    for lay in lays.pool.genomes:
        assert lay.starts is not None and lay.starts.shape == (3, 3)
        for pose in lay.starts:
            one = dataclasses.replace(genome, starts=(tuple(pose),), random_starts=0)
            assert check_layout(lay, one) is None
    # every encounter ran from one of its layout's own starts
    own = {i: {tuple(p) for p in g.starts} for i, g in zip(lays.pool.ids, lays.pool.genomes,
                                                             strict=True)}
    last = enc[enc["layout_id"].isin(own)]
    assert len(last) > 0
    for row in last.itertuples():
        assert (row.start_x, row.start_y, row.start_heading) in own[row.layout_id]
    assert len({(r.start_x, r.start_y) for r in enc.itertuples()}) > 10
    # the checkpoint keeps them
    again = Coevolution(cfg)
    again.load(unpack_driver(pack_driver(loop.snapshot())))
    assert all(np.array_equal(a.starts, b.starts) for a, b in
               zip(again.sides[1].pool.genomes, lays.pool.genomes, strict=True))


def test_minimal_criterion_inserts_only_layouts_some_but_not_all_survive():
    cfg = config(**{"layouts.minimal_criterion": True, "epochs": 3})
    loop, logs, enc, births = run(cfg)
    lays = births[(births["pool"] == "layout") & (births["epoch"] > 0)]
    refused = lays[lays["replaced"] == -1]
    kept = lays[lays["replaced"] >= 0]
    assert len(refused) > 0
    newborn = enc[enc["initiator"] == "layout"]
    for ident in refused["id"]:
        lived = (newborn.loc[newborn["layout_id"] == ident, "cause"] == "survived")
        assert lived.all() or not lived.any()
        assert ident not in loop.sides[1].slot_of
    for ident in kept["id"]:
        lived = (newborn.loc[newborn["layout_id"] == ident, "cause"] == "survived")
        assert lived.any() and not lived.all()
    counted = sum(log.rejections["layout"]["minimal_criterion"] for log in logs)
    assert counted == len(refused)


def test_regret_is_the_layouts_aggregate():
    loop, *_ = run(config(**{"layouts.aggregate": "regret"}))
    side = loop.sides[1]
    for slot in range(len(side.pool)):
        v = side.scores(slot)
        assert side.pool.fitness[slot] == pytest.approx(v.mean() - v.min(), abs=1e-15)
    crit = loop.sides[0]  # the critters keep the run's aggregate
    assert crit.pool.fitness[0] == pytest.approx(AGGREGATORS["mean"](crit.scores(0)))


def test_shared_fitness_shares_each_opponent():
    side = Side(species=None, cfg=None, pool=None, sampler=Sampler("uniform", 7),
                aggregate=None)
    # member 0 alone scores against opponent 10; members 0 and 1 share opponent 11
    side.records = [[(10, 0.5), (11, 0.5)], [(11, 0.5)], [(12, 0.0)]]
    got = side.shared_fitness()
    assert got.tolist() == pytest.approx([(1.0 + 0.5) / 2, 0.5, 0.0])


def test_fitness_sharing_selects_on_shared_fitness(monkeypatch):
    cfg = config(**{"critters.fitness_sharing": True})
    seen = []
    from coevo.critters.species import CritterSpecies

    original = CritterSpecies.breed

    def spy(self, rng, pool, n, fitness=None):
        seen.append((fitness.copy(), pool.fitness.copy()))
        return original(self, rng, pool, n, fitness)

    monkeypatch.setattr(CritterSpecies, "breed", spy)
    loop, *_ = run(cfg)
    assert seen and all(not np.array_equal(f, p) for f, p in seen)
    _, _, enc_off, _ = run(config())
    _, _, enc_on, _ = run(cfg)
    assert not enc_on["score"].equals(enc_off["score"])


@pytest.mark.parametrize("how", ["batch_opponents", "shared"])
def test_a_batch_shares_its_opponents(how):
    kw = {"critters.batch_opponents": True} if how == "batch_opponents" else \
        {"critters.sampling": "shared"}
    cfg = config(**kw)
    loop, logs, enc, births = run(cfg)
    crit = enc[(enc["initiator"] == "critter")]
    batch = cfg.critters.batch_size
    for _, g in crit.groupby(crit["critter_id"] // batch - 0):
        sets = [frozenset(x["layout_id"]) for _, x in g.groupby("critter_id")]
        assert len(set(sets)) == 1
    # without the option, newborns of a batch meet different layouts
    _, _, enc_off, _ = run(config())
    off = enc_off[enc_off["initiator"] == "critter"]
    sets = {frozenset(x["layout_id"]) for _, x in off.groupby("critter_id")}
    assert len(sets) > 1


def test_shared_sample_covers_the_members_opponents_defeat():
    rng = np.random.default_rng(0)
    # opponent 0 defeated members 1, 2, 3; opponent 1 member 1 only; opponent 2 members 2
    # and 3: after 0 is taken, a victory over 1 is worth 1/2 and over 2 or 3 1/2 each
    defeated = [{1, 2, 3}, {1}, {2, 3}, set()]
    assert shared_sample(rng, defeated, {1, 2, 3}, 2) == [0, 2]
    # a member few opponents defeat weighs more: 4 is defeated only by opponent 3
    defeated = [{1, 2}, {1, 2}, {1}, {4}]
    assert shared_sample(rng, defeated, {1, 2, 4}, 2)[1] == 3
    # dead members do not count
    assert shared_sample(rng, [{1, 2, 3}, {9}], {9}, 1) == [1]


def test_shared_sampling_picks_opponents_that_won():
    cfg = config(**{"critters.sampling": "shared"})
    loop, logs, enc, births = run(cfg)
    crit = enc[(enc["initiator"] == "critter")]
    uniform = run(config())[2]
    uni = uniform[uniform["initiator"] == "critter"]
    # the shared sample is made of opponents that defeat critters: harder than uniform
    assert crit["score"].mean() < uni["score"].mean()
