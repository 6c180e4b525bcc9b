"""The Numba engine's entry points: input checks, batch against single trials, threads."""

from __future__ import annotations

import numpy as np
import pytest

import coevo
from coevo.engine.trial import CAUSES
from coevo.lang.generate import ramped_programs
from coevo.world.course import CourseError, box_walls

# The engine tests run on the first reconstruction, whose geometry they were written for
# (the start looks straight up the axis segment at x = 20); the calibrated Bilateral course
# has its own tests in test_bilateral.py (and bilateral-c2 in test_bilateral_c2.py).
OPEN40 = coevo.course("open-40")
START = (20.0, 4.0, 0.25)


def test_open_40_is_the_first_reconstruction():
    segs = OPEN40.segments
    assert segs.shape == (12, 4) and segs.dtype == np.float64
    walls = {tuple(w) for w in box_walls(0, 0, 40, 40).tolist()}
    assert walls <= {tuple(s) for s in segs.tolist()}
    interior = [s for s in segs.tolist() if tuple(s) not in walls]
    mirrored = {(40 - x1, y1, 40 - x2, y2) for x1, y1, x2, y2 in interior}
    canon = {tuple(s) for s in interior} | {(s[2], s[3], s[0], s[1]) for s in interior}
    assert mirrored <= canon  # obstacles mirrored about x = 20
    assert OPEN40.starts[0].tolist() == [20, 4, 0.25]
    assert np.all(np.hypot(OPEN40.starts[1:, 0] - 20, OPEN40.starts[1:, 1] - 4) <= 1 / 3)


def test_simulate_api_fields():
    trial = coevo.simulate("(turn (look-for-obstacle 0.1))", OPEN40.segments, start=START)
    assert trial.cause in CAUSES
    assert trial.trail.shape == (trial.steps + 1, 3)
    assert trial.trail[0].tolist() == list(START)
    assert trial.left + trial.right <= trial.steps
    assert trial.score == pytest.approx(
        trial.raw * trial.excess_penalty * trial.unbalance_penalty)


BOX = box_walls(0, 0, 40, 40)


@pytest.mark.parametrize(("prog", "steps", "cause", "raw", "excess", "unbalance", "score",
                          "left", "right"), [
    # straight along +x from x = 20: the 40th step would reach x = 40 - 0.5 minus nothing
    ("0", 39, "collision", 39 / 300, 1.0, 1.0, 0.13, 0, 0),
    # circling at the turn limit: survives, both penalties at their floor of 0.5
    ("(turn 0.05)", 300, "survived", 1.0, 0.5, 0.5, 0.25, 300, 0),
    ("(turn -0.05)", 300, "survived", 1.0, 0.5, 0.5, 0.25, 0, 300),
    # half the limit every step: 1 - 0.5 * 0.5 on both
    ("(+ (turn 0.05) (turn -0.025))", 300, "survived", 1.0, 0.75, 0.75, 0.5625, 300, 0),
    # a net turn past whiplash on the first step: nothing survived, score 0
    ("(+ (turn 0.05) (turn 0.05))", 0, "whiplash", 0.0, 1.0, 1.0, 0.0, 0, 0),
])
def test_simulate_fields_have_the_values_worked_by_hand(prog, steps, cause, raw, excess,
                                                        unbalance, score, left, right):
    t = coevo.simulate(prog, BOX, start=(20.0, 20.0, 0.0))
    assert (t.steps, t.cause, t.left, t.right) == (steps, cause, left, right)
    assert t.raw == pytest.approx(raw, abs=1e-12)
    assert t.excess_penalty == pytest.approx(excess, abs=1e-12)
    assert t.unbalance_penalty == pytest.approx(unbalance, abs=1e-12)
    assert t.score == pytest.approx(score, abs=1e-12)
    b = coevo.simulate_batch([prog], [(BOX, (20.0, 20.0, 0.0))])
    assert b.score[0, 0] == pytest.approx(score, abs=1e-12)
    assert b.steps[0, 0] == steps and b.cause_names[0, 0] == cause


def test_step_limit_zero_scores_zero_without_warnings():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        t = coevo.simulate("(turn 0.05)", OPEN40, step_limit=0)
        assert (t.steps, t.score, t.raw, t.excess_penalty) == (0, 0.0, 0.0, 1.0)
        assert t.trail.shape == (1, 3)
        b = coevo.simulate_batch(["(turn 0.05)", "0"], OPEN40, step_limit=0)
        assert b.score.tolist() == [[0.0] * 4] * 2 and not np.isnan(b.raw).any()


def test_step_limits_past_the_maximum_are_refused_before_any_allocation():
    from coevo.limits import MAX_STEP_LIMIT

    for bad in (MAX_STEP_LIMIT + 1, 10**9):
        with pytest.raises(ValueError, match="above the maximum 100_000"):
            coevo.simulate("0", OPEN40, step_limit=bad)
        with pytest.raises(ValueError, match="above the maximum 100_000"):
            coevo.simulate_batch(["0"], OPEN40, step_limit=bad)
    assert coevo.simulate("0", BOX, start=(20, 20, 0), step_limit=MAX_STEP_LIMIT).steps == 39


@pytest.mark.parametrize("pairs", [[[0]], [0, 1], [[0, 1, 2]], [[0.5, 1]], "ab",
                                   [[0, 1], [2]]])
def test_bad_pairs_are_refused_by_name(pairs):
    with pytest.raises(ValueError, match=r"pairs must be a \(k, 2\) array"):
        coevo.simulate_batch(["0"], OPEN40, pairs=pairs)


def test_empty_pairs_give_empty_results():
    assert coevo.simulate_batch(["0"], OPEN40, pairs=[]).score.shape == (0,)


def test_straight_ahead_runs_up_the_axis_into_the_centre_segment():
    # (20, 4) facing +y: the 12th step reaches y = 10, the end of segment (20,10)-(20,22).
    trial = coevo.simulate("0", OPEN40.segments, start=START)
    assert (trial.steps, trial.cause) == (11, "collision")
    assert np.all(trial.trail[:, 0] == 20.0)
    assert trial.trail[-1, 1] == 9.5


@pytest.mark.parametrize(
    ("segments", "match"),
    [
        (np.zeros((3, 3)), r"shape \(n, 4\)"),
        (np.zeros(4), r"shape \(n, 4\)"),
        ([[0, 0, 1, np.nan]], "segment 0 is not finite"),
        ([[0, 0, 1, 1], [0, 0, np.inf, 1]], "segment 1 is not finite"),
        ([["a", 0, 1, 1]], "not an array of numbers"),
    ],
)
def test_bad_segments_are_refused(segments, match):
    with pytest.raises(CourseError, match=match):
        coevo.simulate("0", segments, start=START)
    with pytest.raises(CourseError, match=match):
        coevo.simulate_batch(["0"], [(segments, START)])


@pytest.mark.parametrize("start", [(1, 2), (1, 2, 3, 4), (np.nan, 1, 0), (1, np.inf, 0), "abc",
                                   None])
def test_bad_starts_are_refused(start):
    with pytest.raises(CourseError):
        coevo.simulate("0", OPEN40.segments, start=start)


def test_bad_program_text_is_refused():
    with pytest.raises(coevo.ProgramSyntaxError):
        coevo.simulate("(turn", OPEN40.segments, start=START)


@pytest.fixture(scope="module")
def programs():
    return ramped_programs(np.random.default_rng(np.random.SeedSequence(42)), 300)


def test_batch_equals_single_trials(programs):
    cases = OPEN40.cases
    res = coevo.simulate_batch(programs, cases)
    assert res.steps.shape == (len(programs), len(cases))
    for i in range(0, len(programs), 7):
        for k, (_, start) in enumerate(cases):
            t = coevo.simulate(programs[i], OPEN40.segments, start=start)
            assert res.steps[i, k] == t.steps
            assert CAUSES[res.cause[i, k]] == t.cause
            assert res.score[i, k] == t.score
            assert res.excess_penalty[i, k] == t.excess_penalty
            assert res.unbalance_penalty[i, k] == t.unbalance_penalty
            assert res.left[i, k] == t.left and res.right[i, k] == t.right


def test_batch_is_the_same_on_any_thread_count(programs):
    a = coevo.simulate_batch(programs, OPEN40, threads=1)
    b = coevo.simulate_batch(programs, OPEN40, threads=2)
    c = coevo.simulate_batch(programs, OPEN40)
    for f in ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right"):
        assert np.array_equal(getattr(a, f), getattr(b, f))
        assert np.array_equal(getattr(a, f), getattr(c, f))


def test_batch_pairs_and_several_courses(programs):
    box = coevo.Course("box", box_walls(0, 0, 40, 40), [[20, 20, 0.0]])
    cases = [*OPEN40.cases, *box.cases]
    full = coevo.simulate_batch(programs[:40], cases)
    pairs = np.array([[i, k] for i in range(40) for k in range(len(cases))][::3])
    part = coevo.simulate_batch(programs[:40], cases, pairs=pairs)
    assert part.steps.shape == (len(pairs),)
    assert np.array_equal(part.score, full.score[pairs[:, 0], pairs[:, 1]])
    with pytest.raises(IndexError):
        coevo.simulate_batch(programs[:2], cases, pairs=[[2, 0]])


def test_empty_batch_and_steps_argument(programs):
    assert coevo.simulate_batch([], OPEN40).steps.shape == (0, 4)
    short = coevo.simulate_batch(programs[:20], OPEN40, step_limit=10)
    assert short.steps.max() <= 10
    with pytest.raises(ValueError, match="step_limit"):
        coevo.simulate("0", OPEN40.segments, start=START, step_limit=-1)


@pytest.mark.parametrize(("text", "match"), [
    ('{"segments": [[1, 1, 2, 2], [10, 10, 50, 10]]}', r"bad.json: segment 1 .* outside the arena"),
    ('{"segments": [[1, 1, 2, 2], [10, 10, NaN, 10]]}', r"bad.json: segment 1 is not finite"),
    ('{"segments": [[1, 1, 2, 2], [10, 10, 20]]}', r"bad.json: segment 1 must be 4 numbers"),
    ('{"segments": [[1, 1, 2, "x"]]}', r"bad.json: segment 0 has a value that is not a number"),
    ('{"segs": []}', r"bad.json: a course file is an object with a 'segments' list"),
    ('{"segments": [[1, 1, 2, 2]], "starts": [[1, 2]]}', r"bad.json: start 0"),
    ("[1, 2", r"bad.json: not valid JSON"),
])
def test_bad_course_files_name_the_file_and_segment(tmp_path, text, match):
    p = tmp_path / "bad.json"
    p.write_text(text)
    with pytest.raises(CourseError, match=match):
        coevo.course(p)


@pytest.mark.parametrize("name", ["bilateral", "open-40"])
def test_course_file_round_trip(tmp_path, name):
    shipped = coevo.course(name)
    p = tmp_path / "c.json"
    p.write_text(shipped.to_json())
    again = coevo.course(p)
    assert again.name == name and again.arena == shipped.arena and again.meta == shipped.meta
    assert np.array_equal(again.segments, shipped.segments)
    assert np.array_equal(again.starts, shipped.starts)
    with pytest.raises(CourseError, match="unknown course 'nowhere'; shipped courses: "
                       "bilateral, .*open-40"):
        coevo.course("nowhere")


def test_compiled_heading_vector_has_the_same_bits_as_the_python_one():
    """Guards the pinned trig against fused multiply-adds or a different libm creeping in."""
    from coevo.engine.numba_engine import heading_vector as compiled
    from coevo.world.geometry import heading_vector as plain

    rng = np.random.default_rng(11)
    thetas = [*rng.uniform(-50, 50, 3000).tolist(), *rng.normal(0, 1e-3, 1000).tolist(),
              0.0, -0.0, 0.25, 0.5, 0.75, 1.0, -0.25, 0.125, 1e300, -1e300]
    for t in thetas:
        assert compiled(t) == plain(t), t
    c, s = plain(0.25)
    assert (c, s) == (0.0, 1.0) and plain(0.5) == (-1.0, 0.0) and plain(0.75) == (0.0, -1.0)
    for t in rng.uniform(-3, 3, 2000).tolist():
        c, s = plain(t)
        assert abs(c - np.cos(2 * np.pi * t)) < 4e-15 and abs(s - np.sin(2 * np.pi * t)) < 4e-15
