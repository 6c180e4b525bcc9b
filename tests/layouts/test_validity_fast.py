"""check_layout's static path (one compiled call for the cheap rules, Shapely through
``shapely.lib``, each geometry built once) against the plain implementation it replaced,
``tests/validity_ref.py`` (a frozen copy): the same verdict on every layout and config."""

from __future__ import annotations

import dataclasses
import math
from collections import Counter

import numpy as np
import pytest
import shapely
import validity_ref as ref
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from layout_shapes import box_around

from coevo.arrays import readonly
from coevo.layouts import validity
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.operators import random_layout, vary
from coevo.layouts.validity import REASONS, check_layout
from coevo.pools.pairwise import pairwise_sum

CFG = LayoutConfig()
#: configurations that bring out every reason on the layouts of CFG's arena
CONFIGS = [
    CFG,
    LayoutConfig(escape_circle=False),
    LayoutConfig(starts=((20.0, 20.0, 0.0), (5.0, 5.0, 0.1), (35.0, 35.0, 0.6)),
                 start_clearance=0.6, min_free_area=1300.0),
    LayoutConfig(starts=((20.0, 20.0, 0.3),), start_clearance=0.6, min_free_area=5.0,
                 escape_circle=False, min_segments=0),
    LayoutConfig(starts=((3.0, 3.0, 0.0), (37.0, 20.0, 0.5)), start_clearance=1.0,
                 min_free_area=600.0, min_length=1e-12, max_length=30.0, max_material=120.0),
]
#: small arenas (walls near everything) and degenerate bounds, for the random segments
SMALL = [
    LayoutConfig(arena=(0.0, 0.0, 8.0, 8.0), starts=((2.0, 2.0, 0.1),), min_segments=0,
                 min_length=1e-12, max_length=12.0, max_material=60.0, start_clearance=0.6,
                 min_free_area=3.0, escape_circle=False),
    LayoutConfig(arena=(0.0, 0.0, 8.0, 8.0), starts=((4.0, 4.0, 0.0), (1.0, 7.0, 0.5)),
                 min_segments=0, min_length=1e-12, max_length=12.0, max_material=60.0,
                 start_clearance=0.5, min_free_area=2.0),
    LayoutConfig(arena=(0.0, 0.0, 4.0, 5.0), starts=((1.0, 1.0, 0.0),), min_segments=0,
                 min_length=1e-12, start_clearance=0.5, min_free_area=1.0, escape_circle=False),
    LayoutConfig(arena=(-3.0, 1.0, 13.0, 11.0), starts=((5.0, 6.0, 0.25),), min_segments=1,
                 min_length=1e-12, max_length=20.0, max_material=40.0, start_clearance=0.75,
                 min_free_area=20.0),
]


def agree(layouts, cfg) -> Counter:
    got = [check_layout(lay, cfg) for lay in layouts]
    want = [ref.check_layout(lay, cfg) for lay in layouts]
    bad = [(i, g, w) for i, (g, w) in enumerate(zip(got, want, strict=True)) if g != w]
    assert not bad, bad[:10]
    return Counter(want)


def offspring(seed: int, n: int) -> list[Layout]:
    """``n`` offspring (valid or not) of random valid parents, some varied hard, and traps."""
    rng = np.random.default_rng(seed)
    hard = dataclasses.replace(CFG, p_add=0.9, p_delete=0.9, sigma_move=4.0,
                               p_move_segment=0.9, p_rotate_segment=0.9)
    parents = [random_layout(rng, CFG)[0] for _ in range(12)]
    out = []
    for i in range(n):
        a, b = rng.integers(len(parents), size=2)
        out.append(vary(rng, parents[a], parents[b], hard if i % 2 else CFG))
    for _ in range(n // 4):  # walled in about a start, in pieces
        cx, cy = (20.0, 20.0) if rng.random() < 0.5 else (20.0, 4.0)
        a, b = rng.uniform(0.6, 5.0, 2)
        gap = None if rng.random() < 0.4 else (int(rng.integers(4)), rng.uniform(0.3, 2.0))
        segs = np.array(box_around(cx, cy, a, b, gap))
        segs = np.clip(segs + rng.normal(0, 0.05, segs.shape) * (rng.random() < 0.5), 0, 40)
        out.append(Layout(segs))
    return out


def test_offspring_and_traps_agree_with_the_reference_on_every_reason():
    seen = Counter()
    lays = offspring(3, 600)
    for cfg in CONFIGS:
        seen += agree(lays, cfg)
    assert set(seen) == {None, *REASONS}, seen


def test_the_components_path_agrees_with_the_reference(monkeypatch):
    """With the connected-space shortcut off in both, every layout takes the general path."""
    lays = offspring(5, 150)
    monkeypatch.setattr(validity, "_simple_holes", lambda blocked, g: False)
    monkeypatch.setattr(ref, "_simple_holes", lambda blocked, g: False)
    seen = Counter()
    for cfg in CONFIGS:
        seen += agree(lays, cfg)
    assert seen["free_area"] and seen["turning_circle"] and seen[None]


def _specials(cfg: LayoutConfig, axis: int) -> list[float]:
    """Coordinates where the rules change their minds: the walls and the free box's edges,
    the starts and their clearance and circle bounds, the centre box's edges."""
    lo, hi = cfg.arena[axis], cfg.arena[axis + 2]
    c = 0.5 + validity.turning_radius()
    out = [lo, hi, lo + 0.5, hi - 0.5, lo + c, hi - c, lo + 1.0, hi - 1.0,
           np.nextafter(lo, -np.inf), np.nextafter(hi, np.inf)]
    for s in cfg.starts:
        v = s[axis]
        out += [v, v + cfg.start_clearance, v - cfg.start_clearance, v + c, v - c,
                v + 2 * c, v - 2 * c, v + 0.5, v - 0.5]
    return out


def _half(v: int) -> float:
    return v / 2


#: the coordinate strategies, built once per config and axis (by the config's repr, which
#: keeps -0.0 apart from 0.0): hypothesis spends most of a fresh strategy's time validating
#: it, and the examples draw thousands of coordinates
_COORDS: dict[tuple[str, int], st.SearchStrategy[float]] = {}


def coords(cfg: LayoutConfig, axis: int) -> st.SearchStrategy[float]:
    key = (repr(cfg), axis)
    if key not in _COORDS:
        lo, hi = cfg.arena[axis], cfg.arena[axis + 2]
        _COORDS[key] = st.one_of(
            st.sampled_from(_specials(cfg, axis)),
            st.floats(lo, hi),
            st.integers(int(2 * lo), int(2 * hi)).map(_half),
            st.floats(lo - 1.0, hi + 1.0))
    return _COORDS[key]


SMALL_CONFIGS = st.sampled_from(SMALL)
ANY_CONFIG = st.sampled_from(SMALL + CONFIGS)
KINDS = st.sampled_from(("free", "near", "near", "axis", "short"))
#: ... and the degenerate ones, in a quarter of the examples
KINDS_DEGENERATE = st.sampled_from(("free", "near", "near", "axis", "short", "zero", "tiny"))
TINY_STEP = st.sampled_from((1e-9, 0.0, -1e-6))


@st.composite
def segment_rows(draw, cfg: LayoutConfig | None = None, most: int = 10):
    """Segments about ``cfg``'s arena and starts: on the walls and bounds, tiny, axis-aligned,
    short or anything (drawn from the SMALL configs when ``cfg`` is None)."""
    if cfg is None:
        cfg = draw(SMALL_CONFIGS)
    k = draw(st.integers(0, most))
    kinds = KINDS_DEGENERATE if draw(st.integers(0, 3)) == 0 else KINDS
    reach = cfg.max_length / 1.5
    rows = []
    for _ in range(k):
        x1, y1 = draw(coords(cfg, 0)), draw(coords(cfg, 1))
        kind = draw(kinds)
        if kind == "zero":  # refused by min_length (> 0), before any geometry
            x2, y2 = x1, y1
        elif kind == "tiny":  # nearly a point, long enough for the SMALL configs
            x2, y2 = x1 + draw(TINY_STEP), y1 + 1e-9
        elif kind == "axis":
            x2, y2 = ((draw(coords(cfg, 0)), y1) if draw(st.booleans())
                      else (x1, draw(coords(cfg, 1))))
        elif kind == "short":
            x2, y2 = x1 + draw(st.floats(-1.5, 1.5)), y1 + draw(st.floats(-1.5, 1.5))
        elif kind == "near":
            x2, y2 = x1 + draw(st.floats(-reach, reach)), y1 + draw(st.floats(-reach, reach))
        else:
            x2, y2 = draw(coords(cfg, 0)), draw(coords(cfg, 1))
        rows.append([x1, y1, x2, y2])
    segs = np.array(rows, dtype=np.float64).reshape(-1, 4)
    if draw(st.integers(0, 4)):  # mostly inside the arena (on its walls included)
        x0, y0, x1, y1 = cfg.arena
        segs = np.clip(segs, [x0, y0, x0, y0], [x1, y1, x1, y1])
    return segs


@st.composite
def config_and_segments(draw):
    cfg = draw(ANY_CONFIG)
    return cfg, draw(segment_rows(cfg, 4 if cfg.arena == (0.0, 0.0, 4.0, 5.0) else 8))


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(config_and_segments())
def test_random_segments_near_walls_and_starts_agree(case):
    cfg, segs = case
    lay = Layout(segs)
    assert check_layout(lay, cfg) == ref.check_layout(lay, cfg)


@settings(max_examples=100, deadline=None)
@given(segment_rows(), st.sampled_from(SMALL), st.integers(0, 55),
       st.sampled_from([math.nan, math.inf, -math.inf]))
def test_non_finite_coordinates_are_outside_in_both(segs, cfg, where, bad):
    """A Layout refuses them; forced in anyway, both say outside_arena."""
    segs = np.vstack([segs, [[1.0, 1.0, 2.0, 2.0]]])
    segs.reshape(-1)[where % segs.size] = bad
    lay = Layout(np.zeros((1, 4)))
    segs.setflags(write=False)
    object.__setattr__(lay, "segments", segs)
    assert check_layout(lay, cfg) == ref.check_layout(lay, cfg) == "outside_arena"


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(0, 128))
def test_pairwise_sum_is_numpys_sum_bit_for_bit(seed, n):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, 10, n) * 10.0 ** rng.integers(-6, 6, n)
    got, want = pairwise_sum(a, 0, len(a)), a.sum()
    assert np.float64(got).view(np.int64) == np.float64(want).view(np.int64)


@settings(max_examples=100, deadline=None)
@given(segment_rows().filter(len))
def test_the_wkb_lines_are_shapelys_multilinestrings(segs):
    want = shapely.multilinestrings(segs.reshape(-1, 2, 2))
    got = validity._multilines(segs)
    assert got.wkb == want.wkb
    assert shapely.get_coordinates(got).tobytes() == shapely.get_coordinates(want).tobytes()
    assert shapely.get_coordinate_dimension(got) == 2


@pytest.mark.parametrize("cfg", CONFIGS + SMALL)
def test_an_empty_layout_agrees(cfg):
    lay = Layout(np.zeros((0, 4)))
    assert check_layout(lay, cfg) == ref.check_layout(lay, cfg)


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([1.0, 1e155, 1e200]))
def test_the_early_exit_clearance_is_min_distance_compared(seed, scale):
    """_is_clear stops at the first pair that decides; the verdict is min_distance's, NaN
    (overflowing squares) included."""
    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(1, 30)), int(rng.integers(1, 12))
    pts = rng.uniform(-5, 45, (n, 2)) * (scale if rng.random() < 0.5 else 1.0)
    segs = rng.uniform(0, 40, (k, 4)) * scale
    if rng.random() < 0.3:
        segs[0, 2:4] = segs[0, 0:2]
        pts[0] = segs[-1, 0:2]
    need = float(rng.choice([0.0, 2.098, 5.0, 1e150, np.median(pts)]))
    want = validity.min_distance(pts, segs) >= need
    ro = readonly(segs)  # as check_layout passes a layout's segments: the runs' signature
    got = [validity._is_clear(x, y, ro, need) for x, y in pts]
    assert got == want.tolist()


@pytest.mark.parametrize("k", [7, 8, 9, 17, 128, 129, 150, 257])
def test_the_material_bound_to_the_last_bit(k):
    """The material at exactly the bound passes, a bit less fails, in both; beyond 128
    segments the sum is numpy's own (_material)."""
    rng = np.random.default_rng(k)
    x = rng.uniform(1.0, 39.0, k)
    y0 = rng.uniform(10.0, 30.0, k)
    segs = np.c_[x, y0, x + rng.uniform(-0.3, 0.3, k), y0 + rng.uniform(0.1, 0.4, k)]
    segs = np.clip(segs, 0.0, 40.0)
    total = np.hypot(segs[:, 2] - segs[:, 0], segs[:, 3] - segs[:, 1]).sum()
    lay = Layout(segs)
    for bound, want in ((total, None), (np.nextafter(total, 0.0), "material")):
        cfg = LayoutConfig(max_segments=300, min_length=0.05, max_length=12.0,
                           max_material=float(bound), start_clearance=0.5,
                           min_free_area=1.0, escape_circle=False)
        got = check_layout(lay, cfg)
        assert got == ref.check_layout(lay, cfg)
        if want == "material":
            assert got == "material"
        else:
            assert got != "material"


# -- sure acceptance (validity._surely_valid) --------------------------------------------
def shapely_says(lay: Layout, cfg: LayoutConfig):
    """check_layout's verdict with the sure acceptance off: the Shapely rules decide."""
    validity._SURE = False
    try:
        return check_layout(lay, cfg)
    finally:
        validity._SURE = True


def taken_as_sure(lay: Layout, cfg: LayoutConfig) -> bool:
    """Whether check_layout accepts ``lay`` on _surely_valid's word, without Shapely."""
    if lay.motion is not None:
        return False
    g = validity._geometry(cfg)
    s = lay.segments
    code, cand, _ = validity._static_rules(s, g.pts, g.prm, validity._material(s))
    return bool(code < 0 and len(cand)
                and validity._surely_valid(s, g.starts, g.acc, validity.SURE_MARGIN))


HAIRS = st.sampled_from((0.0, 1e-12, -1e-12, 1e-9, -1e-9, 1e-7, -1e-7, 2e-7, 1e-5, 1e-3))
NEAR_KINDS = st.sampled_from(("wall", "pair", "free"))
NEAR_CONFIGS = st.sampled_from(CONFIGS[:2] + SMALL[3:])


@st.composite
def near_misses(draw):
    """Buffers a hair from touching each other or the free box's side (within 1e-3 to
    1e-12 of it, on either side), in chains and loops, about the first start."""
    cfg = draw(NEAR_CONFIGS)
    g = validity._geometry(cfg)
    r = g.r_free
    x0, y0, x1, y1 = cfg.arena
    eps = HAIRS
    rows = []
    sx, sy = cfg.starts[0][:2]
    cx, cy = sx + draw(st.floats(-6, 6)), sy + draw(st.floats(2.5, 9))
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(NEAR_KINDS)
        L = draw(st.floats(1.0, 6.0))
        a = draw(st.floats(0, math.pi))
        dx, dy = 0.5 * L * math.cos(a), 0.5 * L * math.sin(a)
        if kind == "wall":  # its end just inside or outside the free box's reach
            side = draw(st.integers(0, 3))
            px = [x0 + 0.5 + r, x1 - 0.5 - r][side % 2]
            py = [y0 + 0.5 + r, y1 - 0.5 - r][side % 2]
            e = draw(eps)
            if side < 2:
                x, y = px + (e if side == 0 else -e), cy + draw(st.floats(-8, 8))
                rows.append([x, y, x + (2 * dx if side == 0 else -2 * dx), y + 2 * dy])
            else:
                x, y = cx + draw(st.floats(-8, 8)), py + (e if side == 2 else -e)
                rows.append([x, y, x + 2 * dx, y + (2 * dy if side == 2 else -2 * dy)])
        elif kind == "pair" and rows:  # parallel to the last one, 2 r (+ a hair) away
            bx1, by1, bx2, by2 = rows[-1]
            ux, uy = bx2 - bx1, by2 - by1
            n = math.hypot(ux, uy) or 1.0
            off = 2 * r + draw(eps)
            ox, oy = -uy / n * off, ux / n * off
            t = draw(st.floats(-0.5, 0.5))
            rows.append([bx1 + ox + t * ux, by1 + oy + t * uy, bx2 + ox + t * ux,
                         by2 + oy + t * uy])
        else:
            x, y = cx + draw(st.floats(-10, 10)), cy + draw(st.floats(-10, 10))
            rows.append([x - dx, y - dy, x + dx, y + dy])
    segs = np.clip(np.array(rows, dtype=np.float64), [x0, y0, x0, y0], [x1, y1, x1, y1])
    return cfg, segs


@settings(max_examples=500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(config_and_segments(), near_misses()))
def test_sure_acceptance_accepts_only_what_shapely_accepts(case):
    cfg, segs = case
    lay = Layout(segs)
    want = ref.check_layout(lay, cfg)
    assert shapely_says(lay, cfg) == want
    assert check_layout(lay, cfg) == want
    if taken_as_sure(lay, cfg):
        assert want is None


@pytest.mark.parametrize("name", ["walled_in", "corner_cut", "wall_to_wall", "wall_pocket",
                                  "loop_of_three"])
def test_layouts_that_may_split_the_free_space_go_to_shapely(name):
    """Each of these can cut a region off (or does): never taken on the bound's word."""
    sx, sy = 20.0, 4.0
    lays = {
        "walled_in": box_around(sx, sy + 1.0, 2.5, 2.5),
        "corner_cut": [[0.0, 6.0, 6.0, 0.0]],
        "wall_to_wall": [[0.0, 30.0, 40.0, 30.0]],
        "wall_pocket": [[0.2, 10.0, 6.0, 14.0], [0.2, 18.0, 6.0, 14.0]],
        "loop_of_three": [[10.0, 10.0, 16.0, 10.0], [16.0, 10.0, 13.0, 15.0],
                          [13.0, 15.0, 10.0, 10.0]],
    }
    cfg = dataclasses.replace(CFG, max_material=200.0, max_length=60.0, min_free_area=100.0)
    lay = Layout(np.array(lays[name], dtype=np.float64))
    assert not taken_as_sure(lay, cfg)
    assert check_layout(lay, cfg) == ref.check_layout(lay, cfg)


def test_the_area_bound_is_the_stadiums_and_stops_at_min_free_area():
    """One segment in the open: sure while the free box less its stadium (radius r_free)
    keeps min_free_area, not once it would not; Shapely agrees on both sides."""
    g = validity._geometry(CFG)
    lay = Layout(np.array([[14.0, 20.0, 24.0, 20.0]]))
    stadium = 2 * g.r_free * 10.0 + math.pi * g.r_free ** 2
    room = g.free_area - stadium
    yes = dataclasses.replace(CFG, min_free_area=room - 1e-2)  # the margin: 1.5e-3
    no = dataclasses.replace(CFG, min_free_area=room)
    assert taken_as_sure(lay, yes) and check_layout(lay, yes) is None
    assert ref.check_layout(lay, yes) is None
    assert not taken_as_sure(lay, no)
    assert check_layout(lay, no) == ref.check_layout(lay, no)


def test_most_valid_offspring_are_taken_without_shapely():
    """What the bound is for: the valid offspring of a run mostly skip the buffers."""
    lays = offspring(11, 300)
    valid = [lay for lay in lays if shapely_says(lay, CFG) is None]
    sure = [lay for lay in valid if taken_as_sure(lay, CFG)]
    assert len(valid) > 100 and len(sure) > 0.6 * len(valid), (len(valid), len(sure))
