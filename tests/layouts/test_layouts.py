"""Layouts: genome, validity rules (checked against independent constructions), variation."""

from __future__ import annotations

import dataclasses
import json
import math
from collections import Counter

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from layout_shapes import box_around

import coevo
from coevo.layouts import (
    REASONS,
    Layout,
    LayoutConfig,
    breed_layout,
    check_layout,
    circle_centre,
    free_region,
    load_layout,
    random_layout,
    turning_radius,
    vary,
)
from coevo.world.course import CourseError, box_walls

CFG = LayoutConfig()
#: the basic validity rules alone (no escape circle), for the tests of free_area / turning_circle
SPEC = LayoutConfig(escape_circle=False)
R = turning_radius()
CLEAR = 0.5 + R                      # clearance a turning circle's centre needs
# a configuration for hand-built traps: start in the middle, small area bound
TRAP = LayoutConfig(starts=((20.0, 20.0, 0.0),), start_clearance=0.6, min_free_area=5.0,
                    escape_circle=False)

FAST = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.too_slow])


# ---------------------------------------------------------------- independent constructions

def clearance(points, segments, arena) -> np.ndarray:
    """Exact distance from each point to the nearest segment or wall (written apart from
    coevo.layouts.validity)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    segs = np.vstack([box_walls(*arena), np.asarray(segments).reshape(-1, 4)])
    best = np.full(len(pts), np.inf)
    for x1, y1, x2, y2 in segs:
        dx, dy = x2 - x1, y2 - y1
        L2 = dx * dx + dy * dy
        t = ((pts[:, 0] - x1) * dx + (pts[:, 1] - y1) * dy) / L2 if L2 > 0 else 0.0
        t = np.clip(t, 0.0, 1.0)
        d = np.hypot(pts[:, 0] - (x1 + t * dx), pts[:, 1] - (y1 + t * dy))
        best = np.minimum(best, d)
    return best


def flood(mask: np.ndarray, seed: tuple[int, int]) -> np.ndarray:
    """4-connected component of ``mask`` holding ``seed``: runs along rows, then columns,
    until nothing changes."""
    reached = np.zeros_like(mask)
    if not mask[seed]:
        return reached
    reached[seed] = True

    def sweep(m, r):
        # label the runs of each row; a run is reached if any of its cells is
        starts = m & ~np.pad(m, ((0, 0), (1, 0)))[:, :-1]
        ids = np.cumsum(starts.ravel()).reshape(m.shape)
        hit = np.zeros(ids.max() + 1, dtype=bool)
        hit[ids[r & m]] = True
        return m & hit[ids]

    while True:
        new = sweep(mask, reached)
        new = sweep(mask.T, new.T).T
        if (new == reached).all():
            return reached
        reached = new


def grid_component(layout: Layout, cfg: LayoutConfig, start, h: float = 0.1):
    """Grid points (spacing h) connected to ``start`` through points of clearance >=
    0.5 + h/2 (so every grid edge walked is truly free: a sound under-approximation),
    with their clearances."""
    x0, y0, x1, y1 = cfg.arena
    xs = np.arange(x0 + h / 2, x1, h)
    ys = np.arange(y0 + h / 2, y1, h)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    clear = clearance(np.c_[gx.ravel(), gy.ravel()], layout.segments,
                      cfg.arena).reshape(gx.shape)
    mask = clear >= 0.5 + h / 2
    seed = (int(np.argmin(np.abs(xs - start[0]))), int(np.argmin(np.abs(ys - start[1]))))
    comp = flood(mask, seed)
    return comp, clear


def shapely_component(layout: Layout, cfg: LayoutConfig, start):
    """The start's free component by another route: fine buffers (64 per quarter), not
    inflated (so slightly larger than the true free space), subtracted one at a time."""
    x0, y0, x1, y1 = cfg.arena
    free = shapely.box(x0 + 0.5, y0 + 0.5, x1 - 0.5, y1 - 0.5)
    for s in layout.segments:
        free = free.difference(shapely.LineString(s.reshape(2, 2)).buffer(0.5, quad_segs=64))
    p = shapely.Point(start[0], start[1])
    for part in getattr(free, "geoms", [free]):
        if part.intersects(p):
            return part
    return shapely.Polygon()


def check_consistent(layout: Layout, cfg: LayoutConfig) -> str | None:
    """check_layout, and what its verdict implies, against the independent constructions."""
    reason = check_layout(layout, cfg)
    assert reason is None or reason in REASONS
    if reason is None:
        for start in cfg.starts:
            # the start's component really is large (another route gives the area)
            indep = shapely_component(layout, cfg, start)
            assert indep.area >= cfg.min_free_area
            assert free_region(layout, cfg, start).area >= cfg.min_free_area
            # and a critter really can circle there: a centre with the full clearance...
            c = circle_centre(layout, cfg, start)
            assert c is not None
            assert clearance([c], layout.segments, cfg.arena)[0] >= CLEAR - 1e-9
            # ...connected to the start
            assert indep.intersects(shapely.Point(c))
    elif reason == "turning_circle":
        for start in cfg.starts:
            comp, clear = grid_component(layout, cfg, start)
            if comp.any() and clear[comp].max() >= CLEAR + 0.02:
                continue            # this start has a circle; another one must lack it
            break
        else:
            pytest.fail("rejected for turning_circle, but every start reaches a circle")
    elif reason == "free_area":
        small = []
        for start in cfg.starts:
            indep = shapely_component(layout, cfg, start)
            small.append(indep.area < cfg.min_free_area + 0.01 * max(indep.length, 1.0))
        assert any(small), "rejected for free_area, but every start has the area"
    return reason


# ---------------------------------------------------------------- turning radius

def test_turning_radius_derived():
    assert turning_radius() == pytest.approx(0.5 / (2 * math.sin(math.pi * 0.05)))
    assert turning_radius() == pytest.approx(1.5981, abs=1e-4)
    # a regular 20-gon of side 0.5 has that circumradius
    assert turning_radius(1.0, 0.25) == pytest.approx(math.sqrt(0.5))
    with pytest.raises(ValueError):
        turning_radius(0.5, 0.0)


def test_turning_radius_is_the_engines_circle():
    trial = coevo.simulate("(turn 0.05)", box_walls(0, 0, 40, 40), start=(20, 20, 0.0),
                           step_limit=60)
    assert trial.cause == "survived"
    pts = trial.trail[:, :2]
    centre = pts[:20].mean(axis=0)
    assert np.allclose(np.hypot(*(pts - centre).T), R, atol=1e-9)


# ---------------------------------------------------------------- unit rules

def test_each_cheap_rule():
    ok = Layout([[5, 30, 10, 30]])
    assert check_layout(ok, CFG) is None
    assert check_layout(Layout([[5, 30, 45, 30]]), CFG) == "outside_arena"
    assert check_layout(Layout([[-0.1, 30, 5, 30]]), CFG) == "outside_arena"
    assert check_layout(Layout(np.zeros((0, 4))), CFG) == "segment_count"
    many = [[2 + 2.5 * i, 30, 3 + 2.5 * i, 30] for i in range(13)]
    assert check_layout(Layout(many), CFG) == "segment_count"
    assert check_layout(Layout([[5, 30, 5.5, 30]]), CFG) == "segment_length"
    assert check_layout(Layout([[5, 30, 18, 30]]), CFG) == "segment_length"
    lots = [[2, 10 + 3 * i, 14, 10 + 3 * i] for i in range(6)]      # 72 > 60
    assert check_layout(Layout(lots), CFG) == "material"


def test_segment_through_start_is_start_clearance():
    assert check_layout(Layout([[15, 4, 25, 4]]), CFG) == "start_clearance"
    # within the clearance but not through it
    assert check_layout(Layout([[15, 5.9, 25, 5.9]]), CFG) == "start_clearance"
    assert check_layout(Layout([[15, 6.01, 25, 6.01]]), CFG) is None


def test_box_around_start_is_free_area():
    box = Layout(box_around(20, 4, 3, 2.5))
    assert check_layout(box, SPEC) == "free_area"
    assert free_region(box, SPEC, SPEC.starts[0]).area < 30
    # a gap of 1.2 lets the centre out: valid
    assert check_layout(Layout(box_around(20, 4, 3, 2.5, gap=(2, 1.2))), SPEC) is None
    # a gap under 1 body length does not
    assert check_layout(Layout(box_around(20, 4, 3, 2.5, gap=(2, 0.95))), SPEC) == "free_area"


def test_small_box_is_turning_circle():
    cfg = dataclasses.replace(SPEC, min_free_area=1.0, start_clearance=1.5)
    assert check_layout(Layout(box_around(20, 4, 2, 2)), cfg) == "turning_circle"
    assert check_layout(Layout(box_around(20, 4, 2.2, 2.2)), cfg) is None


@pytest.mark.parametrize("delta,expected", [(-0.05, "turning_circle"), (0.05, None)])
def test_corridor_at_the_turning_circle(delta, expected):
    # a closed corridor 12 long, of inner width 2 * (0.5 + R) + delta
    w = 2 * CLEAR + delta
    cfg = dataclasses.replace(TRAP, min_free_area=20.0)
    corridor = Layout(box_around(20, 20, 6, w / 2))
    assert free_region(corridor, cfg, cfg.starts[0]).area > 20
    assert check_consistent(corridor, cfg) == expected
    # the engine agrees: a critter turning at the limit about the corridor's middle
    # survives in the wide one and not in the narrow one
    start = (20 + R, 20, 0.25 - 0.025)      # on the circle, heading along its first chord
    trial = coevo.simulate("(turn 0.05)", corridor.with_walls(cfg.arena), start=start)
    assert (trial.cause == "survived") == (expected is None)


def test_every_start_must_pass():
    cfg = dataclasses.replace(SPEC, starts=((20.0, 4.0, 0.25), (20.0, 30.0, 0.0)))
    ring = Layout(box_around(20, 30, 3, 3))
    assert check_layout(ring, cfg) == "free_area"
    assert check_layout(ring, dataclasses.replace(cfg, starts=cfg.starts[:1])) is None


def test_free_region_empty_when_start_blocked():
    cfg = dataclasses.replace(SPEC, start_clearance=0.0)
    lay = Layout([[15, 4, 25, 4]])
    assert free_region(lay, cfg, (20, 4, 0)).is_empty
    assert check_layout(lay, cfg) == "free_area"
    assert circle_centre(lay, cfg, (20, 4)) is None


# ---------------------------------------------------------------- genome

def test_key_canonical():
    a = Layout([[1, 2, 3, 4], [10, 10, 5, 5], [0.1, 7, 0.1, 2]])
    b = Layout([[0.1, 2, 0.1, 7], [3, 4, 1, 2], [5, 5, 10, 10]])
    assert a.key == b.key
    canon = np.array([[0.1, 2, 0.1, 7], [1, 2, 3, 4], [5, 5, 10, 10]])
    assert a.key == canon.tobytes().decode("latin-1")  # the canonical rows' bytes
    assert Layout([[-0.0, 1, 2, 3]]).key == Layout([[0.0, 1, 2, 3]]).key
    assert Layout([[1, 2, 3, 4.000000000000001]]).key != Layout([[1, 2, 3, 4]]).key
    assert a.count == 3
    assert a.material == pytest.approx(math.sqrt(8) + math.sqrt(50) + 5)


def test_layout_is_read_only_and_copies():
    src = np.array([[1.0, 2, 3, 4]])
    lay = Layout(src)
    src[0, 0] = 9
    assert lay.segments[0, 0] == 1
    with pytest.raises(ValueError):
        lay.segments[0, 0] = 5
    with pytest.raises(CourseError):
        Layout([[1, 2, 3, np.nan]])
    w = lay.with_walls(CFG.arena)
    assert w.shape == (5, 4) and w.flags.c_contiguous
    assert np.array_equal(w[:4], box_walls(*CFG.arena))
    assert lay.with_walls(CFG.arena) is w


def test_json_round_trip(tmp_path):
    lay, _ = random_layout(np.random.default_rng(3), CFG)
    path = tmp_path / "lay.json"
    path.write_text(lay.to_json(CFG, "lay3"))
    course = coevo.course(str(path))
    assert course.name == "lay3"
    assert np.array_equal(course.segments, lay.with_walls(CFG.arena))
    assert np.array_equal(course.starts, np.asarray(CFG.starts))
    assert course.arena == CFG.arena
    back = load_layout(path, CFG)
    assert back.key == lay.key
    assert np.array_equal(back.segments, lay.segments)
    c2 = lay.to_course(CFG, "x")
    assert np.array_equal(c2.segments, course.segments)
    # a bare segment list, walls in either direction, loads too
    walls = box_walls(*CFG.arena)[:, [2, 3, 0, 1]].tolist()
    text = json.dumps(walls + lay.segments.tolist())
    assert Layout.from_json_text(text, CFG).key == lay.key


@pytest.mark.parametrize("bad,match", [
    ("[1, 2, 3, NaN]", "segment 1 is not finite"),
    ("[1, 2, 3, Infinity]", "segment 1 is not finite"),
    ("[1, 2, -Infinity, 4]", "segment 1 is not finite"),
    ("[1, 2, 3]", "segment 1 must have 4 coordinates"),
    ("[1, 2, 3, 4, 5]", "segment 1 must have 4 coordinates"),
    ("[1, 2, 3, 41]", "segment 1 .* outside the arena"),
    ("[-1, 2, 3, 4]", "segment 1 .* outside the arena"),
    ("[1, 2, 3, true]", "segment 1 has a value that is not a number"),
    ("[1, 2, 3, \"4\"]", "segment 1 has a value that is not a number"),
    ("7", "segment 1 must be a list"),
])
def test_bad_layout_json_names_file_and_segment(tmp_path, bad, match):
    path = tmp_path / "bad.json"
    path.write_text('{"segments": [[5, 5, 6, 6], ' + bad + "]}")
    with pytest.raises(CourseError, match=match) as e:
        load_layout(path, CFG)
    assert str(path) in str(e.value)


def test_bad_layout_files(tmp_path):
    with pytest.raises(CourseError, match="no such layout file"):
        load_layout(tmp_path / "nope.json", CFG)
    p = tmp_path / "x.json"
    p.write_text("{not json")
    with pytest.raises(CourseError, match="not valid JSON"):
        load_layout(p, CFG)
    p.write_text('{"segments": [], "arena": [0, 0, 50, 50]}')
    with pytest.raises(CourseError, match="not the configured arena"):
        load_layout(p, CFG)
    p.write_text('{"starts": []}')
    with pytest.raises(CourseError, match="'segments'"):
        load_layout(p, CFG)


@pytest.mark.parametrize("change,match", [
    ({"arena": (0, 0, 0, 40)}, "x0 < x1"),
    ({"arena": (0, 0, 40)}, "4 numbers"),
    ({"starts": ()}, "at least one start"),
    ({"starts": ((50.0, 4.0, 0.0),)}, "inside the arena"),
    ({"starts": ((20.0, 0.2, 0.0),)}, "inside the arena"),
    ({"starts": ((20.0, 4.0),)}, "3 numbers"),
    ({"min_segments": 5, "max_segments": 4}, "min_segments <= max_segments"),
    ({"min_length": 0.0}, "0 < min_length"),
    ({"max_material": 0.5}, "max_material"),
    ({"p_add": 1.5}, "p_add is a probability"),
    ({"p_crossover": -0.1}, "p_crossover"),
    ({"sigma_move": -1.0}, "sigma_move"),
    ({"max_tries": 0}, "max_tries"),
    ({"max_segments": 2.5}, "integer"),
    ({"min_length": float("nan")}, "finite"),
])
def test_config_refuses(change, match):
    with pytest.raises(ValueError, match=match):
        dataclasses.replace(CFG, **change)


def test_config_normalises_lists():
    cfg = LayoutConfig(arena=[0, 0, 30, 30], starts=[[10, 10, 0]])
    assert cfg.arena == (0.0, 0.0, 30.0, 30.0)
    assert cfg.starts == ((10.0, 10.0, 0.0),)
    hash(cfg)


# ---------------------------------------------------------------- properties

seeds = st.integers(0, 2**32 - 1)


@FAST
@given(seeds)
def test_random_layout_valid_and_deterministic(seed):
    lay, rej = random_layout(np.random.default_rng(seed), CFG)
    again, rej2 = random_layout(np.random.default_rng(seed), CFG)
    assert lay.key == again.key and rej == rej2
    assert set(rej) <= set(REASONS)
    assert check_consistent(lay, CFG) is None


probs = st.floats(0.0, 1.0)


@FAST
@given(seeds, probs, probs, probs, probs, probs, probs, st.floats(0.0, 5.0))
def test_vary_gives_valid_or_a_reason(seed, pc, pe, pm, pr, pa, pd, sigma):
    cfg = dataclasses.replace(CFG, p_crossover=pc, p_move_endpoint=pe, p_move_segment=pm,
                              p_rotate_segment=pr, p_add=pa, p_delete=pd, sigma_move=sigma,
                              sigma_rotate=sigma / 10)
    rng = np.random.default_rng(seed)
    mother, _ = random_layout(rng, cfg)
    father, _ = random_layout(rng, cfg)
    for _ in range(20):
        child = vary(rng, mother, father, cfg)
        assert np.isfinite(child.segments).all()
        reason = check_layout(child, cfg)
        assert reason is None or reason in REASONS
        if reason is None:
            mother = child
    check_consistent(mother, cfg)


@FAST
@given(seeds)
def test_breed_layout_valid_new_and_counted(seed):
    rng = np.random.default_rng(seed)
    parents = [random_layout(rng, CFG)[0] for _ in range(2)]
    forbidden = {p.key for p in parents}
    child, rej = breed_layout(rng, parents[0], parents[1], CFG, forbidden)
    assert child.key not in forbidden
    assert check_layout(child, CFG) is None
    assert set(rej) <= set(REASONS) | {"duplicate"}
    again = breed_layout(np.random.default_rng(seed), parents[0], parents[1], CFG, forbidden)
    assert isinstance(again[1], Counter)


def test_breed_layout_gives_up_clearly():
    cfg = dataclasses.replace(CFG, p_crossover=0, p_move_endpoint=0, p_move_segment=0,
                              p_rotate_segment=0, p_add=0, p_delete=0, max_tries=50)
    lay, _ = random_layout(np.random.default_rng(1), cfg)
    with pytest.raises(RuntimeError, match="duplicate"):
        breed_layout(np.random.default_rng(1), lay, lay, cfg, {lay.key})


def test_random_layout_gives_up_clearly():
    cfg = dataclasses.replace(CFG, min_free_area=1e6, max_tries=20)
    with pytest.raises(RuntimeError, match="free_area"):
        random_layout(np.random.default_rng(1), cfg)


@st.composite
def traps(draw):
    """A rectangle about the middle start, perhaps with a gap, plus a few segments."""
    a = draw(st.floats(0.7, 4.5))
    b = draw(st.floats(0.7, 4.5))
    cx = 20 + draw(st.floats(-1, 1)) * (a - 0.6)
    cy = 20 + draw(st.floats(-1, 1)) * (b - 0.6)
    gap = draw(st.one_of(st.none(), st.tuples(st.integers(0, 3), st.floats(0.5, 1.3))))
    segs = box_around(cx, cy, a, b, gap)
    for _ in range(draw(st.integers(0, 2))):
        x, y = draw(st.floats(5, 35)), draw(st.floats(5, 35))
        ang = draw(st.floats(0, math.pi))
        L = draw(st.floats(1.0, 8.0))
        d = 0.5 * L * np.array([math.cos(ang), math.sin(ang)])
        segs.append([x - d[0], y - d[1], x + d[0], y + d[1]])
    return Layout(segs)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(traps())
def test_traps_agree_with_independent_geometry(layout):
    check_consistent(layout, TRAP)


def test_traps_cover_every_verdict():
    """The trap strategy's examples reach all three geometric verdicts (seeded)."""
    rng = np.random.default_rng(0)
    seen = Counter()
    for _ in range(300):
        a, b = rng.uniform(0.7, 4.5, 2)
        gap = None if rng.random() < 0.5 else (int(rng.integers(4)), rng.uniform(0.5, 1.3))
        seen[check_layout(Layout(box_around(20, 20, a, b, gap)), TRAP)] += 1
    assert seen["free_area"] and seen["turning_circle"] and seen[None]


def test_connected_shortcut_agrees_with_components(monkeypatch):
    """check_layout's shortcut for a connected free space (hole-free obstacles clear of the
    walls) gives the verdict of the general path through the components."""
    from coevo.layouts import validity

    rng = np.random.default_rng(7)
    layouts = []
    parents = [random_layout(rng, CFG)[0] for _ in range(10)]
    for _ in range(100):
        layouts.append(vary(rng, parents[rng.integers(10)], parents[rng.integers(10)], CFG))
    fast = [check_layout(lay, CFG) for lay in layouts]
    trap_layouts = [Layout(box_around(20, 20, a, b, gap)) for a, b, gap in
                    [(1.0, 3.0, None), (2.3, 2.3, (1, 1.2)), (4.0, 1.5, (0, 0.8)), (3, 3, None)]]
    fast_traps = [check_layout(lay, TRAP) for lay in trap_layouts]
    monkeypatch.setattr(validity, "_simple_holes", lambda blocked, g: False)
    assert [check_layout(lay, CFG) for lay in layouts] == fast
    assert [check_layout(lay, TRAP) for lay in trap_layouts] == fast_traps


def test_turning_circle_in_a_small_open_arena():
    """A free space that is connected but too cramped for the circle (the shortcut's own
    circle test), and one just roomy enough."""
    cfg = LayoutConfig(arena=(0, 0, 5, 5), starts=((1.0, 4.0, 0.0),), min_free_area=5.0,
                       escape_circle=False)
    lay = Layout([[2.5, 1.2, 2.5, 2.2]])
    assert check_consistent(lay, cfg) == "turning_circle"
    cfg6 = LayoutConfig(arena=(0, 0, 6, 6), starts=((1.0, 5.0, 0.0),), min_free_area=5.0,
                       escape_circle=False)
    lay6 = Layout([[1.2, 1.2, 2.2, 1.2]])
    assert check_consistent(lay6, cfg6) is None


def test_pickle_keeps_layout_read_only():
    import pickle

    lay, _ = random_layout(np.random.default_rng(11), CFG)
    back = pickle.loads(pickle.dumps(lay))
    assert back.key == lay.key and not back.segments.flags.writeable


# ---------------------------------------------------------------- the escape circle

def test_walls_past_the_clearance_on_both_sides_are_start_circle():
    """Segments beyond the start clearance can still wall in a critter that cannot turn on the
    spot: both limit circles blocked is "start_circle", and the engine agrees that neither
    (turn 1) nor (turn -1) survives; with one side a little farther away, that side's circle
    is clear and the critter circling to it survives all 300 steps."""
    x, y, h = CFG.starts[0]
    caged = Layout([[16.4, 1.0, 16.4, 9.0], [23.6, 1.0, 23.6, 9.0]])
    assert check_layout(caged, CFG) == "start_circle"
    assert check_layout(caged, SPEC) is None  # the basic rules alone let it through
    for prog in ("(turn 1)", "(turn -1)"):
        assert coevo.simulate(prog, caged.with_walls(CFG.arena), start=(x, y, h)).cause \
            == "collision"
    half = Layout([[16.2, 1.0, 16.2, 9.0], [23.6, 1.0, 23.6, 9.0]])
    assert check_layout(half, CFG) is None
    left = coevo.simulate("(turn 1)", half.with_walls(CFG.arena), start=(x, y, h))
    assert (left.steps, left.cause) == (300, "survived")


def test_escape_centres_are_where_the_engine_circles():
    from coevo.layouts.validity import escape_centres

    cfg = dataclasses.replace(CFG, starts=((20.0, 4.0, 0.25), (10.0, 30.0, -0.37)))
    centres = escape_centres(cfg)
    for i, start in enumerate(cfg.starts):
        for j, prog in enumerate(("(turn 1)", "(turn -1)")):
            t = coevo.simulate(prog, box_walls(*cfg.arena), start=start, step_limit=60)
            d = np.hypot(*(t.trail[:, :2] - centres[i, j]).T)
            assert np.allclose(d, R, atol=1e-9)


@FAST
@given(st.integers(0, 2**32 - 1))
def test_a_valid_layout_always_lets_a_critter_survive(seed):
    """The promise of the validity rules, checked in the engine: from every start, turning
    at the limit one way or the other survives the whole trial."""
    rng = np.random.default_rng(seed)
    a, _ = random_layout(rng, CFG)
    b, _ = random_layout(rng, CFG)
    for lay in (a, vary(rng, a, b, CFG)):
        if check_layout(lay, CFG) is not None:
            continue
        for start in CFG.starts:
            results = [coevo.simulate(p, lay.with_walls(CFG.arena), start=start)
                       for p in ("(turn 1)", "(turn -1)")]
            assert any(t.cause == "survived" and t.steps == 300 for t in results)


def test_free_area_between_half_the_bound_and_the_bound_is_refused():
    """Regions of 132 and 168 (the bound is 200): a halved bound would admit both."""
    cfg = LayoutConfig()
    # the start (20, 4) walled into a 12 x 13 box against the bottom wall: 11 x 12 for the
    # critter's centre, every other rule met
    box = Layout(np.array([[14, 0, 14, 6.5], [14, 6.5, 14, 13], [26, 0, 26, 6.5],
                           [26, 6.5, 26, 13], [14, 13, 26, 13]], dtype=float))
    area = free_region(box, cfg, cfg.starts[0]).area
    assert 100 < area < 200
    assert check_layout(box, cfg) == "free_area"
    assert check_layout(box, dataclasses.replace(cfg, min_free_area=area - 1)) is None
    # a 14 x 14 arena: the whole free space (connected, one hole) is about 13 x 13
    small = LayoutConfig(arena=(0, 0, 14, 14), starts=((7, 4, 0.25),))
    corner = Layout(np.array([[3, 10, 4, 10]], dtype=float))  # clear of the walls
    area = free_region(corner, small, small.starts[0]).area
    assert 100 < area < 200
    assert check_layout(corner, small) == "free_area"
    assert check_layout(corner, dataclasses.replace(small, min_free_area=area - 1)) is None


@settings(max_examples=200, deadline=None)
@given(st.lists(st.lists(st.one_of(st.floats(-1e6, 1e6),
                                   st.sampled_from([0.0, -0.0, 1e-310, 5e-324, 40.0])),
                         min_size=4, max_size=4), max_size=12))
def test_describe_many_is_describe(rows):
    """The births table's text of a layout: json.dumps of its segments, whichever way."""
    from coevo.layouts.species import LayoutSpecies, _json_rows

    assert _json_rows(rows) == json.dumps(rows)
    lay = Layout(np.array(rows, dtype=np.float64).reshape(-1, 4))
    sp = LayoutSpecies.__new__(LayoutSpecies)
    text, size, material = sp.describe_many([lay])
    d = sp.describe(lay)
    assert (text[0], size[0], material[0]) == (d["genome"], d["size"], d["material"])
