"""A frozen copy of the static path of ``coevo/layouts/operators.py`` (``vary``,
``random_segment``, ``_crossover``, ``_rotate``) and of ``Layout.key``
(``coevo/layouts/genome.py``) as they were before the static breeding was compiled (main at
8c31846): the reference that ``tests/layouts/test_vary_fast.py`` holds the new code to,
draw for draw and bit for bit. Not to be edited (it is the old behaviour).

``vary`` here returns the offspring's segments (the array the old code built its Layout
from) and, like ``random_layout``, covers static layouts only; ``key`` takes a Layout.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np

from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.validity import check_layout
from coevo.limits import TriesExhaustedError

_SEGMENT_TRIES = 1000


def random_segment(rng: np.random.Generator, cfg: LayoutConfig) -> np.ndarray:
    """One segment inside the arena: length uniform in ``[min_length, max_length]``,
    direction uniform, midpoint uniform over the places where it fits."""
    x0, y0, x1, y1 = cfg.arena
    for _ in range(_SEGMENT_TRIES):
        length = rng.uniform(cfg.min_length, cfg.max_length)
        theta = rng.uniform(0.0, math.pi)
        hx = 0.5 * length * math.cos(theta)
        hy = 0.5 * length * math.sin(theta)
        ax, ay = abs(hx), abs(hy)
        if x1 - x0 < 2 * ax or y1 - y0 < 2 * ay:
            continue
        mx = rng.uniform(x0 + ax, x1 - ax)
        my = rng.uniform(y0 + ay, y1 - ay)
        seg = np.array([mx - hx, my - hy, mx + hx, my + hy])
        # rounding may put an end a hair outside the arena: clamp that hair only
        seg[0::2] = np.clip(seg[0::2], x0, x1)
        seg[1::2] = np.clip(seg[1::2], y0, y1)
        return seg
    raise TriesExhaustedError(f"no segment of length in [{cfg.min_length}, {cfg.max_length}] fits "
                       f"the arena {cfg.arena} in {_SEGMENT_TRIES} draws")


def random_layout(rng: np.random.Generator, cfg: LayoutConfig) -> tuple[Layout, Counter]:
    """The old ``random_layout``'s static path."""
    assert not cfg.moving
    rejected: Counter = Counter()
    for _ in range(cfg.max_tries):
        k = int(rng.integers(cfg.min_segments, cfg.max_segments + 1))
        segs = np.array([random_segment(rng, cfg) for _ in range(k)]).reshape(-1, 4)
        layout = Layout(segs)
        reason = check_layout(layout, cfg)
        if reason is None:
            return layout, rejected
        rejected[reason] += 1
    raise TriesExhaustedError(f"no valid random layout in {cfg.max_tries} draws "
                       f"(rejections: {dict(rejected)}); relax the [layouts] bounds")


def _rotate(rng: np.random.Generator, seg: np.ndarray, cfg: LayoutConfig) -> None:
    """Rotate the segment ``seg[0:4]`` (a view, changed in place) about its midpoint by a
    Gaussian angle of ``sigma_rotate`` revolutions."""
    a = 2.0 * math.pi * rng.normal(0.0, cfg.sigma_rotate)
    ca, sa = math.cos(a), math.sin(a)
    mid = 0.5 * (seg[0:2] + seg[2:4])
    for j in (0, 2):
        dx, dy = seg[j:j + 2] - mid
        seg[j:j + 2] = mid + (ca * dx - sa * dy, sa * dx + ca * dy)


def _crossover(rng: np.random.Generator, mother: np.ndarray, father: np.ndarray,
               cfg: LayoutConfig) -> np.ndarray:
    x0, y0, x1, y1 = cfg.arena
    theta = rng.uniform(0.0, 2.0 * math.pi)
    n = np.array([math.cos(theta), math.sin(theta)])
    c = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1)]) @ n

    def side(s: np.ndarray) -> np.ndarray:
        mid = 0.5 * (s[:, 0:2] + s[:, 2:4])
        return mid @ n <= c

    return np.vstack([mother[side(mother)], father[~side(father)]]).reshape(-1, 4)


def vary(rng: np.random.Generator, mother: Layout, father: Layout,
         cfg: LayoutConfig) -> np.ndarray:
    """The old static ``vary``: the offspring's segments (the old code returned
    ``Layout(segs)``)."""
    assert not (cfg.moving or mother.motion is not None or father.motion is not None)
    segs = np.array(mother.segments, dtype=np.float64)
    if rng.random() < cfg.p_crossover:
        segs = _crossover(rng, segs, np.asarray(father.segments, dtype=np.float64), cfg)
    if rng.random() < cfg.p_move_endpoint and len(segs):
        i = int(rng.integers(len(segs)))
        j = 2 * int(rng.integers(2))
        segs[i, j:j + 2] += rng.normal(0.0, cfg.sigma_move, 2)
    if rng.random() < cfg.p_move_segment and len(segs):
        i = int(rng.integers(len(segs)))
        segs[i] += np.tile(rng.normal(0.0, cfg.sigma_move, 2), 2)
    if rng.random() < cfg.p_rotate_segment and len(segs):
        _rotate(rng, segs[int(rng.integers(len(segs)))], cfg)
    if rng.random() < cfg.p_add:
        segs = np.vstack([segs, random_segment(rng, cfg)])
    if rng.random() < cfg.p_delete and len(segs):
        segs = np.delete(segs, int(rng.integers(len(segs))), axis=0)
    return segs


def _canonical(segments: np.ndarray) -> list[tuple[float, float, float, float]]:
    """Each segment with its lexicographically smaller endpoint first, -0.0 as 0.0, sorted."""
    out = []
    for x1, y1, x2, y2 in (segments + 0.0).tolist():
        out.append((x1, y1, x2, y2) if (x1, y1) <= (x2, y2) else (x2, y2, x1, y1))
    out.sort()
    return out


def key(layout: Layout) -> str:
    """The old ``Layout.key``: endpoints ordered, segments sorted, floats by ``repr``."""
    if layout.motion is None:
        return ";".join(",".join(repr(v) for v in s) for s in _canonical(layout.segments))
    rows = sorted(
        (*_canonical(layout.segments[i:i + 1])[0], *(layout.motion[i] + 0.0).tolist())
        for i in range(layout.count))
    return ";".join(",".join(repr(v) for v in r) for r in rows)
