"""Behaviour descriptors from the compiled trial equal the reference engine's: the end pose
is the reference trail's last pose, and the vector is the same function of either."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from coevo.engine.described import DESCRIPTORS, DescribedCases, reference_descriptors
from coevo.engine.prepared import PreparedCases
from coevo.engine.reference import simulate_reference
from coevo.engine.trial import CAUSES
from coevo.lang.program import parse
from coevo.world.course import box_walls
from tests.engine.test_equivalence import layouts, programs, starts


@settings(max_examples=8, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.lists(programs, min_size=2, max_size=2), layouts(), st.lists(starts(), min_size=2,
                                                                        max_size=2))
def test_compiled_descriptors_equal_the_reference_engines(progs, segs, poses):
    seen: list[int] = []
    refs = [[simulate_reference(p, segs, s, coincidences=seen) for s in poses] for p in progs]
    assume(not seen)  # a look through a segment's end: the endpoint rule's measure-zero case
    prep = DescribedCases([(segs, s) for s in poses], 300)
    res, score, end, desc = prep.run_described(progs)
    assert desc.shape == (2, 2, len(DESCRIPTORS))
    for i in range(2):
        for j in range(2):
            ref = refs[i][j]
            assert (int(res.steps[i, j]), CAUSES[res.cause[i, j]]) == (ref.steps, ref.cause)
            assert int(res.cells[i, j]) == ref.cells
            assert (int(res.left[i, j]), int(res.right[i, j])) == (ref.left, ref.right)
            assert np.allclose(end[i, j], ref.trail[-1], rtol=0, atol=1e-9)
            assert np.allclose(desc[i, j], reference_descriptors(ref, poses[j], 1.0),
                               rtol=0, atol=1e-9)
    # the runner with the end pose gives what the plain runner gives
    plain, plain_score = PreparedCases([(segs, s) for s in poses], 300).run(progs)
    assert np.array_equal(plain.steps, res.steps) and np.array_equal(plain_score, score)
    assert np.array_equal(plain.sum_turn, res.sum_turn)


def test_descriptors_of_known_behaviours():
    walls = box_walls(0, 0, 40, 40)
    start = (20.0, 4.0, 0.25)  # heading +y
    prep = DescribedCases([(walls, start)], 40)
    progs = [parse("0"), parse("(turn 0.005)"), parse("(turn -0.01)"), parse("(turn 0.05)")]
    res, _, end, desc = prep.run_described(progs)
    d = dict(zip(DESCRIPTORS, desc[0, 0], strict=True))
    # straight ahead for 40 steps: 20 body lengths forward, no turn, reach 20
    assert res.steps[0, 0] == 40 and end[0, 0, 1] == 24.0
    assert d["forward"] == 1.0 and d["sideways"] == 0.0 and d["balance"] == 0.0
    assert d["heading_cos"] == 1.0 and d["heading_sin"] == 0.0
    assert d["survival"] == 1.0 and d["left"] == 0.0 and d["right"] == 0.0
    left = dict(zip(DESCRIPTORS, desc[1, 0], strict=True))
    right = dict(zip(DESCRIPTORS, desc[2, 0], strict=True))
    assert left["balance"] == 1.0 and left["left"] == 1.0 and right["balance"] == -1.0
    assert left["sideways"] > 0.0 > right["sideways"]  # turning left ends up to the left
    # two revolutions at 0.05 per step: the heading is back where it started
    assert abs(desc[3, 0, DESCRIPTORS.index("heading_cos")] - 1.0) < 1e-9
    # the cases drawn per program, as PreparedCases.run takes them
    prep2 = DescribedCases([(walls, start), (walls, (10.0, 10.0, 0.0))], 40)
    _, _, end2, desc2 = prep2.run_described(progs, cases=np.array([[0], [1], [0], [0]]))
    assert np.array_equal(desc2[0, 0], desc[0, 0]) and np.array_equal(desc2[2, 0], desc[2, 0])
    assert end2[1, 0, 0] != end[1, 0, 0]
