"""The counter-based normal draws (coevo.world.draws): the same bits in plain Python and
compiled, a pure function of the key, and a standard normal."""

from __future__ import annotations

import numpy as np

from coevo.engine import numba_engine as ne
from coevo.world.draws import MOTOR, gauss


def _compiled(*key):
    return ne.gauss(*(np.uint64(k) for k in key))


def test_python_and_compiled_draws_are_the_same_bits():
    rng = np.random.default_rng(0)
    for _ in range(2000):
        key = [int(v) for v in rng.integers(0, 2**63, size=6)]
        key[4] = int(rng.integers(0, 300))
        key[5] = int(rng.integers(0, 8)) if rng.random() < 0.5 else MOTOR
        assert gauss(*key) == _compiled(*key)
    assert gauss(2**64 - 1, 0, 0, 0, 0, 0) == _compiled(2**64 - 1, 0, 0, 0, 0, 0)


def test_same_key_same_value_and_every_word_matters():
    base = (7, 3, 1, 2, 10, 0)
    assert gauss(*base) == gauss(*base)
    values = {gauss(*base)}
    for i in range(6):
        key = list(base)
        key[i] += 1
        values.add(gauss(*key))
    assert len(values) == 7  # a different seed, id, case, start, step or draw: another value


def test_draws_are_standard_normal():
    x = np.array([gauss(1, k, 0, 0, t, j) for k in range(200) for t in range(50)
                  for j in range(2)])
    n = len(x)  # 20000
    assert abs(x.mean()) < 4 / np.sqrt(n)
    assert abs(x.std() - 1.0) < 4 * np.sqrt(0.5 / n)
    # tails: the fraction beyond 1.96 is about 5 %
    assert abs((np.abs(x) > 1.96).mean() - 0.05) < 0.01
    # uncorrelated between neighbouring steps
    y = x.reshape(200, 50, 2)[:, :, 0]
    r = np.corrcoef(y[:, :-1].ravel(), y[:, 1:].ravel())[0, 1]
    assert abs(r) < 0.05


def test_another_seed_other_draws():
    a = np.array([gauss(1, 0, 0, 0, t, 0) for t in range(100)])
    b = np.array([gauss(2, 0, 0, 0, t, 0) for t in range(100)])
    assert not np.any(a == b)
