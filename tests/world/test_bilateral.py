"""The shipped Bilateral course, calibrated by a search over a family of courses
(``docs/bilateral.md``): the targets that a test can hold.

1. every constant turner (net turn a constant ``c`` per step, ``0 < |c| <= 0.075``, made of
   one turn call or several) collides within 40 steps from each of the four starts, in both
   engines; and each start has a witness, a stored net-turn sequence that survives 300 steps,
   replayed in both engines;
2. no program of a random initial pool of 1000 (5 pools) reaches 0.64 from the single start;
3. no ray from a start runs along a segment (no start lies on a segment's line).

The fourth target, the paper's pattern over 30 unseen seeds, is a study
(``results/studies/paper-replication/``). The old reconstruction ``bilateral-c2`` fails
the first target (two-call circlers survive), which shows the check can fail.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import coevo
from coevo.engine.batch import replay_turns
from coevo.engine.reference import replay_reference, simulate_reference
from coevo.lang.generate import ramped_programs
from coevo.runs.config import read_toml
from coevo.runs.single import load_evolve_config
from coevo.world.course import Course, starts_on_segment_lines

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments"
DATA = Path(__file__).parent / "data" / "bilateral_witnesses.json"
BILATERAL = coevo.course("bilateral")
C2 = coevo.course("bilateral-c2")
SINGLE = BILATERAL.meta["start_sets"]["bilat-pool-1"]
REPEAT = BILATERAL.meta["start_sets"]["bilat-repeat-1"]

# -- the starts ---------------------------------------------------------------------------------


def test_starts_are_the_single_start_and_three_repeat_starts_within_a_third():
    assert (SINGLE, REPEAT) == ([0], [1, 2, 3]) and len(BILATERAL.starts) == 4
    d = np.hypot(*(BILATERAL.starts[REPEAT, :2] - BILATERAL.starts[0, :2]).T)
    assert np.all(d <= 1 / 3) and np.all(d > 0)
    assert BILATERAL.arena == (0.0, 0.0, 24.0, 24.0)


@pytest.mark.parametrize("name", ["bilat-pool-1", "bilat-repeat-1", "bilat-repeat-min",
                                  "bilat-noise-low", "bilat-noise-high",
                                  "bilat-repeat-noise-low", "bilat-repeat-noise-high"])
def test_the_paper_and_noise_experiments_run_on_the_calibrated_course(name):
    _, cases = load_evolve_config(read_toml(EXP / f"{name}.toml"), name)
    assert {c.name for c, _ in cases} == {"bilateral"}
    idx = SINGLE if len(cases) == 1 else REPEAT
    assert [s for _, s in cases] == [tuple(BILATERAL.starts[i].tolist()) for i in idx]


# -- 1. constant turners die, witnesses live ---------------------------------------------------

TURN_LIMIT, WHIPLASH = 0.05, 0.075
CONSTANTS = sorted({*(round(k * 0.0025, 6) for k in range(-30, 31) if k),
                    0.0005, -0.0005, 0.001, -0.001, 0.074, -0.074})


def turners(c: float) -> list[str]:
    """Programs whose net turn is ``c`` every step: one call (bare, and beside a look whose
    value is dropped) where ``|c| <= 0.05``; halves; thirds; the limit plus the rest, with
    the first call asking far beyond it (clamped)."""
    def num(v: float) -> str:
        return repr(float(v))

    out = []
    if abs(c) <= TURN_LIMIT:
        out += [f"(turn {num(c)})", f"(+ (look-for-obstacle 0.1) (turn {num(c)}))"]
    out.append(f"(+ (turn {num(c / 2)}) (turn {num(c - c / 2)}))")
    out.append(f"(+ (turn {num(c / 3)}) (turn {num(c / 3)}) (turn {num(c - 2 * (c / 3))}))")
    if abs(c) > TURN_LIMIT:
        s = math.copysign(TURN_LIMIT, c)
        out.append(f"(+ (turn {num(s * 40)}) (turn {num(c - s)}))")
    return out


def test_the_turners_turn_by_their_constant():
    for c in (0.074, -0.06, 0.03, -0.0005):
        for p in turners(c):
            t = coevo.simulate(p, np.zeros((0, 4)), start=(0.0, 0.0, 0.0), step_limit=3)
            assert t.cause == "survived" and np.allclose(np.diff(t.trail[:, 2]), c,
                                                         rtol=0, atol=1e-12), p


def turner_survivors(c: Course, within: int = 40) -> list:
    progs = [p for k in CONSTANTS for p in turners(k)]
    res = coevo.simulate_batch(progs, c, step_limit=within + 1)
    return [(progs[i], j, int(res.steps[i, j]), res.cause_names[i, j])
            for i in range(len(progs)) for j in range(len(c.starts))
            if res.cause_names[i, j] != "collision" or res.steps[i, j] >= within]


def test_every_constant_turner_collides_within_40_steps_from_every_start():
    assert turner_survivors(BILATERAL) == []


def test_the_turner_check_fails_on_bilateral_c2():
    # the old course: circlers such as (+ (turn 0.025) (turn 0.025)) circle out the trial
    bad = turner_survivors(C2)
    assert bad and any(s[2] >= 40 for s in bad)


def test_every_constant_turner_collides_within_40_steps_in_the_reference_engine():
    progs = [turners(k)[-1] for k in CONSTANTS]  # a split one each: several calls per step
    fast = coevo.simulate_batch(progs, BILATERAL, step_limit=41)
    for i, p in enumerate(progs):
        for j, s in enumerate(BILATERAL.starts.tolist()):
            t = simulate_reference(p, BILATERAL.segments, s, step_limit=41)
            assert (t.cause, t.steps) == (fast.cause_names[i, j], fast.steps[i, j]), (p, j)
            assert t.cause == "collision" and t.steps < 40, (p, j)


@pytest.fixture(scope="module")
def witnesses() -> dict:
    return json.loads(DATA.read_text())


def test_witnesses_are_for_this_course(witnesses):
    assert witnesses["course"] == "bilateral"
    assert witnesses["starts"] == BILATERAL.starts.tolist()
    assert witnesses["segments"] == BILATERAL.segments.tolist()


@pytest.mark.parametrize("k", range(4))
def test_each_start_has_a_witness_surviving_300_steps_in_both_engines(witnesses, k):
    turns = np.array(witnesses["turns"][k])
    assert turns.shape == (300,) and np.abs(turns).max() <= WHIPLASH
    start = tuple(BILATERAL.starts[k])
    assert replay_turns(turns, BILATERAL, start) == (300, "survived")
    assert replay_reference(turns, BILATERAL.segments, start) == (300, "survived")
    # and the replay can fail: the same turns from a start the witness was not made for
    # (or its mirror image) run into a wall
    other = tuple(BILATERAL.starts[(k + 1) % 4]) if k else (start[0], start[1], 0.30)
    flipped = -turns
    assert replay_turns(flipped, BILATERAL, start)[1] == "collision" or \
        replay_turns(turns, BILATERAL, other)[1] == "collision"


# -- 2. no random pool reaches 0.64 from the single start -------------------------------------

def initial_pool(seed: int) -> list:
    """The initial pool ``bilat-pool-1`` draws with ``seed`` (its generator settings, the
    first of the three streams spawned from the seed)."""
    cfg, _ = load_evolve_config(read_toml(EXP / "bilat-pool-1.toml"), "bilat-pool-1")
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[0])
    return ramped_programs(rng, cfg.pool_size, cfg.generator)


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5])
def test_no_random_program_reaches_0_64_from_the_single_start(seed):
    pool = initial_pool(seed)
    assert len(pool) == 1000
    single = [(BILATERAL, tuple(BILATERAL.starts[0].tolist()))]
    fit = coevo.simulate_batch(pool, single).score[:, 0]
    assert 0.0 < fit.max() < 0.64, fit.max()


# -- 3. no ray from a start runs along a segment ----------------------------------------------

def test_no_start_lies_on_a_segment_line():
    assert starts_on_segment_lines(BILATERAL) == []
    # the check can fail: a start moved onto the line of the first wall
    moved = Course("moved", BILATERAL.segments, [[5.0, 0.0, 0.25]], arena=BILATERAL.arena)
    assert starts_on_segment_lines(moved)


# -- the course is the family's member it says it is --------------------------------------------

def test_the_interior_obstacles_are_mirrored_about_x_12():
    """Every segment has its mirror image about x = 12 in the course, except those of the
    start's structure below the chevron's top: the inner ring's bottom edge either side of
    the opening (wider on the right), the chevron, the pocket's wall and the slot's post."""
    segs = BILATERAL.segments
    flipped = np.column_stack([24 - segs[:, 0], segs[:, 1], 24 - segs[:, 2], segs[:, 3]])
    match = (np.abs(flipped[:, None, :] - segs[None]).max(-1) <= 1e-9) \
        | (np.abs(flipped[:, None, [2, 3, 0, 1]] - segs[None]).max(-1) <= 1e-9)
    lone = segs[~match.any(1)]
    params = BILATERAL.meta["params"]
    apex_y, t = params["start_y"] + params["apex_ahead"], math.radians(params["apex_angle"])
    top = apex_y + max((params["apex_dx"] + params["opening"]) / math.tan(t),
                       params["arm_length"] * math.cos(t)) + 1e-9
    low = np.maximum(lone[:, 1], lone[:, 3]) <= top
    assert low.all(), lone[~low]
    assert 1 <= len(lone) <= 8


def test_shipped_json_is_the_family_member_of_its_params():
    import sys

    sys.path.insert(0, str(ROOT / "benchmarks"))
    try:
        from bilateral_family import BilateralParams, make_course
    finally:
        sys.path.remove(str(ROOT / "benchmarks"))
    c = make_course(BilateralParams(**BILATERAL.meta["params"]))
    assert c.segments.tolist() == BILATERAL.segments.tolist()
    assert c.starts.tolist() == BILATERAL.starts.tolist()
