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
