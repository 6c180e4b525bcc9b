"""The checker of every rule registry: each rule's compiled twin equals its Python
definition, and a rule registered without a twin gives the same runs, more slowly.

It walks ``RULE_REGISTRIES`` and each registry's ``names()``: a rule added to any registry is
checked here without an edit, and a new registry fails until it has a check below.
"""

from __future__ import annotations

import contextlib

import numpy as np
import pytest
from pandas.testing import assert_frame_equal

from coevo.cli import main
from coevo.coevolution.records import Records
from coevo.coevolution.sampling import Sampler
from coevo.engine.batch import BatchResult
from coevo.engine.scores import score_of, score_pairs
from coevo.pools import kernels
from coevo.pools.aggregators import aggregate_1d, aggregate_rows
from coevo.registry import RULE_REGISTRIES, Rule, RuleRegistry
from coevo.runs.tables import read_table


def state(rng: np.random.Generator):
    return rng.bit_generator.state


def fitness_of(seed: int, n: int = 25) -> np.ndarray:
    rng = np.random.default_rng(seed)
    f = rng.random(n).round(1)  # ties on purpose
    if seed % 3 == 0:
        f[rng.integers(n)] = np.nan
    return f


def check_selection(registry: RuleRegistry, twin) -> None:
    for name, code in registry.compiled():
        for seed in range(30):
            f = fitness_of(seed)
            a, b = np.random.default_rng(seed), np.random.default_rng(seed)
            for size in (1, 3, 7):
                assert twin(b, f, size, code) == registry[name](a, f, size), (name, seed)
                assert state(a) == state(b)


def check_aggregators(registry: RuleRegistry) -> None:
    rng = np.random.default_rng(5)
    for name in registry.names():
        rule = registry[name]
        for n in (1, 2, 7, 130, 300):
            x = rng.random(n)
            if rule.fast is not None:  # the fast path has the definition's bits
                assert np.float64(rule.fast(x)).tobytes() == np.float64(rule(x)).tobytes()
            assert aggregate_1d(rule, x) == float(rule(x))
        rows = rng.random((6, 1))
        if rule.one_case_is_identity:
            assert aggregate_rows(rule, rows).tobytes() == rule(rows).tobytes()
        if rule.code is None:
            continue
        # the compiled record update (Records.credit with the rule's code)
        store, lists = Records(width=2), []
        for _ in range(5):
            v = float(rng.random())
            store.append([(0, v)])
            lists.append([v])
        fitness = np.array([aggregate_1d(rule, np.asarray(x)) for x in lists])
        for _ in range(8):
            slots = rng.integers(-1, 5, size=6)
            scores = rng.random(6)
            touched, new = store.credit(slots, np.arange(6), scores, fitness, rule.code)
            for s, v in zip(slots.tolist(), scores.tolist(), strict=True):
                if s >= 0:
                    lists[s].append(v)
            for s, v in zip(touched.tolist(), new.tolist(), strict=True):
                assert v == aggregate_1d(rule, np.asarray(lists[s])), (name, s)
                fitness[s] = v


def check_scores(registry: RuleRegistry) -> None:
    rng = np.random.default_rng(2)
    n = 50
    res = BatchResult(steps=rng.integers(0, 301, n), cause=np.zeros(n, np.int8),
                      sum_abs_turn=rng.random(n) * 10, sum_turn=rng.random(n) * 4 - 2,
                      left=np.zeros(n, np.int64), right=np.zeros(n, np.int64),
                      step_limit=300, cells=rng.integers(1, 150, n))
    for name, _ in registry.compiled():
        for cell in (0.5, 1.0, 2.0):
            got = score_pairs(name, res, cell, 1.0)[:, 0]
            assert got.tobytes() == np.asarray(score_of(name, res, cell)).tobytes(), name


def check_sampling(registry: RuleRegistry) -> None:
    for name, _ in registry.compiled():
        with python_twin(registry, name) as slow:
            for seed in range(10):
                f = fitness_of(seed, 9)
                a, b = np.random.default_rng(seed), np.random.default_rng(seed)
                fast = Sampler(name, 3).draw_rows(a, f, 0, 4, 5)
                assert fast == Sampler(slow, 3).draw_rows(b, f, 0, 4, 5), (name, seed)
                assert state(a) == state(b)


CHECKS = {
    "selection rule": lambda r: check_selection(r, kernels.select),
    "replacement rule": lambda r: check_selection(r, kernels.replace_slot),
    "aggregator": check_aggregators,
    "score": check_scores,
    "sampling rule": check_sampling,
}


def test_every_rule_registry_has_a_check():
    assert {r.kind for r in RULE_REGISTRIES} == set(CHECKS)
    for r in RULE_REGISTRIES:
        assert all(isinstance(r[n], Rule) for n in r.names())


@pytest.mark.parametrize("registry", RULE_REGISTRIES, ids=lambda r: r.kind)
def test_compiled_twins_equal_their_definitions(registry):
    CHECKS[registry.kind](registry)


@contextlib.contextmanager
def python_twin(registry: RuleRegistry, name: str):
    """``name``'s definition registered for a while without its compiled twin."""
    twin = f"{name}-python"
    registry.add(registry[name].python_only(twin))
    try:
        yield twin
    finally:
        registry.remove(twin)


#: where each registry's rules are configured, in a tiny run of each kind
KEYS = {
    "selection rule": [("evolve", "selection"), ("coevolve", "critters.selection"),
                       ("coevolve", "layouts.selection")],
    "replacement rule": [("evolve", "replacement"), ("coevolve", "critters.replacement")],
    "aggregator": [("evolve", "aggregate"), ("coevolve", "aggregate")],
    "score": [("evolve", "score"), ("coevolve", "score")],
    "sampling rule": [("coevolve", "critters.sampling")],
}
TINY = {"evolve": ["bilat-pool-1", "--set", "pool_size=12", "--set", "individuals=40",
                   "--set", "summary_every=20"],
        "coevolve": ["hosts-parasites-mean", "--set", "critters.pool_size=10", "--set",
                     "layouts.pool_size=4", "--set", "epochs=2", "--set",
                     "critters.batch_size=5", "--set", "layouts.batch_size=2"]}
TABLES = {"evolve": ["births"], "coevolve": ["births", "encounters"]}


def test_keys_cover_every_rule_registry():
    assert set(KEYS) == {r.kind for r in RULE_REGISTRIES}


@pytest.mark.parametrize("registry, kind, key, name",
                         [(r, k, key, n) for r in RULE_REGISTRIES for k, key in KEYS[r.kind]
                          for n, _ in r.compiled()],
                         ids=lambda v: v.kind if isinstance(v, RuleRegistry) else str(v))
def test_a_rule_without_its_twin_gives_the_same_run(tmp_path, registry, kind, key, name):
    with python_twin(registry, name) as slow:
        for rule, out in ((name, tmp_path / "fast"), (slow, tmp_path / "slow")):
            assert main(["run", *TINY[kind], "--set", f'{key}="{rule}"', "--out",
                         str(out)]) == 0
    for table in TABLES[kind]:
        assert_frame_equal(read_table(tmp_path / "fast", table),
                           read_table(tmp_path / "slow", table), check_exact=True)
