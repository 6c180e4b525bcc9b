"""One test (or a few) per rule of ``docs/model.md``, run against every engine.

Each test builds a small situation whose outcome the model decides, with numbers that are
exact in binary where a boundary is tested, and asserts that outcome. Values that are not
observable directly (what ``look-for-obstacle`` returned, what an expression evaluated to) are
made observable through the heading: ``(turn (* 0.01 X))`` from a heading of 0 leaves the
heading at ``0.01 * X`` after the first step, as long as that is within the turn limit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import BILAT_REPEAT_1, CIRCUMNAVIGATOR

from coevo.engine.batch import simulate as simulate_numba
from coevo.engine.reference import simulate_reference
from coevo.engine.trial import CAUSES, Trial, penalties, trial_score
from coevo.lang.program import parse
from coevo.world.course import CourseError, box_walls, course
from coevo.world.geometry import heading_vector

ENGINES = {"reference": simulate_reference, "numba": simulate_numba}


@pytest.fixture(params=["reference", "numba"])
def simulate(request):
    return ENGINES[request.param]


BOX = box_walls(0.0, 0.0, 40.0, 40.0)
# The first reconstruction: its start looks exactly along the axis segment (20,10)-(20,22),
# and a circler survives there, which several rule tests below use.
OPEN40 = course("open-40")
OPEN40_START = (20.0, 4.0, 0.25)
# The paper's course as calibrated (docs/bilateral.md).
BILATERAL = course("bilateral")
COURSES = {"bilateral": BILATERAL, "open-40": OPEN40}
INF = "(* 1e308 10)"
NAN = f"(- {INF} {INF})"

def run(simulate, text: str, segments=BOX, start=(20.0, 20.0, 0.0), step_limit: int = 300) -> Trial:
    return simulate(parse(text), segments, start, step_limit=step_limit)


def first_turn(simulate, text: str, segments=BOX, start=(20.0, 20.0, 0.0)) -> float:
    """The net turn of the first step, read off the trail (the step must survive)."""
    t = run(simulate, text, segments, start, step_limit=1)
    assert t.steps == 1, f"{text}: first step did not survive ({t.cause})"
    return float(t.trail[1, 2] - start[2])


def look_value(simulate, angle: float, segments=BOX, start=(20.0, 20.0, 0.0)) -> float:
    """What ``(look-for-obstacle angle)`` returned on the first step."""
    return first_turn(simulate, f"(turn (* 0.01 (look-for-obstacle {angle!r})))", segments,
                      start) / 0.01


def fog(d: float) -> float:
    return (1.0 - d / 15.0) ** 2 if d < 15.0 else 0.0


def assert_dead_at_first_step(t: Trial, cause: str, start) -> None:
    assert t.cause == cause
    assert t.steps == 0
    assert t.trail.shape == (1, 3)
    assert tuple(t.trail[0]) == tuple(start)
    assert (t.sum_abs_turn, t.sum_turn, t.left, t.right) == (0.0, 0.0, 0, 0)
    assert t.score == 0.0


# -- turn: clamp, immediate effect, value -----------------------------------------------------

@pytest.mark.parametrize("text, c", [("(turn 1)", 0.05), ("(turn 1e308)", 0.05),
                                     ("(turn -1)", -0.05), ("(turn 0.03)", 0.03),
                                     ("(turn -0.03)", -0.03)])
def test_turn_is_clamped_and_heading_is_unwrapped(simulate, text, c):
    start = (20.0, 20.0, 0.0)
    t = run(simulate, text, start=start)
    assert t.cause == "survived" and t.steps == 300
    # heading += clamped turn every step, no wrapping: the same additions, in order
    expected = [0.0]
    for _ in range(300):
        expected.append(expected[-1] + c)
    assert np.array_equal(t.trail[:, 2], np.array(expected))
    assert t.trail[-1, 2] == pytest.approx(300 * c)  # e.g. 15 revolutions, not wrapped
    assert t.sum_turn == pytest.approx(300 * c)
    assert t.sum_abs_turn == pytest.approx(300 * abs(c))
    assert (t.left, t.right) == ((300, 0) if c > 0 else (0, 300))


def test_turn_returns_the_clamped_angle(simulate):
    # the inner turn returns 0.05 (not 1): the outer one turns 0.005, net 0.055 < 0.075
    assert first_turn(simulate, "(turn (* 0.1 (turn 1)))") == pytest.approx(0.055, abs=1e-15)


def test_move_follows_the_heading_after_the_turns(simulate):
    t = run(simulate, "(turn 1)", step_limit=20)
    for k in range(1, 21):
        dx, dy = heading_vector(t.trail[k, 2])
        assert t.trail[k, 0] == pytest.approx(t.trail[k - 1, 0] + 0.5 * dx, abs=1e-12)
        assert t.trail[k, 1] == pytest.approx(t.trail[k - 1, 1] + 0.5 * dy, abs=1e-12)
    assert t.trail[1, 1] > 20.1  # moved along 0.05 rev already on the first step


# -- whiplash ---------------------------------------------------------------------------------

@pytest.mark.parametrize("text", ["(+ (turn 0.05) (turn 0.05))", "(+ (turn -0.05) (turn -0.05))",
                                  "(+ (turn 0.04) (turn 0.04))", "(+ (turn 1) (turn 1) (turn 1))"])
def test_whiplash_above_0_075(simulate, text):
    start = (20.0, 20.0, 0.0)
    assert_dead_at_first_step(run(simulate, text, start=start), "whiplash", start)


@pytest.mark.parametrize("text, net", [("(+ (turn 0.0375) (turn 0.0375))", 0.075),
                                       ("(+ (turn -0.0375) (turn -0.0375))", -0.075),
                                       ("(+ (turn 0.05) (turn 0.024999999999999994))", 0.075)])
def test_net_turn_of_exactly_0_075_is_not_whiplash(simulate, text, net):
    # 2 * double(0.0375) is exactly double(0.075): the net equals the threshold
    t = run(simulate, text, step_limit=10)
    assert t.cause == "survived" and t.steps == 10
    assert t.trail[1, 2] == net
    assert t.sum_abs_turn == pytest.approx(0.75)


def test_whiplash_threshold_is_compared_in_ieee_doubles(simulate):
    # 0.05 + 0.025 is 0.07500000000000001 in doubles, which exceeds double(0.075): the model's
    # "values are IEEE doubles" and "exceeds 0.075" make this whiplash (no tolerance).
    assert 0.05 + 0.025 > 0.075
    start = (20.0, 20.0, 0.0)
    t = run(simulate, "(+ (turn 0.05) (turn 0.025))", start=start)
    assert_dead_at_first_step(t, "whiplash", start)


def test_whiplash_is_judged_on_the_net_turn_after_the_whole_program(simulate):
    # +0.05 +0.05 -0.05: the running total passes 0.075 but the step's net is 0.05
    t = run(simulate, "(+ (turn 0.05) (turn 0.05) (turn -0.05))", step_limit=10)
    assert t.cause == "survived" and t.steps == 10
    assert t.trail[1, 2] == pytest.approx(0.05, abs=1e-15)


def test_net_turn_is_the_signed_sum_per_step(simulate):
    # turns that cancel: no net turn, no left or right step, no excess penalty
    t = run(simulate, "(+ (turn 0.05) (turn -0.05))", step_limit=10)
    assert t.cause == "survived" and t.steps == 10
    assert (t.left, t.right) == (0, 0)
    assert t.sum_abs_turn == 0.0 and t.sum_turn == 0.0
    assert t.excess_penalty == 1.0 and t.unbalance_penalty == 1.0


def test_whiplash_in_mid_trial_keeps_the_survived_steps(simulate):
    # straight up from y = 5; the wall at y = 40 comes within 15 after step 41 (y = 25.5);
    # at y = 25 it is exactly 15 away, which is not seen
    prog = "(iflte (look-for-obstacle 0) 0 (turn 0) (+ (turn 1) (turn 1)))"
    t = run(simulate, prog, start=(20.0, 5.0, 0.25))
    assert t.cause == "whiplash" and t.steps == 41
    assert t.trail.shape == (42, 3)
    assert tuple(t.trail[-1]) == (20.0, 25.5, 0.25)
    assert (t.sum_abs_turn, t.sum_turn, t.left, t.right) == (0.0, 0.0, 0, 0)


# -- collision --------------------------------------------------------------------------------

def test_collision_is_strictly_nearer_than_0_5(simulate):
    # straight down from y = 2: y = 1.5, 1.0, 0.5 (exactly 0.5 from the wall: survives), 0.0
    start = (20.0, 2.0, 0.75)
    t = run(simulate, "0", start=start)
    assert t.cause == "collision" and t.steps == 3
    assert t.trail.shape == (4, 3)
    assert np.array_equal(t.trail[:, 1], [2.0, 1.5, 1.0, 0.5])
    assert np.array_equal(t.trail[:, 0], [20.0] * 4)


def test_collision_distance_is_to_the_segment_not_its_line(simulate):
    # passing the end (19.5, 10) of a segment at exactly 0.5: survives; its line would be 0 away
    segs = np.vstack([BOX, [[10.0, 10.0, 19.5, 10.0]]])
    t = run(simulate, "0", segments=segs, start=(20.0, 4.0, 0.25), step_limit=20)
    assert t.cause == "survived" and t.steps == 20
    assert 10.0 in t.trail[:, 1]
    # a segment end 0.25 away is hit at y = 10 (step 12)
    segs = np.vstack([BOX, [[10.0, 10.0, 19.75, 10.0]]])
    t = run(simulate, "0", segments=segs, start=(20.0, 4.0, 0.25), step_limit=20)
    assert t.cause == "collision" and t.steps == 11


def test_open_40_axis_straight_ahead(simulate):
    # facing exactly up the axis: y = 9.5 is 0.5 from the end (20, 10) and survives, 10 collides
    t = run(simulate, "0", segments=OPEN40.segments, start=OPEN40_START)
    assert t.cause == "collision" and t.steps == 11
    assert tuple(t.trail[-1]) == (20.0, 9.5, 0.25)


# -- look-for-obstacle ------------------------------------------------------------------------

@pytest.mark.parametrize("x, d", [(34.0, 6.0), (32.5, 7.5), (38.0, 2.0), (25.5, 14.5),
                                  (25.0, 15.0), (20.0, 20.0), (1.0, 39.0)])
def test_fog_value_at_known_distances(simulate, x, d):
    # facing +x from (x, 20): the right wall is d = 40 - x ahead
    v = look_value(simulate, 0.0, start=(x, 20.0, 0.0))
    assert v == pytest.approx(fog(d), rel=1e-12, abs=1e-300)
    if d >= 15.0:
        assert v == 0.0


def test_fog_values_worked(simulate):
    assert look_value(simulate, 0.0, start=(34.0, 20.0, 0.0)) == pytest.approx(0.36, rel=1e-12)
    assert look_value(simulate, 0.0, start=(32.5, 20.0, 0.0)) == pytest.approx(0.25, rel=1e-12)


@pytest.mark.parametrize("start, angle", [((20.0, 34.0, 0.0), 0.25), ((20.0, 34.0, 0.0), -0.75),
                                          ((20.0, 34.0, 0.0), 1.25), ((20.0, 34.0, 0.25), 0.0),
                                          ((20.0, 34.0, 0.5), -0.25), ((34.0, 20.0, 0.5), 0.5)])
def test_look_direction_is_heading_plus_argument(simulate, start, angle):
    # each looks at a wall 6 ahead (up from y = 34, or +x from x = 34)
    v = first_turn(simulate, f"(turn (* 0.01 (look-for-obstacle {angle!r})))",
                   start=start) / 0.01
    assert v == pytest.approx(0.36, rel=1e-9)


def test_look_is_a_ray_not_a_line(simulate):
    # facing down from y = 34: the top wall 6 behind is not seen, the bottom one 34 ahead is fog
    assert look_value(simulate, 0.0, start=(20.0, 34.0, 0.75)) == 0.0


def test_look_sees_the_nearest_segment(simulate):
    # a segment at x = 30, 3 ahead of (27, 20), in front of the wall at x = 40 (13 ahead)
    segs = np.vstack([BOX, [[30.0, 10.0, 30.0, 30.0]]])
    v = look_value(simulate, 0.0, segments=segs, start=(27.0, 20.0, 0.0))
    assert v == pytest.approx(fog(3.0), rel=1e-12)


def test_look_meets_a_segment_end(simulate):
    segs = np.vstack([BOX, [[20.0, 10.0, 25.0, 10.0]]])
    v = look_value(simulate, 0.0, segments=segs, start=(20.0, 4.0, 0.25))
    assert v == pytest.approx(0.36, rel=1e-9)


@pytest.mark.parametrize("segment, d", [((20.0, 10.0, 20.0, 22.0), 6.0),
                                        ((20.0, 22.0, 20.0, 10.0), 6.0),
                                        ((20.0, 10.0, 20.0, 30.0), 6.0),
                                        ((20.0, 20.0, 20.0, 30.0), 16.0)])
def test_ray_along_a_segment_meets_its_nearer_point(simulate, segment, d):
    segs = np.vstack([BOX, [segment]])
    v = look_value(simulate, 0.0, segments=segs, start=(20.0, 4.0, 0.25))
    assert v == pytest.approx(fog(d), rel=1e-9)


def test_open_40_start_sees_the_axis_segment(simulate):
    # the open-40 start looks straight along the axis segment (20,10)-(20,22): d = 6
    v = look_value(simulate, 0.0, segments=OPEN40.segments, start=OPEN40_START)
    assert v == pytest.approx(0.36, rel=1e-9)


def test_huge_finite_look_angle_is_not_an_error(simulate):
    t = run(simulate, "(look-for-obstacle 1e300)", step_limit=1)
    assert t.cause == "survived" and t.steps == 1


def test_zero_length_segment_is_a_point_obstacle(simulate):
    # a zero-length segment at (30, 20): seen 10 ahead, and collided with
    segs = np.vstack([BOX, [[30.0, 20.0, 30.0, 20.0]]])
    assert look_value(simulate, 0.0, segments=segs, start=(20.0, 20.0, 0.0)) == \
        pytest.approx(fog(10.0), rel=1e-9)
    t = run(simulate, "0", segments=segs, start=(20.0, 20.0, 0.0))
    assert t.cause == "collision" and t.steps == 19  # x = 29.5 survives, 30 collides


# -- the language -----------------------------------------------------------------------------

@pytest.mark.parametrize("expr, value", [
    ("(% 1 0)", 1.0), ("(% 0 0)", 1.0), ("(% 1 (- 0))", 1.0), (f"(% {INF} 0)", 1.0),
    ("(% 1 2)", 0.5), ("(% 3 -4)", -0.75), (f"(% 1 {INF})", 0.0),
    ("(- 2)", -2.0), ("(- 1 2 3)", -4.0), ("(- 10 1 2 3)", 4.0), ("(- 3 1)", 2.0),
    ("(+)", 0.0), ("(+ 3)", 3.0), ("(+ 1 2 3)", 6.0), ("(+ 1 (+))", 1.0),
    ("(*)", 1.0), ("(* 2)", 2.0), ("(* 2 3 4)", 24.0), ("(+ 1 (*))", 2.0),
    ("(abs (- 3))", 3.0), ("(abs 3)", 3.0),
    ("(iflte 1 2 3 4)", 3.0), ("(iflte 2 2 3 4)", 3.0), ("(iflte 2 1 3 4)", 4.0),
    (f"(iflte {NAN} 0 3 4)", 4.0), (f"(iflte 0 {NAN} 3 4)", 4.0), (f"(iflte {NAN} {NAN} 3 4)", 4.0),
    (f"(iflte {INF} {INF} 3 4)", 3.0), (f"(iflte {INF} 1e308 3 4)", 4.0),
    (f"(% 1 (% {NAN} 1))", math.nan),
])
def test_arithmetic(simulate, expr, value):
    text = f"(turn (* 0.001 {expr}))"
    if math.isnan(value):  # a NaN reaching turn is an error
        start = (20.0, 20.0, 0.0)
        assert_dead_at_first_step(run(simulate, text, start=start), "error", start)
        return
    assert first_turn(simulate, text) == pytest.approx(0.001 * value, rel=1e-12, abs=1e-300)


@pytest.mark.parametrize("text, net", [
    ("(iflte 0 1 (turn 0.01) (turn 0.02))", 0.01),
    ("(iflte 1 0 (turn 0.01) (turn 0.02))", 0.02),
    ("(iflte (turn 0.01) (turn 0.02) (turn 0.001) (turn 0.002))", 0.031),
    ("(iflte (turn 0.02) (turn 0.01) (turn 0.001) (turn 0.002))", 0.032),
    (f"(iflte 0 1 (turn 0.01) (turn {INF}))", 0.01),
    (f"(iflte 1 0 (turn {NAN}) (turn 0.02))", 0.02),
    ("(iflte 0 1 (turn 0.01) (+ (turn 1) (turn 1)))", 0.01),
    (f"(iflte 0 1 (turn 0.01) (look-for-obstacle {INF}))", 0.01),
])
def test_iflte_is_lazy(simulate, text, net):
    assert first_turn(simulate, text) == pytest.approx(net, abs=1e-15)


def test_arguments_are_evaluated_left_to_right(simulate):
    # from heading -0.05 at (34, 20): the first turn brings the heading to exactly 0, and the
    # look then sees the wall 6 straight ahead (0.36); looking before turning would see it
    # 6 / cos(18 deg) away (0.336)
    start = (34.0, 20.0, -0.05)
    net = first_turn(simulate, "(+ (turn 0.05) (turn (* 0.01 (look-for-obstacle 0))))",
                     start=start)
    assert (net - 0.05) / 0.01 == pytest.approx(0.36, rel=1e-9)
    # iflte: a (a turn) before b (a look): 0.05 <= 0.36 - 0.3 takes c; b before a would not
    net = first_turn(simulate, "(iflte (turn 0.05) (- (look-for-obstacle 0) 0.3) "
                               "(turn 0.01) (turn -0.01))", start=start)
    assert net == pytest.approx(0.06, abs=1e-15)


def test_program_value_is_ignored(simulate):
    for text in (INF, NAN, "(look-for-obstacle 0)", "(* 1e308 1e308 (look-for-obstacle 0))"):
        t = run(simulate, text, step_limit=5)
        assert t.cause == "survived" and t.steps == 5, text


# -- errors -----------------------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    f"(turn {INF})", "(turn (* -1e308 10))", f"(turn {NAN})", f"(turn (% {INF} {INF}))",
    f"(look-for-obstacle {INF})", f"(look-for-obstacle {NAN})", "(look-for-obstacle (* -1e308 10))",
    f"(+ (turn 1) (turn 1) (turn {INF}))",   # the error comes before the whiplash check
    f"(turn (* 0 {INF}))",
])
def test_non_finite_argument_is_an_error(simulate, text):
    start = (20.0, 20.0, 0.0)
    assert_dead_at_first_step(run(simulate, text, start=start), "error", start)


def test_error_in_mid_trial_keeps_the_survived_steps(simulate):
    prog = f"(iflte (look-for-obstacle 0) 0 (turn 0) (turn {INF}))"
    t = run(simulate, prog, start=(20.0, 5.0, 0.25))
    assert t.cause == "error" and t.steps == 41
    assert t.trail.shape == (42, 3)
    assert tuple(t.trail[-1]) == (20.0, 25.5, 0.25)
    assert t.raw == pytest.approx(41 / 300)


# -- trail, counts, steps ---------------------------------------------------------------------

@pytest.mark.parametrize("text, start", [("(turn 0.01)", (20.0, 20.0, 0.0)),
                                         ("0", (20.0, 2.0, 0.75)),
                                         ("(+ (turn 1) (turn 1))", (20.0, 20.0, 0.1)),
                                         (f"(turn {INF})", (3.0, 7.0, -2.5))])
def test_trail_starts_with_the_start_pose(simulate, text, start):
    t = run(simulate, text, start=start)
    assert t.cause in CAUSES
    assert t.trail.shape == (t.steps + 1, 3)
    assert t.trail.dtype == np.float64
    assert tuple(t.trail[0]) == start
    assert t.step_limit == 300


def test_steps_argument(simulate):
    t = run(simulate, "(turn 0.01)", step_limit=7)
    assert t.cause == "survived" and t.steps == 7 and t.step_limit == 7
    assert t.trail.shape == (8, 3)
    assert t.raw == 1.0


@pytest.mark.parametrize("text, left, right", [("(turn 0.01)", 10, 0), ("(turn -0.01)", 0, 10),
                                               ("(turn 0)", 0, 0), ("0", 0, 0)])
def test_left_right_counts(simulate, text, left, right):
    t = run(simulate, text, step_limit=10)
    assert (t.left, t.right) == (left, right)


def test_validates_segments_and_start(simulate):
    prog = parse("0")
    with pytest.raises(CourseError):
        simulate(prog, np.zeros((3, 3)), (20.0, 20.0, 0.0))
    with pytest.raises(CourseError):
        simulate(prog, np.vstack([BOX, [[1.0, math.nan, 2.0, 2.0]]]), (20.0, 20.0, 0.0))
    with pytest.raises(CourseError):
        simulate(prog, BOX, (20.0, 20.0))
    with pytest.raises(CourseError):
        simulate(prog, BOX, (20.0, math.inf, 0.0))


# -- score ------------------------------------------------------------------------------------

def test_never_turning_critter_has_no_penalty(simulate):
    t = run(simulate, "0", start=(20.0, 4.0, 0.25), step_limit=20)
    assert t.cause == "survived" and t.steps == 20
    assert (t.excess_penalty, t.unbalance_penalty, t.score) == (1.0, 1.0, 1.0)


@pytest.mark.parametrize("text", ["(turn 1)", "(turn -1)"])
def test_critter_at_the_legal_maximum_has_penalties_one_half(simulate, text):
    # turning at the limit every step circles in place near the open-40 start (on the
    # calibrated Bilateral course a circler dies: test_bilateral.py)
    t = run(simulate, text, segments=OPEN40.segments, start=OPEN40_START)
    assert t.cause == "survived" and t.steps == 300
    assert t.excess_penalty == pytest.approx(0.5)
    assert t.unbalance_penalty == pytest.approx(0.5)
    assert t.score == pytest.approx(0.25)


def test_half_the_limit_every_step_has_penalties_three_quarters(simulate):
    t = run(simulate, "(turn 0.025)")
    assert t.cause == "survived" and t.steps == 300
    assert t.excess_penalty == pytest.approx(0.75)
    assert t.unbalance_penalty == pytest.approx(0.75)


def test_no_step_survived_means_no_penalty(simulate):
    t = run(simulate, "(+ (turn 1) (turn 1))")
    assert t.steps == 0
    assert (t.excess_penalty, t.unbalance_penalty) == (1.0, 1.0)
    assert t.raw == 0.0 and t.score == 0.0


def test_penalties_formula():
    assert penalties(0, 0.0, 0.0) == (1.0, 1.0)
    assert penalties(0, 3.0, -3.0) == (1.0, 1.0)
    assert penalties(10, 0.0, 0.0) == (1.0, 1.0)
    assert penalties(10, 0.5, 0.5) == pytest.approx((0.5, 0.5))
    assert penalties(10, 0.5, -0.5) == pytest.approx((0.5, 0.5))
    assert penalties(10, 0.75, 0.0) == pytest.approx((0.5, 1.0))   # min(1, ...) caps
    assert penalties(10, 0.25, -0.1) == pytest.approx((0.75, 0.9))


def test_circumnavigator_worked_case():
    # the paper: raw 1.0, excess 0.69, unbalance 0.93, score 0.64
    assert trial_score(300, 300, 0.62 * 15, -0.14 * 15) == pytest.approx(0.69 * 0.93)
    assert trial_score(150, 300, 0.0, 0.0) == 0.5
    t = Trial(steps=300, cause="survived", trail=np.zeros((301, 3)), sum_abs_turn=0.62 * 15,
              sum_turn=-0.14 * 15, left=100, right=200)
    assert t.excess_penalty == pytest.approx(0.69)
    assert t.unbalance_penalty == pytest.approx(0.93)
    assert t.raw == 1.0
    assert round(t.score, 2) == 0.64


# -- the paper's two printed programs -------------------------------------------------------

@pytest.mark.parametrize("text", [CIRCUMNAVIGATOR, BILAT_REPEAT_1])
def test_paper_programs_parse_and_print_back(text):
    p = parse(text)
    assert p.text == " ".join(text.split())
    assert parse(p.text) == p


def test_circumnavigator_turns_right_at_the_limit_and_circles_in_place(simulate):
    # on open-40, where circling in place survives (on the calibrated course it dies)
    t = run(simulate, CIRCUMNAVIGATOR, segments=OPEN40.segments, start=OPEN40_START)
    assert t.cause == "survived" and t.steps == 300
    assert (t.left, t.right) == (0, 300)
    expected = [0.25]
    for _ in range(300):
        expected.append(expected[-1] - 0.05)
    assert np.array_equal(t.trail[:, 2], expected)   # every step's net turn is -0.05
    assert t.sum_turn == pytest.approx(-15.0) and t.sum_abs_turn == pytest.approx(15.0)
    assert np.ptp(t.trail[:, 0]) < 3.5 and np.ptp(t.trail[:, 1]) < 3.5
    assert (t.excess_penalty, t.unbalance_penalty) == pytest.approx((0.5, 0.5))


@pytest.mark.parametrize(("name", "start"), [(n, tuple(s)) for n, c in COURSES.items()
                                             for s in c.starts.tolist()])
def test_bilat_repeat_1_runs_and_accounts_consistently(simulate, name, start):
    t = run(simulate, BILAT_REPEAT_1, segments=COURSES[name].segments, start=start)
    assert t.cause in CAUSES and 0 < t.steps <= 300
    assert t.trail.shape == (t.steps + 1, 3) and tuple(t.trail[0]) == start
    turns = np.diff(t.trail[:, 2])
    assert t.left == int((turns > 0).sum()) and t.right == int((turns < 0).sum())
    assert t.sum_turn == pytest.approx(turns.sum(), abs=1e-9)
    assert t.sum_abs_turn == pytest.approx(np.abs(turns).sum(), abs=1e-9)
    assert np.all(np.abs(turns) <= 0.075 + 1e-12)
    steps = np.hypot(np.diff(t.trail[:, 0]), np.diff(t.trail[:, 1]))
    assert np.allclose(steps, 0.5)


@pytest.mark.parametrize("text", [CIRCUMNAVIGATOR, BILAT_REPEAT_1])
@pytest.mark.parametrize(("name", "start"), [(n, tuple(s)) for n, c in COURSES.items()
                                             for s in c.starts.tolist()])
def test_engines_agree_on_the_paper_programs(text, name, start):
    segs = COURSES[name].segments
    a = simulate_reference(parse(text), segs, start)
    b = ENGINES["numba"](parse(text), segs, start)
    assert (a.steps, a.cause, a.left, a.right) == (b.steps, b.cause, b.left, b.right)
    assert np.allclose(a.trail, b.trail, rtol=0, atol=1e-9)
    assert a.sum_abs_turn == pytest.approx(b.sum_abs_turn, abs=1e-9)
    assert a.sum_turn == pytest.approx(b.sum_turn, abs=1e-9)
