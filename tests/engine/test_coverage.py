"""Coverage (docs/model.md, "Coverage and the other scores"): cells of side ``cell`` from the
arena's lower-left corner; ``cells`` = distinct cells among the trail's poses, start
included. The compiled kernel counts them without a trail; the reference engine counts its
trail's; here both are also held against counts made by hand or computed independently.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_equivalence import layouts, programs, starts

import coevo
from coevo.engine.batch import coverage_origin
from coevo.engine.reference import simulate_reference
from coevo.lang.generate import ramped_programs
from coevo.world.course import box_walls

BOX = box_walls(0.0, 0.0, 40.0, 40.0)
cells_sizes = st.one_of(st.sampled_from([1.0, 0.5, 2.0, 0.25, 3.0, 0.1]),
                        st.floats(0.05, 8.0, allow_nan=False))


def by_hand(trail: np.ndarray, cell: float, origin) -> int:
    return len({(math.floor((x - origin[0]) / cell), math.floor((y - origin[1]) / cell))
                for x, y in trail[:, :2].tolist()})


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(programs, layouts(), starts(), cells_sizes, st.booleans())
def test_cells_equal_the_reference_trails_count(prog, segs, start, cell, explicit):
    origin = (-0.3, 1.7) if explicit else None
    t = coevo.simulate(prog, segs, start=start, cell=cell, origin=origin)
    r = simulate_reference(prog, segs, start, cell=cell, origin=origin)
    assert t.cells == r.cells
    assert t.cells == by_hand(t.trail, cell, origin or coverage_origin(segs))
    b = coevo.simulate_batch([prog], [(segs, start)], cell=cell, origin=origin)
    assert b.cells.dtype == np.int64 and b.cells.shape == (1, 1)
    assert b.cells[0, 0] == t.cells


def test_default_origin_is_the_lower_left_corner_of_the_segments():
    assert coverage_origin(box_walls(-3.0, 2.0, 10.0, 20.0)) == (-3.0, 2.0)
    assert coverage_origin(np.array([[5.0, 7.0, 2.0, 9.0]])) == (2.0, 7.0)
    assert coverage_origin(np.zeros((0, 4))) == (0.0, 0.0)
    bil = coevo.course("bilateral")
    assert coverage_origin(bil.segments) == bil.arena[:2]


def test_circler_on_an_open_course():
    # (turn 2): +0.05 rev every step, then 0.5 forward: a 20-gon of side 0.5 (radius 1.598)
    start = (10.3, 10.3, 0.0)
    t = coevo.simulate("(turn 2)", np.zeros((0, 4)), start=start)
    assert (t.steps, t.cause) == (300, "survived")
    # the poses by hand: the 20 corners of the polygon, repeated
    x, y, h = start
    poses = [(x, y)]
    for _ in range(20):
        h += 0.05
        x += 0.5 * math.cos(2 * math.pi * h)
        y += 0.5 * math.sin(2 * math.pi * h)
        poses.append((x, y))
    # no corner within 1e-6 of a cell line (so rounding cannot decide the count)
    assert all(min(v - math.floor(v), math.ceil(v) - v) > 1e-6 for p in poses for v in p)
    expected = len({(math.floor(px), math.floor(py)) for px, py in poses})
    # the circle spans x 8.47..11.63 and y 10.30..13.46: the ring of the 4 x 4 block of
    # cells (8..11, 10..13) without its inner 2 x 2, which no corner enters
    assert expected == 16 - 4
    assert t.cells == expected
    assert simulate_reference("(turn 2)", np.zeros((0, 4)), start).cells == expected
    # cells of side 4: x stays in column 2 (8..12), y crosses 12: cells (2, 2) and (2, 3)
    assert coevo.simulate("(turn 2)", np.zeros((0, 4)), start=start, cell=4.0).cells == 2


def test_straight_run_along_x_counts_the_cells_its_segment_crosses():
    start = (1.3, 2.7, 0.0)
    t = coevo.simulate("(turn 0)", BOX, start=start)
    assert t.cause == "collision"
    x_end = t.trail[-1, 0]
    assert np.all(t.trail[:, 1] == 2.7) and 39.0 < x_end <= 39.5
    # the segment from x = 1.3 to x_end at y = 2.7 crosses the cells x = 1 .. floor(x_end)
    assert t.cells == math.floor(x_end) - math.floor(1.3) + 1 == 39
    assert coevo.simulate("(turn 0)", BOX, start=start, cell=2.0).cells == 20  # 0..19


def test_diagonal_run_counts_the_cells_its_segment_crosses():
    # heading 1/8 rev along y = x + 0.5: the line crosses cell lines at mid-edges, never a
    # corner, and spends 0.707 > 0.5 in each cell, so every cell it crosses holds a pose
    start = (2.25, 2.75, 0.125)
    t = coevo.simulate("(turn 0)", BOX, start=start)
    assert t.cause == "collision"
    (xs, ys), (xe, ye) = t.trail[0, :2], t.trail[-1, :2]
    assert abs((ye - xe) - 0.5) < 1e-9
    # cells a segment crosses: one, plus one per vertical and per horizontal line crossed
    crossed = 1 + (math.floor(xe) - math.floor(xs)) + (math.floor(ye) - math.floor(ys))
    assert t.cells == crossed
    assert t.cells == simulate_reference("(turn 0)", BOX, start).cells


def test_a_trial_that_dies_at_once_covers_its_start_cell():
    t = coevo.simulate("(+ (turn 0.05) (turn 0.05))", BOX, start=(5.5, 5.5, 0.0))
    assert (t.steps, t.cells) == (0, 1)


def test_poses_far_off_the_arena_and_tiny_cells():
    # an open course: 150 body lengths along +x from the origin
    t = coevo.simulate("0", np.zeros((0, 4)), start=(0.25, 0.25, 0.0))
    assert t.cells == 151  # x = 0.25 .. 150.25: cells 0 .. 150
    # cells of 1e-8: indices up to 1.5e10, beyond the kernel's packed keys (its slow path)
    for cell in (1e-8, 1e-300):
        t = coevo.simulate("0", np.zeros((0, 4)), start=(1e6, -1e6, 0.0), cell=cell)
        assert t.cells == by_hand(t.trail, cell, (0.0, 0.0)) == 301
    t = coevo.simulate("0", BOX, start=(20.0, 20.0, 0.25), cell=1e9)
    assert t.cells == 1


def test_batch_cells_shape_threads_and_origin():
    progs = ramped_programs(np.random.default_rng(8), 200)
    bil = coevo.course("bilateral")
    a = coevo.simulate_batch(progs, bil, threads=1, cell=0.5)
    b = coevo.simulate_batch(progs, bil, threads=2, cell=0.5)
    assert a.cells.shape == a.steps.shape == (200, len(bil.starts))
    assert a.cells.dtype == np.int64
    assert np.array_equal(a.cells, b.cells)
    assert (a.cells >= 1).all() and (a.cells <= a.steps + 1).all()
    for i in range(0, 200, 23):
        t = coevo.simulate(progs[i], bil, start=bil.starts[1], cell=0.5)
        assert a.cells[i, 1] == t.cells
    # shifting the origin by whole cells changes nothing; by half a cell it may
    c = coevo.simulate_batch(progs, bil, cell=0.5, origin=(-1.0, 3.0))
    assert np.array_equal(a.cells, c.cells)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "x"])
def test_bad_cell_sizes_are_refused(bad):
    with pytest.raises(ValueError, match="cell"):
        coevo.simulate("0", BOX, start=(20.0, 20.0, 0.0), cell=bad)
    with pytest.raises(ValueError, match="cell"):
        coevo.simulate_batch(["0"], [(BOX, (20.0, 20.0, 0.0))], cell=bad)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(st.integers(-6, 6), st.integers(-6, 6)), min_size=1, max_size=300),
       st.booleans())
def test_the_kernels_count_is_the_number_of_distinct_cells(cells, huge):
    """count_cells sorts packed keys with its own heapsort (not Numba's sort, for the
    compile time); with a cell beyond the key limit it compares pairs instead."""
    from coevo.engine.numba_engine import count_cells

    kx = np.array([float(a) for a, _ in cells] + [0.0])
    ky = np.array([float(b) for _, b in cells] + [0.0])
    if huge:
        kx[0] = 1e300
    keys = np.zeros(len(kx), np.int64)
    want = len({(x, y) for x, y in zip(kx[:-1].tolist(), ky[:-1].tolist(), strict=True)})
    assert count_cells(kx, ky, np.int64(len(cells)), keys) == want
