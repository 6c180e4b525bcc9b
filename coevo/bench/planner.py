"""The witness planner: a beam search over per-step net turns that survives a course.

A witness proves that a start can be survived for a whole trial by a critter that obeys the
motion rules (docs/model.md): each step turns by at most ``WHIPLASH`` (0.075 rev), moves
0.5 along the new heading, and dies when its centre comes nearer than ``0.5 - 1e-10`` to a
segment. The search keeps up to ``beam`` poses per step, spread over the course (at most one
per bucket of position and heading, so that the beam does not crowd into one corridor and
die there together), ranked by their clearance and the free run ahead. Turns are multiples
of 0.025 rev (:data:`ACTIONS`), short in JSON and exact as stored.

The search's own geometry is numpy with a safety ``margin``; the witness it returns is then
replayed exactly as stored by the engines (:func:`coevo.bench.splits.replay`), which decide.
"""

from __future__ import annotations

import numpy as np

from coevo.engine.trial import RADIUS, STEP_LENGTH, STEP_LIMIT

#: The net turns the planner tries at each step (revolutions), as the doubles JSON gives back.
ACTIONS: tuple[float, ...] = tuple(float(f"{k * 0.025:.3f}") for k in range(-3, 4))


def _clearance(px: np.ndarray, py: np.ndarray, segs: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest segment (brute force, numpy)."""
    if len(segs) == 0:
        return np.full(px.shape, np.inf)
    ax, ay = segs[:, 0], segs[:, 1]
    sx, sy = segs[:, 2] - ax, segs[:, 3] - ay
    l2 = sx * sx + sy * sy
    wx = px[:, None] - ax[None]
    wy = py[:, None] - ay[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(l2 > 0, (wx * sx + wy * sy) / l2, 0.0)
    t = np.clip(t, 0.0, 1.0)
    cx = wx - t * sx
    cy = wy - t * sy
    return np.sqrt((cx * cx + cy * cy).min(axis=1))


def _ahead(px, py, ux, uy, segs: np.ndarray, cap: float) -> np.ndarray:
    """Free run along each unit direction to the first segment, at most ``cap``."""
    if len(segs) == 0:
        return np.full(px.shape, cap)
    ax, ay = segs[:, 0], segs[:, 1]
    sx, sy = segs[:, 2] - ax, segs[:, 3] - ay
    apx = ax[None] - px[:, None]
    apy = ay[None] - py[:, None]
    den = ux[:, None] * sy[None] - uy[:, None] * sx[None]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (apx * sy[None] - apy * sx[None]) / den
        w = (apx * uy[:, None] - apy * ux[:, None]) / den
    ok = (den != 0) & (t >= 0) & (w >= 0) & (w <= 1)
    d = np.where(ok, t, cap).min(axis=1)
    return np.minimum(d, cap)


def free_run(segments: np.ndarray, poses: np.ndarray, cap: float = 15.0) -> np.ndarray:
    """The free run straight ahead of each pose ``(x, y, heading)`` to the first segment,
    at most ``cap``."""
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    p = np.asarray(poses, dtype=np.float64).reshape(-1, 3)
    ang = 2.0 * np.pi * p[:, 2]
    return _ahead(p[:, 0], p[:, 1], np.cos(ang), np.sin(ang), segs, cap)


def plan(segments: np.ndarray, start, steps: int = STEP_LIMIT, *, beam: int = 96,
         margin: float = 0.02) -> list[float] | None:
    """A list of ``steps`` net turns from ``start`` ``(x, y, heading)`` that keeps the
    centre at least ``0.5 + margin`` from every segment, or None if the beam dies out.
    Deterministic: the same course and start give the same witness."""
    segs = np.asarray(segments, dtype=np.float64).reshape(-1, 4)
    acts = np.asarray(ACTIONS)
    na = len(acts)
    x = np.array([float(start[0])])
    y = np.array([float(start[1])])
    h = np.array([float(start[2])])
    parents: list[np.ndarray] = []
    choices: list[np.ndarray] = []
    safe = RADIUS + margin
    for _ in range(steps):
        hh = (h[:, None] + acts[None]).ravel()
        ang = 2.0 * np.pi * hh
        ux, uy = np.cos(ang), np.sin(ang)
        xx = np.repeat(x, na) + STEP_LENGTH * ux
        yy = np.repeat(y, na) + STEP_LENGTH * uy
        c = _clearance(xx, yy, segs)
        ok = np.flatnonzero(c >= safe)
        if len(ok) == 0:
            return None
        run = _ahead(xx[ok], yy[ok], ux[ok], uy[ok], segs, 8.0)
        act = np.tile(np.arange(na), len(x))[ok]
        score = np.minimum(c[ok], 1.5) + 0.15 * run - 0.05 * np.abs(acts[act]) / 0.075
        # one pose per bucket (0.5 x 0.5 of position, an eighth of a revolution of heading)
        key = (np.floor(xx[ok] * 2).astype(np.int64) * 100003
               + np.floor(yy[ok] * 2).astype(np.int64)) * 8 \
            + np.floor((hh[ok] % 1.0) * 8).astype(np.int64)
        order = np.lexsort((-score, key))
        first = np.r_[True, key[order][1:] != key[order][:-1]]
        keep = order[first]
        keep = keep[np.argsort(-score[keep], kind="stable")][:beam]
        idx = ok[keep]
        parents.append(idx // na)
        choices.append(idx % na)
        x, y, h = xx[idx], yy[idx], hh[idx]
    # walk back from the best survivor
    out = []
    j = 0
    for p, a in zip(reversed(parents), reversed(choices), strict=True):
        out.append(float(acts[a[j]]))
        j = int(p[j])
    return out[::-1]
