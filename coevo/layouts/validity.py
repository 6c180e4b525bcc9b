"""What makes a layout valid (docs/coevolution.md, "What makes a layout valid").

:func:`check_layout` returns ``None`` for a valid layout, else the first failing reason of
:data:`REASONS`. The cheap rules are numpy (arena, count, length, material, start
clearance); Shapely is used only for the last two, on exact geometry (no grid):

* the **free space** of the critter's centre is the arena shrunk by the body radius 0.5,
  minus every segment buffered by 0.5 (the centre is in collision when *nearer* than 0.5,
  so the free space is closed);
* ``free_area``: the connected part of the free space that holds each start's (x, y) must
  have at least ``min_free_area``;
* ``turning_circle``: that part must hold a disk of radius :func:`turning_radius`, i.e. it
  must hold a point at distance >= ``0.5 + turning_radius()`` from every segment and wall;
* ``start_circle`` (with ``escape_circle``, the default): from each start, one of the two
  circles a critter traces by turning at the limit every step (left or right) must be clear
  (its centre at least ``0.5 + turning_radius()`` from every segment and wall). The two
  rules above are for a point that can go anywhere in its region; a critter that cannot turn
  on the spot can be walled in by segments just past the start clearance, across its
  heading, while its region stays large (seen in the first coevolution runs: the layouts
  learned exactly that). This rule makes "a perfect controller can always survive" true.

Shapely's round buffers are polygons whose vertices lie on the circle and whose edges cut
inside it. Every buffer here is therefore drawn with its radius divided by
``cos(pi / (4 * QUAD_SEGS))``, so that the polygon *contains* the true disk: the computed
free space lies inside the true one, and the check errs only on the safe side. A layout it
accepts truly has the area and a truly clear circle connected to the start; it may reject
a layout whose margin is within about ``0.5 * (1 / cos(pi / 32) - 1) = 0.0024`` (free space)
or ``0.01`` (circle centre clearance) of the bound.

Moving layouts (docs/dynamics.md: a segment may oscillate and blink; ``Layout.motion``): the rules
must hold at every time of a trial. They are checked once, on each segment's **swept
region**, the parallelogram of all its positions (the segment at displacements ``s * A *
(dx, dy)``, ``-1 <= s <= 1``; the sine takes every value in between, so this is exactly the
set it may occupy), with blinking segments taken as always there. That suffices: the
arena rule holds for every position if it holds for the parallelogram's corners (convex);
a start or circle centre at distance >= c from the parallelogram is at distance >= c from
every position; and the free space of the union of the swept regions is contained in the
free space at every time (a segment at one position, or absent, blocks less), so the region
it connects to a start lies inside the region connected to that start at every time, with
at least its area and its clear circle. It is conservative: it rejects some layouts that
would be valid at each actual time (a segment that sweeps over a turning circle only at
times when the critter is elsewhere). The checks are exact Shapely geometry (no fast path).

Speed (``benchmarks/layouts.py``): when the buffered segments form hole-free polygons clear
of the shrunk arena's boundary, the free space is connected, its area is the box's less
theirs, and no difference or component is computed; a circle centre is first looked for
among a coarse grid of candidates whose clearance is computed exactly (numpy), and only
when none is clear, in the exact region of centres (a second buffer). Otherwise the free
space is computed, split into parts, and the start located in them. For a static layout the
cheap rules (and the candidates' clearances, the nearest the start first, stopping at the
first few clear ones) are one compiled call, :func:`_static_rules`, with the numpy rules'
operations; the Shapely calls are those of the functions above, each made once.

Sure acceptance (:func:`_surely_valid`, compiled): Shapely stays the authority, and a
layout that passed the cheap rules with a clear candidate centre skips the buffers only
when bounds prove that Shapely would accept it. Each buffer polygon lies inside its
segment's stadium of radius ``r = 0.5 * INFLATE`` (its vertices are on the circles), so:

* every start is inside the free box and farther than ``r`` from every segment, so no
  buffer holds it;
* take the buffers and the outside of the free box as the nodes of a graph, joined when
  they may meet (segments within ``2 r``; a segment within ``r`` of a side): if each
  buffer reaches at most one side and the graph is a forest, the union of the outside and
  the buffers has no loop (its pieces are convex and meet in convex pieces, no three
  together), so by Alexander duality the free space is connected: the start's part is all
  of it, and it holds the clear candidate centres;
* its area is at least the free box's less the stadiums' (``2 r L + pi r^2`` each).

Every bound must hold by ``SURE_MARGIN`` (1e-7; areas by 1e-6 of the box's), far above
GEOS's rounding, so a near-touch counts as a touch. Anything else (a loop of segments, a
corner cut, a segment from wall to wall, a pocket against a wall) goes to Shapely. Tests
hold the verdicts to the frozen reference on random, near-miss and trap layouts; in the
default host-parasite run 99 % of the valid offspring are taken this way.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numba as nb
import numpy as np
import shapely

from coevo.arrays import readonly
from coevo.engine.trial import RADIUS, STEP_LENGTH, TURN_LIMIT
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.pools.pairwise import pairwise_sum

REASONS = ("outside_arena", "segment_count", "segment_length", "material", "start_clearance",
           "start_circle", "free_area", "turning_circle")

#: Segments per quarter circle of the Shapely buffers.
QUAD_SEGS = 8
#: Buffer radii are multiplied by this, so that the buffer polygons contain the true disks.
INFLATE = 1.0 / math.cos(math.pi / (4 * QUAD_SEGS))
#: Spacing of the candidate circle centres tried (exactly, with numpy) before the Shapely test.
CANDIDATE_SPACING = 4.0


def turning_radius(step: float = STEP_LENGTH, turn_limit: float = TURN_LIMIT) -> float:
    """Radius of the tightest circle a critter turning at the limit every step keeps to.

    Each step turns the heading by ``turn_limit`` revolutions, then moves ``step``: the
    positions after each step are the vertices of a regular polygon of ``1 / turn_limit``
    sides of length ``step``, each side subtending ``2 pi turn_limit`` at the centre. The
    radius returned is that polygon's **circumradius**, ``step / (2 sin(pi turn_limit))``
    (1.598 body lengths for the model's 0.5 and 0.05). Collisions are tested only at those
    vertices, so a closed disk of this radius inside the free space of the centre holds
    every position of such a circle, whatever its phase (the sides cut inside the disk:
    their midpoints are at the apothem, ``R cos(pi turn_limit)`` = 1.578). The body radius
    is not added here: the free space is already shrunk by it.
    """
    if not (step > 0 and math.isfinite(step)):
        raise ValueError(f"step must be a positive finite length, got {step}")
    if not 0 < turn_limit <= 0.5:
        raise ValueError(f"turn_limit must be in (0, 0.5] revolutions, got {turn_limit}")
    return step / (2.0 * math.sin(math.pi * turn_limit))


@dataclass(frozen=True)
class _Geometry:
    """What the check needs of a configuration, computed once per configuration."""

    radius: float              # the turning radius
    r_free: float              # buffer radius of a segment, for the free space
    r_centre: float            # buffer radius of a segment, for circle centres
    lo: np.ndarray             # arena (x0, y0)
    hi: np.ndarray             # arena (x1, y1)
    starts: np.ndarray         # (m, 2)
    free_box: shapely.Polygon      # arena shrunk by the body radius
    centre_box: shapely.Polygon    # arena shrunk by body radius + turning radius
    candidates: np.ndarray     # (n, 2) grid of candidate circle centres inside centre_box
    free_area: float = 0.0     # free_box.area
    centre_empty: bool = True  # centre_box.is_empty
    # the static rules' compiled call (_static_rules): points (starts, escape centres,
    # candidates) and parameters, packed once per configuration
    pts: np.ndarray | None = None
    prm: np.ndarray | None = None
    # what _surely_valid reads: the buffer radius, the free box, its area, min_free_area
    acc: np.ndarray | None = None


@functools.lru_cache(maxsize=32)
def _geometry(cfg: LayoutConfig) -> _Geometry:
    x0, y0, x1, y1 = cfg.arena
    R = turning_radius()
    c = RADIUS + R
    cx = np.arange(x0 + c, x1 - c + 1e-12, CANDIDATE_SPACING)
    cy = np.arange(y0 + c, y1 - c + 1e-12, CANDIDATE_SPACING)
    gx, gy = np.meshgrid(cx, cy)
    cand = np.ascontiguousarray(np.c_[gx.ravel(), gy.ravel()])
    free_box = shapely.box(x0 + RADIUS, y0 + RADIUS, x1 - RADIUS, y1 - RADIUS)
    shapely.prepare(free_box)
    centre_box = (shapely.box(x0 + c, y0 + c, x1 - c, y1 - c)
                  if x1 - x0 >= 2 * c and y1 - y0 >= 2 * c else shapely.Polygon())
    lo, hi, starts = np.array([x0, y0]), np.array([x1, y1]), cfg.start_xy
    # as _escape_ok: the escape centres' clearance from the walls depends on cfg alone
    need = RADIUS + R
    esc = escape_centres(cfg).reshape(-1, 2)
    esc_walls = np.minimum(esc - lo, hi - esc).min(axis=1) >= need
    # the candidates nearest the first start first: check_layout looks for any clear one in
    # a start's part, by the first few before the rest (the order changes no verdict)
    near = cand[np.argsort(np.hypot(*(cand - starts[0]).T), kind="stable")]
    pts = np.ascontiguousarray(np.vstack([starts, esc, near]), dtype=np.float64)
    prm = np.array([x0, y0, x1, y1, cfg.min_segments, cfg.max_segments, cfg.min_length,
                    cfg.max_length, cfg.max_material, cfg.start_clearance, need,
                    RADIUS + R + 1e-9, float(cfg.escape_circle), len(starts), len(esc),
                    len(cand), *esc_walls.astype(np.float64)], dtype=np.float64)
    return _Geometry(
        radius=R, r_free=RADIUS * INFLATE, r_centre=c * INFLATE,
        lo=lo, hi=hi, starts=starts, free_box=free_box, centre_box=centre_box,
        candidates=cand, free_area=free_box.area, centre_empty=bool(centre_box.is_empty),
        pts=pts, prm=prm,
        acc=np.array([RADIUS * INFLATE, x0 + RADIUS, y0 + RADIUS, x1 - RADIUS, y1 - RADIUS,
                      free_box.area, cfg.min_free_area], dtype=np.float64))


def point_segment_distance(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """``(n, k)`` Euclidean distances from ``(n, 2)`` points to ``(k, 4)`` segments."""
    p = np.asarray(points, dtype=np.float64).reshape(-1, 1, 2)
    s = np.asarray(segments, dtype=np.float64).reshape(1, -1, 4)
    a = s[..., 0:2]
    d = s[..., 2:4] - a
    dd = (d * d).sum(-1)
    ap = p - a
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dd > 0, (ap * d).sum(-1) / dd, 0.0)
    t = np.clip(t, 0.0, 1.0)
    q = ap - t[..., None] * d
    return np.hypot(q[..., 0], q[..., 1])


@nb.njit(cache=True, nogil=True)
def _segment_distance(px: float, py: float, segments: np.ndarray, j: int) -> float:
    """The distance from ``(px, py)`` to segment ``j``, as ``point_segment_distance``
    computes it."""
    ax = segments[j, 0]
    ay = segments[j, 1]
    dx = segments[j, 2] - ax
    dy = segments[j, 3] - ay
    dd = dx * dx + dy * dy
    apx = px - ax
    apy = py - ay
    t = (apx * dx + apy * dy) / dd if dd > 0 else 0.0
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    return np.hypot(apx - t * dx, apy - t * dy)


@nb.njit(cache=True, nogil=True)
def _point_distance(px: float, py: float, segments: np.ndarray) -> float:
    """The least distance from ``(px, py)`` to the segments, as ``point_segment_distance``
    computes each (NaN if the first is, as numpy's ``min`` would not say otherwise)."""
    best = np.inf
    for j in range(segments.shape[0]):
        d = _segment_distance(px, py, segments, j)
        if d < best or j == 0:
            best = d
    return best


@nb.njit(cache=True, nogil=True)
def _min_distance(points: np.ndarray, segments: np.ndarray, out: np.ndarray) -> np.ndarray:
    for i in range(points.shape[0]):
        out[i] = _point_distance(points[i, 0], points[i, 1], segments)
    return out


def min_distance(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """``point_segment_distance(points, segments).min(axis=1)`` compiled, the same
    operations per pair (tested bit for bit); at least one segment."""
    p = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    # read-only, as a layout's segments: the kernel's one signature
    s = readonly(np.ascontiguousarray(segments, dtype=np.float64).reshape(-1, 4))
    return _min_distance(p, s, np.empty(p.shape[0], np.float64))


def _lines(layout: Layout):
    return shapely.multilinestrings(layout.segments.reshape(-1, 2, 2))


def _blocked(layout: Layout, g: _Geometry):
    """Union of the segments buffered (inflation-safe) by the body radius; None if no segment."""
    if layout.count == 0:
        return None
    return shapely.buffer(_lines(layout), g.r_free, quad_segs=QUAD_SEGS)


def _simple_holes(blocked, g: _Geometry) -> bool:
    """True when ``blocked`` is a set of hole-free polygons inside the free box, none touching
    its boundary: then the free space (the box minus them) is connected."""
    if blocked is None:
        return True
    if not shapely.lib.contains_properly(g.free_box, blocked):
        return False
    if isinstance(blocked, shapely.Polygon):
        return bool(shapely.lib.get_num_interior_rings(blocked) == 0)
    return bool((shapely.get_num_interior_rings(shapely.get_parts(blocked)) == 0).all())


def _components(layout: Layout, g: _Geometry, starts: np.ndarray, blocked=None):
    """The free space's parts, and per start the index of the part holding it (-1 if none)."""
    if blocked is None:
        blocked = _blocked(layout, g)
    free = g.free_box if blocked is None else shapely.difference(g.free_box, blocked)
    parts = shapely.get_parts(free)
    parts = parts[~shapely.is_empty(parts)]
    which = np.full(len(starts), -1, dtype=np.int64)
    if len(parts):
        shapely.prepare(parts)
        for i, (x, y) in enumerate(starts):
            hit = np.flatnonzero(shapely.intersects_xy(parts, x, y))
            if len(hit):
                which[i] = hit[0]
    return parts, which


def _clear_candidates(layout: Layout, g: _Geometry) -> np.ndarray:
    """The candidate centres at distance >= 0.5 + turning radius from every segment and wall
    (exact distances; the walls by the candidates' placement)."""
    cand = g.candidates
    if len(cand) and layout.count:
        clear = min_distance(cand, layout.segments)
        cand = cand[clear >= RADIUS + g.radius + 1e-9]
    return cand


def _centres(layout: Layout, g: _Geometry):
    """The region of circle centres (inflation-safe), exact geometry."""
    if layout.count == 0:
        return g.centre_box
    return shapely.difference(
        g.centre_box, shapely.buffer(_lines(layout), g.r_centre, quad_segs=QUAD_SEGS))


def _circle_centre(layout: Layout, g: _Geometry, part) -> tuple[float, float] | None:
    """A point of ``part`` at distance >= 0.5 + turning radius from every segment and wall.

    First the candidate grid, clearances computed exactly; then, if none is in ``part``,
    the exact-geometry region of such centres, intersected with ``part``.
    """
    cand = _clear_candidates(layout, g)
    if len(cand):
        inside = np.flatnonzero(shapely.intersects_xy(part, cand[:, 0], cand[:, 1]))
        if len(inside):
            x, y = cand[inside[0]]
            return float(x), float(y)
    if g.centre_box.is_empty:
        return None
    centres = _centres(layout, g)
    if not shapely.intersects(part, centres):
        return None
    pt = shapely.point_on_surface(shapely.intersection(part, centres))
    if pt.is_empty:
        return None
    return float(pt.x), float(pt.y)


def escape_centres(cfg: LayoutConfig) -> np.ndarray:
    """``(m, 2, 2)``: for each start, the centres of the circles traced by ``(turn 1)`` and
    ``(turn -1)``. The first step turns, then moves, so the first chord points at
    ``heading +- turn_limit`` and the centre lies at ``heading +- (0.25 + turn_limit / 2)``
    revolutions (0.275), ``turning_radius()`` away."""
    R = turning_radius()
    out = np.empty((len(cfg.starts), 2, 2))
    for i, (x, y, h) in enumerate(cfg.starts):
        for j, side in enumerate((1.0, -1.0)):
            a = 2.0 * math.pi * (h + side * (0.25 + TURN_LIMIT / 2.0))
            out[i, j] = (x + R * math.cos(a), y + R * math.sin(a))
    return out


def _escape_ok(layout: Layout, cfg: LayoutConfig, g: _Geometry) -> bool:
    """Whether every start has a clear circle at the turn limit, to one side or the other."""
    need = RADIUS + g.radius
    c = escape_centres(cfg)  # (m, 2, 2)
    flat = c.reshape(-1, 2)
    clear = np.minimum(flat - g.lo, g.hi - flat).min(axis=1) >= need  # walls
    if layout.count:
        clear &= min_distance(flat, layout.segments) >= need
    return bool(clear.reshape(-1, 2).any(axis=1).all())


def _start_xy(start) -> np.ndarray:
    xy = np.asarray(start, dtype=np.float64).ravel()[:2]
    if xy.shape != (2,) or not np.isfinite(xy).all():
        raise ValueError(f"a start is (x, y[, heading]) finite numbers, got {start!r}")
    return xy.reshape(1, 2)


def free_region(layout: Layout, cfg: LayoutConfig, start) -> shapely.Polygon:
    """The connected part of the centre's free space that holds ``start``'s (x, y).

    The free space is the arena shrunk by the body radius, minus every segment buffered by
    it (buffers drawn to contain the true disks, see the module's note). An empty Polygon
    when the start is not in the free space.
    """
    g = _geometry(cfg)
    parts, which = _components(layout, g, _start_xy(start))
    return parts[which[0]] if which[0] >= 0 else shapely.Polygon()


def circle_centre(layout: Layout, cfg: LayoutConfig, start) -> tuple[float, float] | None:
    """A centre of a turning circle reachable from ``start``: a point of its free region at
    distance >= ``0.5 + turning_radius()`` from every segment and wall; None if there is none."""
    g = _geometry(cfg)
    parts, which = _components(layout, g, _start_xy(start))
    return _circle_centre(layout, g, parts[which[0]]) if which[0] >= 0 else None


def swept_regions(layout: Layout) -> np.ndarray:
    """Per segment, the Shapely geometry of every position it takes: the segment itself
    (static), or the parallelogram it sweeps (oscillating; blinking changes nothing)."""
    out = []
    mot = layout.motion
    for i, (x1, y1, x2, y2) in enumerate(layout.segments.tolist()):
        if mot is None or mot[i, 3] == 0 or mot[i, 2] == 0:
            out.append(shapely.LineString([(x1, y1), (x2, y2)]))
            continue
        ox, oy = mot[i, 2] * mot[i, 0], mot[i, 2] * mot[i, 1]
        out.append(shapely.convex_hull(shapely.MultiPoint(
            [(x1 - ox, y1 - oy), (x2 - ox, y2 - oy), (x2 + ox, y2 + oy), (x1 + ox, y1 + oy)])))
    return np.array(out, dtype=object)


def _check_moving(layout: Layout, cfg: LayoutConfig, g: _Geometry) -> str | None:
    """:func:`check_layout` at every time of a trial, on the swept regions (module note)."""
    from coevo.world.course import swept_box

    s = layout.segments
    box = swept_box(s, layout.motion)
    if not ((box[:, 0:2] >= g.lo).all() and (box[:, 2:4] <= g.hi).all()):
        return "outside_arena"
    reason = _size_rules(s, cfg)
    if reason is not None:
        return reason
    geoms = swept_regions(layout)
    if len(s) == 0:
        return check_layout(Layout(s), cfg)

    def clearance(points: np.ndarray) -> np.ndarray:
        pts = shapely.points(points)
        return shapely.distance(pts[:, None], geoms[None, :]).min(axis=1)

    if clearance(g.starts).min() < cfg.start_clearance:
        return "start_clearance"
    if cfg.escape_circle:
        need = RADIUS + g.radius
        flat = escape_centres(cfg).reshape(-1, 2)
        clear = (np.minimum(flat - g.lo, g.hi - flat).min(axis=1) >= need) \
            & (clearance(flat) >= need)
        if not clear.reshape(-1, 2).any(axis=1).all():
            return "start_circle"
    union = shapely.union_all(geoms)
    blocked = shapely.buffer(union, g.r_free, quad_segs=QUAD_SEGS)
    parts = shapely.get_parts(shapely.difference(g.free_box, blocked))
    parts = parts[~shapely.is_empty(parts)]
    which = np.full(len(g.starts), -1, dtype=np.int64)
    for i, (x, y) in enumerate(g.starts):
        hit = np.flatnonzero(shapely.intersects_xy(parts, x, y)) if len(parts) else []
        if len(hit):
            which[i] = hit[0]
    if (which < 0).any():
        return "free_area"
    if (shapely.area(parts)[which] < cfg.min_free_area).any():
        return "free_area"
    if g.centre_box.is_empty:
        return "turning_circle"
    centres = shapely.difference(g.centre_box,
                                 shapely.buffer(union, g.r_centre, quad_segs=QUAD_SEGS))
    for w in np.unique(which):
        if not shapely.intersects(parts[w], centres):
            return "turning_circle"
    return None


def _size_rules(s: np.ndarray, cfg: LayoutConfig) -> str | None:
    """The cheap rules on the segments' count, lengths and material."""
    if not cfg.min_segments <= len(s) <= cfg.max_segments:
        return "segment_count"
    lengths = np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1])
    if len(s) and (lengths.min() < cfg.min_length or lengths.max() > cfg.max_length):
        return "segment_length"
    if lengths.sum() > cfg.max_material:
        return "material"
    return None


def _material(s: np.ndarray) -> float:
    """The segments' total length as :func:`_size_rules` computes it, for _static_rules
    when there are more than 128 (numpy's pairwise summation then splits; NaN when there
    are fewer: _static_rules sums them itself)."""
    if len(s) <= 128:
        return math.nan
    with np.errstate(all="ignore"):  # the value only counts for finite coordinates
        return float(np.hypot(s[:, 2] - s[:, 0], s[:, 3] - s[:, 1]).sum())


#: how many clear candidate centres check_layout tries first (the nearest the first start)
_FIRST = 8


@nb.njit(cache=True, nogil=True)
def _is_clear(px: float, py: float, segments: np.ndarray, need: float) -> bool:
    """``_min_distance`` of the point ``>= need``: the same operations per pair, stopping as
    soon as the outcome is known (the running minimum only falls; NaN first stays NaN)."""
    best = np.inf
    for j in range(segments.shape[0]):
        d = _segment_distance(px, py, segments, j)
        if d < best or j == 0:
            best = d
        if not best >= need:  # below, or NaN: so it stays
            return False
    return best >= need


@nb.njit(cache=True, nogil=True)
def _scan_candidates(s: np.ndarray, pts: np.ndarray, prm: np.ndarray, i0: int, most: int):
    """``(xy, i1)``: the clear candidates (:func:`_clear_candidates`'s rule) among the
    packed ones from index ``i0``, up to ``most`` of them, and the index after the last
    one looked at (the number of candidates when all were)."""
    ns, ne, nc = int(prm[13]), int(prm[14]), int(prm[15])
    cand = pts[ns + ne:ns + ne + nc]
    k = s.shape[0]
    xy = np.empty((min(most, nc - i0) if i0 < nc else 0, 2), np.float64)
    n = 0
    i = i0
    while i < nc and n < most:
        if k == 0 or _is_clear(cand[i, 0], cand[i, 1], s, prm[11]):
            xy[n, 0] = cand[i, 0]
            xy[n, 1] = cand[i, 1]
            n += 1
        i += 1
    return xy[:n].copy(), i


@nb.njit(cache=True, nogil=True)
def _static_rules(s: np.ndarray, pts: np.ndarray, prm: np.ndarray, material: float):
    """The cheap rules of a static layout in one call: ``(code, xy, i1)`` with ``code``
    the index in REASONS of the first failing one of outside_arena, segment_count,
    segment_length, material, start_clearance and start_circle, or -1 if they all hold; then
    ``xy, i1`` are the first ``_FIRST`` clear candidate centres (:func:`_scan_candidates`:
    the rest, if needed, from ``i1`` on), else none.

    ``pts`` and ``prm`` are packed by :func:`_geometry`; ``material`` is :func:`_material`.
    Each rule is the numpy one's operations, in its order (lengths by ``hypot``, their sum
    by numpy's pairwise summation, clearances by :func:`_min_distance`), compared as numpy
    compares them.
    """
    none = np.empty((0, 2), np.float64)
    x0, y0, x1, y1 = prm[0], prm[1], prm[2], prm[3]
    k = s.shape[0]
    for j in range(k):
        for c in range(4):
            v = s[j, c]
            if c % 2 == 0:
                ok = np.isfinite(v) and v >= x0 and v <= x1
            else:
                ok = np.isfinite(v) and v >= y0 and v <= y1
            if not ok:
                return 0, none, 0
    if not (prm[4] <= k and k <= prm[5]):
        return 1, none, 0
    lengths = np.empty(k, np.float64)
    for j in range(k):
        lengths[j] = np.hypot(s[j, 2] - s[j, 0], s[j, 3] - s[j, 1])
    for j in range(k):
        if lengths[j] < prm[6] or lengths[j] > prm[7]:
            return 2, none, 0
    if (pairwise_sum(lengths, 0, k) if k <= 128 else material) > prm[8]:
        return 3, none, 0
    ns, ne = int(prm[13]), int(prm[14])
    if k:
        nan = False
        m = np.inf
        for i in range(ns):  # numpy's min: NaN if any
            d = _point_distance(pts[i, 0], pts[i, 1], s)
            if np.isnan(d):
                nan = True
            elif d < m:
                m = d
        if not nan and m < prm[9]:
            return 4, none, 0
    if prm[12] != 0.0:
        need = prm[10]
        for i in range(ne // 2):
            ok = False
            for e in (ns + 2 * i, ns + 2 * i + 1):  # to one side or the other
                if prm[16 + e - ns] != 0.0 and (
                        k == 0 or _point_distance(pts[e, 0], pts[e, 1], s) >= need):
                    ok = True
            if not ok:
                return 5, none, 0
    xy, i1 = _scan_candidates(s, pts, prm, 0, _FIRST)
    return -1, xy, i1


#: the margin (body lengths) by which _surely_valid's bounds must hold: far above the
#: rounding of GEOS's coordinates (1e-14 of an arena of 40) and of the distances here
SURE_MARGIN = 1e-7


@nb.njit(cache=True, nogil=True)
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@nb.njit(cache=True, nogil=True)
def _segments_distance(s: np.ndarray, i: int, j: int) -> float:
    """The distance between segments ``i`` and ``j``: 0 when they cross, else the least
    of the four endpoint-to-segment distances (a near-miss the crossing test gets wrong
    either way has an endpoint near the other segment, so a small distance)."""
    ax, ay, bx, by = s[i, 0], s[i, 1], s[i, 2], s[i, 3]
    cx, cy, dx, dy = s[j, 0], s[j, 1], s[j, 2], s[j, 3]
    d1 = _orient(ax, ay, bx, by, cx, cy)
    d2 = _orient(ax, ay, bx, by, dx, dy)
    d3 = _orient(cx, cy, dx, dy, ax, ay)
    d4 = _orient(cx, cy, dx, dy, bx, by)
    if d1 * d2 < 0.0 and d3 * d4 < 0.0:
        return 0.0
    return min(min(_segment_distance(ax, ay, s, j), _segment_distance(bx, by, s, j)),
               min(_segment_distance(cx, cy, s, i), _segment_distance(dx, dy, s, i)))


@nb.njit(cache=True, nogil=True)
def _root(parent: np.ndarray, i: int) -> int:
    while parent[i] != i:
        i = parent[i]
    return i


@nb.njit(cache=True, nogil=True)
def _surely_valid(s: np.ndarray, starts: np.ndarray, acc: np.ndarray, m: float) -> bool:
    """True only when the Shapely rules (``free_area``, ``turning_circle``) surely accept a
    static layout that passed :func:`_static_rules` with a clear candidate centre: a
    sufficient condition, by bounds that hold with margin ``m`` (module note, "Sure
    acceptance"). False says nothing: Shapely then decides."""
    k = s.shape[0]
    r, fx0, fy0, fx1, fy1 = acc[0], acc[1], acc[2], acc[3], acc[4]
    if k == 0:
        return False
    for i in range(starts.shape[0]):
        sx, sy = starts[i, 0], starts[i, 1]
        if not (fx0 + m < sx < fx1 - m and fy0 + m < sy < fy1 - m):
            return False
        for j in range(k):
            if not _segment_distance(sx, sy, s, j) > r + m:
                return False
    # the buffers and the outside of the free box as a graph (node k: the outside); a
    # forest, each buffer reaching at most one side, means the free space is connected
    parent = np.arange(k + 1)
    blocked = 0.0
    for i in range(k):
        xa, xb = min(s[i, 0], s[i, 2]), max(s[i, 0], s[i, 2])
        ya, yb = min(s[i, 1], s[i, 3]), max(s[i, 1], s[i, 3])
        sides = ((xa - r <= fx0 + m) + (xb + r >= fx1 - m) + (ya - r <= fy0 + m)
                 + (yb + r >= fy1 - m))
        if sides > 1:
            return False
        if sides == 1:
            a, b = _root(parent, i), _root(parent, k)
            if a == b:
                return False
            parent[a] = b
        length = np.hypot(s[i, 2] - s[i, 0], s[i, 3] - s[i, 1])
        if not length > 0.0:
            return False
        blocked += 2.0 * r * length + np.pi * r * r  # the stadium's area, >= its polygon's
    for i in range(k):
        for j in range(i + 1, k):
            if not _segments_distance(s, i, j) > 2.0 * r + m:
                a, b = _root(parent, i), _root(parent, j)
                if a == b:
                    return False
                parent[a] = b
    return acc[5] - blocked >= acc[6] + 1e-6 * max(1.0, acc[5])


_lib = shapely.lib
_QUAD = np.intc(QUAD_SEGS)
_ROUND = np.intc(shapely.BufferCapStyle.get_value("round"))
_JOIN = np.intc(shapely.BufferJoinStyle.get_value("round"))
_MITRE = 5.0
_TWO_SIDED = np.bool_(False)
_WKB_RAISE = np.uint8(shapely.io.DecodingErrorOptions.get_value("raise"))


#: a LineString of two 2D points in WKB (little endian), as a record
_WKB_LINE = np.dtype([("order", "u1"), ("type", "<u4"), ("n", "<u4"), ("xy", "<f8", (4,))])


def _multilines(s: np.ndarray):
    """``shapely.multilinestrings(s.reshape(-1, 2, 2))`` (at least one segment), read from
    its WKB, written with numpy: the same geometry (tested), at half the cost."""
    rec = np.empty(len(s), _WKB_LINE)
    rec["order"] = 1
    rec["type"] = 2
    rec["n"] = 2
    rec["xy"] = s
    wkb = np.empty((), dtype=object)
    wkb[()] = b"\x01\x05\x00\x00\x00" + len(s).to_bytes(4, "little") + rec.tobytes()
    return _lib.from_wkb(wkb, _WKB_RAISE)


def _buffer(lines, radius: float):
    """``shapely.buffer(lines, radius, quad_segs=QUAD_SEGS)`` (round caps and joins)."""
    return _lib.buffer(lines, radius, _QUAD, _ROUND, _JOIN, _MITRE, _TWO_SIDED)


def _any_inside(part, xy: np.ndarray) -> bool:
    """``shapely.intersects_xy(part, xy[:, 0], xy[:, 1]).any()`` (``part`` prepared)."""
    inside = _lib.intersects_xy(part, xy[:, 0], xy[:, 1])
    return bool(inside[inside.argmax()]) if len(inside) else False


#: whether check_layout takes _surely_valid's word (the tests turn it off to compare)
_SURE = True

#: the last configuration check_layout saw and its _geometry (the lru_cache hashes cfg)
_last_geometry: tuple = (None, None)


def check_layout(layout: Layout, cfg: LayoutConfig) -> str | None:
    """None if ``layout`` is valid under ``cfg``, else the first failing reason of REASONS
    (for a moving layout, at every time of a trial: see the module's note).

    The static path: the cheap rules in one compiled call (:func:`_static_rules`), then the
    Shapely rules as :func:`_blocked`, :func:`_simple_holes`, :func:`_components` and
    :func:`_circle_centre` decide them: the same Shapely operations on the same geometry,
    each made once and through ``shapely.lib`` (``tests/layouts/test_validity_fast.py``
    holds the plain composition of those functions as the reference)."""
    global _last_geometry
    last, g = _last_geometry
    if last is not cfg:
        g = _geometry(cfg)
        _last_geometry = (cfg, g)
    if layout.motion is not None:
        return _check_moving(layout, cfg, g)
    s = layout.segments
    code, cand, i1 = _static_rules(s, g.pts, g.prm, _material(s))
    if code >= 0:
        return REASONS[code]
    if _SURE and len(cand) and _surely_valid(s, g.starts, g.acc, SURE_MARGIN):
        return None  # what the Shapely rules below would say (module note)
    lib = _lib
    starts = g.starts
    if len(s):
        lines = _multilines(s)
        blocked = _buffer(lines, g.r_free)
    else:
        lines = blocked = None
    if _simple_holes(blocked, g):
        # the free space is connected: one area, and any clear centre will do
        if blocked is not None:
            lib.prepare(blocked)  # as shapely.contains_xy does
            inside = lib.contains_xy(blocked, starts[:, 0], starts[:, 1])
            if inside[inside.argmax()]:
                return "free_area"
        area = g.free_area - (0.0 if blocked is None else lib.area(blocked))
        if area < cfg.min_free_area:
            return "free_area"
        if len(cand):
            return None
        if g.centre_empty or (
                lines is not None and lib.covered_by(g.centre_box, _buffer(lines, g.r_centre))):
            return "turning_circle"
        return None
    free = g.free_box if blocked is None else lib.difference(g.free_box, blocked)
    if isinstance(free, shapely.Polygon):  # its one part (get_parts would copy it)
        if lib.is_empty(free):
            return "free_area"
        parts = np.empty(1, dtype=object)
        parts[0] = free
    else:
        parts = shapely.get_parts(free)
        parts = parts[~lib.is_empty(parts)]
        if not len(parts):
            return "free_area"
    lib.prepare(parts)
    which = []
    for x, y in starts.tolist():
        hit = lib.intersects_xy(parts, x, y)
        w = int(hit.argmax())  # the first part holding the start, if any
        if not hit[w]:
            return "free_area"
        which.append(w)
    for a in lib.area(parts[which]).tolist():
        if a < cfg.min_free_area:
            return "free_area"
    centres = rest = None
    for w in sorted(set(which)):
        part = parts[w]
        if _any_inside(part, cand):
            continue
        if rest is None:
            rest = _scan_candidates(s, g.pts, g.prm, i1, len(g.candidates))[0]
        if _any_inside(part, rest):
            continue
        if g.centre_empty:
            return "turning_circle"
        if centres is None:
            centres = (g.centre_box if lines is None else
                       lib.difference(g.centre_box, _buffer(lines, g.r_centre)))
        if not lib.intersects(part, centres):
            return "turning_circle"
        if lib.is_empty(lib.point_on_surface(lib.intersection(part, centres))):
            return "turning_circle"
    return None
