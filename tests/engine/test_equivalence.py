"""The Numba engine held against the plain-Python/Shapely reference engine.

Random programs (all functions, variadic forms, odd literals), random layouts (free and
grid-snapped segments, so parallel and collinear rays occur) and random starts: the two
engines must give the same steps, cause and turn counts, and trails equal to 1e-9.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coevo.engine.batch import simulate, simulate_batch
from coevo.engine.numba_engine import ray_distance
from coevo.engine.reference import _World, simulate_reference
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


def assert_same_until_coincidence(a, ref, seen):
    """The engines agree on the whole trial, or up to the first look that passed within
    END_TOLERANCE of a segment's end (``seen``, from the reference): whether the compiled
    sign test counts such an end is decided by rounding (docs/model.md, the endpoint rule),
    a measure-zero coincidence that grid-snapped layouts make common."""
    try:
        assert_same(a, ref)
    except AssertionError:
        if not seen:
            raise
        first = seen[0]
        assert a.steps >= first and ref.steps >= first
        assert np.allclose(a.trail[:first + 1], ref.trail[:first + 1], rtol=0, atol=1e-9)


@settings(max_examples=EXAMPLES, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(programs, layouts(), starts())
def test_numba_engine_equals_reference(prog, segs, start):
    seen: list[int] = []
    ref = simulate_reference(prog, segs, start, coincidences=seen)
    assert_same_until_coincidence(simulate(prog, segs, start=start), ref, seen)


# A ray through a segment's endpoint, found by Hypothesis: at step 1 the diagonal ray meets
# the end (20, 13) at d = 13.642; Shapely's intersection of the rounded ray was empty, the
# compiled sign test counted it, and the trials parted (27 steps against 28).
ENDPOINT_CASE = ("(iflte (iflte 0 0 0.001953125 0) (look-for-obstacle 0) 0 (turn 0.01))",
                 [[0.0, 8.0, 20.0, 13.0]], (30.0, 3.0, 0.375))


def test_ray_through_an_endpoint_is_the_same_trial_in_both_engines():
    text, extra, start = ENDPOINT_CASE
    segs = np.vstack([box_walls(0, 0, 40, 40), np.asarray(extra)])
    seen: list[int] = []
    ref = simulate_reference(text, segs, start, coincidences=seen)
    assert 1 in seen  # the reference knows it met an end
    assert_same(simulate(text, segs, start=start), ref)


def test_a_critter_touching_a_wall_at_its_radius_survives_in_both_engines():
    """Four half-steps down from (2, 2) put the centre at exactly 0.5 from the wall y = 0 and
    from a collinear segment over it (found by Hypothesis: Shapely's distance to the second
    rounded below 0.5): the contact rule's tolerance makes both engines call it no collision."""
    segs = np.vstack([box_walls(0, 0, 40, 40), [[16.0, 0.0, 1.1875, 0.0], [0.0] * 4]])
    prog = "(* (look-for-obstacle 0.01) (% 0.1 0.5))"
    a, ref = (simulate(prog, segs, start=(2.0, 2.0, -0.25)),
              simulate_reference(prog, segs, (2.0, 2.0, -0.25)))
    assert_same(a, ref)
    assert a.steps == 3 and a.trail[-1, 1] == 0.5 and a.cause == "collision"


@pytest.mark.parametrize("seg", [[20, 1, 20, 5], [20, 5, 20, 1], [20, 5, 20, 9], [20, 9, 20, 5]])
def test_axis_aligned_ray_meets_either_end_in_both_engines(seg):
    """A ray along +x from (10, 5) meets the vertical segment exactly at one of its ends (the
    near end in the sign test's terms, ``u = 0``, or the far one, ``u = 1``): segments are
    closed, so both engines see it at distance 10, and the critter that turns on seeing it
    turns at once."""
    s = np.asarray([seg], dtype=float)
    assert ray_distance(s, 0, 1, 10.0, 5.0, 1.0, 0.0) == 10.0
    assert _World(s).sight(10.0, 5.0, 1.0, 0.0) == 10.0
    segs = np.vstack([box_walls(0, 0, 40, 40), s])
    prog = "(iflte (look-for-obstacle 0) 0 0 (turn 0.05))"
    a, ref = simulate(prog, segs, start=(10.0, 5.0, 0.0)), simulate_reference(prog, segs,
                                                                             (10.0, 5.0, 0.0))
    assert_same(a, ref)
    assert a.left >= 1 and a.trail[1, 2] == 0.05  # it saw the end from the start


@settings(max_examples=max(10, EXAMPLES // 4), deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.lists(programs, min_size=1, max_size=6), layouts(), st.lists(starts(), min_size=1,
                                                                         max_size=3))
def test_batch_equals_reference(progs, segs, start_list):
    res = simulate_batch(progs, [(segs, s) for s in start_list])
    for i, p in enumerate(progs):
        for k, s in enumerate(start_list):
            seen: list[int] = []
            ref = simulate_reference(p, segs, s, coincidences=seen)
            same = (res.steps[i, k] == ref.steps and CAUSES[res.cause[i, k]] == ref.cause
                    and abs(res.score[i, k] - ref.score) <= 1e-9)
            if not same:  # only past a look through a segment's end (see above)
                assert seen, (str(p), s, int(res.steps[i, k]), ref.steps)
                assert min(int(res.steps[i, k]), ref.steps) >= seen[0]
