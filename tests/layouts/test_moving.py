"""Moving layouts (docs/dynamics.md): motion travels with its segment, and the validity rules
hold at every time of a trial (checked on the swept regions)."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import coevo
from coevo.layouts.genome import Layout, LayoutConfig, load_layout
from coevo.layouts.operators import breed_layout, random_layout, vary
from coevo.layouts.species import LayoutSpecies
from coevo.layouts.validity import check_layout
from coevo.pools.config import PoolConfig
from coevo.world.course import segments_at

MOVING = LayoutConfig(p_oscillate=0.6, p_blink=0.3, p_mutate_motion=0.3)
FAST = settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def test_static_config_draws_static_layouts_as_before():
    a, _ = random_layout(np.random.default_rng(3), LayoutConfig())
    b, _ = random_layout(np.random.default_rng(3), dataclasses.replace(LayoutConfig(),
                                                                        max_amplitude=1.0))
    assert a.motion is None and a.key == b.key


def test_a_segment_sweeping_over_the_start_is_refused():
    # 3 from the start (20, 4): fine at rest, but an amplitude of 2 brings it within 1
    seg = np.array([[15.0, 7.0, 25.0, 7.0]])
    assert check_layout(Layout(seg), LayoutConfig()) is None
    mot = np.array([[0.0, 1.0, 2.0, 50.0, 0.0, 0.0, 0.0, 0.0]])
    assert check_layout(Layout(seg, motion=mot), LayoutConfig()) == "start_clearance"
    mot[0, 2] = 0.5  # sweeps 2.5 .. 3.5 from the start: clear
    assert check_layout(Layout(seg, motion=mot), LayoutConfig()) is None
    # sweeping out of the arena
    out = np.array([[2.0, 30.0, 8.0, 30.0]])
    side = np.array([[1.0, 0.0, 2.5, 50.0, 0.0, 0.0, 0.0, 0.0]])
    assert check_layout(Layout(out, motion=side), LayoutConfig()) == "outside_arena"


@FAST
@given(st.integers(0, 2**32 - 1))
def test_valid_moving_layouts_are_valid_at_every_time(seed):
    rng = np.random.default_rng(seed)
    a, _ = random_layout(rng, MOVING)
    b, _ = random_layout(rng, MOVING)
    kid, _ = breed_layout(rng, a, b, MOVING)
    for lay in (a, b, kid):
        assert check_layout(lay, MOVING) is None
        for t in range(0, 301, 7):
            segs, _ = segments_at(lay.segments, lay.motion, float(t))
            assert check_layout(Layout(segs), MOVING) is None, (seed, t)


@FAST
@given(st.integers(0, 2**32 - 1))
def test_a_valid_moving_layout_lets_a_circler_survive(seed):
    rng = np.random.default_rng(seed)
    lay, _ = random_layout(rng, MOVING)
    course = lay.to_course(MOVING, "m")
    for start in MOVING.starts:
        results = [coevo.simulate(p, course, start=start) for p in ("(turn 1)", "(turn -1)")]
        assert any(t.steps == 300 for t in results)


def test_motion_travels_through_json_checkpoints_and_variation(tmp_path):
    rng = np.random.default_rng(5)
    lay = next(x for x in (random_layout(rng, MOVING)[0] for _ in range(50))
               if x.motion is not None)
    p = tmp_path / "l.json"
    p.write_text(lay.to_json(MOVING, "l"))
    back = load_layout(p, MOVING)
    assert back.key == lay.key and np.array_equal(back.motion, lay.motion)
    c = coevo.course(p)
    assert c.motion is not None and (c.motion[:4] == 0).all()
    sp = LayoutSpecies(PoolConfig(), MOVING)
    dec = sp.decode(json.loads(json.dumps(sp.encode(lay))))
    assert dec.key == lay.key
    assert "motion" in json.loads(sp.describe(lay)["genome"])
    # a segment's motion row moves with it: every row of a child is a parent's or a new one
    kid = vary(np.random.default_rng(1), lay, lay, dataclasses.replace(
        MOVING, p_add=0.0, p_mutate_motion=0.0))
    rows = {tuple(r) for r in lay.motion.tolist()}
    assert kid.motion is None or all(tuple(r) in rows for r in kid.motion.tolist())
    # a moving and a static layout of the same segments are different genomes
    assert Layout(lay.segments).key != lay.key
