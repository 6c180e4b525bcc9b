"""One test per registry: every registered entry run through the public API, and checked
against what its name means (an entry added without a meaning here fails)."""

from __future__ import annotations

import statistics
from pathlib import Path

import numpy as np
import pytest

import coevo
from coevo.cli import main
from coevo.coevolution.config import CoevolveConfig
from coevo.coevolution.sampling import SAMPLING
from coevo.critters.species import CritterSpecies  # noqa: F401  (registers "critter")
from coevo.layouts.species import LayoutSpecies  # noqa: F401  (registers "layout")
from coevo.pools import AGGREGATORS, REPLACEMENT, SELECTION, SPECIES, Pool
from coevo.runs.kinds import RUN_KINDS, run_kind
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[1]
EXP = ROOT / "coevo" / "experiments"

AGGREGATE_MEANING = {"mean": statistics.fmean, "min": min, "max": max,
                     "median": statistics.median,
                     "regret": lambda x: statistics.fmean(x) - min(x)}


@pytest.mark.parametrize("name", AGGREGATORS.names())
def test_aggregators_mean_what_they_say(name):
    assert set(AGGREGATORS.names()) == set(AGGREGATE_MEANING)
    rng = np.random.default_rng(3)
    for n in (1, 2, 5, 8):
        x = rng.random(n)
        assert AGGREGATORS[name](x) == pytest.approx(AGGREGATE_MEANING[name](x.tolist()),
                                                     rel=0, abs=1e-15)
    assert AGGREGATORS[name](np.array([[0.1, 0.9], [0.5, 0.5]])).shape == (2,)


def _draws(rng_seed: int, n: int, size: int) -> np.ndarray:
    return np.random.default_rng(rng_seed).integers(n, size=size)


SELECTION_MEANING = {
    "tournament": lambda f, seed, size: int(max(_draws(seed, len(f), size),
                                                key=lambda i: (f[i], -list(
                                                    _draws(seed, len(f), size)).index(i)))),
    "random": lambda f, seed, size: int(np.random.default_rng(seed).integers(len(f))),
}
REPLACEMENT_MEANING = {
    "inverse_tournament": lambda f, seed, size: int(min(
        _draws(seed, len(f), size), key=lambda i: (f[i], list(_draws(seed, len(f),
                                                                      size)).index(i)))),
    "worst": lambda f, seed, size: int(np.flatnonzero(f == f.min())[0]),
    "random": lambda f, seed, size: int(np.random.default_rng(seed).integers(len(f))),
}


@pytest.mark.parametrize("registry, meaning", [(SELECTION, SELECTION_MEANING),
                                               (REPLACEMENT, REPLACEMENT_MEANING)],
                         ids=["selection", "replacement"])
def test_selection_and_replacement_rules_mean_what_they_say(registry, meaning):
    assert set(registry.names()) == set(meaning)
    f = np.random.default_rng(0).random(30).round(1)  # ties on purpose
    for name in registry.names():
        for seed in range(40):
            got = registry[name](np.random.default_rng(seed), f, 7)
            assert got == meaning[name](f, seed, 7), (name, seed)


@pytest.mark.parametrize("name", SELECTION.names())
def test_each_selection_rule_drives_a_run(tmp_path, name):
    out = tmp_path / name
    assert main(["run", str(EXP / "bilat-pool-1.toml"), "--out", str(out),
                 "--set", "pool_size=20", "--set", "individuals=40", "--set",
                 f'selection="{name}"', "--set", "summary_every=20"]) == 0
    assert len(read_table(out, "births")) == 40


@pytest.mark.parametrize("name", SAMPLING.names())
def test_each_sampling_rule_drives_a_coevolution(tmp_path, name):
    out = tmp_path / name
    assert main(["run", str(EXP / "hosts-parasites-mean.toml"), "--out", str(out),
                 "--set", "critters.pool_size=16", "--set", "layouts.pool_size=5",
                 "--set", "epochs=2", "--set", f'critters.sampling="{name}"',
                 "--set", f'layouts.sampling="{name}"']) == 0
    enc = read_table(out, "encounters")
    births = read_table(out, "births")
    later = enc[enc["epoch"] == 2]
    # every opponent met is an individual that was born
    for col, pool in (("critter_id", "critter"), ("layout_id", "layout")):
        assert set(later[col]) <= set(births.loc[births["pool"] == pool, "id"])
    if name == "hall_of_fame":
        champions = set(read_table(out, "epochs").query("pool == 'layout'")["champion_id"])
        met = later.loc[later["initiator"] == "critter", "layout_id"]
        assert set(met) <= champions


@pytest.mark.parametrize("name", ["evolve", "coevolve", "evolve:map_elites"])
def test_each_run_kind_runs_resumes_and_replays(tmp_path, name, capsys):
    assert RUN_KINDS.names() == [] or set(RUN_KINDS.names()) == {"evolve", "coevolve"}
    name, _, pool = name.partition(":")  # a single-pool run's pool writes its archive too
    exp = {"evolve": ["bilat-repeat-1.toml", "--set", "pool_size=20", "--set",
                      "individuals=40", "--set", "summary_every=20"],
           "coevolve": ["hosts-parasites-min.toml", "--set", "critters.pool_size=16",
                        "--set", "layouts.pool_size=5", "--set", "epochs=1"]}[name]
    if pool:
        exp += ["--set", f"pool={pool}"]
    out = tmp_path / name
    assert main(["run", str(EXP / exp[0]), "--out", str(out), *exp[1:]]) == 0
    kind = run_kind(name)
    for t in kind.tables:
        if t.startswith("archive") and not pool:  # the archive of a novelty or MAP-Elites pool
            assert not (out / f"{t}.parquet").exists()
            continue
        assert len(read_table(out, t)) > 0
    assert main(["resume", str(out)]) == 0  # complete: nothing to do
    capsys.readouterr()
    assert main(["replay", str(out)]) == 0
    assert "fitness over" in capsys.readouterr().out


def _species_cases():
    cfg = CoevolveConfig()
    return {"critter": SPECIES["critter"](cfg.critters),
            "layout": SPECIES["layout"](cfg.layouts, cfg.layouts.genome)}


@pytest.mark.parametrize("name", ["critter", "layout"])
def test_each_species_keeps_the_contract(name, tmp_path):
    cases = _species_cases()
    assert set(SPECIES.names()) == set(cases)
    sp = cases[name]
    assert sp.name == name and isinstance(sp, coevo.pools.Species)
    rng = np.random.default_rng(11)
    genomes, _ = sp.initial(rng, 12)
    keys = [sp.key(g) for g in genomes]
    assert len(set(keys)) == 12
    pool = Pool(key=sp.key)
    for i, g in enumerate(genomes):
        pool.add(g, i, float(i) / 12)
    kids, parents, rejections = sp.breed(rng, pool, 5)
    assert len(kids) == 5 and parents.shape == (5, 2)
    assert set(parents.ravel()) <= set(range(12))
    kid_keys = {sp.key(k) for k in kids}
    assert len(kid_keys) == 5 and not kid_keys & set(keys)
    assert all(v > 0 for v in rejections.values())
    for g in genomes + kids:
        assert sp.key(sp.decode(sp.encode(g))) == sp.key(g)
        assert set(sp.describe(g)) == {"genome", "size", "material"}
    assert set(sp.stats(genomes)) == {"mean_size", "mean_material"}
    suffix, text = sp.champion_file(genomes[0], 0, 3, "x")
    path = tmp_path / f"champion.{suffix}"
    path.write_text(text)
    if suffix == "lisp":
        from coevo.runs.replay import read_program
        assert read_program(path).text == sp.key(genomes[0])
    else:
        back = coevo.course(path)
        assert len(back.segments) == len(genomes[0].segments) + 4
