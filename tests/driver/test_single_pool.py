"""The single-pool GP as a configuration of the driver: ask, evaluate, tell gives the births
that the GP's own batch step gives, bit for bit, and the compiled loop stays its pool's."""

from __future__ import annotations

import numpy as np
import pytest

import coevo
from coevo.critters.gp import GPConfig, SteadyStateGP
from coevo.driver.fixed import GPPool, single_pool
from coevo.pools.contract import AskTellPool

BILATERAL = coevo.course("bilateral")
FIELDS = ("ids", "parents", "case_score", "case_steps", "case_cause", "case_cells",
          "fitness", "inserted", "replaced")


def _same(a, b) -> None:
    for f in FIELDS:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    assert a.critter_steps == b.critter_steps
    assert a.texts() == b.texts()


@pytest.mark.parametrize("kw", [{"batch_size": 8}, {"batch_size": 1},
                                {"batch_size": 5, "insertion": "if_better"},
                                {"batch_size": 4, "replacement": "worst",
                                 "aggregate": "min"}])
def test_ask_evaluate_tell_is_the_gp_step(kw):
    cfg = GPConfig(**{"pool_size": 30, "individuals": 90, **kw})
    cases = BILATERAL.cases[1:]
    gp = SteadyStateGP(cfg, cases, seed=5)
    driver = single_pool(cfg, cases, 5)
    while not gp.done:
        _same(gp.step(limit=7), driver.run_batch(limit=7))
    assert driver.pool.gp.done
    assert np.array_equal(gp.pool.fitness, driver.pool.gp.pool.fitness)
    assert gp.pool.keys == driver.pool.gp.pool.keys


def test_ask_evaluate_tell_with_cases_drawn_per_newborn():
    cfg = GPConfig(pool_size=20, individuals=60, batch_size=6)
    cases = BILATERAL.cases

    def draws():
        return {"draw": 2, "draw_rng": np.random.default_rng(4)}

    gp = SteadyStateGP(cfg, cases, 5, **draws())
    driver = single_pool(cfg, cases, 5, **draws())
    while not gp.done:
        _same(gp.step(), driver.run_batch())
        assert np.array_equal(gp.last_drawn, driver.pool.gp.last_drawn)


def test_run_many_is_the_compiled_loop_of_the_pool():
    cfg = GPConfig(pool_size=30, individuals=200, batch_size=1)
    cases = BILATERAL.cases[:1]
    a, b = single_pool(cfg, cases, 9), single_pool(cfg, cases, 9)
    a.run_batch()
    b.run_batch()
    _same(a.run_many(limit=100), b.pool.gp.step_many(limit=100))
    # and the births of the compiled loop are those of ask, evaluate, tell one by one
    c, d = single_pool(cfg, cases, 9), single_pool(cfg, cases, 9)
    c.run_batch()
    d.run_batch()
    many = d.run_many(limit=50)
    assert len(many) == 50
    one = [c.run_batch() for _ in range(50)]
    assert np.array_equal(many.fitness, np.concatenate([o.fitness for o in one]))
    assert many.texts() == [t for o in one for t in o.texts()]


def test_the_gp_pool_keeps_the_contract():
    pool = GPPool(SteadyStateGP(GPConfig(pool_size=10, individuals=20), BILATERAL.cases[:1],
                                seed=1))
    assert isinstance(pool, AskTellPool) and pool.role == "host"
