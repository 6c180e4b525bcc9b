"""Moving and blinking segments and noise (docs/dynamics.md) in both engines.

The compiled engine against the reference on hypothesis cases with motion and with noise
(same steps, cause, trails within 1e-9); the trial clock (a blinking segment is seen and
collides only when it is on, an oscillating one at its displaced position); noise
statistics, reproducibility, and independence of batch order and thread count.
"""

from __future__ import annotations

import numpy as np
import pytest
from engine.test_equivalence import EXAMPLES, assert_same, layouts, programs, starts
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coevo.engine.batch import simulate, simulate_batch
from coevo.engine.reference import simulate_reference
from coevo.engine.trial import CAUSES
from coevo.world.course import Course, box_walls

SLOW = [HealthCheck.too_slow, HealthCheck.data_too_large]


#: a motion's choices, built once (a sampled_from made inside the draw is validated afresh
#: every time, most of the cost of an example)
PERIODS = st.sampled_from((4.0, 7.5, 20.0, 37.0))
PHASES = st.sampled_from((0.0, 0.25, 0.5, 0.9))
BLINK_PERIODS = st.sampled_from((2.0, 5.0, 13.0))
DUTIES = st.sampled_from((0.2, 0.5, 1.0))
BLINK_PHASES = st.sampled_from((0.0, 0.3))


@st.composite
def motions(draw, n: int):
    mot = np.zeros((n, 8))
    for i in range(4 if n >= 4 else 0, n):  # walls (the first four rows) never move
        if draw(st.booleans()):
            a = draw(st.floats(0.0, 1.0)) * 2 * np.pi
            mot[i, 0:5] = (np.cos(a), np.sin(a), draw(st.floats(0.0, 3.0)), draw(PERIODS),
                           draw(PHASES))
        if draw(st.integers(0, 2)) == 0:
            mot[i, 5:8] = (draw(BLINK_PERIODS), draw(DUTIES), draw(BLINK_PHASES))
    return mot


@st.composite
def moving_cases(draw):
    segs = draw(layouts())
    return segs, draw(motions(len(segs)))


noise = st.tuples(st.sampled_from([0.0, 0.05, 0.3]), st.sampled_from([0.0, 0.005, 0.03]),
                  st.integers(0, 2**63 - 1), st.tuples(st.integers(0, 10**6),
                                                       st.integers(0, 99), st.integers(0, 3)))


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=SLOW)
@given(programs, moving_cases(), starts(), noise, st.integers(1, 300))
def test_compiled_equals_reference_with_motion_and_noise(prog, case, start, nz, steps):
    segs, mot = case
    s, m, seed, key = nz
    kw = {"motion": mot, "sensor_noise": s, "motor_noise": m, "seed": seed, "key": key}
    a = simulate(prog, segs, start=start, step_limit=steps, **kw)
    assert_same(a, simulate_reference(prog, segs, start, steps, **kw))
    assert a.cells == simulate_reference(prog, segs, start, steps, **kw).cells


@settings(max_examples=max(10, EXAMPLES // 4), deadline=None, suppress_health_check=SLOW)
@given(st.lists(programs, min_size=1, max_size=5), moving_cases(),
       st.lists(starts(), min_size=1, max_size=3), noise)
def test_batch_with_motion_and_noise_equals_reference_and_threads(progs, case, start_list, nz):
    segs, mot = case
    s, m, seed, _ = nz
    crs = Course("moving", segs, np.asarray(start_list), arena=(0, 0, 40, 40), motion=mot)
    kw = {"sensor_noise": s, "motor_noise": m, "seed": seed}
    one = simulate_batch(progs, crs, threads=1, **kw)
    two = simulate_batch(progs, crs, threads=2, **kw)
    for f in ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells"):
        assert np.array_equal(getattr(one, f), getattr(two, f))
    for i, p in enumerate(progs):
        for k, st_ in enumerate(start_list):
            ref = simulate_reference(p, segs, st_, motion=crs.motion, key=(i, k, 0), **kw)
            assert one.steps[i, k] == ref.steps and CAUSES[one.cause[i, k]] == ref.cause
            assert abs(one.score[i, k] - ref.score) <= 1e-9


# -- the trial clock -----------------------------------------------------------------------

WALLS = box_walls(0, 0, 40, 40)
AHEAD = np.vstack([WALLS, [[10.0, 20.0, 30.0, 20.0]]])  # a segment 10 ahead of (20, 10)
START = (20.0, 10.0, 0.25)


def _engines(prog, mot, steps=300, **kw):
    a = simulate(prog, AHEAD, start=START, step_limit=steps, motion=mot, **kw)
    b = simulate_reference(prog, AHEAD, START, steps, motion=mot, **kw)
    assert_same(a, b)
    return a


def test_a_blinking_segment_is_seen_only_when_on():
    # look; turn left by 0.05 * the look value only: turns only at the times it sees it
    prog = "(turn (* 0.05 (look-for-obstacle 0)))"
    mot = np.zeros((5, 8))
    mot[4, 5:8] = (10.0, 0.5, 0.0)  # on for t mod 10 in [0, 5)
    trial = _engines(prog, mot, steps=3)  # far enough that it survives three steps
    # on at t = 0, 1, 2: every step turns
    assert trial.left == 3
    mot[4, 7] = 0.5  # now off for t mod 10 in [0, 5): never seen in three steps
    trial = _engines(prog, mot, steps=3)
    assert trial.left == 0 and trial.sum_abs_turn == 0.0
    # on at t = 0, 1 only (frac(t / 4 + 0.5) < 0.5 for t = 2, 3)
    mot[4, 5:8] = (4.0, 0.5, 0.0)
    trial = _engines(prog, mot, steps=3)
    assert trial.left == 2 and trial.right == 0


def test_a_blinking_segment_collides_only_when_on():
    # straight ahead from y = 10: step t moves to y = 10.5 + 0.5 t; y = 19.5 (t = 18) is at
    # exactly 0.5 (not nearer), so the move of step t = 19 to y = 20 is the fatal one
    mot = np.zeros((5, 8))
    assert _engines("0", None).steps == 19
    # that collision test uses time t + 1 = 20: off from time 20 on, the critter passes
    mot[4, 5:8] = (1000.0, 0.02, 0.0)  # on for t < 20
    assert _engines("0", mot).steps > 19
    mot[4, 5:8] = (1000.0, 0.021, 0.0)  # on for t <= 20
    assert _engines("0", mot).steps == 19


def test_an_oscillating_segment_is_seen_and_hit_at_its_displaced_position():
    mot = np.zeros((5, 8))
    mot[4, 0:5] = (0.0, -1.0, 5.0, 1000.0, 0.25)  # at t ~ 0: displaced by -5 (y = 15)
    prog = "(look-for-obstacle 0)"
    t = _engines(prog, mot)
    # y = 15 - 5 * (1 - tiny): hit around y = 14.5 instead of 19.5
    assert 6 <= t.steps <= 9
    from coevo.engine.reference import _positions
    seg_at = _positions(AHEAD, mot, float(t.steps + 1))[4]
    assert abs(seg_at[1] - 15.0) < 0.05
    # with phase 0 the segment starts at y = 20 and comes down: it is met earlier than 19
    mot[4, 4] = 0.0
    mot[4, 3] = 80.0
    t2 = _engines(prog, mot)
    assert t2.steps < 18


def test_static_rows_change_nothing():
    prog = "(turn (- (look-for-obstacle 0.02) (look-for-obstacle -0.03)))"
    plain = simulate(prog, AHEAD, start=START)
    with_zero = simulate(prog, AHEAD, start=START, motion=np.zeros((5, 8)),
                         sensor_noise=0.0, motor_noise=0.0, seed=5, key=(1, 2, 3))
    assert np.array_equal(plain.trail, with_zero.trail) and plain.cells == with_zero.cells


# -- noise ---------------------------------------------------------------------------------

def test_motor_noise_has_the_configured_mean_and_sd():
    # (turn 0): every heading change of a step is the motor draw
    open_arena = box_walls(-1000, -1000, 1000, 1000)
    sigma = 0.004
    incs = []
    for k in range(40):
        t = simulate("(turn 0)", open_arena, start=(0.0, 0.0, 0.0), motor_noise=sigma,
                     seed=11, key=(k, 0, 0))
        assert t.steps == 300
        incs.append(np.diff(t.trail[:, 2]))
    x = np.concatenate(incs)  # 12000 draws
    assert abs(x.mean()) < 4 * sigma / np.sqrt(len(x))
    assert abs(x.std() / sigma - 1.0) < 0.03


def test_sensor_noise_has_the_configured_mean_and_sd():
    # one step; the program turns by 0.01 * the noisy look value: sum_turn reveals it
    prog = "(turn (* 0.01 (look-for-obstacle 0)))"
    NEAR = (20.0, 15.0, 0.25)  # 5 from the segment: a look value of 4/9
    v0 = simulate(prog, AHEAD, start=NEAR, step_limit=1).sum_turn / 0.01
    assert 0.3 < v0 < 0.6
    sigma = 0.05
    res = simulate_batch([prog] * 4000, [(AHEAD, NEAR)], step_limit=1, sensor_noise=sigma,
                         seed=3)
    v = res.sum_turn[:, 0] / 0.01
    assert abs(v.mean() - v0) < 4 * sigma / np.sqrt(len(v))
    assert abs(v.std() / sigma - 1.0) < 0.05
    # clipping to [0, 1]
    big = simulate_batch([prog] * 500, [(AHEAD, NEAR)], step_limit=1, sensor_noise=5.0, seed=3)
    w = big.sum_turn[:, 0] / 0.01
    assert w.min() == 0.0 and w.max() == 1.0


def test_a_noisy_trial_is_reproducible_and_independent_of_its_batch():
    prog = "(turn (- (look-for-obstacle 0.05) (look-for-obstacle -0.05)))"
    kw = {"sensor_noise": 0.1, "motor_noise": 0.01, "seed": 9}
    a = simulate(prog, AHEAD, start=START, key=(5, 0, 0), **kw)
    b = simulate(prog, AHEAD, start=START, key=(5, 0, 0), **kw)
    assert np.array_equal(a.trail, b.trail)
    other = simulate(prog, AHEAD, start=START, key=(5, 0, 0), **{**kw, "seed": 10})
    assert not np.array_equal(a.trail[: min(len(a.trail), len(other.trail))],
                              other.trail[: min(len(a.trail), len(other.trail))])
    # in a batch, as program key 5 on case key (0, 0), among others in another order
    progs = ["(turn 0.01)", prog, "(turn (look-for-obstacle 0))"]
    res = simulate_batch(progs, [(AHEAD, START)], program_keys=[7, 5, 2], **kw)
    assert res.steps[1, 0] == a.steps and res.sum_turn[1, 0] == a.sum_turn
    rev = simulate_batch(progs[::-1], [(AHEAD, START)], program_keys=[2, 5, 7], threads=2, **kw)
    assert rev.steps[1, 0] == a.steps and rev.sum_turn[1, 0] == a.sum_turn


@pytest.mark.parametrize("bad", [-0.1, float("nan"), "x"])
def test_bad_noise_is_refused(bad):
    with pytest.raises(ValueError, match="noise"):
        simulate("0", AHEAD, start=START, sensor_noise=bad)
