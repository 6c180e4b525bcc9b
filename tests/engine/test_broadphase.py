"""The broad phase and look reuse against the brute force: the same trials, bit for bit.

The brute force (``brute=True``: every segment for every ray and collision test, no look
reuse) is today's kernel; the broad phase must give the same steps, cause, turn sums, counts
and trails to the last bit. ``grid_from=0`` forces the grid on courses of any size (by
default it is skipped below ``GRID_FROM`` segments). Layouts cover the edge cases the grid
has: segments lying on its cell lines, rays along those lines, zero-length segments, starts
off the grid (open courses), and dense clutter.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_equivalence import programs, starts

import coevo
from coevo.engine import numba_engine as ne
from coevo.engine.reference import simulate_reference
from coevo.lang.generate import ramped_programs
from coevo.lang.program import parse
from coevo.world.course import box_walls

FIELDS = ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells")
SETTINGS = settings(max_examples=40, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def grid_of(segs: np.ndarray) -> tuple[float, float, float, int, int]:
    """``(x0, y0, cell, nx, ny)`` of the broad-phase grid built for ``segs``."""
    g_f, g_i, *_ = ne.build_broadphase(np.ascontiguousarray(segs, dtype=np.float64),
                                       np.array([0, len(segs)], dtype=np.int64))
    return float(g_f[0, 0]), float(g_f[0, 1]), float(g_f[0, 2]), int(g_i[0, 0]), int(g_i[0, 1])


def on_grid_lines(segs: np.ndarray, rng: np.random.Generator, k: int) -> np.ndarray:
    """``segs`` with up to ``k`` interior segments (after the 4 walls) replaced by segments
    lying on the grid's cell lines; the grid depends only on the bounding box (square
    walls) and the count, both kept, so they lie exactly on the lines of their own grid."""
    x0, y0, cell, nx, ny = grid_of(segs)
    lo, hi = segs[:, [0, 2]].min(), segs[:, [0, 2]].max()  # the walls' box, kept
    xs = [x for x in x0 + np.arange(1, nx) * cell if lo <= x <= hi]
    ys = [y for y in y0 + np.arange(1, ny) * cell if lo <= y <= hi]
    out = segs.copy()
    for j in range(4, min(len(segs), 4 + k)):
        if rng.random() < 0.5:
            ya, yb = sorted(rng.choice(ys, 2))
            out[j] = (rng.choice(xs), ya, rng.choice(xs), yb)
            out[j, 2] = out[j, 0]
        else:
            xa, xb = sorted(rng.choice(xs, 2))
            out[j] = (xa, rng.choice(ys), xb, 0.0)
            out[j, 3] = out[j, 1]
    assert grid_of(out)[:3] == (x0, y0, cell)
    return out


@st.composite
def clutter(draw, walls: bool = True):
    """A dense layout: random free segments, grid-snapped ones and zero-length ones."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(1, 140))
    a = rng.uniform(0, 40, (n, 2))
    ang = rng.uniform(0, 2 * np.pi, n)
    length = rng.uniform(0, 5, n)
    segs = np.column_stack([a, a + length[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])])
    if walls:
        segs = np.clip(segs, 0.0, 40.0)
    snap = rng.random(n) < 0.3
    segs[snap] = np.round(segs[snap])
    point = rng.random(n) < 0.05
    segs[point, 2:] = segs[point, :2]  # zero-length segments
    if walls:
        segs = np.vstack([box_walls(0, 0, 40, 40), segs])
    if walls and draw(st.booleans()) and len(segs) > 8:
        segs = on_grid_lines(segs, rng, 8)
    return np.ascontiguousarray(segs)


@st.composite
def grid_line_starts(draw, segs: np.ndarray):
    """A start on one of the grid's cell lines, heading along it (or a random start)."""
    x0, y0, cell, nx, ny = grid_of(segs)
    if draw(st.booleans()):
        return draw(starts())
    i = draw(st.integers(0, nx))
    j = draw(st.integers(0, ny))
    h = draw(st.sampled_from([0.0, 0.25, 0.5, 0.75, 0.125]))
    return (x0 + i * cell, y0 + j * cell + draw(st.sampled_from([0.0, 0.5 * cell])), h)


def assert_identical(a, b):
    for f in ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells"):
        assert getattr(a, f) == getattr(b, f), f
    assert a.trail.shape == b.trail.shape
    assert np.array_equal(a.trail, b.trail)


@SETTINGS
@given(programs, st.data())
def test_grid_equals_brute_force_bit_for_bit(prog, data):
    segs = data.draw(clutter(walls=data.draw(st.booleans())))
    start = data.draw(grid_line_starts(segs))
    brute = coevo.simulate(prog, segs, start=start, brute=True)
    assert_identical(coevo.simulate(prog, segs, start=start, grid_from=0), brute)
    assert_identical(coevo.simulate(prog, segs, start=start), brute)


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(programs, st.data())
def test_grid_equals_reference(prog, data):
    segs = data.draw(clutter())
    start = data.draw(grid_line_starts(segs))
    t = coevo.simulate(prog, segs, start=start, grid_from=0)
    r = simulate_reference(prog, segs, start)
    assert (t.steps, t.cause, t.left, t.right, t.cells) == (r.steps, r.cause, r.left, r.right,
                                                             r.cells)
    assert np.allclose(t.trail, r.trail, rtol=0, atol=1e-9)


def test_open_course_critters_off_the_grid():
    # segments in a small patch, critters starting far outside it and running through it
    rng = np.random.default_rng(4)
    a = rng.uniform(18, 22, (40, 2))
    segs = np.column_stack([a, a + rng.uniform(-1, 1, (40, 2))])
    progs = ramped_programs(np.random.default_rng(5), 150)
    progs += [parse("0"), parse("(turn 0.01)"), parse("(turn (look-for-obstacle 0))")]
    cases = [(segs, (0.0, 20.0, 0.0)), (segs, (-30.0, -30.0, 0.125)), (segs, (60.0, 19.5, 0.5)),
             (segs, (20.0, 60.0, 0.75)), (segs, (1e6, 1e6, 0.3))]
    a = coevo.simulate_batch(progs, cases, brute=True, threads=1)
    b = coevo.simulate_batch(progs, cases, grid_from=0, threads=1)
    for f in FIELDS:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    # some do cross the patch and die there
    assert (a.cause[:, :4] == 1).any()


LOOK_ARGS = ["0", "0.1", "-0.1", "0.5", "0.01", "2", "0.25"]


@st.composite
def look_heavy(draw):
    """A program of many looks in few directions, with turns between some of them."""
    looks = st.sampled_from(LOOK_ARGS).map(lambda a: f"(look-for-obstacle {a})")
    term = st.one_of(looks, looks, looks,
                     looks.map(lambda lk: f"(turn (* 0.01 {lk}))"),
                     st.tuples(looks, looks, looks, looks).map(
                         lambda t: f"(iflte {' '.join(t)})"))
    body = draw(st.lists(term, min_size=8, max_size=60))
    return parse(f"(turn (- (+ {' '.join(body)}) {len(body) / 2}))")


@SETTINGS
@given(look_heavy(), st.sampled_from(["bilateral", "clutter"]), st.integers(0, 3))
def test_look_reuse_is_bit_identical(prog, which, k):
    if which == "bilateral":
        course = coevo.course("bilateral")
        segs, start = course.segments, tuple(course.starts[k])
    else:
        rng = np.random.default_rng(k)
        a = rng.uniform(2, 38, (60, 2))
        segs = np.vstack([box_walls(0, 0, 40, 40),
                          np.column_stack([a, a + rng.uniform(-2, 2, (60, 2))])])
        start = (20.0, 20.0, 0.1 * k)
    brute = coevo.simulate(prog, segs, start=start, brute=True)
    assert_identical(coevo.simulate(prog, segs, start=start), brute)


@pytest.fixture(scope="module")
def dense():
    rng = np.random.default_rng(9)
    a = rng.uniform(1, 39, (128, 2))
    far = np.hypot(a[:, 0] - 20, a[:, 1] - 4) > 3
    a = a[far]
    segs = np.vstack([box_walls(0, 0, 40, 40),
                      np.column_stack([a, a + rng.uniform(-1.5, 1.5, a.shape)])])
    return coevo.Course("dense", segs, [[20, 4, 0.25], [20, 4, 0.0], [5, 35, 0.6]])


def test_batch_with_grid_same_on_any_thread_count_and_as_brute(dense):
    assert len(dense.segments) >= ne.GRID_FROM
    progs = ramped_programs(np.random.default_rng(2), 300)
    a = coevo.simulate_batch(progs, dense, threads=1)
    b = coevo.simulate_batch(progs, dense, threads=2)
    c = coevo.simulate_batch(progs, dense, brute=True, threads=2)
    for f in FIELDS:
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
        assert np.array_equal(getattr(a, f), getattr(c, f)), f
    assert a.critter_steps > 5000  # the workload is not trivially short


def test_grid_registers_every_segment_near_each_cell():
    """Every segment is listed in every cell its bounding box (grown by the margin) meets."""
    rng = np.random.default_rng(3)
    a = rng.uniform(0, 40, (80, 2))
    segs = np.ascontiguousarray(np.vstack([box_walls(0, 0, 40, 40),
                                           np.column_stack([a, a + rng.uniform(-4, 4, (80, 2))])]))
    g_f, g_i, cell_off, cell_seg, ang_off, ang_seg = ne.build_broadphase(
        segs, np.array([0, len(segs)], dtype=np.int64))
    x0, y0, cell, _, margin = g_f[0]
    nx, ny = g_i[0, :2]
    for i, (ax, ay, bx, by) in enumerate(segs):
        for jy in range(ny):
            for ix in range(nx):
                meets = (min(ax, bx) - margin <= x0 + (ix + 1) * cell
                         and max(ax, bx) + margin >= x0 + ix * cell
                         and min(ay, by) - margin <= y0 + (jy + 1) * cell
                         and max(ay, by) + margin >= y0 + jy * cell)
                k = jy * nx + ix
                if meets:
                    assert i in cell_seg[cell_off[k]:cell_off[k + 1]], (i, ix, jy)
    # and every non-degenerate segment is in the direction bucket of its own direction
    for i, (ax, ay, bx, by) in enumerate(segs):
        b = int(np.floor(ne._seg_angle(bx - ax, by - ay) / ne._BUCKET)) % ne._ANGLE_BUCKETS
        assert i in ang_seg[ang_off[b]:ang_off[b + 1]]


def _grid_args(segs: np.ndarray):
    grid = ne.build_broadphase(segs, np.array([0, len(segs)], dtype=np.int64))
    return grid, np.zeros(len(segs), np.int64), np.zeros(1, np.int64)


def _fog(d: float) -> float:
    return (1.0 - d / 15.0) ** 2 if d < 15.0 else 0.0


def assert_same_ray(segs, grid, mark, qid, px, py, dx, dy):
    brute = ne.ray_distance(segs, 0, len(segs), px, py, dx, dy)
    fast = ne.ray_distance_grid(segs, 0, len(segs), 0, grid, mark, qid, px, py, dx, dy)
    if brute < 15.0:
        assert fast == brute, (px, py, dx, dy, brute, fast)
    else:
        assert fast >= 15.0, (px, py, dx, dy, brute, fast)
    assert _fog(fast) == _fog(brute)


def test_rays_through_dense_clutter_and_along_grid_lines():
    rng = np.random.default_rng(12)
    a = rng.uniform(0, 40, (150, 2))
    segs = np.vstack([box_walls(0, 0, 40, 40),
                      np.clip(np.column_stack([a, a + rng.uniform(-3, 3, (150, 2))]), 0, 40)])
    segs = np.ascontiguousarray(on_grid_lines(segs, rng, 30))
    grid, mark, qid = _grid_args(segs)
    x0, y0, cell, nx, ny = grid_of(segs)
    for _ in range(6000):
        if rng.random() < 0.3:  # on a grid line (or node), along an axis or a diagonal
            px = x0 + rng.integers(0, nx + 1) * cell
            py = y0 + rng.integers(0, ny + 1) * cell if rng.random() < 0.5 else rng.uniform(0, 40)
            theta = rng.integers(0, 8) / 8
        else:
            px, py = rng.uniform(-5, 45, 2)
            theta = rng.uniform(-2, 2)
        dx, dy = ne.heading_vector(theta)
        assert_same_ray(segs, grid, mark, qid, px, py, dx, dy)


def test_near_collinear_segments_whose_brute_force_hit_is_rounding_noise():
    """A segment within 1e-15 of the ray's line and parallel to it: the brute force's
    crossing formula turns rounding into a 'hit' almost anywhere along the line, here nearer
    than the segment's near end. With an obstacle across the ray between that phantom hit
    and the segment, a grid walk would stop at the obstacle and miss the phantom; the grid
    must still agree with the brute force (such segments are tested wherever they lie: the
    direction buckets)."""
    rng = np.random.default_rng(13)
    a = rng.uniform(0, 40, (40, 2))
    clutter_segs = np.clip(np.column_stack([a, a + rng.uniform(-2, 2, (40, 2))]), 0, 40)
    cases = 0
    while cases < 40:
        px, py = rng.uniform(2, 38, 2)
        dx, dy = ne.heading_vector(rng.uniform(0, 1))
        ln, k = rng.uniform(2, 14), rng.uniform(0.5, 10)
        e1, e2 = rng.normal(0, 1e-15, 2)
        ax, ay = px + ln * dx - e1 * dy, py + ln * dy + e1 * dx
        bx, by = ax + k * dx - e2 * dy, ay + k * dy + e2 * dx
        ghost = np.array([[ax, ay, bx, by]])
        d = ne.ray_distance(ghost, 0, 1, px, py, dx, dy)
        if not d < ln - 0.5:
            continue
        m = 0.5 * (d + ln)  # a real obstacle across the ray between the phantom and the segment
        cx, cy = px + m * dx, py + m * dy
        blocker = [[cx - 0.3 * dy, cy + 0.3 * dx, cx + 0.3 * dy, cy - 0.3 * dx]]
        segs = np.ascontiguousarray(np.vstack([box_walls(-30, -30, 70, 70), clutter_segs,
                                               ghost, blocker]))
        if ne.ray_distance(segs, 0, len(segs), px, py, dx, dy) != d:
            continue  # the clutter is nearer still: not the case wanted
        cases += 1
        grid, mark, qid = _grid_args(segs)
        assert_same_ray(segs, grid, mark, qid, px, py, dx, dy)


def _boundary_heading(rng: np.random.Generator) -> tuple[float, float]:
    """A unit direction whose pseudo-angle lies within a few ulps of a direction bucket's
    edge ``k * _BUCKET`` (an exact binary fraction), on either side of it."""
    k = int(rng.integers(1, ne._ANGLE_BUCKETS))
    p = k * ne._BUCKET + rng.integers(-3, 4) * 2.0**-52
    # _seg_angle(sx, sy) = 1 - sx / (|sx| + sy) with sy >= 0: invert it for |sx| + sy = 1
    sx, sy = 1.0 - p, 1.0 - abs(1.0 - p)
    h = float(np.hypot(sx, sy))
    return sx / h, sy / h


def test_near_collinear_segments_at_a_direction_bucket_edge():
    """Mutant numba_engine.py:363 (a segment registered only in its own direction bucket, not
    its neighbours): a ray whose direction lies on a bucket's edge, against a segment within
    rounding of parallel to it, whose direction rounds into the next bucket. Its phantom hit
    (rounding noise of the crossing formula, as above) is nearer than a real obstacle, so
    the grid finds it only through the direction buckets; it must still equal the brute
    force, bit for bit."""
    rng = np.random.default_rng(29)
    # short segments far from the rays, so that the grid's cells are small (about 6 x 6):
    # the blocker's cell then ends the walk before the ghost's cells
    a = rng.uniform(-29, -20, (300, 2))
    far = np.column_stack([a, a + rng.uniform(-0.5, 0.5, (300, 2))])
    cases = across = 0
    while cases < 60:
        px, py = rng.uniform(2, 38, 2)
        dx, dy = _boundary_heading(rng)
        if rng.random() < 0.5:
            dx, dy = -dx, -dy
        ln, k = rng.uniform(2, 14), rng.uniform(0.5, 10)
        e1, e2 = rng.normal(0, 1e-15, 2)
        ax, ay = px + ln * dx - e1 * dy, py + ln * dy + e1 * dx
        bx, by = ax + k * dx - e2 * dy, ay + k * dy + e2 * dx
        ghost = np.array([[ax, ay, bx, by]])
        d = ne.ray_distance(ghost, 0, 1, px, py, dx, dy)
        if not d < ln - 0.5:
            continue
        m = 0.5 * (d + ln)
        cx, cy = px + m * dx, py + m * dy
        blocker = [[cx - 0.3 * dy, cy + 0.3 * dx, cx + 0.3 * dy, cy - 0.3 * dx]]
        segs = np.ascontiguousarray(np.vstack([box_walls(-30, -30, 70, 70), far, ghost,
                                               blocker]))
        if ne.ray_distance(segs, 0, len(segs), px, py, dx, dy) != d:
            continue
        bucket = [int(np.floor(ne._seg_angle(x, y) / ne._BUCKET)) % ne._ANGLE_BUCKETS
                  for x, y in ((dx, dy), (bx - ax, by - ay))]
        across += bucket[0] != bucket[1]
        cases += 1
        grid, mark, qid = _grid_args(segs)
        assert_same_ray(segs, grid, mark, qid, px, py, dx, dy)
    assert across >= 5  # the cases the test is for: ray and segment in neighbouring buckets
