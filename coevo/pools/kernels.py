"""Compiled selection and replacement, drawing exactly the numbers of the Python rules.

Numba's ``Generator`` methods advance the same bit generator as NumPy's and, for the calls
used here (``integers(0, n)``, ``integers(0, n, size)``, ``random()``), produce the same
numbers (tested against :mod:`coevo.pools.selection` on random pools). The Python rules
stay the definition; these are what the loops call for the built-in rules, one compiled call
instead of a handful of NumPy calls on tiny arrays.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from coevo.fastrng import below, generator

_JIT = {"cache": True, "nogil": True}

#: the branches of :func:`select` and :func:`replace_slot`: each is the ``code`` of the rule
#: registered with it (``pools.selection``), the rule's definition being its Python function
SELECT_TOURNAMENT, SELECT_RANDOM = 0, 1
REPLACE_INVERSE_TOURNAMENT, REPLACE_WORST, REPLACE_RANDOM = 0, 1, 2
#: the one sampling rule with a compiled twin (:func:`uniform_rows`)
SAMPLE_UNIFORM = 0


@nb.njit(**_JIT)
def _arg_best(fitness, draws, sign):
    """``draws[argmax(sign * fitness[draws])]`` as NumPy picks it: the first of the best,
    or the first NaN (NumPy's argmax and argmin both stop at a NaN)."""
    best = draws[0]
    bv = fitness[best]
    if math.isnan(bv):
        return best
    for k in range(1, draws.shape[0]):
        d = draws[k]
        v = fitness[d]
        if math.isnan(v):
            return d
        if (v > bv) if sign > 0 else (v < bv):
            best, bv = d, v
    return best


@nb.njit(**_JIT)
def _draws(rng, n, size):
    """``rng.integers(0, n, size)``, the same draws (NumPy fills the array with the scalar
    draw, one after another): one function for every bounded integer (fastrng.below) rather
    than Numba's array form, built four times more."""
    out = np.empty(size, np.int64)
    for j in range(size):
        out[j] = below(rng, np.int64(n))
    return out


@nb.njit(**_JIT)
def select(rng, fitness, size, code):
    """One parent by the selection rule whose ``code`` this is: ``selection.tournament`` or
    ``select_random``."""
    n = fitness.shape[0]
    if code == 0:
        return _arg_best(fitness, _draws(rng, n, size), np.int64(1))
    return below(rng, np.int64(n))


@nb.njit(**_JIT)
def select_pair(rng, fitness, size, code):
    """Two parents, mother first (two calls of :func:`select`)."""
    a = select(rng, fitness, size, code)
    b = select(rng, fitness, size, code)
    return a, b


@nb.njit(**_JIT)
def replace_slot(rng, fitness, size, code):
    """The slot to replace by the replacement rule whose ``code`` this is:
    ``inverse_tournament``, ``worst`` (no draw) or ``random``."""
    n = fitness.shape[0]
    if code == 0:
        return _arg_best(fitness, _draws(rng, n, size), np.int64(-1))
    if code == 1:
        best = 0
        for i in range(1, n):
            v = fitness[i]
            if math.isnan(fitness[best]):
                break
            if math.isnan(v) or v < fitness[best]:
                best = i
        return best
    return below(rng, np.int64(n))


@nb.njit(**_JIT)
def replace_slots(rng, fitness, size, code, fits, take, update):
    """The slots of a batch's insertions, in order: for each newborn ``i`` with ``take[i]``
    the :func:`replace_slot` draw on ``fitness`` (-1 where not taken); with ``update`` the
    newborn's fitness ``fits[i]`` is written into its slot before the next draw (what
    inserting one at a time does to the pool's fitness). ``fitness`` is changed in place:
    pass a copy."""
    out = np.full(fits.shape[0], -1, np.int64)
    for i in range(fits.shape[0]):
        if take[i]:
            slot = replace_slot(rng, fitness, size, code)
            out[i] = slot
            if update:
                fitness[slot] = fits[i]
    return out


@nb.njit(**_JIT)
def uniform_rows(rng, n_pool, k, rows):
    """``rows`` draws of ``k`` opponent slots by the ``uniform`` sampling rule, each row as
    ``Sampler.draw`` makes it: one ``integers(0, n_pool)`` per draw, a slot already in the
    row drawn again (at most ``100 k`` times a row) when the pool has ``k`` members."""
    out = np.empty((rows, k), np.int64)
    distinct = n_pool >= k
    for r in range(rows):
        m = 0
        redraws = 0
        while m < k:
            pick = below(rng, np.int64(n_pool))
            if distinct and redraws < 100 * k:
                seen = False
                for j in range(m):
                    if out[r, j] == pick:
                        seen = True
                        break
                if seen:
                    redraws += 1
                    continue
            out[r, m] = pick
            m += 1
    return out


# -- the same, taking the generator as its pointers (coevo.fastrng: no unboxing per call) --
@nb.njit(**_JIT)
def select_pair_at(ptrs, fitness, size, code):
    """:func:`select_pair` on ``generator(ptrs)``: the same draws."""
    return select_pair(generator(ptrs), fitness, size, code)


@nb.njit(**_JIT)
def replace_slots_at(ptrs, fitness, size, code, fits, take, update):
    """:func:`replace_slots` on ``generator(ptrs)``: the same draws."""
    return replace_slots(generator(ptrs), fitness, size, code, fits, take, update)


@nb.njit(**_JIT)
def uniform_rows_at(ptrs, n_pool, k, rows):
    """:func:`uniform_rows` on ``generator(ptrs)``: the same draws."""
    return uniform_rows(generator(ptrs), n_pool, k, rows)


_C = nb.types.Array
_P = nb.types.UniTuple(nb.types.int64, 5)  # a generator's pointers (coevo.fastrng)
#: the argument types a coevolution calls these with (compiled ahead at a cold start:
#: coevo.ahead; tested against a run's)
SIGNATURES = {
    "replace_slots_at": (_P, _C(nb.types.float64, 1, "C"), nb.types.int64, nb.types.int64,
                         _C(nb.types.float64, 1, "C"), _C(nb.types.boolean, 1, "C"),
                         nb.types.boolean),
    "select_pair_at": (_P, _C(nb.types.float64, 1, "C", readonly=True), nb.types.int64,
                       nb.types.int64),
    "uniform_rows_at": (_P, nb.types.int64, nb.types.int64, nb.types.int64),
}
