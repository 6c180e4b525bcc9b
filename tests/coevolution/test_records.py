"""The compiled records: the same sums, the same fitness, as the aggregates of NumPy lists."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coevo.coevolution.records import OTHER, Records, mean_rows, pairwise_sum
from coevo.pools.aggregators import AGGREGATORS, agg_mean, aggregate_1d

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)


def same(a: float, b: float) -> bool:
    return (np.isnan(a) and np.isnan(b)) or (a == b and np.signbit(a) == np.signbit(b))


@settings(max_examples=300, deadline=None)
@given(st.lists(floats, min_size=1, max_size=600), st.integers(0, 7))
def test_pairwise_sum_is_numpys_add_reduce(values, offset):
    buf = np.zeros(len(values) + offset + 3)
    buf[offset:offset + len(values)] = values
    with np.errstate(all="ignore"):
        want = float(np.add.reduce(buf[offset:offset + len(values)]))
    assert same(pairwise_sum(buf, offset, len(values)), want)


@pytest.mark.parametrize("n", [1, 7, 8, 9, 127, 128, 129, 255, 256, 257, 1000, 1031, 5000,
                               40000])
def test_pairwise_sum_at_the_block_edges(n):
    rng = np.random.default_rng(n)
    assert same(pairwise_sum(np.full(n, -0.0), 0, n), 0.0)
    for scale in (1.0, 1e-8, 1e12):
        x = rng.normal(size=n) * scale * 10.0 ** rng.integers(-6, 6, n)
        assert same(pairwise_sum(x, 0, n), float(np.add.reduce(x)))


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 40), st.integers(1, 9), st.randoms(use_true_random=False))
def test_mean_rows_is_aggregate_1d_per_row(n, k, rnd):
    x = np.array([[rnd.choice([0.0, 1.0, 0.25, 1 / 3, rnd.random(), -0.0]) for _ in range(k)]
                  for _ in range(n)])
    got = mean_rows(x)
    for i in range(n):
        assert same(got[i], aggregate_1d(agg_mean, x[i]))


@pytest.mark.parametrize("name", ["mean", "min", "median", "regret"])
def test_credit_gives_each_member_the_aggregate_of_its_whole_record(name):
    """Credited in batches, in order, members leaving (-1): every record and fitness is
    what appending to Python lists and aggregating them gives."""
    rng = np.random.default_rng(3)
    agg = AGGREGATORS[name]
    mode = OTHER if agg.code is None else agg.code
    slots = 23
    store = Records(width=2)  # small, so that it grows
    lists = []
    for _ in range(slots):
        rec = [(int(rng.integers(100)), float(rng.random()))
               for _ in range(int(rng.integers(1, 4)))]
        store.append(rec)
        lists.append(list(rec))
    fitness = np.array([aggregate_1d(agg, np.asarray([v for _, v in r])) for r in lists])
    for _ in range(60):
        m = int(rng.integers(1, 300))
        who = rng.integers(-1, slots, m)
        opp = rng.integers(0, 1000, m)
        val = rng.choice([0.0, 0.5, 1.0, rng.random()], m)
        touched, new = store.credit(who, opp, val, fitness, mode)
        order = list(dict.fromkeys(int(s) for s in who if s >= 0))
        assert touched.tolist() == order
        for s, o, v in zip(who.tolist(), opp.tolist(), val.tolist(), strict=True):
            if s >= 0:
                lists[s].append((o, v))
        if mode == OTHER:
            new = np.array([aggregate_1d(agg, store.row(s)) for s in touched.tolist()])
        fitness[touched] = new
        if rng.random() < 0.2:  # a newborn takes a slot
            s = int(rng.integers(slots))
            rec = [(int(rng.integers(100)), float(rng.random()))]
            store.set(s, rec)
            lists[s] = list(rec)
            fitness[s] = aggregate_1d(agg, np.asarray([v for _, v in rec]))
    for s in range(slots):
        assert store.record(s) == lists[s]
        want = aggregate_1d(agg, np.asarray([v for _, v in lists[s]], dtype=np.float64))
        assert same(fitness[s], want), (s, fitness[s], want)


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 12), st.integers(1, 6), st.integers(1, 30), st.integers(0, 1),
       st.integers(0, 2**32 - 1))
def test_opponents_as_slots_are_the_opponents_as_pairs(n, k, size, r, seed):
    """_distinct_slots gives what _distinct gives of the same opponents as (id, genome)
    rows: the distinct ones in first-met order, the pairs, and the ids newborn by newborn."""
    from coevo.driver.encounters import distinct_opponents as _distinct
    from coevo.driver.encounters import distinct_slots as _distinct_slots
    from coevo.pools.pool import Pool

    rng = np.random.default_rng(seed)
    pool = Pool(key=str)
    for i, ident in enumerate(rng.permutation(1000)[:size].tolist()):
        pool.add(f"g{ident}", ident, float(i))
    picks = rng.integers(0, size, (n, k))
    rows = [[(pool.ids[s], pool.genomes[s]) for s in row] for row in picks.tolist()]
    want_distinct, which = _distinct(rows)
    distinct, pairs, opp_ids = _distinct_slots(pool, picks, r)
    assert distinct == want_distinct
    w = np.asarray(which, dtype=np.int64)
    assert np.array_equal(pairs[:, r], w[:, 0]) and np.array_equal(pairs[:, 1 - r], w[:, 1])
    assert opp_ids == [oid for row in rows for oid, _ in row]


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 20), st.integers(0, 5), st.integers(2, 12), st.integers(0, 2**32 - 1))
def test_set_rows_is_set_in_order(n, k, size, seed):
    """Rows set at once leave what setting them one after another leaves (a slot given
    twice: its last row)."""
    rng = np.random.default_rng(seed)
    a, b = Records(), Records()
    for _ in range(size):
        rec = [(int(o), float(v)) for o, v in zip(rng.integers(0, 99, 3), rng.random(3),
                                                  strict=True)]
        a.append(rec)
        b.append(rec)
    slots = rng.integers(0, size, n)
    opp, val = rng.integers(0, 99, (n, k)), rng.random((n, k))
    for i in range(n):
        a.set(int(slots[i]), (opp[i], val[i]))
    b.set_rows(slots, opp, val)
    assert [a.record(s) for s in range(size)] == [b.record(s) for s in range(size)]
