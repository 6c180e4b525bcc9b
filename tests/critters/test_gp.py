"""Steady-state GP: selection, crossover, mutation, uniqueness, size limit, aggregates."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import coevo
from coevo.critters.gp import GPConfig, SteadyStateGP
from coevo.engine.reference import simulate_reference
from coevo.lang.generate import GeneratorConfig, random_program
from coevo.lang.program import parse
from coevo.lang.variation import MUTATIONS, VariationConfig, crossover, pick_point
from coevo.pools.aggregators import AGGREGATORS, aggregate
from coevo.pools.selection import REPLACEMENT, SELECTION

BILATERAL = coevo.course("bilateral")


def test_tournament_picks_the_fittest_of_its_draws():
    fitness = np.random.default_rng(0).random(50)
    for seed in range(20):
        got = SELECTION["tournament"](np.random.default_rng(seed), fitness, 7)
        draws = np.random.default_rng(seed).integers(50, size=7)
        assert got == draws[np.argmax(fitness[draws])]
        worst = REPLACEMENT["inverse_tournament"](np.random.default_rng(seed), fitness, 7)
        assert worst == draws[np.argmin(fitness[draws])]
    assert REPLACEMENT["worst"](np.random.default_rng(0), fitness, 7) == np.argmin(fitness)


def test_tournament_pressure_grows_with_size():
    fitness = np.arange(100, dtype=float)
    rng = np.random.default_rng(1)
    mean_rank = {k: np.mean([SELECTION["tournament"](rng, fitness, k) for _ in range(2000)])
                 for k in (1, 2, 7)}
    assert mean_rank[1] < mean_rank[2] < mean_rank[7]
    assert mean_rank[7] == pytest.approx(100 * 7 / 8, abs=3)  # E[max of 7 uniform]


def test_crossover_points_are_90_percent_internal():
    prog = parse("(+ (turn 0.1) (* (look-for-obstacle 0) 2) (abs 0.5))")
    rng = np.random.default_rng(2)
    picks = [pick_point(rng, prog) for _ in range(20000)]
    internal = np.mean([prog.arity[i] > 0 for i in picks])
    assert internal == pytest.approx(0.9, abs=0.01)
    leaf_only = parse("0.5")
    assert pick_point(rng, leaf_only) == 0


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_crossover_sizes_and_closure(seed):
    rng = np.random.default_rng(seed)
    mother, father = random_program(rng), random_program(rng)
    r1 = np.random.default_rng(seed + 1)
    child = crossover(r1, mother, father)
    r2 = np.random.default_rng(seed + 1)
    i, j = pick_point(r2, mother), pick_point(r2, father)
    assert len(child) == len(mother) - mother.size[i] + father.size[j]
    assert str(child.subtree(i)) == str(father.subtree(j))
    assert parse(str(child)) == child  # closure: parses and prints back


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from(sorted(MUTATIONS)))
def test_mutations_give_well_formed_programs(seed, name):
    rng = np.random.default_rng(seed)
    prog = random_program(rng)
    child = MUTATIONS[name](rng, prog, GeneratorConfig())
    assert parse(str(child)) == child
    t = coevo.simulate(child, BILATERAL.segments, start=BILATERAL.starts[0], step_limit=5)
    # a well-formed program runs: a real trial, not the interpreter's error
    assert t.cause in ("survived", "collision", "whiplash")
    assert 0 <= t.steps <= 5 and t.trail.shape == (t.steps + 1, 3)
    assert (t.cause == "survived") == (t.steps == 5)
    assert 0.0 <= t.score <= 1.0
    ref = simulate_reference(child, BILATERAL.segments,
                             BILATERAL.starts[0], step_limit=5)
    assert (ref.steps, ref.cause) == (t.steps, t.cause)


def test_aggregates():
    scores = np.array([[0.46, 0.19, 0.02], [1.0, 1.0, 0.0]])
    assert aggregate("mean", scores) == pytest.approx([0.22333333, 2 / 3])
    assert aggregate("min", scores).tolist() == [0.02, 0.0]
    assert {"mean", "min"} <= set(AGGREGATORS.names())
    with pytest.raises(KeyError, match="unknown aggregator 'avg'; known: max, mean"):
        AGGREGATORS["avg"]


def small_gp(**kw) -> SteadyStateGP:
    cfg = GPConfig(**{"pool_size": 40, "individuals": 200, "batch_size": 8, **kw})
    return SteadyStateGP(cfg, BILATERAL.cases[1:], seed=kw.pop("seed", 5))


def run_to_end(gp: SteadyStateGP):
    batches = []
    while not gp.done:
        batches.append(gp.step())
    return batches


def test_pool_stays_unique_and_offspring_respect_the_size_limit():
    gp = small_gp(variation=VariationConfig(max_size=30))
    seen_texts: list[set[str]] = []
    while not gp.done:
        b = gp.step()
        assert len(set(gp.pool.keys)) == len(gp.pool) == 40
        if b.ids[0] >= 40:
            assert max(len(p) for p in b.programs) <= 30
        assert len({str(p) for p in b.programs}) == len(b.programs)
        seen_texts.append(set(gp.pool.keys))
    assert gp.born == 200


def test_offspring_are_never_duplicates_of_the_pool():
    gp = small_gp(batch_size=1)
    gp.step()
    for _ in range(100):
        before = set(gp.pool.keys)
        b = gp.step()
        assert str(b.programs[0]) not in before


def test_batch_aggregate_is_the_configured_one():
    meaning = {"mean": lambda row: sum(row) / len(row), "min": min, "max": max}
    for name in meaning:
        gp = small_gp(aggregate=name, individuals=80)
        for b in run_to_end(gp):
            want = [meaning[name](row.tolist()) for row in b.case_score]
            assert b.fitness.tolist() == pytest.approx(want, rel=0, abs=1e-15)
    # the cases' scores differ within rows, so the three aggregates are told apart
    rows = [row for b in run_to_end(small_gp(individuals=80)) for row in b.case_score]
    assert sum(row.min() < row.max() for row in rows) > 10


def test_insertion_if_better_refuses_ties():
    """Where every trial dies at once (the start is boxed in), every fitness ties at 0:
    under if_better no newborn may enter, under always every one does."""
    from coevo.world.course import box_walls

    cell = np.vstack([box_walls(0, 0, 40, 40), box_walls(19.7, 19.7, 20.3, 20.3)])
    cases = [(cell, (20.0, 20.0, 0.0))]
    for insertion, inserted in (("if_better", False), ("always", True)):
        cfg = GPConfig(pool_size=20, individuals=60, batch_size=5, insertion=insertion)
        gp = SteadyStateGP(cfg, cases, seed=3)
        gp.step()
        assert (gp.pool.fitness == 0).all()
        later = run_to_end(gp)
        assert all((b.inserted == inserted).all() for b in later)
        assert all((b.replaced >= 0).all() == inserted for b in later)


def test_insertion_if_better_never_lowers_the_pool():
    gp = small_gp(insertion="if_better", individuals=300)
    gp.step()
    prev = np.sort(gp.pool.fitness)
    while not gp.done:
        gp.step()
        now = np.sort(gp.pool.fitness)
        assert np.all(now >= prev - 1e-15)
        prev = now


def test_converged_pool_is_reported():
    # "0.5" and "(abs 0.5)" under a size limit of 2: every child is one of them
    gp = small_gp(pool_size=2, individuals=10, batch_size=1, max_breed_tries=50,
                  variation=VariationConfig(max_size=2),
                  generator=GeneratorConfig(terminals=(0.5,), functions=("abs",), min_depth=1,
                                            max_depth=2))
    gp.step()
    with pytest.raises(RuntimeError, match="converged"):
        gp.step()


def test_same_seed_same_run_and_state_round_trip():
    a, b = small_gp(), small_gp()
    ba, bb = run_to_end(a), run_to_end(b)
    assert [str(p) for x in ba for p in x.programs] == [str(p) for x in bb for p in x.programs]
    c = small_gp()
    for _ in range(5):
        c.step()
    d = small_gp()
    d.load_state(c.state())
    rest_c, rest_d = run_to_end(c), run_to_end(d)
    assert [str(p) for x in rest_c for p in x.programs] == \
        [str(p) for x in rest_d for p in x.programs]
    assert c.pool.keys == d.pool.keys


@pytest.mark.parametrize(("kw", "match"), [
    ({"individuals": 10}, "at least pool_size"),
    ({"aggregate": "avg"}, "unknown aggregate 'avg'"),
    ({"replacement": "oldest"}, "unknown replacement"),
    ({"insertion": "never"}, "insertion"),
])
def test_gp_config_errors(kw, match):
    with pytest.raises(ValueError, match=match):
        GPConfig(**{"pool_size": 40, **kw})


def test_births_texts_never_use_the_shared_printer():
    """A run's writer thread prints a batch's programs with its own printer: a program whose
    text was never asked for is printed by that printer, not by ``Program.text``'s."""
    from coevo.critters.gp import Births
    from coevo.lang.program import Printer

    progs = [coevo.parse("(turn (look-for-obstacle 0.1))"), coevo.parse("(+ 0.5 2)")]
    fresh = [coevo.Program(p.op, p.arity, p.value) for p in progs]  # no text cached yet
    n = len(fresh)
    z = np.zeros((n, 1))
    b = Births(np.arange(n), np.full((n, 2), -1), fresh, z, z, z, z, np.zeros(n),
               np.ones(n, bool), np.full(n, -1), 0)
    assert b.texts(Printer()) == [p.text for p in progs]
    assert all("text" not in p.__dict__ for p in fresh)
