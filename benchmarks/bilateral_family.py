"""A parameterised family of Bilateral courses, searched to calibrate the shipped one.

The paper's Figure 1 is lost; what its text says of the course (walled, mirrored obstacles,
an uncluttered path round the edge with obstacles just inside it) and what its results need
(one start hard, three close starts much harder, no circling in place) are turned here into
a family of 24 x 24 courses (``docs/bilateral.md`` tells the search and its outcome):

- the edge band: an inner ring ``band`` in from the outer walls, so that the path round the
  edge is narrower than a legal circle (about 3.1 body lengths with the body); posts stick
  out of the outer wall every ``post_spacing`` (``post_length`` long) and out of the inner
  ring, half a spacing further on (``inner_length``), so that following the wall takes
  constant correction;
- the start, in the middle of the bottom band facing up into an opening of the inner ring,
  ``apex_ahead`` in front of the sharp apex of a chevron (arms ``apex_angle`` from the
  vertical). Left of the apex the arm closes a pocket against the opening's left wall (narrower
  than 3.1: a critter that enters it dies); right of it the way is open into the interior.
  ``bay`` is the opening's extent right of the axis; ``right_post`` raises a post at its
  edge up to that fraction of the apex's height, which makes the way right of the apex a
  slot (narrow for a small ``bay``) that a critter must aim at. The apex is ``apex_dx``
  right of the axis, so that the repeat starts, a quarter body length
  to either side, pass it on different sides;
- the interior obstacles, mirrored about ``x = 12``: bars from the inner ring's sides at
  ``y = 12`` and diagonal bars at the top, scaled by ``clutter``; ``side_gap`` opens the inner
  ring's sides there (0: closed).

Every coordinate is rounded to 1e-6 so that a course prints and reloads the same.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from coevo.world.course import Course, box_walls

SIZE = 24.0
AXIS = SIZE / 2
#: the repeat starts' offsets from the single start (within 1/3 body length, as the paper's)
REPEAT_OFFSETS = ((-0.25, 0.0), (0.0, 0.25), (0.25, 0.0))


@dataclass(frozen=True)
class BilateralParams:
    """One member of the family (lengths in body lengths, angles in degrees)."""

    band: float = 2.2
    post_spacing: float = 4.0
    post_length: float = 0.6
    inner_length: float = 0.5
    start_y: float = 1.1
    apex_ahead: float = 2.5
    apex_dx: float = 0.12
    apex_angle: float = 35.0
    arm_length: float = 3.0
    opening: float = 2.2
    bay: float = 3.5
    right_post: float = 0.0
    side_gap: float = 0.0
    clutter: float = 1.0
    closed: bool = False
    grid: float = 0.0

    def __post_init__(self) -> None:
        checks = [("band", 1.5, 3.0), ("post_spacing", 2.0, 8.0), ("post_length", 0.0, 1.2),
                  ("inner_length", 0.0, 1.2), ("start_y", 0.6, 2.0), ("apex_ahead", 1.0, 4.0),
                  ("apex_dx", -0.5, 0.5), ("apex_angle", 10.0, 70.0), ("arm_length", 0.5, 8.0),
                  ("opening", 1.0, 3.5), ("bay", 1.0, 5.0), ("right_post", 0.0, 1.0),
                  ("side_gap", 0.0, 6.0),
                  ("clutter", 0.0, 1.5)]
        for name, lo, hi in checks:
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi):
                raise ValueError(f"BilateralParams.{name}: {v!r} is outside [{lo}, {hi}]")
        if not (self.grid == 0 or 3.0 <= self.grid <= 8.0):
            raise ValueError(f"BilateralParams.grid: {self.grid!r} is neither 0 nor in [3, 8]")
        if self.start_y + 0.25 + 0.5 >= self.band + self.apex_ahead - 0.5:
            raise ValueError("BilateralParams: the start is too close to the apex")


def _r(v: float) -> float:
    return round(float(v), 6)


def _mirror(segs: list[tuple[float, float, float, float]]) -> list:
    """``segs`` and their mirror images about the axis."""
    out = []
    for x1, y1, x2, y2 in segs:
        out.append((x1, y1, x2, y2))
        out.append((2 * AXIS - x1, y1, 2 * AXIS - x2, y2))
    return out


def _posts_along(a: float, b: float, spacing: float, phase: float) -> list[float]:
    """Positions ``a + phase + k * spacing`` strictly inside ``(a, b)``, a body length clear
    of both ends."""
    out, t = [], a + phase
    while t < b - 1.0:
        if t > a + 1.0:
            out.append(t)
        t += spacing
    return out


def segments_of(p: BilateralParams) -> np.ndarray:
    """The course's segments: outer walls first, then the band, the start's chevron, the
    interior."""
    w, s = p.band, p.post_spacing
    lo, hi = w, SIZE - w
    segs: list[tuple[float, float, float, float]] = [tuple(r) for r in box_walls(0, 0, SIZE,
                                                                             SIZE).tolist()]
    o = p.opening
    # the inner ring: bottom edge with the opening above the start; sides with side gaps
    b = p.bay
    segs += [(lo, lo, AXIS - o, lo), (AXIS + b, lo, hi, lo)]
    reach = max(o, b)
    segs += [(lo, SIZE - w, hi, SIZE - w)]
    g = p.side_gap / 2
    if g > 0:
        segs += _mirror([(lo, lo, lo, AXIS - g), (lo, AXIS + g, lo, hi)])
    else:
        segs += _mirror([(lo, lo, lo, hi)])
    # outer posts: bottom and top walls symmetric about the axis, side walls mirrored; none
    # within the opening's reach of the start
    outer, inner = [], []
    for x in _posts_along(AXIS, SIZE, s, s / 2):
        if x - AXIS > reach + 1.0:
            outer.append((x, 0.0, x, p.post_length))
        outer.append((x, SIZE, x, SIZE - p.post_length))
    for x in _posts_along(AXIS, hi, s, s):
        if x - AXIS > reach + 0.5:
            inner.append((x, lo, x, lo - p.inner_length))
        inner.append((x, hi, x, hi + p.inner_length))
    for y in _posts_along(0.0, SIZE, s, s / 2 + 1.0):
        outer.append((SIZE, y, SIZE - p.post_length, y))
    for y in _posts_along(lo, hi, s, s / 2 + 1.0 + s / 2 - lo):
        if g == 0 or abs(y - AXIS) > g + 0.3:
            inner.append((hi, y, hi + p.inner_length, y))
    segs += _mirror([q for q in outer + inner if p.post_length > 0 or q in inner])
    # the chevron in front of the start and the pocket on its left
    ax, ay = AXIS + p.apex_dx, p.start_y + p.apex_ahead
    t = math.radians(p.apex_angle)
    left_x = AXIS - o
    left_len = (ax - left_x) / math.sin(t)
    lx, ly = left_x, ay + left_len * math.cos(t)
    segs.append((ax, ay, lx, ly))                       # left arm, closing the pocket
    segs.append((left_x, lo, left_x, ly))               # the pocket's left wall
    segs.append((ax, ay, ax + p.arm_length * math.sin(t), ay + p.arm_length * math.cos(t)))
    if p.right_post > 0 and not p.closed:  # a slot right of the apex, narrower with the bay
        segs.append((AXIS + b, lo, AXIS + b, lo + p.right_post * (ay - lo)))
    if p.closed:  # the opening is a bay: its top and right wall close the interior off
        top = max(ly, ay + p.arm_length * math.cos(t)) + 0.8
        segs.append((left_x, ly, left_x, top))
        segs.append((left_x, top, AXIS + b, top))
        segs.append((AXIS + b, top, AXIS + b, lo))
        return _finish(segs)
    # interior: bars at mid-height from the ring's sides, diagonals at the top, mirrored
    c = p.clutter
    if c > 0:
        segs += _mirror([(lo, AXIS, lo + 3.5 * c, AXIS),
                         (lo + 2.0, AXIS + 5.0, lo + 2.0 + 2.5 * c, AXIS + 5.0 + 2.5 * c),
                         (lo + 2.0, AXIS - 4.0, lo + 2.0 + 2.5 * c, AXIS - 4.0 + 2.5 * c)])
        segs += [(AXIS - 2.0 * c, hi - 3.0, AXIS + 2.0 * c, hi - 3.0)]
    if p.grid > 0:  # posts on a grid, mirrored, keeping circles in the interior small
        q = p.grid
        ys = [lo + q * (j + 0.5) for j in range(int((hi - lo) / q))]
        xs = [AXIS + q * (k + 0.5) for k in range(int((hi - AXIS) / q))]
        segs += _mirror([(x - 0.5, y, x + 0.5, y) for x in xs for y in ys
                         if y > ly + 1.0 and x < hi - 1.0 and y < hi - 1.0])
    return _finish(segs)


def _finish(segs: list) -> np.ndarray:
    """Rounded coordinates, no zero-length segment."""
    segs = [q for q in segs if (q[0], q[1]) != (q[2], q[3])]
    arr = np.array([[_r(v) for v in q] for q in segs], dtype=np.float64)
    return arr


def starts_of(p: BilateralParams) -> np.ndarray:
    """The single start, then the three repeat starts, all facing up."""
    x0, y0 = AXIS, p.start_y
    return np.array([[x0, y0, 0.25], *[[_r(x0 + dx), _r(y0 + dy), 0.25]
                                       for dx, dy in REPEAT_OFFSETS]], dtype=np.float64)


def make_course(p: BilateralParams, name: str = "bilateral") -> Course:
    """The course of ``p``; ``meta`` records its parameters and its start sets."""
    return Course(name=name, segments=segments_of(p), starts=starts_of(p),
                  arena=(0.0, 0.0, SIZE, SIZE),
                  meta={"start_sets": {"bilat-pool-1": [0], "bilat-repeat-1": [1, 2, 3]},
                        "family": "coevo.world.bilateral_family",
                        "params": asdict(p)})
