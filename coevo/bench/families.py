"""Course families of the benchmark: seeded generators of walled courses (docs/benchmark.md).

Each family is a function ``draw(rng, small) -> Draft``: the arena side, the interior
segments, the region where starts may go (a Shapely geometry, or None for anywhere free)
and the parameters drawn. ``small`` asks for an arena of side 24 or less (the splits ask for
it on every other course of a family, so that at least a third of them are that small).
Coordinates are rounded to 1/1000 so that the JSON files say exactly what the engines read.

Geometry that decides what a course tests: a step moves 0.5 and a step's net turn is at most
0.075 rev, so the tightest circle of the centre has radius ``0.5 / (2 sin(0.075 pi)) = 1.07``
and circling needs a free disk about 3.14 across (4.2 at one turn call's 0.05). A corridor
of width 2-3 can be neither circled in nor turned back in: a critter there must follow it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import MultiLineString, box

#: Digits kept of every coordinate (and heading) written to a course file.
DIGITS = 3


@dataclass
class Draft:
    """What a family draws: ``side`` (the arena is ``[0, side]^2``), interior ``segments``
    ``(n, 4)``, the ``region`` starts are drawn in (None: anywhere free) and ``params``."""

    side: float
    segments: np.ndarray
    region: object | None = None
    params: dict = field(default_factory=dict)


def _r(v: float) -> float:
    return round(float(v), DIGITS)


def _side(rng: np.random.Generator, small: bool, lo: float = 16.0, hi: float = 48.0) -> float:
    """An arena side in whole body lengths: ``[lo, 24]`` when small, else ``(24, hi]``."""
    if small:
        return float(rng.integers(int(lo), 25))
    return float(rng.integers(25, int(hi) + 1))


def _ring_segments(ring) -> list[list[float]]:
    c = np.asarray(ring.coords)
    return [[_r(a[0]), _r(a[1]), _r(b[0]), _r(b[1])] for a, b in zip(c[:-1], c[1:], strict=True)
            if (abs(a - b) > 1e-9).any()]


def boundary_segments(geom) -> list[list[float]]:
    """The segments of every ring (exterior and holes) of a polygon or multipolygon, with
    collinear runs merged (``simplify(0)``)."""
    geom = shapely.simplify(geom, 0.0)
    polys = list(geom.geoms) if hasattr(geom, "geoms") else [geom]
    out: list[list[float]] = []
    for p in polys:
        out += _ring_segments(p.exterior)
        for h in p.interiors:
            out += _ring_segments(h)
    return out


def _arr(segs) -> np.ndarray:
    return np.asarray(segs, dtype=np.float64).reshape(-1, 4)


# ----------------------------------------------------------------------------- corridors

def _polyomino(rng, nx: int, ny: int, k: int) -> set[tuple[int, int]]:
    """``k`` grid squares grown from a random one by adding random edge neighbours."""
    cells = {(int(rng.integers(nx)), int(rng.integers(ny)))}
    for _ in range(50 * k):
        if len(cells) >= k:
            break
        cx, cy = sorted(cells)[int(rng.integers(len(cells)))]
        dx, dy = ((1, 0), (-1, 0), (0, 1), (0, -1))[int(rng.integers(4))]
        n = (cx + dx, cy + dy)
        if 0 <= n[0] < nx and 0 <= n[1] < ny:
            cells.add(n)
    return cells


def ring(rng: np.random.Generator, small: bool) -> Draft:
    """A closed corridor of width 2-3 around a random polyomino of grid squares: one loop
    with several bends, no junction and no dead end. Its walls are the two offsets of the
    centre line (mitred corners); the starts lie in the corridor."""
    side = _side(rng, small, 16, 44)
    width = float(rng.choice([2.0, 2.25, 2.5, 2.75, 3.0]))
    pitch = width + float(rng.choice([1.5, 2.0, 2.5, 3.0, 4.0]))
    margin = width / 2 + 1.0
    n = int((side - 2 * margin) // pitch)
    n = max(n, 1)
    off = (side - n * pitch) / 2
    for _ in range(100):
        k = int(rng.integers(1, max(2, (n * n * 2) // 3) + 1))
        cells = _polyomino(rng, n, n, k)
        poly = shapely.union_all([box(off + i * pitch, off + j * pitch, off + (i + 1) * pitch,
                                      off + (j + 1) * pitch) for i, j in cells])
        if poly.geom_type == "Polygon" and not poly.interiors and poly.exterior.is_simple:
            break
    centre = shapely.simplify(poly.exterior, 0.0)
    band = centre.buffer(width / 2, join_style="mitre", mitre_limit=10.0)
    return Draft(side, _arr(boundary_segments(band)), band,
                 {"side": side, "width": width, "pitch": pitch, "squares": len(cells),
                  "bends": len(centre.coords) - 1})


def _connected(nodes: set, edges: set) -> bool:
    if not nodes:
        return False
    adj: dict = {v: [] for v in nodes}
    for a, b in edges:
        adj[a].append(b)
        adj[b].append(a)
    seen, todo = set(), [next(iter(nodes))]
    while todo:
        v = todo.pop()
        if v in seen:
            continue
        seen.add(v)
        todo += adj[v]
    return seen == nodes


def network(rng: np.random.Generator, small: bool) -> Draft:
    """Corridors of width 2-3 along the edges of a grid graph from which random edges are
    removed while every junction keeps at least two corridors and all stay connected: a
    network with loops and junctions and no dead end."""
    side = _side(rng, small, 16, 48)
    width = float(rng.choice([2.0, 2.25, 2.5, 2.75, 3.0]))
    pitch = width + float(rng.choice([2.0, 3.0, 4.0, 5.0]))
    margin = width / 2 + 1.0
    n = max(1, int((side - 2 * margin) // pitch))
    off = (side - n * pitch) / 2
    nodes = {(i, j) for i in range(n + 1) for j in range(n + 1)}
    edges = {((i, j), (i + 1, j)) for i in range(n) for j in range(n + 1)} | \
            {((i, j), (i, j + 1)) for i in range(n + 1) for j in range(n)}
    drop = float(rng.uniform(0.2, 0.6))
    order = sorted(edges)
    rng.shuffle(order)
    for e in order[:int(drop * len(order))]:
        rest = edges - {e}
        deg = {v: 0 for v in nodes}
        for a, b in rest:
            deg[a] += 1
            deg[b] += 1
        if min(deg[e[0]], deg[e[1]]) >= 2 and _connected(nodes, rest):
            edges = rest
    pt = lambda v: (off + v[0] * pitch, off + v[1] * pitch)  # noqa: E731
    lines = MultiLineString([[pt(a), pt(b)] for a, b in sorted(edges)])
    band = lines.buffer(width / 2, cap_style="square", join_style="mitre", mitre_limit=10.0)
    return Draft(side, _arr(boundary_segments(band)), band,
                 {"side": side, "width": width, "pitch": pitch, "junctions": len(nodes),
                  "corridors": len(edges)})


def maze(rng: np.random.Generator, small: bool) -> Draft:
    """A grid maze (random depth-first) of cells 4-5 wide, braided: every dead end opened
    into a neighbour, then a share of the other walls removed, so that it has loops and no
    dead end. Walls are merged into straight runs."""
    cell = float(rng.choice([4.0, 4.25, 4.5, 5.0]))
    side0 = _side(rng, small, 16, 48)
    n = max(3, int(side0 // cell))
    side = _r(n * cell)
    walls = {("v", i, j) for i in range(1, n) for j in range(n)} | \
            {("h", i, j) for i in range(n) for j in range(1, n)}

    def wall_between(a, b):
        (ax, ay), (bx, by) = a, b
        if ax != bx:
            return ("v", max(ax, bx), ay)
        return ("h", ax, max(ay, by))

    def nbrs(c):
        x, y = c
        return [(x + dx, y + dy) for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= x + dx < n and 0 <= y + dy < n]

    start = (int(rng.integers(n)), int(rng.integers(n)))
    seen, stack = {start}, [start]
    while stack:
        c = stack[-1]
        free = [m for m in nbrs(c) if m not in seen]
        if not free:
            stack.pop()
            continue
        m = free[int(rng.integers(len(free)))]
        walls.discard(wall_between(c, m))
        seen.add(m)
        stack.append(m)

    def openings(c):
        return sum(wall_between(c, m) not in walls for m in nbrs(c))

    for c in sorted(seen):
        if openings(c) == 1:
            closed = [m for m in nbrs(c) if wall_between(c, m) in walls]
            m = closed[int(rng.integers(len(closed)))]
            walls.discard(wall_between(c, m))
    extra = float(rng.uniform(0.05, 0.2))
    for w in sorted(walls):
        if rng.random() < extra:
            walls.discard(w)
    segs = []
    for i in range(1, n):  # vertical runs at x = i * cell
        run = None
        for j in range(n + 1):
            if j < n and ("v", i, j) in walls:
                run = j if run is None else run
            elif run is not None:
                segs.append([_r(i * cell), _r(run * cell), _r(i * cell), _r(j * cell)])
                run = None
    for j in range(1, n):
        run = None
        for i in range(n + 1):
            if i < n and ("h", i, j) in walls:
                run = i if run is None else run
            elif run is not None:
                segs.append([_r(run * cell), _r(j * cell), _r(i * cell), _r(j * cell)])
                run = None
    return Draft(side, _arr(segs), None, {"side": side, "cell": cell, "cells": n,
                                          "extra_openings": round(extra, 3)})


# ----------------------------------------------------------------------------- rooms

def rooms(rng: np.random.Generator, small: bool) -> Draft:
    """A grid of 2 x 2 to 4 x 4 rooms (8 to 24 wide) with thin walls; the rooms are joined
    by doors 2-3 wide (a spanning tree of the rooms plus some more), each at a random place
    along its wall."""
    side = _side(rng, small, 16, 48)
    k = int(min(4, max(2, side // 8)))
    k = int(rng.integers(2, k + 1))
    size = side / k
    rooms_ = [(i, j) for i in range(k) for j in range(k)]
    pairs = [((i, j), (i + 1, j)) for i in range(k - 1) for j in range(k)] + \
            [((i, j), (i, j + 1)) for i in range(k) for j in range(k - 1)]
    order = list(range(len(pairs)))
    rng.shuffle(order)
    parent = {r: r for r in rooms_}

    def find(r):
        while parent[r] != r:
            r = parent[r]
        return r

    doors = set()
    for q in order:
        a, b = pairs[q]
        if find(a) != find(b):
            parent[find(a)] = find(b)
            doors.add(pairs[q])
        elif rng.random() < 0.4:
            doors.add(pairs[q])
    segs = []
    for a, b in pairs:
        if a[0] != b[0]:  # vertical wall at x = b[0] * size, y in [a[1], a[1]+1] * size
            x, y0 = b[0] * size, a[1] * size
            line = ((x, y0), (x, y0 + size))
        else:
            y, x0 = b[1] * size, a[0] * size
            line = ((x0, y), (x0 + size, y))
        (x1, y1), (x2, y2) = line
        if (a, b) not in doors:
            segs.append([_r(x1), _r(y1), _r(x2), _r(y2)])
            continue
        w = float(rng.choice([2.0, 2.5, 3.0]))
        t0 = float(rng.uniform(1.0, size - 1.0 - w))
        ux, uy = (x2 - x1) / size, (y2 - y1) / size
        segs.append([_r(x1), _r(y1), _r(x1 + ux * t0), _r(y1 + uy * t0)])
        segs.append([_r(x1 + ux * (t0 + w)), _r(y1 + uy * (t0 + w)), _r(x2), _r(y2)])
    # interior wall pieces meet at the grid's crossings: drop zero-length pieces
    segs = [s for s in segs if (s[0], s[1]) != (s[2], s[3])]
    return Draft(side, _arr(segs), None, {"side": side, "rooms": k * k, "doors": len(doors)})


# ----------------------------------------------------------------------------- clutter

#: Segments per 100 square body lengths at each clutter density.
CLUTTER_DENSITY = {"low": 0.8, "mid": 1.6, "high": 2.6}


def clutter(rng: np.random.Generator, small: bool, density: str | None = None) -> Draft:
    """Random segments 1.5-4 long at a density of :data:`CLUTTER_DENSITY` (``low``, ``mid``
    or ``high``), uniform positions and angles; the generator checks validity afterwards."""
    side = _side(rng, small, 16, 48)
    if density is None:
        density = ("low", "mid", "high")[int(rng.integers(3))]
    count = max(2, round(CLUTTER_DENSITY[density] * side * side / 100))
    segs = []
    while len(segs) < count:
        ln = float(rng.uniform(1.5, 4.0))
        a = float(rng.uniform(0, math.pi))
        cx, cy = rng.uniform(1.0, side - 1.0, size=2)
        dx, dy = 0.5 * ln * math.cos(a), 0.5 * ln * math.sin(a)
        s = [_r(cx - dx), _r(cy - dy), _r(cx + dx), _r(cy + dy)]
        if min(s) > 0.5 and max(s) < side - 0.5:
            segs.append(s)
    return Draft(side, _arr(segs), None, {"side": side, "density": density, "count": count})


def clutter_density(density: str) -> Callable[[np.random.Generator, bool], Draft]:
    """:func:`clutter` at one density."""
    def draw(rng: np.random.Generator, small: bool) -> Draft:
        return clutter(rng, small, density)
    draw.__doc__ = f"Clutter at density {density!r} ({CLUTTER_DENSITY[density]} per 100)."
    return draw


# ----------------------------------------------------------------------------- posts

def posts(rng: np.random.Generator, small: bool) -> Draft:
    """Square posts (0.6-1.2 across) in a row along every wall, 1.5-2.5 from it and 3-6
    apart, and a few in the middle: a critter that keeps to a wall must weave between
    them."""
    side = _side(rng, small, 16, 40)
    s = float(rng.choice([0.6, 0.8, 1.0, 1.2]))
    gap = float(rng.choice([1.5, 2.0, 2.5]))
    step = float(rng.choice([3.0, 4.0, 5.0, 6.0]))
    centres = []
    d = gap + s / 2
    t = d + float(rng.uniform(1.0, step))
    while t < side - d - 1.0:
        centres += [(t, d), (side - t, side - d), (d, side - t), (side - d, t)]
        t += step
    for _ in range(int(rng.integers(0, 4))):
        centres.append(tuple(rng.uniform(side * 0.3, side * 0.7, size=2)))
    segs = []
    for cx, cy in centres:
        segs += boundary_segments(box(cx - s / 2, cy - s / 2, cx + s / 2, cy + s / 2))
    return Draft(side, _arr(segs), None, {"side": side, "post": s, "gap": gap, "spacing": step,
                                          "posts": len(centres)})


# ----------------------------------------------------------------------------- open, mirrored

def open_arena(rng: np.random.Generator, small: bool) -> Draft:
    """An empty walled square of side 20 to 60."""
    side = float(rng.integers(20, 25)) if small else float(rng.integers(25, 61))
    return Draft(side, _arr([]), None, {"side": side})


def mirrored(rng: np.random.Generator, small: bool) -> Draft:
    """Bilateral-like: segments drawn in the left half and mirrored about the vertical axis,
    a chevron across the axis and sometimes a segment on it."""
    side = _side(rng, small, 18, 40)
    h = side / 2
    segs = []
    for _ in range(int(rng.integers(2, 5))):
        ln = float(rng.uniform(2.0, min(6.0, side / 4)))
        a = float(rng.uniform(0, math.pi))
        cx = float(rng.uniform(2.0, h - 2.0))
        cy = float(rng.uniform(2.0, side - 2.0))
        dx, dy = 0.5 * ln * math.cos(a), 0.5 * ln * math.sin(a)
        s = [_r(cx - dx), _r(cy - dy), _r(cx + dx), _r(cy + dy)]
        if min(s[0], s[2]) > 0.5 and max(s[0], s[2]) < h - 0.5 and min(s[1], s[3]) > 0.5 \
                and max(s[1], s[3]) < side - 0.5:
            segs.append(s)
            segs.append([_r(side - s[0]), s[1], _r(side - s[2]), s[3]])
    cy = float(rng.uniform(side * 0.4, side * 0.75))
    arm = float(rng.uniform(1.5, side / 6))
    drop = float(rng.uniform(0.5, 2.0)) * (1 if rng.random() < 0.5 else -1)
    segs.append([_r(h - arm), _r(cy - drop), _r(h), _r(cy)])
    segs.append([_r(h + arm), _r(cy - drop), _r(h), _r(cy)])
    if rng.random() < 0.5:
        y0 = float(rng.uniform(side * 0.1, side * 0.3))
        segs.append([_r(h), _r(y0), _r(h), _r(y0 + float(rng.uniform(1.0, 3.0)))])
    return Draft(side, _arr(segs), None, {"side": side, "pairs": (len(segs) - 2) // 2})


#: The families by name, in the splits' order. ``corridor`` families cannot be circled in
#: (the layout pool's turning-circle rules do not apply to them; their witnesses do).
FAMILIES: dict[str, Callable[[np.random.Generator, bool], Draft]] = {
    "ring": ring,
    "network": network,
    "maze": maze,
    "rooms": rooms,
    "clutter-low": clutter_density("low"),
    "clutter-mid": clutter_density("mid"),
    "clutter-high": clutter_density("high"),
    "posts": posts,
    "open": open_arena,
    "mirrored": mirrored,
}
CORRIDOR_FAMILIES = frozenset({"ring", "network", "maze"})

