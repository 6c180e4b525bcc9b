"""The second reconstruction of the Bilateral course, ``bilateral-c2`` (the shipped
``bilateral`` until the calibration by search of ``docs/bilateral.md``), held to what it was
built for: circlers die from every start, no random pool program reaches 0.64, no start looks
along a segment, the mirror symmetry; plus its coordinates. The calibrated course's own tests
are in ``test_bilateral.py``.

Each constraint is a check that returns its violations; bilateral-c2 must have none, and the
first reconstruction, ``open-40``, must have some, so that every check is shown to be able to
fail.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import CIRCUMNAVIGATOR

import coevo
from coevo.engine.trial import CAUSES
from coevo.lang import opcodes as oc
from coevo.lang.generate import ramped_programs
from coevo.lang.program import Program, format_number
from coevo.runs.config import read_toml
from coevo.runs.single import load_evolve_config
from coevo.world.course import Course, box_walls, starts_on_segment_lines

EXP = Path(__file__).resolve().parents[2] / "coevo" / "experiments"
BILATERAL = coevo.course("bilateral-c2")
OPEN40 = coevo.course("open-40")
COURSES = {"bilateral-c2": BILATERAL, "open-40": OPEN40}
#: (course, whether the calibration constraints hold on it)
HOLDS = [("bilateral-c2", True), ("open-40", False)]

SINGLE = BILATERAL.meta["start_sets"]["bilat-pool-1"]
REPEAT = BILATERAL.meta["start_sets"]["bilat-repeat-1"]


def single_start(c: Course) -> tuple[float, float, float]:
    """The single start of ``bilat-pool-1``: the first start of a shipped Bilateral course."""
    (i,) = c.meta["start_sets"]["bilat-pool-1"]
    return tuple(map(float, c.starts[i]))


# -- the coordinates -----------------------------------------------------------------------

def test_bilateral_c2_coordinates():
    interior = [(6, 4.8, 9, 7.8), (18, 4.8, 15, 7.8), (4.2, 12, 7.8, 12), (19.8, 12, 16.2, 12),
                (7.2, 16.2, 9.6, 18.6), (16.8, 16.2, 14.4, 18.6), (10.2, 20.4, 13.8, 20.4),
                (12, 6, 9.5, 8.5), (12, 6, 14.5, 8.5)]
    assert BILATERAL.arena == (0.0, 0.0, 24.0, 24.0)
    assert BILATERAL.segments.tolist() == [*box_walls(0, 0, 24, 24).tolist(),
                                           *[list(map(float, s)) for s in interior]]
    assert BILATERAL.starts.tolist() == [[12, 2, 0.25], [11.75, 2, 0.25], [12, 2.25, 0.25],
                                         [12.25, 2, 0.25]]
    # the first start is the single start, the other three the repeat starts
    assert (SINGLE, REPEAT) == ([0], [1, 2, 3])
    assert single_start(BILATERAL) == (12.0, 2.0, 0.25)
    d = np.hypot(*(BILATERAL.starts[REPEAT, :2] - BILATERAL.starts[0, :2]).T)
    assert np.all(d <= 1 / 3)


# -- 1. circling in place dies from every start ------------------------------------------------

CIRCLERS = ["(turn 2)", "(turn -2)", "(turn 0.03)", "(turn -0.03)", CIRCUMNAVIGATOR]


def circler_survivors(c: Course, within: int = 20) -> list[tuple[str, tuple, int, str]]:
    """(program, start, steps, cause) of every circler that lives ``within`` steps or more."""
    res = coevo.simulate_batch(CIRCLERS, c)
    return [(" ".join(p.split()), tuple(c.starts[k].tolist()), int(res.steps[i, k]),
             CAUSES[res.cause[i, k]])
            for i, p in enumerate(CIRCLERS) for k in range(len(c.starts))
            if res.steps[i, k] >= within or CAUSES[res.cause[i, k]] == "survived"]


@pytest.mark.parametrize(("name", "holds"), HOLDS)
def test_circlers_die_within_20_steps_from_every_start(name, holds):
    survivors = circler_survivors(COURSES[name])
    assert (not survivors) == holds, survivors
    if not holds:  # on open-40 every circler circles out the whole trial from every start
        assert len(survivors) == len(CIRCLERS) * 4
        assert all(s[2:] == (300, "survived") for s in survivors)


def test_circlers_die_by_collision():
    res = coevo.simulate_batch(CIRCLERS, BILATERAL)
    assert set(res.cause_names.ravel()) == {"collision"}
    assert res.steps.min() >= 1 and res.score.max() < 0.25


# -- 2. no program of a random initial pool reaches 0.64 from the single start -----------------

# The first three seeds. The constraint does not hold for every pool: 7 of seeds 1..100 hold
# a one-rule wall follower at 0.83 to 0.84 (seeds 13, 22, 25, 47, 60, 65, 66; see
# `python benchmarks/calibration.py --pools 100` and FOLLOWER below).
POOL_SEEDS = [1, 2, 3]


def initial_pool(seed: int) -> list[Program]:
    """The initial pool of ``bilat-pool-1`` run with ``seed``: its generator settings and the
    stream its GP draws the pool from (the first of three spawned from the seed)."""
    cfg, _ = load_evolve_config(read_toml(EXP / "bilat-pool-1.toml"), "bilat-pool-1")
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[0])
    return ramped_programs(rng, cfg.pool_size, cfg.generator)


@pytest.fixture(scope="module")
def pools() -> dict[int, list[Program]]:
    return {s: initial_pool(s) for s in POOL_SEEDS}


def test_initial_pool_is_the_runs_own(pools):
    from coevo.critters.gp import SteadyStateGP

    cfg, cases = load_evolve_config(read_toml(EXP / "bilat-pool-1.toml"), "bilat-pool-1")
    gp = SteadyStateGP(cfg, [(c.segments, s) for c, s in cases], 1)
    assert [p.text for p in gp.step().programs] == [p.text for p in pools[1]]


@pytest.mark.parametrize("seed", POOL_SEEDS)
@pytest.mark.parametrize(("name", "holds"), HOLDS)
def test_no_random_program_reaches_0_64_from_the_single_start(pools, seed, name, holds):
    c = COURSES[name]
    assert len(pools[seed]) == 1000
    fit = coevo.simulate_batch(pools[seed], [(c, single_start(c))]).score[:, 0]
    assert (fit.max() < 0.64) == holds, fit.max()
    if holds:  # not an empty pool: its best scores at least what a surviving circler does
        assert fit.max() >= 0.25


# -- 3. no ray from a start runs along a segment -----------------------------------------------

@pytest.mark.parametrize(("name", "holds"), HOLDS)
def test_no_start_lies_on_a_segment_line(name, holds):
    bad = starts_on_segment_lines(COURSES[name])
    assert (not bad) == holds, bad
    if not holds:  # open-40: (20, 4) and (20, 4.25) look straight along (20,10)-(20,22)
        assert {b[0][:2] for b in bad} == {(20.0, 4.0), (20.0, 4.25)}


SHIFT = 1e-9
#: A 1e-9 shift moves what the looks see continuously, by about 1e-8: the score may follow.
SCORE_TOL = 1e-6
SHIFTS = [tuple(d * SHIFT if j == i else 0.0 for j in range(3)) for i in range(3) for d in (1, -1)]
LOOKERS = ["(turn (look-for-obstacle 0))", "(turn (look-for-obstacle 0.1))",
           "(turn (look-for-obstacle -0.1))", "(turn (- (look-for-obstacle 0)))",
           "(turn (look-for-obstacle 0.01))", "(turn (* 2 (look-for-obstacle 0)))"]


def clearance(trail: np.ndarray, segs: np.ndarray) -> np.ndarray:
    """Distance of each pose of ``trail`` to the nearest segment."""
    p, a, b = trail[:, None, :2], segs[None, :, :2], segs[None, :, 2:]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    return np.hypot(*np.moveaxis(p - (a + t[..., None] * ab), -1, 0)).min(axis=1)


def unstable_starts(c: Course, programs: list[str]) -> tuple[list, list]:
    """Trials whose steps or cause change, or whose score moves by more than 1e-6, when the
    start moves by 1e-9 in x, y or heading. Returns (ray-driven changes, collision ties): a
    change where the unshifted trail passes a segment at exactly 0.5, the collision distance,
    is a tie that rule 4 decides by one ulp, which no ray has to do with."""
    n, m = len(c.starts), len(SHIFTS)
    cases = [(c, tuple(s)) for s in c.starts.tolist()]
    cases += [(c, tuple(np.add(s, d))) for s in c.starts.tolist() for d in SHIFTS]
    res = coevo.simulate_batch(programs, cases)
    rays, ties = [], []
    for i, prog in enumerate(programs):
        for k in range(n):
            for j in range(m):
                a, b = (i, k), (i, n + k * m + j)
                if (res.steps[a], res.cause[a]) == (res.steps[b], res.cause[b]) and \
                        abs(res.score[a] - res.score[b]) <= SCORE_TOL:
                    continue
                trail = coevo.simulate(prog, c.segments, start=cases[k][1]).trail
                tie = bool(np.any(np.abs(clearance(trail[1:], c.segments) - 0.5) <= 1e-12))
                (ties if tie else rays).append((prog, cases[k][1], SHIFTS[j],
                                                int(res.steps[a]), int(res.steps[b])))
    return rays, ties


@pytest.fixture(scope="module")
def random_programs() -> list[str]:
    return [p.text for p in ramped_programs(np.random.default_rng(np.random.SeedSequence(7)), 300)]


@pytest.mark.parametrize(("name", "holds"), HOLDS)
def test_look_driven_trials_are_stable_under_1e_9_shifts(name, holds):
    rays, ties = unstable_starts(COURSES[name], LOOKERS)
    assert (not rays) == holds, rays
    if holds:  # they turn at once, so none runs into the collision tie below
        assert not ties
    else:  # open-40: seeing the axis segment edge-on hinges on x being exactly 20
        assert ("(turn (look-for-obstacle 0))", (20.0, 4.0, 0.25), (SHIFT, 0.0, 0.0), 300, 11) \
            in rays


@pytest.mark.parametrize(("name", "holds"), HOLDS)
def test_random_programs_are_stable_under_1e_9_shifts(random_programs, name, holds):
    rays, ties = unstable_starts(COURSES[name], random_programs)
    assert (not rays) == holds, rays[:5]
    if holds:
        # What does change on bilateral-c2 is one collision tie, reported to the
        # lead: from (12, 2) straight up, the 7th step ends at (12, 5.5), exactly 0.5 from
        # the chevron's apex (12, 6), and survives; 1e-9 further up it collides.
        assert ties and {(t[1], t[2]) for t in ties} == {((12.0, 2.0, 0.25), (0.0, SHIFT, 0.0))}
        assert {t[3:] for t in ties} == {(7, 6)}


# -- 4. mirror symmetry about x = 12 -----------------------------------------------------------

def mirror_violations(c: Course, axis: float, tol: float = 1e-12) -> list:
    """Segments whose mirror image about ``x = axis`` is not a segment of the course (either
    way round), and repeat starts whose mirror image is not a repeat start; the single start
    on the axis. Segments match to ``tol``: the decimal coordinates are mirror images, their
    doubles only to rounding (24 - 4.2 is not the double nearest 19.8)."""
    segs = c.segments
    flipped = np.column_stack([2 * axis - segs[:, 0], segs[:, 1], 2 * axis - segs[:, 2],
                               segs[:, 3]])
    same = np.abs(flipped[:, None, :] - segs[None, :, :]).max(-1) <= tol
    reversed_ = np.abs(flipped[:, None, [2, 3, 0, 1]] - segs[None, :, :]).max(-1) <= tol
    bad: list = [s.tolist() for s, ok in zip(segs, (same | reversed_).any(1), strict=True)
                 if not ok]
    repeat = {tuple(c.starts[i].tolist()) for i in c.meta["start_sets"]["bilat-repeat-1"]}
    bad += [s for s in repeat if (2 * axis - s[0], s[1], 0.5 - s[2]) not in repeat]
    single = single_start(c)
    if single != (2 * axis - single[0], single[1], 0.5 - single[2]):
        bad.append(single)
    return bad


@pytest.mark.parametrize(("name", "axis", "holds"), [("bilateral-c2", 12.0, True),
                                                     ("open-40", 12.0, False)])
def test_course_is_mirror_symmetric_about_x_12(name, axis, holds):
    bad = mirror_violations(COURSES[name], axis)
    assert (not bad) == holds, bad


def test_open_40_is_mirror_symmetric_about_its_own_axis():
    # the check is not merely failing on a course of another size
    assert mirror_violations(OPEN40, 20.0) == []


def mirrored(p: Program) -> str:
    """The program that, in the mirror world, computes the same values: every look and
    every turn takes the negated angle, and a turn's value is negated back."""
    def walk(i: int) -> tuple[str, int]:
        o, n = int(p.op[i]), int(p.arity[i])
        if o == oc.CONST:
            return format_number(float(p.value[i])), i + 1
        args, j = [], i + 1
        for _ in range(n):
            a, j = walk(j)
            args.append(a)
        if o == oc.TURN:
            return f"(- (turn (- {args[0]})))", j
        if o == oc.LOOK:
            return f"(look-for-obstacle (- {args[0]}))", j
        return "(" + " ".join([oc.NAMES[o], *args]) + ")", j

    return walk(0)[0]


#: A wall follower of a random pool (seed 13) that scores 0.83 from the single start.
FOLLOWER = ("(iflte 0.5 (* (look-for-obstacle (+ 0.01 0)) 2) (+ (iflte 2 (- 0.5 0) 0 0) "
            "(turn 0.1)) (% (iflte 0.5 (% 0.1 0.5) 2 (look-for-obstacle 0.5)) 0.01))")


def test_mirrored_program_from_the_mirrored_start_gives_the_mirrored_trail(pools):
    # the longest-lived of a random pool, so that the trails are long and turn both ways
    steps = coevo.simulate_batch(pools[1], BILATERAL).steps.min(axis=1)
    longest = [pools[1][i] for i in np.argsort(-steps, kind="stable")[:30]]
    programs = [*map(coevo.parse, [*LOOKERS, CIRCUMNAVIGATOR, FOLLOWER]), *longest]
    pairs = [(1, 3), (3, 1), (0, 0), (2, 2)]  # (11.75, 2) <-> (12.25, 2); the axis starts
    compared = 0
    for p in programs:
        q = mirrored(p)
        for k, m in pairs:
            a = coevo.simulate(p, BILATERAL.segments, start=tuple(BILATERAL.starts[k]))
            b = coevo.simulate(q, BILATERAL.segments, start=tuple(BILATERAL.starts[m]))
            assert (a.steps, a.cause, a.left, a.right) == (b.steps, b.cause, b.right, b.left), \
                (p.text, k)
            x, y, h = a.trail.T
            flipped = np.column_stack([24.0 - x, y, 0.5 - h])
            assert np.allclose(flipped, b.trail, rtol=0, atol=1e-9), (p.text, k)
            assert a.score == pytest.approx(b.score, abs=1e-12)
            compared += a.steps
    assert compared > 10_000  # long trails among them, not only early deaths
