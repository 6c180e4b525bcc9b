"""A frozen copy of ``coevo/layouts/validity.py`` as it was before ``check_layout``'s static
path was fused and trimmed (main at 68dc466): the reference that
``tests/layouts/test_validity_fast.py`` holds the new one to, verdict for verdict. Not to
be edited (it is the old behaviour).

Original module docstring follows.

What makes a layout valid (docs/coevolution.md, "What makes a layout valid").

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
space is computed, split into parts, and the start located in them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numba as nb
import numpy as np
import shapely

from coevo.engine.trial import RADIUS, STEP_LENGTH, TURN_LIMIT
from coevo.layouts.genome import Layout, LayoutConfig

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
    return _Geometry(
        radius=R, r_free=RADIUS * INFLATE, r_centre=c * INFLATE,
        lo=np.array([x0, y0]), hi=np.array([x1, y1]), starts=cfg.start_xy,
        free_box=free_box,
        centre_box=(shapely.box(x0 + c, y0 + c, x1 - c, y1 - c)
                    if x1 - x0 >= 2 * c and y1 - y0 >= 2 * c else shapely.Polygon()),
        candidates=cand)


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
def _min_distance(points: np.ndarray, segments: np.ndarray, out: np.ndarray) -> np.ndarray:
    n, k = points.shape[0], segments.shape[0]
    for i in range(n):
        px = points[i, 0]
        py = points[i, 1]
        best = np.inf
        for j in range(k):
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
            d = np.hypot(apx - t * dx, apy - t * dy)
            if d < best or j == 0:
                best = d
        out[i] = best
    return out


def min_distance(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """``point_segment_distance(points, segments).min(axis=1)`` compiled, the same
    operations per pair (tested bit for bit); at least one segment."""
    p = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    s = np.ascontiguousarray(segments, dtype=np.float64).reshape(-1, 4)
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
    return bool((shapely.get_num_interior_rings(shapely.get_parts(blocked)) == 0).all()
                and shapely.contains_properly(g.free_box, blocked))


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


def check_layout(layout: Layout, cfg: LayoutConfig) -> str | None:
    """None if ``layout`` is valid under ``cfg``, else the first failing reason of REASONS
    (for a moving layout, at every time of a trial: see the module's note)."""
    g = _geometry(cfg)
    if layout.motion is not None:
        return _check_moving(layout, cfg, g)
    s = layout.segments
    ends = s.reshape(-1, 2)
    if not (np.isfinite(ends).all() and (ends >= g.lo).all() and (ends <= g.hi).all()):
        return "outside_arena"
    reason = _size_rules(s, cfg)
    if reason is not None:
        return reason
    if len(s) and min_distance(g.starts, s).min() < cfg.start_clearance:
        return "start_clearance"
    if cfg.escape_circle and not _escape_ok(layout, cfg, g):
        return "start_circle"
    blocked = _blocked(layout, g)
    if _simple_holes(blocked, g):
        # the free space is connected: one area, and any clear centre will do
        if blocked is not None and shapely.contains_xy(blocked, g.starts[:, 0],
                                                       g.starts[:, 1]).any():
            return "free_area"
        area = g.free_box.area - (0.0 if blocked is None else shapely.area(blocked))
        if area < cfg.min_free_area:
            return "free_area"
        if len(_clear_candidates(layout, g)):
            return None
        if g.centre_box.is_empty or (
                layout.count and shapely.covered_by(
                    g.centre_box,
                    shapely.buffer(_lines(layout), g.r_centre, quad_segs=QUAD_SEGS))):
            return "turning_circle"
        return None
    parts, which = _components(layout, g, g.starts, blocked)
    if (which < 0).any():
        return "free_area"
    areas = shapely.area(parts)
    if (areas[which] < cfg.min_free_area).any():
        return "free_area"
    for w in np.unique(which):
        if _circle_centre(layout, g, parts[w]) is None:
            return "turning_circle"
    return None
