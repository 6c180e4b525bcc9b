"""The compiled loop helpers against their Python definitions: same text, same offspring,
same slots, same scores, same fitness, bit for bit, and the same random draws (the
generator's state after each call is compared too: a helper that drew one number more
would change every later result of a run)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from helpers import ROOT
from hypothesis import given, settings
from hypothesis import strategies as st

import coevo
from coevo.engine.prepared import PreparedCases, trial_scores
from coevo.engine.trial import trial_score
from coevo.lang import kernels
from coevo.lang.generate import GeneratorConfig, random_program
from coevo.lang.program import Program, print_python, print_text
from coevo.lang.variation import VariationConfig, breed, breed_fast
from coevo.pools import kernels as pk
from coevo.pools import selection
from coevo.pools.aggregators import AGGREGATORS, aggregate_1d, aggregate_rows
from coevo.pools.pool import Pool

ODD_TERMINALS = (0.0, -0.0, 0.01, 2.0, -3.5, 1e-300, 123456789.0, 2.0 ** 60, 1 / 3)
GEN = GeneratorConfig(terminals=ODD_TERMINALS, max_depth=5, max_size=60)


def programs(seed: int, n: int, cfg: GeneratorConfig = GEN) -> list[Program]:
    rng = np.random.default_rng(seed)
    return [random_program(rng, cfg) for _ in range(n)]


def same_state(a: np.random.Generator, b: np.random.Generator) -> bool:
    return a.bit_generator.state == b.bit_generator.state


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_compiled_printer_prints_what_the_python_printer_prints(seed):
    for p in programs(seed, 20):
        assert print_text(p.op, p.arity, p.value) == print_python(p.op, p.arity, p.value)
        assert coevo.parse(p.text).text == p.text


def test_printer_learns_new_constants_and_keeps_signed_zero_apart():
    for text in ("(+ -0.0 0)", "(turn 1.2345678901234567e-300)", "(+)", "(- 7 (abs 1e16))"):
        p = coevo.parse(text)
        assert p.text == print_python(p.op, p.arity, p.value)
    assert coevo.parse("(+ -0.0 0)").text == "(+ -0.0 0)"


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([1.0, 0.7]), st.sampled_from([0.0, 0.5]),
       st.sampled_from([0.9, 0.0, 1.0]))
def test_compiled_breeding_is_breed(seed, crossover_rate, mutation_rate, p_internal):
    var = VariationConfig(crossover_rate=crossover_rate, mutation_rate=mutation_rate,
                          p_internal=p_internal)
    pool = programs(seed, 12)
    a, b = np.random.default_rng(seed), np.random.default_rng(seed)
    for k in range(30):
        m, f = pool[k % 12], pool[(5 * k + 1) % 12]
        want = breed(a, m, f, var, GEN)
        got = breed_fast(b, m, f, var, GEN)
        assert got.text == want.text and same_state(a, b)
        assert np.array_equal(got.size, want.size)
        for x, y in zip(got.code, want.code, strict=True):
            assert np.array_equal(x, y)
        Program(got.op, got.arity, got.value)  # well formed
        pool[k % 12] = got


def fitness_cases(seed: int):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 60))
    f = rng.choice([0.0, 0.25, 0.5, 1.0], n) if rng.random() < 0.5 else rng.random(n)
    if rng.random() < 0.2:
        f[rng.integers(n)] = np.nan
    return f


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 9))
def test_compiled_selection_and_replacement_are_the_rules(seed, size):
    f = fitness_cases(seed)
    for name, code in selection.SELECTION.compiled():
        a, b = np.random.default_rng(seed), np.random.default_rng(seed)
        for _ in range(5):
            assert pk.select(b, f, size, code) == selection.SELECTION[name](a, f, size)
            assert same_state(a, b)
    for name, code in selection.REPLACEMENT.compiled():
        a, b = np.random.default_rng(seed), np.random.default_rng(seed)
        for _ in range(5):
            assert pk.replace_slot(b, f, size, code) == selection.REPLACEMENT[name](a, f, size)
            assert same_state(a, b)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0, 1, 7, 300]))
def test_compiled_trial_score_is_trial_score(seed, step_limit):
    rng = np.random.default_rng(seed)
    n = 50
    steps = rng.integers(0, max(step_limit, 1) + 1, n)
    steps[:5] = 0
    sabs = rng.random(n) * steps * 0.05 * rng.choice([0.3, 1.0, 1.7], n)
    ssig = (rng.random(n) - 0.5) * 2 * sabs
    got = trial_scores(steps, step_limit, sabs, ssig, np.empty(n))
    want = trial_score(steps, step_limit, sabs, ssig)
    assert np.array_equal(got.view(np.int64), want.view(np.int64))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_aggregate_1d_has_the_registry_bits(seed):
    rng = np.random.default_rng(seed)
    for n in (1, 2, 5, 7, 8, 9, 17, 130, int(rng.integers(1, 400))):
        rec = rng.random(n) * rng.choice([1.0, 1e-3, 1e6])
        for name in AGGREGATORS.names():
            agg = AGGREGATORS[name]
            assert aggregate_1d(agg, rec) == float(agg(rec)), (name, n)
    rows = rng.random((9, 1)) * rng.choice([1.0, 1e-300, 1e6])
    rows[0, 0] = 0.0
    for name in AGGREGATORS.names():
        agg = AGGREGATORS[name]
        want = agg(rows)
        assert np.array_equal(aggregate_rows(agg, rows).view(np.int64), want.view(np.int64))


def test_prepared_cases_give_simulate_batch_results():
    course = coevo.course("bilateral-c2")
    cases = [(course.segments, (12.0, 2.0, 0.25)), (course.segments, (11.75, 2.0, 0.25)),
             (coevo.course("open-40").segments, (20.0, 4.0, 0.25))]
    progs = programs(3, 40, GeneratorConfig())
    prep = PreparedCases(cases, 300)
    for batch in (progs[:1], progs[:7], progs):  # serial and parallel task counts
        got_res, paper = prep.run(batch)
        res = coevo.simulate_batch(batch, cases)
        fields = ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells",
                  "score")
        got = [getattr(got_res, f) for f in fields] + [paper]
        want = [getattr(res, f) for f in fields] + [res.score]
        for g, w in zip(got, want, strict=True):
            assert g.shape == w.shape and np.array_equal(g, w)


def test_pool_fitness_is_a_read_only_view_that_follows_the_pool():
    pool: Pool[str] = Pool(key=str)
    for i in range(40):
        pool.add(f"g{i}", i, i / 40)
    f = pool.fitness
    with pytest.raises(ValueError):
        f[0] = 1.0
    pool.set_fitness(3, 0.99)
    pool.replace(5, "new", 41, 0.5)
    assert f[3] == 0.99 and f[5] == 0.5 and np.array_equal(f, pool.fitness)


def test_kernels_subtree_end_is_subtree_size():
    for p in programs(9, 30):
        for i in range(len(p)):
            assert kernels.subtree_end(p.arity, i) == i + p.size[i]


@pytest.mark.slow
def test_runs_benchmark_quick_prints_its_last_line():
    pytest.importorskip("deap")
    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "runs.py"), "--quick"],
                         capture_output=True, text=True, timeout=180, check=True).stdout
    last = dict(kv.split("=") for kv in out.strip().splitlines()[-1].split())
    assert list(last) == ["pool1_s", "pool1_trials_s", "coevo_s", "coevo_trials_s",
                          "late_speedup", "ratio_vs_deap", "segs132_vs_segs20",
                          "pool1_share_median", "pool1_cpu_share_median"]
    assert all(float(v) > 0 for v in last.values())


def test_prepared_cases_with_noise_and_motion_give_simulate_batch_results():
    from coevo.world.course import Course

    course = coevo.course("bilateral-c2")
    mot = np.zeros((len(course.segments), 8))
    mot[6] = (0.0, 1.0, 1.0, 30.0, 0.0, 11.0, 0.7, 0.1)
    moving = Course("m", course.segments, course.starts, arena=course.arena, motion=mot)
    cases = [(course, (12.0, 2.0, 0.25)), (moving, (11.75, 2.0, 0.25))]
    progs = programs(4, 40, GeneratorConfig())
    kw = {"sensor_noise": 0.05, "motor_noise": 0.004, "seed": 17}
    prep = PreparedCases(cases, 300, **kw)
    ids = np.arange(1000, 1000 + len(progs))
    got, paper = prep.run(progs, ids)
    res = coevo.simulate_batch(progs, cases, program_keys=ids, **kw)
    for f in ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells"):
        assert np.array_equal(getattr(got, f), getattr(res, f))
    assert np.array_equal(paper, res.score)
    # one individual alone: the same trial (keyed by its id, not its place in the batch)
    alone, _ = prep.run(progs[5:6], ids[5:6])
    assert np.array_equal(alone.steps[0], res.steps[5])
