"""The Numba engine held against the plain-Python/Shapely reference engine.

Random programs (all functions, variadic forms, odd literals), random layouts (free and
grid-snapped segments, so parallel and collinear rays occur) and random starts: the two
engines must give the same steps, cause and turn counts, and trails equal to 1e-9.
"""

from __future__ import annotations

import os

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coevo.engine.batch import simulate, simulate_batch
from coevo.engine.reference import simulate_reference
from coevo.engine.trial import CAUSES
from coevo.lang.generate import random_program
from coevo.lang.program import format_number, parse
from coevo.world.course import box_walls, course

EXAMPLES = int(os.environ.get("COEVO_EQUIVALENCE_EXAMPLES", "60"))
# both shipped courses: the calibrated one, and open-40 whose start looks along a segment
SHIPPED = [course("bilateral").segments, course("open-40").segments]

literals = st.one_of(
    st.sampled_from([0.0, 0.01, 0.1, 0.5, 2.0, 1.0, -0.001, 0.25, -0.25, 0.05, 0.075, -0.0]),
    st.floats(-3, 3, allow_nan=False, allow_infinity=False),
    st.sampled_from([1e308, -1e308, 1e-300, 15.0]),
)

FIXED = {"%": 2, "abs": 1, "iflte": 4, "turn": 1, "look-for-obstacle": 1}


def _node(children):
    fixed = st.sampled_from(sorted(FIXED)).flatmap(
        lambda f: st.lists(children, min_size=FIXED[f], max_size=FIXED[f]).map(
            lambda args: f"({f} {' '.join(args)})"))
    variadic = st.tuples(st.sampled_from(["+", "-", "*"]),
                         st.lists(children, min_size=0, max_size=4)).filter(
        lambda t: t[0] != "-" or t[1]).map(
        lambda t: f"({t[0]}{''.join(' ' + a for a in t[1])})")
    return st.one_of(fixed, fixed, variadic)


program_texts = st.recursive(literals.map(format_number), _node, max_leaves=30)
generated = st.integers(0, 2**32 - 1).map(lambda s: str(random_program(np.random.default_rng(s))))
programs = st.one_of(program_texts, generated).map(parse)

coord = st.floats(0.0, 40.0, allow_nan=False)
grid = st.integers(0, 40).map(float)


@st.composite
def layouts(draw):
    n = draw(st.integers(0, 8))
    segs = []
    for _ in range(n):
        c = grid if draw(st.booleans()) else coord
        segs.append([draw(c), draw(c), draw(c), draw(c)])
    if draw(st.integers(0, 4)) == 0:
        return draw(st.sampled_from(SHIPPED))
    return np.vstack([box_walls(0, 0, 40, 40), np.asarray(segs, dtype=float).reshape(-1, 4)])


@st.composite
def starts(draw):
    if draw(st.booleans()):
        x, y = draw(st.integers(2, 38)), draw(st.integers(2, 38))
        h = draw(st.integers(-8, 8)) / 8
    else:
        x, y = draw(st.floats(1.0, 39.0)), draw(st.floats(1.0, 39.0))
        h = draw(st.floats(-2.0, 2.0))
    return (float(x), float(y), float(h))


def assert_same(a, b):
    assert (a.steps, a.cause) == (b.steps, b.cause)
    assert (a.left, a.right) == (b.left, b.right)
    assert a.trail.shape == b.trail.shape
    assert np.allclose(a.trail, b.trail, rtol=0, atol=1e-9)
    assert abs(a.sum_abs_turn - b.sum_abs_turn) <= 1e-9
    assert abs(a.sum_turn - b.sum_turn) <= 1e-9
    assert abs(a.score - b.score) <= 1e-9


@settings(max_examples=EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(programs, layouts(), starts())
def test_numba_engine_equals_reference(prog, segs, start):
    assert_same(simulate(prog, segs, start=start), simulate_reference(prog, segs, start))


@settings(max_examples=max(10, EXAMPLES // 4), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.lists(programs, min_size=1, max_size=6), layouts(), st.lists(starts(), min_size=1,
                                                                         max_size=3))
def test_batch_equals_reference(progs, segs, start_list):
    res = simulate_batch(progs, [(segs, s) for s in start_list])
    for i, p in enumerate(progs):
        for k, s in enumerate(start_list):
            ref = simulate_reference(p, segs, s)
            assert res.steps[i, k] == ref.steps
            assert CAUSES[res.cause[i, k]] == ref.cause
            assert abs(res.score[i, k] - ref.score) <= 1e-9
