"""The generalists study's arms do what they claim (docs/generalists.md): the train bank
draws from train seeds only; randomised training draws fresh cases per newborn, fixed-many a
fixed set; a band admits only layouts inside it; a replay buffer replays at its rate."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from coevo.bench.bank import bank_plan, bank_seeds
from coevo.bench.splits import COMPOSITION, SPLIT_SEEDS, TRAIN_BASE, split_plan
from coevo.coevolution.sampling import SAMPLING, Sampler
from coevo.critters.gp import SteadyStateGP
from coevo.engine.prepared import PreparedCases
from coevo.lang.program import parse
from coevo.runs.config import ConfigError
from coevo.runs.single import case_stream, load_evolve_config, resolve_cases
from coevo.world.course import course
from tests.coevolution.test_remedies import config, run


def test_bank_draws_train_seeds_only_in_the_test_splits_mix():
    plan = bank_plan(192)
    assert len(set(plan)) == 192
    for fam, n in COMPOSITION.items():  # three copies of the published mix
        assert sum(f == fam for f, _ in plan) == 3 * n
    published = {s for split in SPLIT_SEEDS for _, s in split_plan(split)}
    seeds = bank_seeds(192)
    assert min(seeds) >= TRAIN_BASE and not published & set(seeds)
    assert bank_plan(64) == plan[:64]  # a smaller bank is a prefix


def test_prepared_cases_run_each_program_on_its_own_drawn_cases():
    c = course("bilateral")
    cases = [(c.segments, (12.0, 0.984, 0.25)), (c.segments, (11.75, 0.984, 0.25)),
             (course("open-40").segments, (20.0, 4.0, 0.25))]
    prep = PreparedCases(cases, 300)
    progs = [parse("(turn 0.05)"), parse("(turn (look-for-obstacle 0.3))"),
             parse("(turn (* 0.1 (look-for-obstacle 0.5)))")]
    full_res, full = prep.run(progs)
    drawn = np.array([[2, 0], [1, 1], [0, 2]])
    res, score = prep.run(progs, cases=drawn)
    assert score.shape == (3, 2)
    for p in range(3):
        for j in range(2):
            assert score[p, j] == full[p, drawn[p, j]]
            assert res.steps[p, j] == full_res.steps[p, drawn[p, j]]
    with pytest.raises(ValueError, match="case indices"):
        prep.run(progs, cases=np.array([[3], [0], [0]]))


def _evolve(draw: str, seed: int = 3, k: int = 2, bank: int = 4) -> dict:
    return {"experiment": "t", "seed": seed, "pool_size": 12, "individuals": 30,
            "batch_size": 6, "score": "paper_x_coverage",
            "train": {"draw": draw, "k": k, "bank": bank}}


def test_randomised_draws_fresh_cases_for_every_newborn_from_the_bank():
    cfg, cases = load_evolve_config(_evolve("per_birth"), "t")
    assert len(cases) == 12  # every case of a 4-course bank: 3 starts each
    gp = SteadyStateGP(cfg, [(c.segments, s) for c, s in cases], cfg.seed, draw=2,
                       draw_rng=case_stream(cfg.seed))
    seen = []
    while not gp.done:
        b = gp.step()
        assert b.case_score.shape == (len(b), 2)
        seen.append(gp.last_drawn)
    drawn = np.concatenate(seen)
    assert len(drawn) == 30 and drawn.min() >= 0 and drawn.max() < 12
    assert len({tuple(r) for r in drawn.tolist()}) > 10  # newborns meet different cases
    # the draws are the case stream's: the same seed draws the same, another does not
    again = case_stream(cfg.seed).integers(12, size=(12, 2))
    assert np.array_equal(again, seen[0])


def test_fixed_many_draws_one_fixed_set_per_seed():
    cfg, cases = load_evolve_config(_evolve("per_run", k=3), "t")
    cfg2, cases2 = load_evolve_config(_evolve("per_run", k=3), "t")
    assert [s for _, s in cases] == [s for _, s in cases2] and len(cases) == 3
    names = {c.name for c, _ in cases}
    assert all(int(n.rsplit("-", 1)[1]) >= TRAIN_BASE for n in names)
    other = resolve_cases(load_evolve_config(_evolve("per_run", seed=4, k=3), "t")[0], "t")
    assert [(c.name, s) for c, s in other] != [(c.name, s) for c, s in cases]


def test_train_options_are_checked():
    with pytest.raises(ConfigError, match="train.draw"):
        load_evolve_config(_evolve("sometimes"), "x.toml")
    with pytest.raises(ConfigError, match="x.toml: train.source"):
        load_evolve_config({**_evolve("per_birth"), "train": {"draw": "per_birth",
                                                              "source": "no.such:bank"}},
                           "x.toml")
    with pytest.raises(ConfigError, match="train.k"):
        load_evolve_config({**_evolve("per_run"), "train": {"draw": "per_run", "k": 0}},
                           "x.toml")


@pytest.mark.parametrize("band", [(0.2, 0.6), (0.0, 0.2)])
def test_a_band_admits_only_layouts_inside_it(band):
    cfg = config(**{"layouts.band": list(band), "epochs": 3})
    loop, logs, enc, births = run(cfg)
    lays = births[(births["pool"] == "layout") & (births["epoch"] > 0)]
    newborn = enc[enc["initiator"] == "layout"]
    share = newborn.assign(lived=newborn["cause"] == "survived") \
        .groupby("layout_id")["lived"].mean()
    inside = (share >= band[0]) & (share <= band[1])
    kept = lays["replaced"] >= 0
    assert kept.any() and (~kept).any()
    assert np.array_equal(kept.to_numpy(), inside.loc[lays["id"]].to_numpy())
    assert sum(log.rejections["layout"]["band"] for log in logs) == int((~kept).sum())


def test_band_and_minimal_criterion_are_one_rule_each():
    with pytest.raises(ConfigError, match="band"):
        config(**{"layouts.band": [0.5, 0.2]})
    with pytest.raises(ConfigError, match="one"):
        config(**{"layouts.band": [0.2, 0.8], "layouts.minimal_criterion": True})
    # the band over the newborn's critters that MCC is: the same run
    _, _, enc_a, births_a = run(config(**{"layouts.minimal_criterion": True}))
    _, _, enc_b, births_b = run(config(**{"layouts.band": [0.1, 0.9]}))
    pd.testing.assert_frame_equal(births_a, births_b)
    pd.testing.assert_frame_equal(enc_a, enc_b)


def test_the_buffer_draws_the_fittest_only():
    fit = np.random.default_rng(0).permutation(100) / 100.0
    top = set(np.argsort(-fit)[:10].tolist())
    rng = np.random.default_rng(1)
    picks = {SAMPLING["buffer"](rng, fit, 0, 10)[1] for _ in range(500)}
    assert picks == top


def test_a_replay_buffer_replays_at_the_configured_rate():
    fit = np.random.default_rng(0).permutation(100) / 100.0
    top = set(np.argsort(-fit)[:10].tolist())
    s = Sampler("buffer:0.3,uniform:0.7", 10)
    rows = s.draw_rows(np.random.default_rng(2), fit, 0, 1, 20000)
    share = np.mean([row[0][1] in top for row in rows])
    # replayed with probability 0.3; a uniform draw lands in the buffer a tenth of the time
    assert share == pytest.approx(0.3 + 0.7 * 0.1, abs=0.02)


def test_loading_a_bank_experiment_makes_no_course(tmp_path, monkeypatch):
    """Checking a configuration (a sweep's check, a dry run, config show) must not make
    the train bank: that takes minutes on a fresh machine; a run makes what it draws."""
    from coevo.bench.bank import bank_dir
    from coevo.runs.kinds import load_experiment
    from coevo.warmup import TINY

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    for name in ("gen-randomised", "gen-fixed-many", "gen-novelty", "gen-map-elites"):
        kind, cfg = load_experiment(name)
        assert cfg.train.bank == 192
    assert not bank_dir().exists()
    assert "train.bank=2" in TINY["evolve"]  # the warm-up draws from two courses only
