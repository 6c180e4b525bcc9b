"""The Numba core: ray casting, clearance and a whole trial in one compiled call.

Rays and collision tests go through a broad phase (a grid per course, built once per batch)
that tests only the segments that can decide the result, with the brute force's per-segment
arithmetic, so results are bit for bit the brute force's (kept callable, ``grid_from`` above
the course's size and ``reuse=False``). Looks repeated within a step reuse their value.
A trial also counts the coverage cells its trail visits, without storing the trail.

Compiled once (``cache=True``) for all programs: a program is data (its bytecode), never
compiled code. The interpreter runs both bytecodes: the plain one (``Program.code``, the
original opcodes: what ``brute=True`` runs) and the engine's (``Program.run_code``: folded,
static branches selected, superinstructions; ``coevo.lang.kernels.run_bytecode``).
No ``fastmath`` anywhere: the trajectories decide fitness, and reassociated floating point
would change them. ``error_model="numpy"`` drops Python's division checks
(the ray cast divides by a determinant that may be zero; the result is then masked).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numba as nb
import numpy as np
from numba.core import cgutils, types
from numba.extending import intrinsic

from coevo.address import Callee
from coevo.engine.trial import (
    COLLISION,
    CONTACT_TOLERANCE,
    END_TOLERANCE,
    ERROR,
    FOG,
    RADIUS,
    STEP_LENGTH,
    SURVIVED,
    TURN_LIMIT,
    WHIPLASH,
    WHIPLASH_DEATH,
)
from coevo.lang import opcodes as oc
from coevo.lang.arith import nary, protected_div
from coevo.world import draws, geometry

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}

_PUSH, _ADD, _SUB, _MUL, _DIV, _ABS = oc.PUSH, oc.ADD, oc.SUB, oc.MUL, oc.DIV, oc.ABS
_TURN, _LOOK, _JNLE, _JMP = oc.TURN, oc.LOOK, oc.JNLE, oc.JMP
_LOOKC, _TURNC, _JNLEC, _CJNLE, _LOOKCJ, _PUSHJ = (oc.LOOKC, oc.TURNC, oc.JNLEC, oc.CJNLE,
                                                    oc.LOOKCJ, oc.PUSHJ)
_ADD2, _SUB2, _MUL2, _NEG = oc.ADD2, oc.SUB2, oc.MUL2, oc.NEG
_ADDC, _CADD, _SUBC, _CSUB, _MULC, _CMUL, _DIVC, _CDIV = (oc.ADDC, oc.CADD, oc.SUBC, oc.CSUB,
                                                          oc.MULC, oc.CMUL, oc.DIVC, oc.CDIV)
_R2 = (RADIUS - CONTACT_TOLERANCE) ** 2  # the contact rule (trial.py)
_END = END_TOLERANCE
_PAD = 16  # doubles: 128 bytes
_BLOCK = 1  # tasks a worker takes at a time (from a shared counter: see run_range)


#: The shared heading vector (coevo.world.geometry), compiled from the same source.
heading_vector = nb.njit(**_JIT)(geometry.heading_vector)
#: The shared counter-based normal draw (coevo.world.draws), compiled from the same source.
gauss = nb.njit(**_JIT)(draws.gauss)
_MOTOR = np.uint64(draws.MOTOR)


# -- the per-segment arithmetic (one copy, used by the brute force and the broad phase) -------

@nb.njit(inline="always", **_JIT)
def _ray_one(segs: np.ndarray, i: int, px: float, py: float, dx: float, dy: float) -> float:
    """Distance along the ray to where it meets ``segs[i]`` by the pinned formula, ``inf`` if
    it does not (see :func:`ray_distance`)."""
    ax = segs[i, 0]
    ay = segs[i, 1]
    sx = segs[i, 2] - ax
    sy = segs[i, 3] - ay
    apx = ax - px
    apy = ay - py
    denom = dx * sy - dy * sx
    tnum = apx * sy - apy * sx
    unum = apx * dy - apy * dx
    # ``unum`` is the signed distance of ``a`` from the ray's line (``u`` is a unit vector)
    # and ``unum - denom`` that of ``b``: an end within _END of the line is on it.
    if denom > 0.0:
        if tnum >= 0.0 and unum >= -_END and unum <= denom + _END:
            return tnum / denom
    elif denom < 0.0:
        if tnum <= 0.0 and unum <= _END and unum >= denom - _END:
            return tnum / denom
    elif abs(unum) <= _END:
        # collinear: parallel and on the ray's line; project both ends onto the ray
        ta = apx * dx + apy * dy
        tb = (apx + sx) * dx + (apy + sy) * dy
        if max(ta, tb) >= 0.0:
            return max(min(ta, tb), 0.0)
    return np.inf


@nb.njit(inline="always", **_JIT)
def _near(segs: np.ndarray, i: int, px: float, py: float) -> bool:
    """Whether the centre ``p`` is nearer than the radius to ``segs[i]`` (see :func:`collides`)."""
    ax = segs[i, 0]
    ay = segs[i, 1]
    sx = segs[i, 2] - ax
    sy = segs[i, 3] - ay
    wx = px - ax
    wy = py - ay
    l2 = sx * sx + sy * sy
    t = (wx * sx + wy * sy) / l2
    t = min(max(t, 0.0), 1.0)
    if l2 == 0.0:
        t = 0.0
    cx = wx - t * sx
    cy = wy - t * sy
    return (cx * cx + cy * cy) < _R2


@nb.njit(**_JIT)
def ray_distance(segs: np.ndarray, lo: int, hi: int, px: float, py: float, dx: float,
                 dy: float) -> float:
    """Distance from ``p`` along the unit direction ``(dx, dy)`` to the nearest point where
    the ray meets one of ``segs[lo:hi]``; ``inf`` if it meets none (the brute force).

    The distance is pinned to one formula, shared with the reference engine, because the
    trajectories are chaotic (one ulp in a look value can become a different path):
    ``d = cross(a - p, s) / cross(u, s)`` for a crossing; for a collinear overlap the nearer
    end, ``max(0, min(dot(a - p, u), dot(b - p, u)))``. Whether the ray crosses a segment is
    decided by signs (``t >= 0`` and ``0 <= u <= 1`` without dividing, each end within
    ``END_TOLERANCE`` of the ray's line counted on it: the endpoint rule, docs/model.md), so
    the one division is paid only for the segments actually met.
    """
    best = np.inf
    for i in range(lo, hi):
        best = min(best, _ray_one(segs, i, px, py, dx, dy))
    return best


@nb.njit(**_JIT)
def collides(segs: np.ndarray, lo: int, hi: int, px: float, py: float) -> bool:
    """Whether the centre ``p`` is nearer than the critter's radius to any of ``segs[lo:hi]``."""
    hit = False
    for i in range(lo, hi):
        hit |= _near(segs, i, px, py)
    return hit


# -- moving and blinking segments (docs/dynamics.md) --------------------------------------------
#
# A course with any moving or blinking segment skips the broad phase: each time its segments
# are set to their positions at that time (``world_at``: a scratch copy of the course and an
# on/off mask) and every ray and collision test runs the brute force over the segments that
# are on, with the same per-segment arithmetic. A static course never enters this code.


@nb.njit(**_JIT)
def world_at(segs, motion, s0: int, s1: int, t: float, cur, on) -> None:
    """The segments ``segs[s0:s1]`` at time ``t`` into ``cur[0:s1 - s0]`` and whether each
    exists then into ``on``: both endpoints displaced by ``A * sin(2 pi (t / P + phi)) *
    (dx, dy)`` (the sine is the y of the shared heading vector of ``t / P + phi``
    revolutions), present where ``frac(t / Q + psi) < D``; ``P`` or ``Q`` 0: not moving,
    not blinking. The reference engine's ``_positions`` is this formula, term for term."""
    for i in range(s0, s1):
        k = i - s0
        p = motion[i, 3]
        if p > 0.0:
            sv = heading_vector(t / p + motion[i, 4])[1]
            off = motion[i, 2] * sv
            ox = off * motion[i, 0]
            oy = off * motion[i, 1]
            cur[k, 0] = segs[i, 0] + ox
            cur[k, 1] = segs[i, 1] + oy
            cur[k, 2] = segs[i, 2] + ox
            cur[k, 3] = segs[i, 3] + oy
        else:
            cur[k, 0] = segs[i, 0]
            cur[k, 1] = segs[i, 1]
            cur[k, 2] = segs[i, 2]
            cur[k, 3] = segs[i, 3]
        q = motion[i, 5]
        if q > 0.0:
            b = t / q + motion[i, 7]
            on[k] = (b - math.floor(b)) < motion[i, 6]
        else:
            on[k] = True


@nb.njit(**_JIT)
def ray_distance_on(cur, on, n: int, px: float, py: float, dx: float, dy: float) -> float:
    """:func:`ray_distance` over the segments ``cur[:n]`` that are ``on``."""
    best = np.inf
    for i in range(n):
        if on[i]:
            best = min(best, _ray_one(cur, i, px, py, dx, dy))
    return best


@nb.njit(**_JIT)
def collides_on(cur, on, n: int, px: float, py: float) -> bool:
    """:func:`collides` over the segments ``cur[:n]`` that are ``on``."""
    hit = False
    for i in range(n):
        if on[i]:
            hit |= _near(cur, i, px, py)
    return hit


# -- the broad phase ---------------------------------------------------------------------------
#
# Per course: a uniform grid of square cells (CSR lists of segment indices) and a table of
# directions (CSR lists per bucket of angle mod pi). Rays walk the grid by DDA; the collision
# test reads the cells under the critter's disk. Both run the per-segment arithmetic above on
# a subset of the segments, so they return the brute force's bits whenever that subset holds
# every segment that could decide the result. Why it does, with eps = 2**-53 and
# R = 1 + the largest |coordinate| of the grid (the critter is inside it, else brute force):
#
# * A segment at least THETA (1.9e-3 rad) from parallel to the ray has |cross(u, s)| >= THETA|s|
#   as computed; then the rounding in ``tnum``, ``unum`` and ``denom`` moves the computed
#   ``d`` by at most about 10 eps |a - p| / THETA, and the point ``p + d u`` lies within
#   m ~ 1e-11 R of the segment (the perpendicular errors are ~eps R). Registering each
#   segment in every cell within 2 * margin (margin = 1e-9 R >> m + the DDA's own rounding,
#   plus END_TOLERANCE / THETA: the endpoint rule lets a hit fall that far past an end) of its
#   bounding box puts it in the cell, as walked, where its computed hit lies.
# * A segment within THETA of parallel may be "hit" anywhere along the ray's line by
#   rounding (computed ``tnum`` and ``denom`` both noise); those are always tested: every
#   segment sits in the direction buckets within one bucket of its own (a pseudo-angle of
#   2/1024, an angle of at least 1.95e-3 rad > THETA) and the ray tests its bucket's list.
#   Zero-length segments meet a ray only in the collinear branch, whose distance is a
#   projection (well conditioned): they are left to the grid. Segments shorter than 1e-100
#   (subnormal products) go in every bucket.
# * The walk stops once the best distance so far is <= the exit distance of the cell just
#   read minus the margin (every unread segment's computed hit is farther), or once that
#   exit distance minus the margin reaches the fog range (a ray's value is 0 for d >= 15,
#   whatever the nearest hit beyond), or at the grid's edge (no segment lies near it).
#   The minimum over the segments read thus equals the minimum over all of them, or both
#   are >= 15 and the look's value is 0 either way.
# * A collision needs a point of the segment within 0.5 (+ ~eps R) of the centre, so the
#   cells under the square of half-side 0.5 + margin around it hold every candidate.
# The grid is used only on courses of at least GRID_FROM segments: below that, walking it
# costs more than testing them all (measured: 12-segment Bilateral, 20-segment clutter).
# Each query marks the segments it has tested (``mark``), so a segment in several cells is
# tested once; that changes the cost only.

_ANGLE_BUCKETS = 1024
_BUCKET = 2.0 / _ANGLE_BUCKETS  # of pseudo-angle (_seg_angle): an angle of >= 1.95e-3 rad
_MAX_CELLS_SIDE = 128
_GRID_DENSITY = 1.0  # cell side = _GRID_DENSITY * sqrt(area per segment)
_TINY = 1e-100
GRID_FROM = 32  # segments


@nb.njit(**_JIT)
def _seg_angle(sx: float, sy: float) -> float:
    """A pseudo-angle of the direction of ``(sx, sy)`` modulo pi, in [0, 2]: ``1 - x / (|x| +
    y)`` with the vector turned to ``y >= 0``. Cheaper than atan2 and monotone in the angle;
    its derivative in the angle lies in [1/2, 1], so angles less than ``w`` apart have
    pseudo-angles less than ``w`` apart (circularly: 2 is 0).
    """
    if sy < 0.0 or (sy == 0.0 and sx < 0.0):
        sx = -sx
        sy = -sy
    return 1.0 - sx / (abs(sx) + sy)


@nb.njit(**_JIT)
def _cell_range(lo: float, hi: float, g0: float, inv: float, n: int) -> tuple[int, int]:
    """Cells ``k`` of one axis (clamped to ``[0, n)``) meeting ``[lo, hi]``; empty if none."""
    flo = (lo - g0) * inv
    fhi = (hi - g0) * inv
    if n == 0 or fhi < 0.0 or flo >= n:
        return 0, -1
    k0 = int(math.floor(max(flo, 0.0)))
    k1 = int(math.floor(min(fhi, n - 1.0)))
    return max(k0, 0), min(k1, n - 1)


@nb.njit(**_JIT)
def build_broadphase(segs: np.ndarray, seg_off: np.ndarray):
    """The grids and direction tables of every course ``segs[seg_off[c]:seg_off[c + 1]]``.

    Returns ``(g_f, g_i, cell_off, cell_seg, ang_off, ang_seg)``: per course ``g_f[c]`` is
    ``(x0, y0, cell, 1 / cell, margin)`` and ``g_i[c]`` is ``(nx, ny, first cell, first
    bucket)`` into the concatenated CSR offsets ``cell_off`` (items ``cell_seg``, absolute
    segment indices in ascending order) and ``ang_off`` (items ``ang_seg``). Built once per
    batch, for all the trials on each course.
    """
    n_c = seg_off.shape[0] - 1
    g_f = np.zeros((n_c, 5), np.float64)
    g_i = np.zeros((n_c, 4), np.int64)
    n_cells = 0
    for c in range(n_c):
        s0 = seg_off[c]
        s1 = seg_off[c + 1]
        if s1 == s0:
            g_f[c, 2] = 1.0
            g_f[c, 3] = 1.0
            g_i[c, 2] = n_cells
            continue
        # one loop, not eight array reductions (each compiles a reduction of its own; the
        # same extremes: min and max of the same doubles in any order)
        xmin = segs[s0, 0]
        xmax = xmin
        ymin = segs[s0, 1]
        ymax = ymin
        for i in range(s0, s1):
            for j in (0, 2):
                xmin = min(xmin, segs[i, j])
                xmax = max(xmax, segs[i, j])
                ymin = min(ymin, segs[i, j + 1])
                ymax = max(ymax, segs[i, j + 1])
        r = 1.0 + max(max(abs(xmin), abs(xmax)), max(abs(ymin), abs(ymax)))
        # the endpoint rule's tolerance moves a hit at most _END / THETA past a segment's end
        margin = 1e-9 * r + _END / 1.9e-3
        pad = 4.0 * margin
        w = xmax - xmin + 2.0 * pad
        h = ymax - ymin + 2.0 * pad
        cell = max(_GRID_DENSITY * math.sqrt(w * h / (s1 - s0)),
                   max(w, h) / _MAX_CELLS_SIDE)
        nx = max(1, int(math.ceil(w / cell)))
        ny = max(1, int(math.ceil(h / cell)))
        g_f[c, 0] = xmin - pad
        g_f[c, 1] = ymin - pad
        g_f[c, 2] = cell
        g_f[c, 3] = 1.0 / cell
        g_f[c, 4] = margin
        g_i[c, 0] = nx
        g_i[c, 1] = ny
        g_i[c, 2] = n_cells
        n_cells += nx * ny + 1
    for c in range(n_c):
        g_i[c, 3] = c * (_ANGLE_BUCKETS + 1)
    # pass 1 counts, pass 2 fills (items in ascending segment order)
    cell_off = np.zeros(n_cells + 1, np.int64)
    ang_off = np.zeros(n_c * (_ANGLE_BUCKETS + 1) + 1, np.int64)
    for fill in range(2):
        if fill == 1:
            tot = 0
            for k in range(n_cells):
                cnt = cell_off[k]
                cell_off[k] = tot
                tot += cnt
            cell_off[n_cells] = tot
            cell_seg = np.empty(tot, np.int64)
            tot = 0
            for k in range(ang_off.shape[0] - 1):
                cnt = ang_off[k]
                ang_off[k] = tot
                tot += cnt
            ang_off[ang_off.shape[0] - 1] = tot
            ang_seg = np.empty(tot, np.int64)
            cpos = cell_off.copy()
            apos = ang_off.copy()
        for c in range(n_c):
            s0 = seg_off[c]
            s1 = seg_off[c + 1]
            if s1 == s0:
                continue
            x0, y0, _, inv, margin = g_f[c, 0], g_f[c, 1], g_f[c, 2], g_f[c, 3], g_f[c, 4]
            nx, ny, cb, ab = g_i[c, 0], g_i[c, 1], g_i[c, 2], g_i[c, 3]
            for i in range(s0, s1):
                ax, ay, bx, by = segs[i, 0], segs[i, 1], segs[i, 2], segs[i, 3]
                i0, i1 = _cell_range(min(ax, bx) - 2.0 * margin, max(ax, bx) + 2.0 * margin,
                                     x0, inv, nx)
                j0, j1 = _cell_range(min(ay, by) - 2.0 * margin, max(ay, by) + 2.0 * margin,
                                     y0, inv, ny)
                for jy in range(j0, j1 + 1):
                    for ix in range(i0, i1 + 1):
                        k = cb + jy * nx + ix
                        if fill == 0:
                            cell_off[k] += 1
                        else:
                            cell_seg[cpos[k]] = i
                            cpos[k] += 1
                sx = bx - ax
                sy = by - ay
                if sx == 0.0 and sy == 0.0:
                    continue
                if max(abs(sx), abs(sy)) < _TINY:
                    b0, b1 = 0, _ANGLE_BUCKETS - 1
                else:
                    b = int(math.floor(_seg_angle(sx, sy) / _BUCKET))
                    b0, b1 = b - 1, b + 1
                for bb in range(b0, b1 + 1):
                    k = ab + bb % _ANGLE_BUCKETS
                    if fill == 0:
                        ang_off[k] += 1
                    else:
                        ang_seg[apos[k]] = i
                        apos[k] += 1
    return g_f, g_i, cell_off, cell_seg, ang_off, ang_seg


@nb.njit(inline="always", **_JIT)
def ray_distance_grid(segs, s0: int, s1: int, c: int, grid, mark, qid, px: float, py: float,
                      dx: float, dy: float) -> float:
    """:func:`ray_distance` on course ``c`` through its broad phase: the same bits where the
    ray's value ``(1 - d/15)**2`` can differ (the nearest distance when it is below 15; one
    at or above 15 otherwise). See the comment above :func:`build_broadphase` for why."""
    g_f, g_i, cell_off, cell_seg, ang_off, ang_seg = grid
    x0 = g_f[c, 0]
    y0 = g_f[c, 1]
    cell = g_f[c, 2]
    inv = g_f[c, 3]
    margin = g_f[c, 4]
    nx = g_i[c, 0]
    ny = g_i[c, 1]
    fx = (px - x0) * inv
    fy = (py - y0) * inv
    if not (fx >= 0.0 and fx < nx and fy >= 0.0 and fy < ny):
        return ray_distance(segs, s0, s1, px, py, dx, dy)  # off the grid: all of them
    qid[0] += 1
    q = qid[0]
    best = np.inf
    # segments near parallel to the ray, wherever they are
    ab = g_i[c, 3] + int(math.floor(_seg_angle(dx, dy) / _BUCKET)) % _ANGLE_BUCKETS
    for j in range(ang_off[ab], ang_off[ab + 1]):
        i = ang_seg[j]
        if mark[i - s0] != q:
            mark[i - s0] = q
            best = min(best, _ray_one(segs, i, px, py, dx, dy))
    # the cells along the ray, nearest first
    ix = min(int(math.floor(fx)), nx - 1)
    iy = min(int(math.floor(fy)), ny - 1)
    cb = g_i[c, 2]
    if dx > 0.0:
        tx = (x0 + (ix + 1) * cell - px) / dx
    elif dx < 0.0:
        tx = (x0 + ix * cell - px) / dx
    else:
        tx = np.inf
    if dy > 0.0:
        ty = (y0 + (iy + 1) * cell - py) / dy
    elif dy < 0.0:
        ty = (y0 + iy * cell - py) / dy
    else:
        ty = np.inf
    while True:
        k = cb + iy * nx + ix
        for j in range(cell_off[k], cell_off[k + 1]):
            i = cell_seg[j]
            if mark[i - s0] != q:
                mark[i - s0] = q
                best = min(best, _ray_one(segs, i, px, py, dx, dy))
        t_exit = min(tx, ty) - margin
        if best <= t_exit or t_exit >= FOG:
            break
        if tx < ty:
            if dx > 0.0:
                ix += 1
                if ix >= nx:
                    break
                tx = (x0 + (ix + 1) * cell - px) / dx
            else:
                ix -= 1
                if ix < 0:
                    break
                tx = (x0 + ix * cell - px) / dx
        else:
            if dy > 0.0:
                iy += 1
                if iy >= ny:
                    break
                ty = (y0 + (iy + 1) * cell - py) / dy
            else:
                iy -= 1
                if iy < 0:
                    break
                ty = (y0 + iy * cell - py) / dy
    return best


@nb.njit(inline="always", **_JIT)
def collides_grid(segs, s0: int, c: int, grid, mark, qid, px: float, py: float) -> bool:
    """:func:`collides` on course ``c``, testing only the segments in the cells under the
    critter's disk (the same answer: see the comment above :func:`build_broadphase`)."""
    g_f, g_i, cell_off, cell_seg, ang_off, ang_seg = grid
    x0 = g_f[c, 0]
    y0 = g_f[c, 1]
    inv = g_f[c, 3]
    reach = RADIUS + g_f[c, 4]
    nx = g_i[c, 0]
    ny = g_i[c, 1]
    cb = g_i[c, 2]
    i0, i1 = _cell_range(px - reach, px + reach, x0, inv, nx)
    j0, j1 = _cell_range(py - reach, py + reach, y0, inv, ny)
    qid[0] += 1
    q = qid[0]
    hit = False
    for jy in range(j0, j1 + 1):
        for ix in range(i0, i1 + 1):
            k = cb + jy * nx + ix
            for j in range(cell_off[k], cell_off[k + 1]):
                i = cell_seg[j]
                if mark[i - s0] != q:
                    mark[i - s0] = q
                    hit |= _near(segs, i, px, py)
    return hit


# -- coverage ----------------------------------------------------------------------------------

_KEY_LIMIT = 2.0**30


@nb.njit(**_JIT)
def _sort_keys(a, n: int) -> None:
    """Heapsort of ``a[:n]`` in place. Numba's ``ndarray.sort`` compiles a quicksort that
    cost about 4 s of every cold start; the count needs only equal keys side by side."""
    for start in range(n // 2 - 1, -1, -1):
        _sift_down(a, start, n)
    for end in range(n - 1, 0, -1):
        t = a[0]
        a[0] = a[end]
        a[end] = t
        _sift_down(a, np.int64(0), end)  # not a literal: one signature


@nb.njit(**_JIT)
def _sift_down(a, i: int, n: int) -> None:
    v = a[i]
    while True:
        c = 2 * i + 1
        if c >= n:
            break
        if c + 1 < n and a[c + 1] > a[c]:
            c += 1
        if a[c] <= v:
            break
        a[i] = a[c]
        i = c
    a[i] = v


@nb.njit(**_JIT)
def count_cells(kx, ky, k: int, keys) -> int:
    """Distinct pairs among ``(kx[j], ky[j])``, ``j < k`` (cell indices held as floats, so
    that a pose far outside the arena cannot overflow an integer); ``keys`` is scratch."""
    small = True
    for j in range(k):
        if not (abs(kx[j]) < _KEY_LIMIT and abs(ky[j]) < _KEY_LIMIT):
            small = False
            break
    if small:
        for j in range(k):
            keys[j] = ((int(kx[j]) + (1 << 30)) << 32) | (int(ky[j]) + (1 << 30))
        _sort_keys(keys, k)
        n = 0
        for j in range(k):
            if j == 0 or keys[j] != keys[j - 1]:
                n += 1
        return n
    n = 0
    for j in range(k):
        seen = False
        for i in range(j):
            if kx[i] == kx[j] and ky[i] == ky[j]:
                seen = True
                break
        if not seen:
            n += 1
    return n


_LOOK_CACHE = 64  # distinct look directions remembered within one step


@nb.njit(**_JIT)
def new_scratch(max_segs: int, steps: int):
    """Per-thread work arrays of :func:`run_trial`: ``(mark, qid, look directions, look
    values, cell x, cell y, cell keys, segments now, segments on)``."""
    return (np.zeros(max(max_segs, 1), np.int64), np.zeros(1, np.int64),
            np.empty(_LOOK_CACHE, np.float64), np.empty(_LOOK_CACHE, np.float64),
            np.empty(steps + 1, np.float64), np.empty(steps + 1, np.float64),
            np.empty(steps + 1, np.int64), np.empty((max(max_segs, 1), 4), np.float64),
            np.ones(max(max_segs, 1), np.bool_))


@nb.njit(**_JIT)
def run_trial(cop, cia, cfa, c0: int, c1: int, segs, s0: int, s1: int, c: int, grid, x: float,
              y: float, h: float, steps: int, trail, record: bool, stack, scratch,
              grid_from: int, reuse: bool, ox: float, oy: float, cell: float, motion,
              moving: bool, sig_s: float, sig_m: float, seed, k1, k2, k3):
    """One trial: ``steps`` evaluations of the bytecode ``cop/cia/cfa[c0:c1]`` on
    ``segs[s0:s1]`` (course ``c`` of ``grid``, from :func:`build_broadphase`) from
    ``(x, y, h)``. The bytecode is the plain one (``Program.code``) or the engine's, with
    the superinstructions of :mod:`coevo.lang.opcodes` (``Program.run_code``); each of
    those does the floating-point operations of the plain instructions it stands for, in
    their order, and checks the arguments of looks and turns alike (a non-finite one ends
    the trial with ``error``), so both give the same trials, bit for bit.

    On a course of at least ``grid_from`` segments rays and collision tests go through the
    broad phase; with ``reuse``, a look in a direction (``heading + argument``, the same
    double) already looked in during the step takes that look's value (the critter has not
    moved, so it is the same ray), and a look or move in a direction of the last step's
    looks or move takes that heading vector (a critter that did not turn looks the same
    ways again; the same double gives the same vector). Both leave every result bit for
    bit as the brute force gives it (``grid_from`` above the course's size,
    ``reuse=False``).

    Returns ``(survived steps, cause, sum |net turn|, sum net turn, left, right, cells)``,
    ``cells`` the number of distinct coverage cells ``(floor((x - ox) / cell),
    floor((y - oy) / cell))`` among the trail's poses, start included; with ``record``,
    ``trail[k]`` is the pose after survived step k (``trail[0]`` the start).

    With ``moving`` (the course has moving or blinking segments, ``motion[s0:s1]``) the looks
    of step ``t`` see the world at time ``t`` and the collision test after the move the world
    at ``t + 1`` (:func:`world_at`), by brute force. ``sig_s > 0`` adds ``sig_s`` times the
    draw ``gauss(seed, k1, k2, k3, t, j)`` to the ``j``-th look of step ``t`` (after the
    look reuse, which keeps noiseless values), clipped to [0, 1]; ``sig_m > 0`` adds ``sig_m
    * gauss(seed, k1, k2, k3, t, MOTOR)`` revolutions to the step's net turn (the sum of its
    clamped turns) and to the heading, before the whiplash test; the noisy net turn is the
    one counted. With both 0 and a static course no operation differs from the model's.
    """
    mark, qid, lk_t, lk_v, kx, ky, keys, cur, on = scratch
    use_grid = s1 - s0 >= grid_from
    n_s = s1 - s0
    if moving:
        world_at(segs, motion, s0, s1, 0.0, cur, on)
    n = 0
    cause = SURVIVED
    sabs = 0.0
    ssig = 0.0
    left = 0
    right = 0
    if record:
        trail[0, 0] = x
        trail[0, 1] = y
        trail[0, 2] = h
    # coverage: the cell of each pose, appended when it differs from the last one
    kx[0] = np.floor((x - ox) / cell)
    ky[0] = np.floor((y - oy) / cell)
    nk = np.int64(1)  # not a literal: count_cells compiles for one signature
    # with reuse, the heading vectors of the last step's looks (rows 2-4: direction, x, y;
    # rows 0-1: this step's) and of its move: a critter that did not turn looks and moves
    # in the same directions again (the same doubles: heading_vector's same bits)
    hv = np.empty((5, _LOOK_CACHE if reuse else 0), np.float64)
    npv = 0
    nl = 0
    mh = np.nan
    mdx = 0.0
    mdy = 0.0
    for t in range(steps):
        if reuse:
            for j in range(nl):
                hv[2, j] = lk_t[j]
                hv[3, j] = hv[0, j]
                hv[4, j] = hv[1, j]
            npv = nl
        net = 0.0
        sp = 0
        pc = c0
        err = False
        nl = 0
        nlook = 0
        while pc < c1:
            o = cop[pc]
            if o == _PUSH:
                stack[sp] = cfa[pc]
                sp += 1
            elif o == _LOOK or o == _LOOKC or o == _LOOKCJ:  # noqa: SIM109
                a = stack[sp - 1] if o == _LOOK else cfa[pc]
                if not math.isfinite(a):
                    err = True
                    break
                theta = h + a
                found = False
                v = 0.0
                if reuse:
                    for j in range(nl):
                        # equal finite doubles are the same bits but for +-0, and both
                        # zeros give heading_vector the same bits (r = 0.0 either way)
                        if lk_t[j] == theta:
                            v = lk_v[j]
                            found = True
                            break
                if not found:
                    known = False
                    if reuse:  # a direction of the last step: its heading vector again
                        for j in range(npv):
                            if hv[2, j] == theta:
                                dx = hv[3, j]
                                dy = hv[4, j]
                                known = True
                                break
                    if not known:
                        dx, dy = heading_vector(theta)
                    if moving:
                        d = ray_distance_on(cur, on, n_s, x, y, dx, dy)
                    elif use_grid:
                        d = ray_distance_grid(segs, s0, s1, c, grid, mark, qid, x, y, dx, dy)
                    else:
                        d = ray_distance(segs, s0, s1, x, y, dx, dy)
                    if d < FOG:
                        g = 1.0 - d / FOG
                        v = g * g
                    if reuse and nl < _LOOK_CACHE:
                        lk_t[nl] = theta
                        lk_v[nl] = v
                        hv[0, nl] = dx
                        hv[1, nl] = dy
                        nl += 1
                if sig_s > 0.0:
                    v = v + sig_s * gauss(seed, k1, k2, k3, np.uint64(t), np.uint64(nlook))
                    v = min(max(v, 0.0), 1.0)
                    nlook += 1
                if o == _LOOKCJ:  # (iflte (look c) c2 ...): the value is compared, not kept
                    if not (v <= cfa[pc + 1]):
                        pc = c0 + cia[pc]
                    else:
                        pc += 2
                    continue
                if o == _LOOKC:
                    sp += 1
                stack[sp - 1] = v
            elif o == _JNLEC:
                sp -= 1
                if not (stack[sp] <= cfa[pc]):
                    pc = c0 + cia[pc]
                    continue
            elif o == _JMP:
                pc = c0 + cia[pc]
                continue
            elif o == _PUSHJ:
                stack[sp] = cfa[pc]
                sp += 1
                pc = c0 + cia[pc]
                continue
            elif o == _JNLE:
                b = stack[sp - 1]
                a = stack[sp - 2]
                sp -= 2
                if not (a <= b):
                    pc = c0 + cia[pc]
                    continue
            elif o == _CJNLE:
                sp -= 1
                if not (cfa[pc] <= stack[sp]):
                    pc = c0 + cia[pc]
                    continue
            elif o == _TURN or o == _TURNC:  # noqa: SIM109
                if o == _TURN:
                    a = stack[sp - 1]
                else:
                    a = cfa[pc]
                    sp += 1
                if not math.isfinite(a):
                    err = True
                    break
                cl = min(max(a, -TURN_LIMIT), TURN_LIMIT)
                h += cl
                net += cl
                stack[sp - 1] = cl
            elif o == _ADD2:
                sp -= 1
                stack[sp - 1] = stack[sp - 1] + stack[sp]
            elif o == _SUB2:
                sp -= 1
                stack[sp - 1] = stack[sp - 1] - stack[sp]
            elif o == _MUL2:
                sp -= 1
                stack[sp - 1] = stack[sp - 1] * stack[sp]
            elif o == _ADDC:
                stack[sp - 1] = stack[sp - 1] + cfa[pc]
            elif o == _CADD:
                stack[sp - 1] = cfa[pc] + stack[sp - 1]
            elif o == _SUBC:
                stack[sp - 1] = stack[sp - 1] - cfa[pc]
            elif o == _CSUB:
                stack[sp - 1] = cfa[pc] - stack[sp - 1]
            elif o == _MULC:
                stack[sp - 1] = stack[sp - 1] * cfa[pc]
            elif o == _CMUL:
                stack[sp - 1] = cfa[pc] * stack[sp - 1]
            elif o == _DIVC:
                stack[sp - 1] = protected_div(stack[sp - 1], cfa[pc])
            elif o == _CDIV:
                stack[sp - 1] = protected_div(cfa[pc], stack[sp - 1])
            elif o == _NEG:
                stack[sp - 1] = -stack[sp - 1]
            elif o == _ADD or o == _SUB or o == _MUL:  # noqa: SIM109
                # k arguments stack[base:sp] (k = 0: the result is pushed)
                base = sp - cia[pc]
                stack[base] = nary(o, stack, base, cia[pc], 1)
                sp = base + 1
            elif o == _DIV:
                sp -= 1
                stack[sp - 1] = protected_div(stack[sp - 1], stack[sp])
            elif o == _ABS:
                stack[sp - 1] = abs(stack[sp - 1])
            pc += 1
        if err:
            cause = ERROR
            break
        if sig_m > 0.0:
            eps = sig_m * gauss(seed, k1, k2, k3, np.uint64(t), _MOTOR)
            net += eps
            h += eps
        if abs(net) > WHIPLASH:
            cause = WHIPLASH_DEATH
            break
        if reuse and h == mh:
            dx = mdx
            dy = mdy
        else:
            dx, dy = heading_vector(h)
            mh = h
            mdx = dx
            mdy = dy
        x += STEP_LENGTH * dx
        y += STEP_LENGTH * dy
        if moving:
            world_at(segs, motion, s0, s1, t + 1.0, cur, on)
            hit = collides_on(cur, on, n_s, x, y)
        elif use_grid:
            hit = collides_grid(segs, s0, c, grid, mark, qid, x, y)
        else:
            hit = collides(segs, s0, s1, x, y)
        if hit:
            cause = COLLISION
            break
        n += 1
        sabs += abs(net)
        ssig += net
        if net > 0.0:
            left += 1
        elif net < 0.0:
            right += 1
        if record:
            trail[n, 0] = x
            trail[n, 1] = y
            trail[n, 2] = h
        fx = np.floor((x - ox) / cell)
        fy = np.floor((y - oy) / cell)
        if fx != kx[nk - 1] or fy != ky[nk - 1]:
            kx[nk] = fx
            ky[nk] = fy
            nk += 1
    cells = count_cells(kx, ky, nk, keys)
    return n, cause, sabs, ssig, left, right, cells


@intrinsic
def fetch_add(typingctx, arr, idx, val):
    """``arr[idx] += val`` as one atomic read-modify-write; returns the value before.
    (LLVM's ``atomicrmw``: Numba has no atomics on the CPU.)"""
    if not (isinstance(arr, types.Array) and arr.dtype == types.int64
            and isinstance(idx, types.Integer) and isinstance(val, types.Integer)):
        return None
    sig = types.int64(arr, idx, val)

    def codegen(context, builder, sig, args):
        aryty = sig.args[0]
        ary = context.make_array(aryty)(context, builder, args[0])
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [args[1]])
        v = context.cast(builder, args[2], sig.args[2], types.int64)
        return builder.atomic_rmw("add", ptr, v, "seq_cst")

    return sig, codegen


# -- the trial by its address (coevo.address): compiled once, called by every kernel that runs
# trials (the task runner, the births loop) rather than compiled into each of them

_I32 = types.Array(types.int32, 1, "C")
_I64 = types.Array(types.int64, 1, "C")
_F64 = types.Array(types.float64, 1, "C")
_F64_2 = types.Array(types.float64, 2, "C")
_GRID = types.Tuple((_F64_2, types.Array(types.int64, 2, "C"), _I64, _I64, _I64, _I64))
_SCRATCH = types.Tuple((_I64, _I64, _F64, _F64, _F64, _F64, _I64, _F64_2,
                        types.Array(types.boolean, 1, "C")))
_i, _f, _b, _u = types.int64, types.float64, types.boolean, types.uint64
#: :func:`run_trial`'s one signature: what the task runner and the births loop pass
TRIAL_ARGS = (_I32, _I32, _F64, _i, _i, _F64_2, _i, _i, _i, _GRID, _f, _f, _f, _i, _F64_2,
              _b, _F64, _SCRATCH, _i, _b, _f, _f, _f, _F64_2, _b, _f, _f, _u, _u, _u, _u)
TRIAL_RETURNS = types.Tuple((_i, _i, _f, _f, _i, _i, _i))
#: the argument types of the kernels compiled ahead at a cold start (coevo.ahead)
SIGNATURES = {"run_trial": TRIAL_ARGS}
#: :func:`run_trial` by its address (coevo.address)
TRIAL = Callee(run_trial, TRIAL_ARGS, TRIAL_RETURNS)
#: the machine address of :func:`run_trial` compiled for :data:`TRIAL_ARGS`
trial_address = TRIAL.address
#: ``trial_at(address, args)``: ``run_trial(*args)`` through :func:`trial_address`
trial_at = TRIAL.call


@nb.njit(**_JIT)
def run_range(trial, w, stride, deal, cop, cia, cfa, code_off, segs, seg_off, grid, t_prog,
              t_course, t_pose, t_origin, steps, max_code, max_segs, grid_from, reuse, cell,
              outs, end, dyn):
    """The task runner (the trial at address ``trial``), worker ``w`` of ``stride``: with
    ``deal`` empty, the blocks ``w, w + stride, ...``; else the next block not yet taken,
    from the shared counter ``deal[_PAD]``, until none is left (so a worker that drew short
    trials, or had its core taken by another thread, takes more). Which worker runs a task
    never changes its result. With ``end`` of one row per task, ``end[i]`` gets task
    ``i``'s last survived pose (the trial records its trail); ``end`` of no rows records
    nothing.

    Called by :func:`run_tasks` on one thread or several (it releases the GIL)."""
    # Padded on both sides: two workers' stacks must not share a cache line (false sharing
    # on every push halved the parallel speed-up when they did).
    o_steps, o_cause, o_sabs, o_ssig, o_left, o_right, o_cells = outs
    motion, c_moving, t_key, sig_s, sig_m, seed = dyn
    noisy = sig_s > 0.0 or sig_m > 0.0
    record = end.shape[0] > 0
    k1 = k2 = k3 = np.uint64(0)
    buf = np.empty(max_code + 1 + 2 * _PAD, np.float64)
    stack = buf[_PAD:]
    trail = np.empty((steps + 1 if record else 1, 3), np.float64)
    scratch = new_scratch(max_segs + 2 * _PAD, steps)
    n_tasks = t_prog.shape[0]
    shared = deal.shape[0] > 0
    b = fetch_add(deal, _PAD, 1) if shared else w
    while b * _BLOCK < n_tasks:
        b0 = b * _BLOCK
        for i in range(b0, min(b0 + _BLOCK, n_tasks)):
            p = t_prog[i]
            c = t_course[i]
            if noisy:
                k1 = t_key[i, 0]
                k2 = t_key[i, 1]
                k3 = t_key[i, 2]
            n, cause, sabs, ssig, left, right, cells = trial_at(trial, (
                cop, cia, cfa, code_off[p], code_off[p + 1], segs, seg_off[c], seg_off[c + 1],
                c, grid, t_pose[i, 0], t_pose[i, 1], t_pose[i, 2], steps, trail, record, stack,
                scratch, grid_from, reuse, t_origin[i, 0], t_origin[i, 1], cell, motion,
                c_moving[c], sig_s, sig_m, seed, k1, k2, k3))
            o_steps[i] = n
            o_cause[i] = cause
            o_sabs[i] = sabs
            o_ssig[i] = ssig
            o_left[i] = left
            o_right[i] = right
            o_cells[i] = cells
            if record:
                end[i, 0] = trail[n, 0]
                end[i, 1] = trail[n, 1]
                end[i, 2] = trail[n, 2]
        b = fetch_add(deal, _PAD, 1) if shared else b + stride


#: what :func:`run_range` gets as ``end`` when no end pose is wanted
NO_END = np.zeros((0, 3), np.float64)
_POOL: list[ThreadPoolExecutor] = []


def run_tasks(args: tuple, workers: int = 1, end: np.ndarray = NO_END) -> None:
    """Run the tasks of ``args`` (:func:`run_range`'s arguments after ``deal``, without
    ``end``) on ``workers`` threads, each taking the next task from a shared counter; each
    task writes only its own output slots, so the thread count changes no result.

    Threads of this process (``run_range`` releases the GIL) rather than a ``prange``: a
    parallel kernel compiles the whole trial a second time (about 10 s at each cold start)
    for no speed that threads do not give."""
    *head, outs, dyn = (_writable(a) for a in args)
    if workers <= 1:
        run_range(trial_address(), 0, 1, _NO_DEAL, *head, outs, end, dyn)
        return
    deal = np.zeros(2 * _PAD + 1, np.int64)  # the counter alone on its cache line
    if not _POOL or _POOL[0]._max_workers < workers - 1:
        if _POOL:
            _POOL.pop().shutdown(wait=False)
        _POOL.append(ThreadPoolExecutor(workers - 1, thread_name_prefix="coevo-trials"))
    trial = trial_address()
    # the calling thread is worker 0: one hand-off fewer per batch
    jobs = [_POOL[0].submit(run_range, trial, w, workers, deal, *head, outs, end, dyn)
            for w in range(1, workers)]
    try:
        run_range(trial, 0, workers, deal, *head, outs, end, dyn)
    finally:
        for job in jobs:
            job.result()  # re-raises a worker's error here


_NO_DEAL = np.zeros(0, np.int64)


def _writable(a):
    """``a`` with every read-only array in it copied: the trial is compiled for writable
    arrays only (:data:`TRIAL_ARGS`; a course's or a program's arrays may be read-only)."""
    if isinstance(a, np.ndarray):
        return a if a.flags.writeable else a.copy()
    if isinstance(a, tuple):
        return tuple(_writable(x) for x in a)
    return a


def static_dyn(n_courses: int):
    """The ``dyn`` argument of the task runners for static courses without noise."""
    return (np.zeros((1, 8), np.float64), np.zeros(max(n_courses, 1), np.bool_),
            np.zeros((1, 3), np.uint64), 0.0, 0.0, np.uint64(0))


# -- replaying a turn sequence (the benchmark's solvability witnesses) ---------------------------

@nb.njit(**_JIT)
def replay_turns(segs: np.ndarray, x: float, y: float, h: float, turns: np.ndarray):
    """``(steps survived, cause)`` of a critter that makes the net turn ``turns[t]`` at step
    ``t`` instead of running a program: the step's rules otherwise (``|turn| > 0.075`` is
    whiplash, the heading changes by the turn, the centre moves 0.5 along
    :func:`heading_vector`, a centre nearer than ``0.5 - CONTACT_TOLERANCE`` to a segment is
    a collision), brute force over all ``segs``. A non-finite turn is an error."""
    n_s = segs.shape[0]
    for t in range(turns.shape[0]):
        a = turns[t]
        if not math.isfinite(a):
            return t, ERROR
        if abs(a) > WHIPLASH:
            return t, WHIPLASH_DEATH
        h += a
        dx, dy = heading_vector(h)
        x += STEP_LENGTH * dx
        y += STEP_LENGTH * dy
        if collides(segs, 0, n_s, x, y):
            return t, COLLISION
    return turns.shape[0], SURVIVED
