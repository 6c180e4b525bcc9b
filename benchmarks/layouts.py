"""Layout validity benchmark: the cost of ``check_layout`` against the encounters it admits.

    python benchmarks/layouts.py               # 2000 offspring per workload, grid on 200
    python benchmarks/layouts.py --quick       # 300 offspring, grid on 100
    python benchmarks/layouts.py --seed 3 --offspring 5000 --grid 1000 --grid-h 0.1

Two seeded workloads of ``--offspring`` offspring each (``vary`` of two parents drawn
uniformly from a pool of 100 valid layouts, default ``LayoutConfig``), every offspring timed
through ``check_layout``:

* ``random``: the pool is 100 random valid layouts and stays so (the offspring of random
  parents);
* ``adversarial``: a steady-state pool started from valid layouts whose segments were
  drawn within 6 body lengths (in x and y) of the start, then selected for a small free
  region about the start (tournament of 2 on the area of ``free_region`` within 6 body
  lengths of the start, each valid new offspring replacing the pool's largest), i.e. the
  parasites' pressure towards walling the critter in, so that the geometric rules
  (``free_area``, ``turning_circle``) are exercised near their bounds.

Printed: time per check (valid and rejected, by reason), rejections by reason, the time of
the encounters an admitted layout then plays (``--trials`` random programs of
``ramped_programs`` on the layout's course through ``coevo.simulate_batch``, one call per
layout, programs x starts, as the coevolution runs a newborn's encounters), and their
ratio. Then a grid approximation of the two geometric rules (exact clearance at the
centres of cells of ``--grid-h``, 4-connected flood fill from the start's cell,
``scipy.ndimage.label`` where SciPy is installed; area = cells x h^2; a circle where a
reached cell has clearance >= 0.5 + turning radius) on ``--grid`` offspring of each
workload that pass the cheap rules: its speed, and how often its verdict differs from the
exact one.

The last line is machine-readable:

    check_ms=<x> encounters_ms=<y> ratio=<x/y>

with ``check_ms`` the check time spent per *admitted* layout of the random workload (all
offspring checked, valid or not, divided by the valid ones), ``encounters_ms`` the time of
one admitted layout's encounters (median over the layouts of the best of 3 calls; the faster
of all threads and one thread, as a batch of 50 short trials may not repay the threads).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time
from collections import Counter, defaultdict

import numpy as np
import shapely

import coevo
from coevo.lang.generate import ramped_programs
from coevo.layouts import (
    REASONS,
    LayoutConfig,
    check_layout,
    free_region,
    random_layout,
    turning_radius,
    vary,
)
from coevo.layouts.validity import point_segment_distance
from coevo.world.course import box_walls

POOL = 100
LOCAL = 6.0
REPEATS = 3
GEOMETRIC = ("free_area", "turning_circle")


def timed_check(layout, cfg):
    t0 = time.perf_counter()
    reason = check_layout(layout, cfg)
    return reason, time.perf_counter() - t0


def local_area(layout, cfg, radius=LOCAL):
    """Area of the start's free region within ``radius`` of the start: what a parasite that
    crowds the critter lowers step by step (the whole region's area only drops when the
    start is closed in)."""
    x, y, _ = cfg.starts[0]
    disk = shapely.Point(x, y).buffer(radius)
    return shapely.intersection(free_region(layout, cfg, cfg.starts[0]), disk).area


def crowded_pool(rng, cfg):
    """POOL valid layouts whose segments were drawn in a box of 2 * LOCAL about the start."""
    x, y, _ = cfg.starts[0]
    x0, y0, x1, y1 = cfg.arena
    near = dataclasses.replace(cfg, arena=(max(x0, x - LOCAL), max(y0, y - LOCAL),
                                           min(x1, x + LOCAL), min(y1, y + LOCAL)),
                               min_free_area=0.0, starts=(cfg.starts[0],))
    pool = []
    while len(pool) < POOL:
        lay = random_layout(rng, near)[0]
        if check_layout(lay, cfg) is None:
            pool.append(lay)
    return pool


def workload(rng, cfg, n, adversarial: bool):
    """``n`` offspring, each checked and timed; returns (records, pool)."""
    pool = crowded_pool(rng, cfg) if adversarial else [random_layout(rng, cfg)[0]
                                                        for _ in range(POOL)]
    keys = {p.key for p in pool}
    area = [local_area(p, cfg) for p in pool] if adversarial else None
    records = []
    for _ in range(n):
        if adversarial:
            a, b, c, d = rng.integers(POOL, size=4)
            mother = pool[a if area[a] <= area[b] else b]
            father = pool[c if area[c] <= area[d] else d]
        else:
            mother, father = pool[rng.integers(POOL)], pool[rng.integers(POOL)]
        child = vary(rng, mother, father, cfg)
        reason, dt = timed_check(child, cfg)
        records.append((child, reason, dt))
        if adversarial and reason is None and child.key not in keys:
            worse = int(np.argmax(area))
            keys.discard(pool[worse].key)
            keys.add(child.key)
            pool[worse] = child
            area[worse] = local_area(child, cfg)
    return records, pool


def report_checks(name, records):
    by = defaultdict(list)
    for _, reason, dt in records:
        by["valid" if reason is None else reason].append(dt)
    n = len(records)
    print(f"\n[{name}] {n} offspring checked")
    print(f"  {'verdict':16s} {'count':>6s} {'share':>7s} {'mean ms':>9s} {'median ms':>10s} "
          f"{'max ms':>8s}")
    for k in ("valid", *REASONS):
        if by.get(k):
            t = np.asarray(by[k]) * 1e3
            print(f"  {k:16s} {len(t):6d} {len(t) / n:7.1%} {t.mean():9.4f} "
                  f"{np.median(t):10.4f} {t.max():8.3f}")
    rejected = [dt for _, r, dt in records if r is not None]
    if rejected:
        print(f"  {'rejected (all)':16s} {len(rejected):6d} {len(rejected) / n:7.1%} "
              f"{np.mean(rejected) * 1e3:9.4f} {np.median(rejected) * 1e3:10.4f}")
    total = sum(dt for _, _, dt in records)
    n_valid = len(by["valid"])
    per_admitted = total / n_valid if n_valid else math.inf
    print(f"  rejections by reason: {dict(Counter(r for _, r, _ in records if r))}")
    print(f"  check time per admitted layout (all offspring's checks / valid ones): "
          f"{per_admitted * 1e3:.4f} ms")
    return per_admitted, (np.mean(by["valid"]) if n_valid else math.nan)


def encounters(rng, cfg, layouts, trials):
    """Time of each layout's ``trials`` encounters, one simulate_batch call per layout (best
    of REPEATS), on all threads and on one."""
    programs = ramped_programs(rng, trials)
    warm = layouts[0].to_course(cfg, "warm")
    coevo.simulate_batch(programs, warm)                   # compile, start the threads
    coevo.simulate_batch(programs, warm, threads=1)
    per, per1, steps = [], [], 0
    for i, lay in enumerate(layouts):
        course = lay.to_course(cfg, f"l{i}")
        best, best1 = math.inf, math.inf
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            res = coevo.simulate_batch(programs, course)
            best = min(best, time.perf_counter() - t0)
            t0 = time.perf_counter()
            coevo.simulate_batch(programs, course, threads=1)
            best1 = min(best1, time.perf_counter() - t0)
        per.append(best)
        per1.append(best1)
        steps += res.critter_steps
    n_trials = len(layouts) * len(programs) * len(cfg.starts)
    return np.asarray(per), np.asarray(per1), steps, n_trials


def grid_verdict(layout, cfg, h, label, detail=False):
    """The grid approximation of the two geometric rules: None, 'free_area' or
    'turning_circle' (with ``detail``: and the first start's component area and best
    clearance)."""
    x0, y0, x1, y1 = cfg.arena
    xs = np.arange(x0 + h / 2, x1, h)
    ys = np.arange(y0 + h / 2, y1, h)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    pts = np.c_[gx.ravel(), gy.ravel()]
    segs = np.vstack([box_walls(*cfg.arena), layout.segments])
    clear = point_segment_distance(pts, segs).min(axis=1).reshape(gx.shape)
    free = clear >= 0.5
    lab = label(free)
    need = 0.5 + turning_radius()
    if detail:
        sx, sy, _ = cfg.starts[0]
        i = min(int((sx - x0) / h), len(xs) - 1)
        j = min(int((sy - y0) / h), len(ys) - 1)
        comp = (lab == lab[i, j]) & (lab[i, j] > 0)
        return (grid_verdict(layout, cfg, h, label), comp.sum() * h * h,
                clear[comp].max() if comp.any() else 0.0)
    for sx, sy, _ in cfg.starts:
        i = min(int((sx - x0) / h), len(xs) - 1)
        j = min(int((sy - y0) / h), len(ys) - 1)
        if lab[i, j] == 0:
            return "free_area"
        comp = lab == lab[i, j]
        if comp.sum() * h * h < cfg.min_free_area:
            return "free_area"
    for sx, sy, _ in cfg.starts:
        i = min(int((sx - x0) / h), len(xs) - 1)
        j = min(int((sy - y0) / h), len(ys) - 1)
        if clear[lab == lab[i, j]].max() < need:
            return "turning_circle"
    return None


def _runs_reached(m, reached):
    """Cells of ``m`` in a row run of ``m`` that holds a cell of ``reached``."""
    starts = m & ~np.pad(m, ((0, 0), (1, 0)))[:, :-1]
    ids = np.cumsum(starts.ravel()).reshape(m.shape)
    hit = np.zeros(ids.max() + 1, dtype=bool)
    hit[ids[reached & m]] = True
    return m & hit[ids]


def _label_numpy(mask):
    """4-connected labels without SciPy: sweeps of row and column runs from each seed."""
    lab = np.zeros(mask.shape, dtype=np.int64)
    todo = mask.copy()
    n = 0
    while todo.any():
        n += 1
        reached = np.zeros_like(mask)
        reached[np.unravel_index(np.argmax(todo), mask.shape)] = True
        while True:
            new = _runs_reached(mask, reached)
            new = _runs_reached(mask.T, new.T).T
            if (new == reached).all():
                break
            reached = new
        lab[reached] = n
        todo &= ~reached
    return lab


def get_label():
    try:
        from scipy import ndimage
        return (lambda m: ndimage.label(m)[0]), "scipy.ndimage.label"
    except ImportError:
        return _label_numpy, "numpy run sweeps (SciPy not installed)"


def fine_area(layout, cfg):
    """Area of the start's free region by another route: buffers of 64 segments per quarter
    circle, not inflated (slightly larger than the true region), subtracted one by one."""
    x0, y0, x1, y1 = cfg.arena
    free = shapely.box(x0 + 0.5, y0 + 0.5, x1 - 0.5, y1 - 0.5)
    for seg in layout.segments:
        free = free.difference(shapely.LineString(seg.reshape(2, 2)).buffer(0.5, quad_segs=64))
    p = shapely.Point(*cfg.starts[0][:2])
    return sum(part.area for part in shapely.get_parts(free) if part.intersects(p))


def compare_grid(name, records, cfg, h, n, label):
    # every geometric rejection, then valid offspring up to n
    geo = [(lay, r, dt) for lay, r, dt in records if r in GEOMETRIC]
    ok = [(lay, r, dt) for lay, r, dt in records if r is None]
    chosen = (geo + ok)[:max(n, len(geo))]
    sample = [(lay, r) for lay, r, _ in chosen]
    if not sample:
        return
    agree = Counter()
    times = []
    for lay, exact in sample:
        t0 = time.perf_counter()
        g = grid_verdict(lay, cfg, h, label)
        times.append(time.perf_counter() - t0)
        agree[(exact, g)] += 1
    ex_t = [dt for _, _, dt in chosen]
    dis = sum(v for (e, g), v in agree.items() if e != g)
    print(f"\n[{name}] grid h={h} on {len(sample)} offspring past the cheap rules "
          f"({len(geo)} rejected by the exact check): "
          f"{np.mean(times) * 1e3:.2f} ms per check (exact check: {np.mean(ex_t) * 1e3:.3f} ms, "
          f"{np.mean(times) / np.mean(ex_t):.0f}x faster than the grid)")
    print(f"  disagreements: {dis} of {len(sample)} ({dis / len(sample):.1%})")
    for (e, g), v in sorted(agree.items(), key=lambda kv: -kv[1]):
        print(f"    exact={str(e):15s} grid={str(g):15s} {v}")
    shown = 0
    for lay, exact in sample:
        g, g_area, g_clear = grid_verdict(lay, cfg, h, label, detail=True)
        if g != exact and shown < 5:
            shown += 1
            region = free_region(lay, cfg, cfg.starts[0])
            print(f"    differs: exact {exact} (area {region.area:.2f}; by fine buffers "
                  f"{fine_area(lay, cfg):.2f}), grid {g} (area {g_area:.2f}, best clearance "
                  f"{g_clear:.3f} of {0.5 + turning_radius():.3f} needed); layout {lay.key}")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--offspring", type=int, default=2000)
    ap.add_argument("--trials", type=int, default=50, help="encounters per admitted layout")
    ap.add_argument("--layouts", type=int, default=50,
                    help="admitted layouts whose encounters are timed")
    ap.add_argument("--grid", type=int, default=200,
                    help="offspring per workload compared with the grid approximation")
    ap.add_argument("--grid-h", type=float, default=0.1)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    if args.quick:
        args.offspring, args.grid, args.layouts = 300, 100, 20
    cfg = LayoutConfig()
    rng = np.random.default_rng(np.random.SeedSequence(args.seed))
    print(f"layout check benchmark: seed {args.seed}, {args.offspring} offspring per workload, "
          f"default LayoutConfig (turning radius {turning_radius():.4f})")
    # warm up shapely and the config cache outside the clocks
    for _ in range(20):
        check_layout(random_layout(rng, cfg)[0], cfg)

    rec_r, pool_r = workload(rng, cfg, args.offspring, adversarial=False)
    per_admitted, valid_mean = report_checks("random", rec_r)
    rec_a, pool_a = workload(rng, cfg, args.offspring, adversarial=True)
    report_checks("adversarial", rec_a)
    areas = [free_region(p, cfg, cfg.starts[0]).area for p in pool_a]
    local = [local_area(p, cfg) for p in pool_a]
    print(f"  adversarial pool after the run: start's free region median {np.median(areas):.0f}, "
          f"min {np.min(areas):.0f} (bound {cfg.min_free_area}); within {LOCAL} of the start "
          f"median {np.median(local):.0f} (of {math.pi * LOCAL ** 2:.0f} at most)")

    admitted = [lay for lay, r, _ in rec_r if r is None][: args.layouts]
    per, per1, steps, n_trials = encounters(rng, cfg, admitted, args.trials)
    enc = float(min(np.median(per), np.median(per1)))
    rate = steps / per1.sum()
    full = args.trials * len(cfg.starts) * 300 / rate
    print(f"\nencounters: {args.trials} random programs x {len(cfg.starts)} start(s) on each of "
          f"{len(admitted)} admitted layouts ({n_trials} trials, {steps / n_trials:.1f} "
          f"critter-steps per trial on average)")
    print(f"  per layout, one simulate_batch call: median {np.median(per) * 1e3:.3f} ms "
          f"(all threads), "
          f"{np.median(per1) * 1e3:.3f} ms (1 thread); {rate / 1e6:.2f} M critter-steps/s "
          f"on 1 thread")
    print(f"  at full length ({args.trials} trials x 300 steps, evolved critters) that rate "
          f"gives {full * 1e3:.2f} ms per layout")
    print(f"  encounters_ms = {enc * 1e3:.3f}; check / encounters: {per_admitted / enc:.3f} "
          f"(random programs), "
          f"{per_admitted / full:.3f} (full-length trials); "
          f"one valid check {valid_mean * 1e3:.3f} ms")

    label, how = get_label()
    print(f"\ngrid approximation: flood fill by {how}")
    compare_grid("random", rec_r, cfg, args.grid_h, args.grid, label)
    compare_grid("adversarial", rec_a, cfg, args.grid_h, args.grid, label)

    print(f"\ncheck_ms={per_admitted * 1e3:.4f} encounters_ms={enc * 1e3:.4f} "
          f"ratio={per_admitted / enc:.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
