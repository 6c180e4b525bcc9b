"""Engine benchmark: one seeded workload through four implementations of the critter model.

    python benchmarks/engine.py            # 1000 programs, best of 5 for the Numba engine
    python benchmarks/engine.py --quick    # 100 programs, a smoke test

The workload is ``--programs`` random programs of the project's generator (ramped
half-and-half, unique, size at most 50), one trial each on open-40 (the first reconstruction
of Bilateral, on which benchmarks/README.md was measured) from (20, 4, 0.25), run by

  (a) the Numba engine on one thread      ``simulate_batch(..., threads=1)``
  (b) its batch entry point on all cores  ``simulate_batch(..., threads=None)``
  (c) the reference engine                ``coevo.engine.reference.simulate_reference``
  (d) a DEAP implementation of the model  ``benchmarks/deap_peer.py``

It checks that (a), (c) and (d) agree on every trial (same steps, same cause, fitness within
1e-9) and that (b) is identical to (a), then prints critter-steps per second for each (a
critter-step is a survived step, or the fatal step of a trial that died) and the ratios to
(d). Program preparation (the Numba engine's bytecode, DEAP's ``gp.compile``) is done before
the clocks start and timed apart.

Two figures of the broad phase and the look reuse (issue 9), both on one thread:

  segs132_vs_segs20  time per critter-step of the same programs on seeded random clutter in
                     the walled 40 x 40 arena, 132 segments (128 + walls) against 20 (16 +
                     walls), from the same start; for the brute force too, for comparison.
  late_speedup       large programs (``--late DIR``: the last quarter of that run folder's
                     births, e.g. ``coevo run experiments/bilat-pool-1.toml --out DIR --set
                     individuals=40000``; without it, large random programs) on Bilateral
                     from (20, 4, 0.25): the brute force's time over the engine's, same trials.

Both paths must give identical results (checked; a difference is a disagreement). Exit
status 1 if any trial disagrees.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numba as nb
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import deap_peer  # noqa: E402
from deap import gp  # noqa: E402

import coevo  # noqa: E402
from coevo.engine.reference import simulate_reference  # noqa: E402
from coevo.engine.trial import CAUSES  # noqa: E402
from coevo.lang.generate import GeneratorConfig, ramped_programs  # noqa: E402
from coevo.world.course import box_walls  # noqa: E402

START = (20.0, 4.0, 0.25)
FITNESS_TOL = 1e-9
TARGET_ENGINE = 1.5e6      # (a), critter-steps/s
TARGET_VS_DEAP = 50.0      # (a) / (d)
TARGET_BATCH = 1.8         # (b) / (a)
TARGET_SEGS = 2.0          # segs132_vs_segs20 at most
TARGET_LATE = 2.0          # late_speedup at least
FIELDS = ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells")


def clutter(rng: np.random.Generator, n: int, start=START, clearance: float = 2.5) -> np.ndarray:
    """``n`` random segments (length 1 to 3, any direction) inside the walled 40 x 40 arena,
    none nearer than ``clearance`` to the start, then the four walls."""
    segs: list[list[float]] = []
    while len(segs) < n:
        x, y = rng.uniform(1, 39, 2)
        a = rng.uniform(0, 2 * np.pi)
        length = rng.uniform(1, 3)
        x2, y2 = x + length * np.cos(a), y + length * np.sin(a)
        if not (0.5 < x2 < 39.5 and 0.5 < y2 < 39.5):
            continue
        if min(np.hypot(x - start[0], y - start[1]), np.hypot(x2 - start[0], y2 - start[1]),
               np.hypot((x + x2) / 2 - start[0], (y + y2) / 2 - start[1])) < clearance:
            continue
        segs.append([x, y, x2, y2])
    return np.ascontiguousarray(np.vstack([box_walls(0, 0, 40, 40), np.reshape(segs, (-1, 4))]))


def late_programs(run_dir: str | None, n: int, seed: int) -> tuple[list, str]:
    """``n`` programs from the last quarter of ``run_dir``'s births (evenly spaced), or large
    random programs when no run folder is given."""
    if run_dir:
        births = coevo.read_table(run_dir, "births")
        last = births["program"].iloc[3 * len(births) // 4:]
        pick = last.iloc[:: max(1, len(last) // n)].iloc[:n]
        progs = [coevo.parse(p) for p in pick]
        return progs, f"last quarter of {run_dir} births"
    cfg = GeneratorConfig(min_depth=6, max_depth=9, max_size=200)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 135]))
    progs = [p for p in ramped_programs(rng, 4 * n, cfg) if len(p) >= 100][:n]
    return progs, "large random programs (size >= 100)"


def best_time(fn, repeats: int) -> tuple[float, object]:
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def same(a, b) -> bool:
    return all(np.array_equal(getattr(a, f), getattr(b, f)) for f in FIELDS)


def critter_steps(trials) -> int:
    return sum(t.steps + (t.cause != "survived") for t in trials)


def first_divergence(trail_a: np.ndarray, trail_b: np.ndarray) -> int | None:
    """Index of the first pose where two trails differ (bitwise), or None."""
    n = min(len(trail_a), len(trail_b))
    diff = np.flatnonzero((trail_a[:n] != trail_b[:n]).any(axis=1))
    if len(diff):
        return int(diff[0])
    return None if len(trail_a) == len(trail_b) else n


def describe(i, prog, name, other, eng, segments) -> list[str]:
    """Lines on one disagreement between the Numba engine (a) and ``other`` (engine c or d)."""
    lines = [f"  trial {i}: engine and {name} disagree",
             f"    program: {prog}",
             f"    engine : steps={eng['steps']} cause={eng['cause']} fitness={eng['fitness']!r}",
             f"    {name:<7}: steps={other.steps} cause={other.cause} "
             f"fitness={other.score!r} (diff {other.score - eng['fitness']:.3g})"]
    trail = getattr(other, "trail", None)
    if trail is not None:
        mine = coevo.simulate(prog, segments, START).trail
        k = first_divergence(mine, trail)
        if k is not None and k < min(len(mine), len(trail)):
            lines.append(f"    trails first differ after step {k}: engine {mine[k].tolist()} "
                         f"{name} {trail[k].tolist()} (previous pose {mine[k - 1].tolist()})")
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--programs", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=5,
                    help="timing repeats for (a) and (b), best taken (default 5)")
    ap.add_argument("--quick", action="store_true", help="100 programs (a smoke test)")
    ap.add_argument("--late", metavar="DIR", default=None,
                    help="run folder whose births' last quarter gives the late programs")
    ap.add_argument("--late-programs", type=int, default=400)
    args = ap.parse_args(argv)
    n_prog = 100 if args.quick else args.programs
    repeats = max(1, args.repeats)

    rng = np.random.default_rng(np.random.SeedSequence(args.seed))
    programs = ramped_programs(rng, n_prog)
    course = coevo.course("open-40")
    segments = course.segments
    cases = [(segments, START)]
    seg_list = [tuple(s) for s in segments.tolist()]
    sizes = [len(p) for p in programs]
    print(f"workload: {n_prog} programs (seed {args.seed}, size {min(sizes)}..{max(sizes)}, "
          f"mean {np.mean(sizes):.1f}), one trial each on {course.name} from {START}; "
          f"{os.cpu_count()} CPUs, numba threads {nb.get_num_threads()}, "
          f"load average {os.getloadavg()[0]:.2f}")

    # -- program preparation, outside the clocks ----------------------------------------
    t0 = time.perf_counter()
    for p in programs:
        p.run_code  # noqa: B018  (the engine's bytecode, cached on the Program)
        p.code  # noqa: B018  (and the plain one, what brute=True runs)
    t_bytecode = time.perf_counter() - t0
    trees = [deap_peer.program_to_tree(p) for p in programs]
    t0 = time.perf_counter()
    routines = [gp.compile(tree, deap_peer.pset) for tree in trees]
    t_gpcompile = time.perf_counter() - t0
    print(f"preparation (not timed below): engine bytecode {t_bytecode * 1e3:.1f} ms, "
          f"DEAP gp.compile {t_gpcompile * 1e3:.1f} ms")

    # -- (a) and (b): warm up (compile, start the thread pool), then best of N ----------
    coevo.simulate_batch(programs[:8], cases, threads=1)
    coevo.simulate_batch(programs[:8], cases, threads=None)

    # (a) and (b) alternate, so that both see the same machine (other work may be running)
    t_a = t_b = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        res_a = coevo.simulate_batch(programs, cases, threads=1)
        t_a = min(t_a, time.perf_counter() - t0)
        t0 = time.perf_counter()
        res_b = coevo.simulate_batch(programs, cases, threads=None)
        t_b = min(t_b, time.perf_counter() - t0)
    steps_total = res_a.critter_steps

    # -- (c) the reference engine, once ---------------------------------------------------
    t0 = time.perf_counter()
    ref = [simulate_reference(p, segments, START) for p in programs]
    t_c = time.perf_counter() - t0

    # -- (d) the DEAP peer, once ----------------------------------------------------------
    t0 = time.perf_counter()
    peer = [deap_peer.run_trial(r, seg_list, START) for r in routines]
    t_d = time.perf_counter() - t0

    # -- broad phase: 132 against 20 segments; late programs, brute force against engine ----
    crng = np.random.default_rng(np.random.SeedSequence([args.seed, 132]))
    c20, c132 = clutter(crng, 16), clutter(crng, 128)
    seg_t: dict[tuple[str, int], float] = {}
    seg_res = {}
    for brute in (False, True):
        for segs in (c20, c132):
            coevo.simulate_batch(programs[:8], [(segs, START)], threads=1, brute=brute)
    for _ in range(repeats):  # alternate, so that all four see the same machine
        for brute in (False, True):
            for segs in (c20, c132):
                t0 = time.perf_counter()
                r = coevo.simulate_batch(programs, [(segs, START)], threads=1, brute=brute)
                k = ("brute" if brute else "engine", len(segs))
                seg_t[k] = min(seg_t.get(k, math.inf), (time.perf_counter() - t0))
                seg_res[k] = r
    per_step = {k: seg_t[k] / seg_res[k].critter_steps for k in seg_t}
    segs_ratio = per_step[("engine", 132)] / per_step[("engine", 20)]
    segs_ratio_brute = per_step[("brute", 132)] / per_step[("brute", 20)]
    late, late_src = late_programs(args.late, 40 if args.quick else args.late_programs, args.seed)
    late_cases = [(segments, START)]
    coevo.simulate_batch(late[:4], late_cases, threads=1, brute=True)
    coevo.simulate_batch(late[:4], late_cases, threads=1)
    t_late_b = t_late_e = math.inf
    for _ in range(repeats):
        tb, late_b = best_time(lambda: coevo.simulate_batch(late, late_cases, threads=1,
                                                            brute=True), 1)
        te, late_e = best_time(lambda: coevo.simulate_batch(late, late_cases, threads=1), 1)
        t_late_b, t_late_e = min(t_late_b, tb), min(t_late_e, te)
    late_speedup = t_late_b / t_late_e

    # -- agreement ------------------------------------------------------------------------
    problems: list[str] = []
    fields = ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right")
    unequal = [f for f in fields if not np.array_equal(getattr(res_a, f), getattr(res_b, f))]
    if unequal:
        problems.append(f"  batch (b) differs from engine (a) in: {', '.join(unequal)}")
    for n_segs in (20, 132):
        if not same(seg_res[("engine", n_segs)], seg_res[("brute", n_segs)]):
            problems.append(f"  engine and brute force differ on the {n_segs}-segment clutter")
    if not same(late_b, late_e):
        problems.append("  engine and brute force differ on the late programs")
    fit_a = res_a.score[:, 0]
    bad = {"reference": 0, "deap": 0}
    for i, prog in enumerate(programs):
        eng = {"steps": int(res_a.steps[i, 0]), "cause": CAUSES[res_a.cause[i, 0]],
               "fitness": float(fit_a[i])}
        for name, other in (("reference", ref[i]), ("deap", peer[i])):
            if (other.steps != eng["steps"] or other.cause != eng["cause"]
                    or not abs(other.score - eng["fitness"]) <= FITNESS_TOL):
                bad[name] += 1
                problems.extend(describe(i, prog, name, other, eng, segments))

    # -- report ---------------------------------------------------------------------------
    rate = {"engine": steps_total / t_a, "batch": res_b.critter_steps / t_b,
            "reference": critter_steps(ref) / t_c, "deap": critter_steps(peer) / t_d}
    secs = {"engine": t_a, "batch": t_b, "reference": t_c, "deap": t_d}
    label = {"engine": f"(a) Numba engine, 1 thread (best of {repeats})",
             "batch": f"(b) batch, all cores (best of {repeats})",
             "reference": "(c) reference engine (once)",
             "deap": "(d) DEAP peer (once)"}
    print(f"load average after the runs: {os.getloadavg()[0]:.2f}")
    causes = np.bincount(res_a.cause.ravel(), minlength=len(CAUSES))
    print(f"critter-steps: {steps_total} ("
          + ", ".join(f"{c} {k}" for c, k in zip(CAUSES, causes, strict=True)) + ")")
    for k in rate:
        print(f"{label[k]:<42} {secs[k] * 1e3:9.1f} ms {rate[k]:14,.0f} steps/s "
              f"{rate[k] / rate['deap']:8.1f}x deap")
    print(f"agreement: batch identical to engine: {'yes' if not unequal else 'NO'}; "
          f"reference disagrees on {bad['reference']} of {n_prog}; "
          f"DEAP disagrees on {bad['deap']} of {n_prog} "
          f"(steps, cause, fitness within {FITNESS_TOL:g})")
    ratio = rate["engine"] / rate["deap"]
    speedup = rate["batch"] / rate["engine"]
    for ok, text in ((rate["engine"] >= TARGET_ENGINE,
                      f"(a) >= {TARGET_ENGINE:,.0f} steps/s: {rate['engine']:,.0f}"),
                     (ratio >= TARGET_VS_DEAP, f"(a) >= {TARGET_VS_DEAP:g}x (d): {ratio:.1f}x"),
                     (speedup >= TARGET_BATCH, f"(b) >= {TARGET_BATCH:g}x (a): {speedup:.2f}x")):
        print(f"target {text} -- {'met' if ok else 'NOT met'}")
    print(f"clutter, one thread, {n_prog} programs from {START}: per critter-step, engine "
          f"{per_step[('engine', 20)] * 1e9:.0f} ns (20 segments, "
          f"{seg_res[('engine', 20)].critter_steps} steps) and "
          f"{per_step[('engine', 132)] * 1e9:.0f} ns (132, "
          f"{seg_res[('engine', 132)].critter_steps} steps): {segs_ratio:.2f}x; brute force "
          f"{per_step[('brute', 20)] * 1e9:.0f} and {per_step[('brute', 132)] * 1e9:.0f} ns: "
          f"{segs_ratio_brute:.2f}x")
    sizes_late = [len(p) for p in late]
    print(f"late programs: {len(late)} {late_src} (size mean {np.mean(sizes_late):.0f}), one "
          f"thread on {course.name}: brute force {t_late_b * 1e3:.1f} ms, engine "
          f"{t_late_e * 1e3:.1f} ms ({late_e.critter_steps} critter-steps): {late_speedup:.2f}x")
    for ok, text in ((segs_ratio <= TARGET_SEGS,
                      f"segs132_vs_segs20 <= {TARGET_SEGS:g}: {segs_ratio:.2f}"),
                     (late_speedup >= TARGET_LATE,
                      f"late_speedup >= {TARGET_LATE:g}: {late_speedup:.2f}")):
        print(f"target {text} -- {'met' if ok else 'NOT met'}")
    if problems:
        print("disagreements:")
        print("\n".join(problems))
    print(f"engine={rate['engine']:.0f} batch={rate['batch']:.0f} "
          f"reference={rate['reference']:.0f} deap={rate['deap']:.0f} ratio_vs_deap={ratio:.1f} "
          f"segs132_vs_segs20={segs_ratio:.2f} late_speedup={late_speedup:.2f}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
