"""The pools' kernels given a generator's pointers (coevo.fastrng) draw what they draw given
the generator itself: the same results and the same state after, for every bit generator."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from coevo.fastrng import pointers
from coevo.pools import kernels
from coevo.pools.selection import REPLACEMENT, SELECTION

BITS = [np.random.PCG64, np.random.PCG64DXSM, np.random.Philox, np.random.SFC64,
        np.random.MT19937]


def same(x, y) -> bool:
    """Equal generator states (dicts that may hold arrays)."""
    if isinstance(x, dict):
        return x.keys() == y.keys() and all(same(x[k], y[k]) for k in x)
    if isinstance(x, np.ndarray):
        return np.array_equal(x, y)
    return x == y


def twins(bits, seed: int):
    return np.random.Generator(bits(seed)), np.random.Generator(bits(seed))


@pytest.mark.parametrize("bits", BITS)
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 60), size=st.integers(1, 9),
       code=st.sampled_from([c for _, c in SELECTION.compiled()]))
def test_select_pair_at_is_select_pair(bits, seed, n, size, code):
    a, b = twins(bits, seed)
    fit = np.random.default_rng(seed).random(n)
    fit[::3] = fit[0]  # ties
    fit.setflags(write=False)  # a pool's fitness view, as the runs pass it (one signature)
    for _ in range(5):
        assert kernels.select_pair_at(pointers(b), fit, size, code) == \
            kernels.select_pair(a, fit, size, code)
    assert same(a.bit_generator.state, b.bit_generator.state)
    assert a.random() == b.random()  # and numpy's own draws go on from the same state


@pytest.mark.parametrize("bits", BITS)
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n_pool=st.integers(1, 40), k=st.integers(1, 8),
       rows=st.integers(1, 12))
def test_uniform_rows_at_is_uniform_rows(bits, seed, n_pool, k, rows):
    a, b = twins(bits, seed)
    want = kernels.uniform_rows(a, n_pool, k, rows)
    assert np.array_equal(kernels.uniform_rows_at(pointers(b), n_pool, k, rows), want)
    assert same(a.bit_generator.state, b.bit_generator.state)


@pytest.mark.parametrize("bits", BITS)
@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(2, 50), size=st.integers(1, 9),
       code=st.sampled_from([c for _, c in REPLACEMENT.compiled()]), update=st.booleans())
def test_replace_slots_at_is_replace_slots(bits, seed, n, size, code, update):
    a, b = twins(bits, seed)
    r = np.random.default_rng(seed + 1)
    fit, fits = r.random(n), r.random(7)
    take = r.random(7) < 0.8
    want = kernels.replace_slots(a, fit.copy(), size, code, fits, take, update)
    got = kernels.replace_slots_at(pointers(b), fit.copy(), size, code, fits, take, update)
    assert np.array_equal(got, want)
    assert same(a.bit_generator.state, b.bit_generator.state)


def test_pointers_follow_a_reset_state():
    """The pointers are read once per generator; a state set afterwards is what they see."""
    a, b = twins(np.random.PCG64, 5)
    p = pointers(b)
    a.bit_generator.state = b.bit_generator.state = np.random.PCG64(9).state
    fit = np.linspace(0, 1, 30)
    fit.setflags(write=False)
    assert kernels.select_pair_at(p, fit, 7, 0) == kernels.select_pair(a, fit, 7, 0)
    assert same(a.bit_generator.state, b.bit_generator.state)
