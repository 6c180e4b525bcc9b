"""Random layouts and layout variation; every draw takes an explicit ``numpy.random.Generator``.

* :func:`random_layout`: a random *valid* layout (rejection sampling, rejections counted);
* :func:`vary`: one offspring, by crossover then mutation; it may be invalid;
* :func:`breed_layout`: :func:`vary` again until the offspring is valid and new.

Crossover is spatial: a random line through the arena (uniform direction, through a
uniform point) splits it in two; the offspring takes the mother's segments whose midpoints
lie on one side and the father's on the other, so that neighbouring segments (a trap, a
corridor) travel together. Mutations each pick one segment uniformly: move an endpoint
(a Gaussian step of ``sigma_move`` in x and y), translate the segment (the same step for
both ends), rotate it about its midpoint (a Gaussian angle of ``sigma_rotate``
revolutions), add a random segment, delete a segment. Nothing is clipped to the arena: an
offspring that leaves it is rejected as ``outside_arena`` and counted.
"""

from __future__ import annotations

import dataclasses
import math
from collections import Counter

import numpy as np

from coevo import limits
from coevo.fastrng import pointers
from coevo.layouts import compiled
from coevo.layouts.genome import Layout, LayoutConfig
from coevo.layouts.validity import check_layout
from coevo.limits import TriesExhaustedError

_SEGMENT_TRIES = compiled.SEGMENT_TRIES


def params(cfg: LayoutConfig) -> np.ndarray:
    """The compiled kernels' view of ``cfg`` (``compiled.N_PARAMS`` floats), made once per
    configuration object: building it costs more than a whole compiled offspring."""
    hit = _PARAMS.get(id(cfg))
    if hit is not None and hit[0] is cfg:
        return hit[1]
    p = np.empty(compiled.N_PARAMS, dtype=np.float64)
    p[[compiled.P_CROSS, compiled.P_END, compiled.P_SEG, compiled.P_ROT, compiled.P_ADD,
       compiled.P_DEL]] = (cfg.p_crossover, cfg.p_move_endpoint, cfg.p_move_segment,
                           cfg.p_rotate_segment, cfg.p_add, cfg.p_delete)
    p[[compiled.SIGMA_MOVE, compiled.SIGMA_ROT]] = cfg.sigma_move, cfg.sigma_rotate
    p[[compiled.X0, compiled.Y0, compiled.X1, compiled.Y1]] = cfg.arena
    p[[compiled.MIN_LEN, compiled.MAX_LEN]] = cfg.min_length, cfg.max_length
    p.setflags(write=False)
    if len(_PARAMS) >= 64:  # configurations come and go in tests and sweeps: stay small
        _PARAMS.clear()
    _PARAMS[id(cfg)] = (cfg, p)  # the entry holds cfg, so its id is not reused meanwhile
    return p


_PARAMS: dict[int, tuple[LayoutConfig, np.ndarray]] = {}


def _no_segment(cfg: LayoutConfig) -> TriesExhaustedError:
    return TriesExhaustedError(f"no segment of length in [{cfg.min_length}, {cfg.max_length}] "
                               f"fits the arena {cfg.arena} in {_SEGMENT_TRIES} draws")


def random_segment(rng: np.random.Generator, cfg: LayoutConfig) -> np.ndarray:
    """One segment inside the arena: length uniform in ``[min_length, max_length]``,
    direction uniform, midpoint uniform over the places where it fits (compiled:
    :func:`coevo.layouts.compiled.random_segment`)."""
    seg = np.empty(4, dtype=np.float64)
    if not compiled.random_segment(pointers(rng), params(cfg), seg):
        raise _no_segment(cfg)
    return seg


def random_motion(rng: np.random.Generator, cfg: LayoutConfig) -> np.ndarray:
    """One segment's motion row (``MOTION_COLUMNS``): it oscillates with probability
    ``p_oscillate`` (direction uniform, amplitude uniform in ``(0, max_amplitude]``, period
    uniform in ``[min_period, max_period]``, phase uniform in [0, 1)) and blinks with
    probability ``p_blink`` (period as above, duty uniform in ``[min_duty, 1]``, phase
    uniform). No draw is made for a probability of 0."""
    row = np.zeros(8)
    if cfg.p_oscillate > 0 and rng.random() < cfg.p_oscillate:
        a = rng.uniform(0.0, 2.0 * math.pi)
        amp = cfg.max_amplitude - rng.uniform(0.0, cfg.max_amplitude)  # (0, max]
        row[0:5] = (math.cos(a), math.sin(a), amp,
                    rng.uniform(cfg.min_period, cfg.max_period), rng.random())
    if cfg.p_blink > 0 and rng.random() < cfg.p_blink:
        row[5:8] = (rng.uniform(cfg.min_period, cfg.max_period),
                    1.0 - rng.uniform(0.0, 1.0 - cfg.min_duty), rng.random())
    return row


def _with_motion(segs: np.ndarray, motion: np.ndarray | None) -> Layout:
    if motion is None or not ((motion[:, 3] > 0).any() or (motion[:, 5] > 0).any()):
        return Layout(segs)
    return Layout(segs, motion=motion)


def random_layout(rng: np.random.Generator, cfg: LayoutConfig) -> tuple[Layout, Counter]:
    """A random valid layout and the rejections (by reason) it took to find it.

    Draws a segment count uniform in ``[min_segments, max_segments]`` and that many
    :func:`random_segment`, until :func:`check_layout` accepts (at most ``max_tries``
    draws, then RuntimeError).
    """
    rejected: Counter = Counter()
    for _ in range(cfg.max_tries):
        k = int(rng.integers(cfg.min_segments, cfg.max_segments + 1))
        if cfg.moving:
            rows = [(random_segment(rng, cfg), random_motion(rng, cfg)) for _ in range(k)]
            segs = np.array([r[0] for r in rows]).reshape(-1, 4)
            layout = _with_motion(segs, np.array([r[1] for r in rows]).reshape(-1, 8))
        else:
            segs, ok = compiled.random_segments(pointers(rng), params(cfg), k)
            if not ok:
                raise _no_segment(cfg)
            layout = Layout.from_checked(segs)
        reason = check_layout(layout, cfg)
        if reason is None:
            return layout, rejected
        rejected[reason] += 1
    raise TriesExhaustedError(f"no valid random layout in {cfg.max_tries} draws "
                       f"(rejections: {dict(rejected)}); relax the [layouts] bounds")


def random_starts(rng: np.random.Generator, layout: Layout, cfg: LayoutConfig) -> Layout:
    """``layout`` with ``cfg.random_starts`` start poses of its own: positions uniform in the
    arena at least ``start_clearance`` from the walls, headings uniform, each kept only if
    the layout is valid from it (the rules of :func:`check_layout`). At most ``max_tries``
    draws, then RuntimeError."""
    x0, y0, x1, y1 = cfg.arena
    c = max(cfg.start_clearance, 0.5)
    poses: list[tuple[float, float, float]] = []
    for _ in range(cfg.max_tries):
        pose = (float(rng.uniform(x0 + c, x1 - c)), float(rng.uniform(y0 + c, y1 - c)),
                float(rng.random()))
        one = dataclasses.replace(cfg, starts=(pose,), random_starts=0)
        if check_layout(layout, one) is None:
            poses.append(pose)
            if len(poses) == cfg.random_starts:
                return Layout(layout.segments, starts=np.asarray(poses), motion=layout.motion)
    raise RuntimeError(f"found only {len(poses)} of {cfg.random_starts} valid start poses "
                       f"in {cfg.max_tries} draws")


def _rotate(rng: np.random.Generator, seg: np.ndarray, cfg: LayoutConfig) -> None:
    """Rotate the segment ``seg[0:4]`` (a view, changed in place) about its midpoint by a
    Gaussian angle of ``sigma_rotate`` revolutions."""
    a = 2.0 * math.pi * rng.normal(0.0, cfg.sigma_rotate)
    ca, sa = math.cos(a), math.sin(a)
    mid = 0.5 * (seg[0:2] + seg[2:4])
    for j in (0, 2):
        dx, dy = seg[j:j + 2] - mid
        seg[j:j + 2] = mid + (ca * dx - sa * dy, sa * dx + ca * dy)


def _split(mother: np.ndarray, father: np.ndarray, theta: float, cx: float,
           cy: float) -> np.ndarray:
    """The crossover's split by NumPy, from its draws: the mother's rows on the line's
    side ``mid @ n <= c``, then the father's on the other (the compiled split's fallback)."""
    n = np.array([math.cos(theta), math.sin(theta)])
    c = np.array([cx, cy]) @ n

    def side(s: np.ndarray) -> np.ndarray:
        mid = 0.5 * (s[:, 0:2] + s[:, 2:4])
        return mid @ n <= c

    return np.ascontiguousarray(
        np.vstack([mother[side(mother)], father[~side(father)]]).reshape(-1, 4))


def vary(rng: np.random.Generator, mother: Layout, father: Layout,
         cfg: LayoutConfig) -> Layout:
    """One offspring of ``mother`` (and ``father``, with probability ``p_crossover``).

    Crossover, then each mutation with its probability, in the order of LayoutConfig: move
    an endpoint, move a segment, rotate a segment, add a segment, delete a segment. The
    offspring may be invalid (the caller checks it) but its coordinates are finite; it may
    also equal a parent when no operator changed anything.

    Static layouts take one compiled call (:func:`coevo.layouts.compiled.vary_static`, the
    draws and float bits of the NumPy code it replaced). With moving layouts
    (``cfg.moving``) each segment's motion travels with it (crossover, moves, rotations and
    deletions), an added segment draws its own (:func:`random_motion`), and last, with
    probability ``p_mutate_motion``, one segment's motion is redrawn.
    """
    if cfg.moving or mother.motion is not None or father.motion is not None:
        return _vary_moving(rng, mother, father, cfg)
    p, ptrs = params(cfg), pointers(rng)
    segs, status, theta, cx, cy = compiled.vary_static(ptrs, mother.segments, father.segments,
                                                       p, compiled.MARGIN)
    if status == compiled.CROSSOVER_IN_NUMPY:
        segs, status = compiled.mutate(
            ptrs, _split(mother.segments, father.segments, theta, cx, cy), p)
    if status == compiled.NO_SEGMENT:
        raise _no_segment(cfg)
    if status == compiled.NOT_FINITE or len(segs) > limits.MAX_SEGMENTS:
        return Layout(segs)  # raises, with the message of a layout given by hand
    return Layout.from_checked(segs)


def _motion_or_zeros(lay: Layout) -> np.ndarray:
    return np.zeros((lay.count, 8)) if lay.motion is None else np.array(lay.motion)


def _vary_moving(rng: np.random.Generator, mother: Layout, father: Layout,
                 cfg: LayoutConfig) -> Layout:
    """:func:`vary` for layouts whose segments carry motion rows (columns 4..11 here)."""
    rows = np.hstack([np.array(mother.segments, dtype=np.float64), _motion_or_zeros(mother)])
    if rng.random() < cfg.p_crossover:
        other = np.hstack([np.array(father.segments, dtype=np.float64),
                           _motion_or_zeros(father)])
        x0, y0, x1, y1 = cfg.arena
        theta = rng.uniform(0.0, 2.0 * math.pi)
        n = np.array([math.cos(theta), math.sin(theta)])
        c = np.array([rng.uniform(x0, x1), rng.uniform(y0, y1)]) @ n

        def side(s: np.ndarray) -> np.ndarray:
            return (0.5 * (s[:, 0:2] + s[:, 2:4])) @ n <= c

        rows = np.vstack([rows[side(rows)], other[~side(other)]]).reshape(-1, 12)
    if rng.random() < cfg.p_move_endpoint and len(rows):
        i = int(rng.integers(len(rows)))
        j = 2 * int(rng.integers(2))
        rows[i, j:j + 2] += rng.normal(0.0, cfg.sigma_move, 2)
    if rng.random() < cfg.p_move_segment and len(rows):
        i = int(rng.integers(len(rows)))
        rows[i, 0:4] += np.tile(rng.normal(0.0, cfg.sigma_move, 2), 2)
    if rng.random() < cfg.p_rotate_segment and len(rows):
        _rotate(rng, rows[int(rng.integers(len(rows)))], cfg)
    if rng.random() < cfg.p_add:
        rows = np.vstack([rows, np.r_[random_segment(rng, cfg), random_motion(rng, cfg)]])
    if rng.random() < cfg.p_delete and len(rows):
        rows = np.delete(rows, int(rng.integers(len(rows))), axis=0)
    if cfg.p_mutate_motion > 0 and rng.random() < cfg.p_mutate_motion and len(rows):
        rows[int(rng.integers(len(rows))), 4:12] = random_motion(rng, cfg)
    return _with_motion(rows[:, 0:4].copy(), rows[:, 4:12].copy())


def breed_layout(rng: np.random.Generator, mother: Layout, father: Layout, cfg: LayoutConfig,
                 forbidden: set[str] | frozenset[str] = frozenset()
                 ) -> tuple[Layout, Counter]:
    """:func:`vary` until the offspring is valid and its key is not in ``forbidden``.

    Returns the offspring and the rejections by reason (REASONS, and ``"duplicate"`` for a
    key in ``forbidden``; the duplicate test comes first, as it is the cheaper). At most
    ``max_tries`` offspring, then RuntimeError.
    """
    rejected: Counter = Counter()
    for _ in range(cfg.max_tries):
        child = vary(rng, mother, father, cfg)
        if child.key in forbidden:
            rejected["duplicate"] += 1
            continue
        reason = check_layout(child, cfg)
        if reason is None:
            return child, rejected
        rejected[reason] += 1
    raise TriesExhaustedError(f"no valid new offspring of these parents in {cfg.max_tries} tries "
                       f"(rejections: {dict(rejected)})")
