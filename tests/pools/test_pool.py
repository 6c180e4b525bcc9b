"""The steady-state pool: unique keys, replacement, and the best by fitness then age."""

from __future__ import annotations

import numpy as np
import pytest

from coevo.pools import Pool, PoolConfig


def make(fitness: list[float], ids: list[int] | None = None) -> Pool[str]:
    pool: Pool[str] = Pool(key=str)
    for i, f in enumerate(fitness):
        pool.add(f"g{i}", i if ids is None else ids[i], f)
    return pool


def test_best_is_the_fittest():
    assert make([0.1, 0.7, 0.3]).best() == 1


def test_best_breaks_ties_towards_the_earliest_born():
    # slots hold ids out of birth order: the earliest-born of the tied is id 2, in slot 3
    pool = make([0.5, 0.9, 0.9, 0.9], ids=[7, 9, 5, 2])
    assert pool.best() == 3
    pool = make([0.9, 0.9], ids=[1, 4])
    assert pool.best() == 0


def test_keys_are_unique():
    pool = make([0.1, 0.2])
    with pytest.raises(ValueError, match="duplicate"):
        pool.add("g0", 5, 0.3)
    with pytest.raises(ValueError, match="duplicate"):
        pool.replace(1, "g0", 5, 0.3)
    pool.replace(1, "g1", 6, 0.4)  # its own key may come back
    pool.replace(0, "new", 7, 0.9)
    assert "g0" not in pool and "new" in pool
    assert pool.ids == [7, 6] and np.array_equal(pool.fitness, [0.9, 0.4])


def test_pool_config_refuses_unknown_rules():
    with pytest.raises(ValueError, match="selection: unknown selection 'roulette'"):
        PoolConfig(selection="roulette")
    with pytest.raises(ValueError, match="pool_size"):
        PoolConfig(pool_size=1)


def test_replace_many_is_the_pool_that_replacing_one_after_another_leaves():
    # a newcomer may take the key of a member that another newcomer replaces
    seq, many = make([0.1, 0.2, 0.3]), make([0.1, 0.2, 0.3])
    seq.changed.clear()
    many.changed.clear()
    seq.replace(0, "x", 10, 0.5)
    seq.replace(2, "g0", 11, 0.6)  # "g0" left the pool above
    many.replace_many([2, 0], ["g0", "x"], [11, 10], [0.6, 0.5], ["g0", "x"])
    for pool in (seq, many):
        assert pool.genomes == ["x", "g1", "g0"] and pool.keys == pool.genomes
        assert pool.ids == [10, 1, 11]
        assert pool.fitness.tolist() == [0.5, 0.2, 0.6]
        assert set(pool.changed) == {0, 2}
    assert "g2" not in many and "g0" in many


def test_replace_many_refuses_a_key_still_in_the_pool():
    pool = make([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="duplicate individual 'g1'"):
        pool.replace_many([0], ["g1"], [9], [0.4], ["g1"])
