"""Held-out suite: courses valid under the layout rules, reference critters, evaluation."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import coevo
from coevo.analysis import suite
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.validity import check_layout, point_segment_distance
from coevo.world.course import CourseError, shipped_courses

ROOT = Path(__file__).resolve().parents[2]
LISTED = suite.SUITES["heldout"]
SHIPPED = [n for n in LISTED if n in shipped_courses()]


def test_suite_lists_required_and_enough_courses():
    assert set(suite.REQUIRED) <= set(LISTED)
    assert len(LISTED) >= 10
    missing = sorted(set(LISTED) - set(SHIPPED))
    # only the courses other branches ship may be absent here
    assert set(missing) <= set(suite.REQUIRED), f"suite courses not shipped: {missing}"
    assert len(SHIPPED) >= 10
    if missing:
        with pytest.raises(CourseError, match="not shipped: " + ", ".join(missing)):
            suite.suite_courses()
    assert [c.name for c in suite.suite_courses(missing="skip")] == SHIPPED


@pytest.mark.parametrize("name", SHIPPED)
def test_course_is_valid_from_every_start(name):
    c = suite.suite_courses(missing="skip")[SHIPPED.index(name)]
    assert len(c.starts) >= 3
    assert c.meta.get("description"), "a course says what it tests"
    assert suite.check_course(c) is None
    if name not in suite.REQUIRED:          # the courses this suite designed
        assert suite.check_starts(c) is None
    cfg = suite.layout_config(c)
    assert cfg.arena == c.arena and len(cfg.starts) == len(c.starts)
    if name in suite.CLEARANCE_EXEMPT:  # its own least start-to-segment distance, below 2
        own = point_segment_distance(c.starts[:, :2], suite.interior(c).segments).min()
        assert own - 1e-3 < cfg.start_clearance <= min(own, 2.0)
    else:
        assert cfg.start_clearance == 2.0
    assert cfg.min_free_area == LayoutConfig().min_free_area
    if name in suite.ESCAPE_EXEMPT:
        assert not cfg.escape_circle
        return
    assert cfg.escape_circle
    assert check_layout(suite.interior(c), cfg) is None
    # the rule, seen in the engine: from every start, circling at the limit to one side
    # or the other survives the whole trial
    res = coevo.simulate_batch(["(turn 2)", "(turn -2)"], c)
    assert (res.steps == 300).any(axis=0).all(), res.steps


def test_check_course_rejects_what_the_rules_reject():
    box = coevo.course("empty-box")
    # two segments along the start's heading, just past the clearance on either side:
    # both circles at the turn limit (centres 1.58 to the sides) are cut
    x, y, _ = box.starts[0]
    segs = np.vstack([box.segments, [[x - 4, y + 2.2, x + 4, y + 2.2],
                                     [x - 4, y - 2.2, x + 4, y - 2.2]]])
    bad = coevo.Course("bad", segs, box.starts, arena=box.arena)
    assert suite.check_course(bad) == "start_circle"
    near_wall = coevo.Course("w", box.segments, [[1.5, 15.3, 0.0]] * 3, arena=box.arena)
    assert suite.check_starts(near_wall) == "wall_clearance"
    on_line = coevo.Course("l", np.vstack([box.segments, [[20, 2, 20, 4]]]),
                           [[20, 12.3, 0.25], *box.starts[1:]], arena=box.arena)
    assert suite.check_course(on_line) is None and suite.check_starts(on_line) == "start_on_line"
    assert suite.check_course(coevo.Course("two", box.segments, box.starts[:2],
                                           arena=box.arena)) == "too_few_starts"


def test_clutter_is_seeded_and_its_file_names_the_seed():
    data = json.loads((suite.COURSES_DIR / "clutter.json").read_text())
    assert data["meta"]["seed"] == 19940601 and data["meta"]["count"] == 16
    c = suite.generate_clutter(np.random.SeedSequence(5), count=6)
    assert suite.check_course(c) is None and suite.check_starts(c) is None
    assert len(suite.interior(c).segments) == 6
    again = suite.generate_clutter(np.random.SeedSequence(5), count=6)
    np.testing.assert_array_equal(c.segments, again.segments)


# ----------------------------------------------------------------- reference critters

def test_reference_critters_parse_and_bilat_sources_match():
    crit = suite.reference_critters()
    assert {"circler", "straight", "wall-follower", "wall-follower-v0", "bilat-pool-1",
            "bilat-repeat-1", "bilat-repeat-min"} <= set(crit)
    for name, prog in crit.items():
        assert coevo.parse(str(prog)).size.tolist() == prog.size.tolist(), name
    for run in ("bilat-pool-1", "bilat-repeat-1", "bilat-repeat-min"):
        text = (suite.CRITTERS_DIR / f"{run}.lisp").read_text()
        assert text.startswith(f"; source: results/reference/{run}/best.txt")
        ref = coevo.parse((ROOT / "results" / "reference" / run / "best.txt").read_text())
        assert str(crit[run]) == str(ref)


def test_circler_scores_a_quarter_where_it_survives_and_dies_where_tight():
    circler = suite.reference_critters()["circler"]
    box = coevo.course("empty-box")
    t = coevo.simulate(circler, box, start=box.starts[0])
    # raw 1, excess and unbalance penalties 0.5 each (at the limit, always left)
    assert t.cause == "survived" and t.score == pytest.approx(0.25)
    ev = suite.evaluate({"circler": circler}, suite.suite_courses(missing="skip"))
    survived = ev.trials[ev.trials.cause == "survived"]
    np.testing.assert_allclose(survived.score, 0.25)
    # corridors: from the start by the lane's left wall only the right-hand circle is clear
    died = ev.trials[(ev.trials.course == "corridors") & (ev.trials.cause == "collision")]
    assert len(died) >= 1 and (died.score < 0.05).all()


def _right_wall_fraction(trail: np.ndarray, segs: np.ndarray, within: float = 3.5) -> float:
    """Fraction of poses with a segment within ``within`` on the critter's right."""
    p, a = trail[:, :2], segs[:, :2]
    d = segs[:, 2:] - a
    dd = (d * d).sum(1)
    t = np.clip(((p[:, None] - a) * d).sum(2) / np.where(dd > 0, dd, 1), 0, 1)
    rel = a + t[..., None] * d - p[:, None]
    h = 2 * np.pi * trail[:, 2]
    side = np.cos(h)[:, None] * rel[..., 1] - np.sin(h)[:, None] * rel[..., 0]
    return float(((np.hypot(rel[..., 0], rel[..., 1]) <= within) & (side < 0)).any(1).mean())


@pytest.mark.parametrize("name", ["empty-box", "corridors", "zigzag", "spiral"])
def test_wall_follower_follows_walls(name):
    # the right-hand rule of the first wall follower (the benchmark's rewrite centres in
    # corridors instead: tests/bench/test_bench.py holds it to its own measure)
    crit = suite.reference_critters()
    c = coevo.course(name)
    for start in c.starts:
        t = coevo.simulate(crit["wall-follower-v0"], c, start=start)
        assert t.cause == "survived"
        assert _right_wall_fraction(t.trail, c.segments) >= 0.85
        cells = {(int(x), int(y)) for x, y, _ in t.trail}
        assert len(cells) >= 50        # it travels; a circler stays in about 12 cells
    circ = coevo.simulate(crit["circler"], coevo.course("empty-box"))
    assert _right_wall_fraction(circ.trail, coevo.course("empty-box").segments) == 0.0


# ----------------------------------------------------------------- evaluate

def test_evaluate_straight_runner_in_a_box_known_by_geometry():
    box = coevo.course("empty-box")        # 30 x 30; starts listed in the file
    ev = suite.evaluate({"straight": "(turn 0)", "circler": "(turn 2)"}, [box])
    t = ev.trials
    assert list(t.columns) == ["program", "course", "start", "x", "y", "heading", "score",
                               "steps", "cause"]
    assert len(t) == 2 * len(box.starts) == 8
    s = t[t.program == "straight"].set_index("start")
    # survive while the centre stays >= 0.5 from the wall ahead: (7.3 + 0.5 k <= 29.5),
    # (14.1 + 0.5 k <= 29.5), (12.2 - 0.5 k >= 0.5), diagonal (16.1 + 0.5 k / sqrt 2 <= 29.5)
    assert s.steps.tolist() == [44, 30, 23, 37]
    assert (s.cause == "collision").all()
    np.testing.assert_allclose(s.score, s.steps / 300)   # no turn: both penalties 1
    summ = ev.summary.set_index(["program", "course"])
    assert list(ev.summary.columns) == ["program", "course", "mean", "min", "survived",
                                        "trials"]
    assert summ.loc[("straight", "empty-box"), "mean"] == pytest.approx(134 / 4 / 300)
    assert summ.loc[("straight", "empty-box"), "min"] == pytest.approx(23 / 300)
    assert summ.loc[("circler", "empty-box"), "survived"] == 1.0
    assert summ.loc[("straight", "(suite)"), "trials"] == 4


def test_evaluate_matches_simulate_and_takes_other_aggregates():
    courses = [coevo.course("rooms"), coevo.course("slalom")]
    prog = suite.reference_critters()["wall-follower"]
    ev = suite.evaluate([prog], courses, aggregates=("median", "max"))
    assert set(ev.trials.program) == {str(prog)}
    for row in ev.trials.itertuples():
        c = courses[0] if row.course == "rooms" else courses[1]
        tr = coevo.simulate(prog, c, start=c.starts[row.start])
        assert (tr.steps, tr.cause) == (row.steps, row.cause)
        assert tr.score == pytest.approx(row.score)
    assert {"median", "max"} <= set(ev.summary.columns)
    # the aggregates are what the words mean, per course and over the suite
    import statistics

    groups = {name: g.score.tolist() for name, g in ev.trials.groupby("course")}
    groups["(suite)"] = ev.trials.score.tolist()
    summ = ev.summary.set_index("course")
    for name, scores in groups.items():
        assert len(set(scores)) > 1  # so median, max and min differ
        assert summ.loc[name, "median"] == pytest.approx(statistics.median(scores), abs=1e-15)
        assert summ.loc[name, "max"] == max(scores)
    with pytest.raises(KeyError):
        suite.evaluate([prog], courses, aggregates=("nope",))


def test_evaluate_layouts_zero_sum_per_layout_and_critter():
    cfg = LayoutConfig(arena=(0.0, 0.0, 30.0, 30.0), starts=((15.3, 15.7, 0.0),))
    wall = Layout(np.array([[24.0, 10.0, 24.0, 20.0]]))
    ev = suite.evaluate_layouts({"wall": wall, "box": coevo.course("empty-box")},
                                {"straight": "(turn 0)", "circler": "(turn 2)"}, config=cfg)
    t = ev.trials
    assert list(t.columns[:2]) == ["layout", "critter"]
    np.testing.assert_allclose(t.layout_score, 1 - t.score)
    w = t[(t.layout == "wall") & (t.critter == "straight")].iloc[0]
    # from x = 15.3 heading +x the segment at x = 24 is hit: 15.3 + 0.5 k <= 23.5
    assert w.steps == 16 and w.cause == "collision"
    s = ev.summary.set_index(["layout", "critter"])
    assert s.loc[("wall", "circler"), "mean"] == pytest.approx(0.75)
    assert s.loc[("box", "(suite)"), "trials"] == 2 * 4
    with pytest.raises(ValueError, match="LayoutConfig"):
        suite.evaluate_layouts({"wall": wall}, {"s": "(turn 0)"})
