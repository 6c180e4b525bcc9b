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
the clocks start and timed apart. Exit status 1 if any trial disagrees.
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
from coevo.lang.generate import ramped_programs  # noqa: E402

START = (20.0, 4.0, 0.25)
FITNESS_TOL = 1e-9
TARGET_ENGINE = 1.5e6      # (a), critter-steps/s
TARGET_VS_DEAP = 50.0      # (a) / (d)
TARGET_BATCH = 1.8         # (b) / (a)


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
             f"fitness={other.fitness!r} (diff {other.fitness - eng['fitness']:.3g})"]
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
        p.code  # noqa: B018  (bytecode, cached on the Program)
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

    # -- agreement ------------------------------------------------------------------------
    problems: list[str] = []
    fields = ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right")
    unequal = [f for f in fields if not np.array_equal(getattr(res_a, f), getattr(res_b, f))]
    if unequal:
        problems.append(f"  batch (b) differs from engine (a) in: {', '.join(unequal)}")
    fit_a = res_a.fitness[:, 0]
    bad = {"reference": 0, "deap": 0}
    for i, prog in enumerate(programs):
        eng = {"steps": int(res_a.steps[i, 0]), "cause": CAUSES[res_a.cause[i, 0]],
               "fitness": float(fit_a[i])}
        for name, other in (("reference", ref[i]), ("deap", peer[i])):
            if (other.steps != eng["steps"] or other.cause != eng["cause"]
                    or not abs(other.fitness - eng["fitness"]) <= FITNESS_TOL):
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
    if problems:
        print("disagreements:")
        print("\n".join(problems))
    print(f"engine={rate['engine']:.0f} batch={rate['batch']:.0f} "
          f"reference={rate['reference']:.0f} deap={rate['deap']:.0f} ratio_vs_deap={ratio:.1f}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
