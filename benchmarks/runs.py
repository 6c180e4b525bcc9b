"""Whole runs against their trials: how much of a run is the engine's work.

    python benchmarks/runs.py            # bilat-pool-1 (40000), 20 host-parasite epochs,
                                         # DEAP-style loop (2000 births), clutter 20/132
    python benchmarks/runs.py --quick    # a smoke run of every part (a few seconds)

Parts, each timed in this one process (ratios only; the clocks of another run are not
comparable on a shared machine). Each whole run and its trials alone are timed one after
the other ``--repeat`` times (default 3) and the best of each is reported, with every pair:
on this virtual machine the same trials took from 3.1 to 4.9 s within an hour, and a single
pair taken minutes apart measured the host as much as the code.

1. ``bilat-pool-1`` (seed 21, batch 1): the run through the library (``new_run(...).run()``,
   no progress bar), then every program of its births table re-run alone through
   ``simulate_batch`` on one thread (the thread count the run uses: a batch of one trial
   runs serially), bytecode prepared before the clock. ``pool1_trials_s / pool1_s`` is the
   trials' share of the run. The re-run's steps must equal the table's (checked). The
   programs are also timed by quarter of the run (critter-steps/s per quarter, mean size).
2. ``hosts-parasites-mean`` (seed 21, 20 epochs): the run, then its encounters re-run alone
   from the births and encounters tables (programs, layouts, starts) through one
   ``simulate_batch(..., pairs=...)`` on all cores (what the run's batches use); steps
   checked equal.
3. The steady-state loop per individual: DEAP (``tools.selTournament``, ``gp.cxOnePoint``,
   ``PrimitiveTree``, the model of ``deap_peer.py``) against coevo's ``SteadyStateGP``
   (``step_many``, what a run calls: the compiled loop of births), on
   bilat-pool-1's settings (pool 1000, tournaments of 7, inverse-tournament replacement of
   7, size limit 200, unique offspring), from the same evaluated initial pool, for 2000
   births each. ``ratio_vs_deap`` = DEAP seconds per birth / coevo seconds per birth.
4. Random programs on seeded random clutter of 20 and of 132 segments (walls included),
   one thread: seconds per critter-step, ``segs132_vs_segs20`` their ratio.

``late_speedup``: the last quarter of bilat-pool-1's programs timed (best of ``--repeat``,
in turns) on the engine with its brute-force path (``simulate_batch(..., brute=True)``,
where the engine has one) over its default path. ``brute=True`` is the engine as it was
before its speed-ups: the plain bytecode ``Program.code`` (no constant folding, no static
branch selection, no superinstructions: the same interpreter running only the original
opcodes), no grid, no
look reuse; both bytecodes are prepared before the clock. An engine without that flag has
no "old" path to compare with in the same run: then ``late_speedup`` is 1.0 (the engine
against itself) and the per-quarter throughput above is the figure to read.

``pool1_share_median``: the trials' share within each pair of part 1 (a run and its trials
alone, timed back to back), the median over the pairs. The share of the best of each can be
thrown by one fast moment of either: four calls on this machine within ten minutes gave 66 %
to 98 %; five pairs of one call gave 70 % to 103 %, median 75 %. ``pool1_cpu_share_median``:
the same pairs on the calling thread's CPU clock (``time.thread_time``), which leaves out the
time the run's thread waited, for the writer thread or for a core taken by another tenant of
the machine: under load the wall clock of a two-thread run suffers more than that of the
one-thread trials (six pairs in a slow hour: wall 62-79 %, CPU 78-87 %).

Last line: ``pool1_s=... pool1_trials_s=... coevo_s=... coevo_trials_s=... late_speedup=...
ratio_vs_deap=... segs132_vs_segs20=... pool1_share_median=...
pool1_cpu_share_median=...``.
"""

from __future__ import annotations

import argparse
import inspect
import json
import random
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
ROOT = HERE.parent

import deap_peer  # noqa: E402
from deap import base, creator, gp, tools  # noqa: E402

import coevo  # noqa: E402
from coevo.critters.gp import GPConfig, SteadyStateGP  # noqa: E402
from coevo.lang.generate import GeneratorConfig, ramped_programs  # noqa: E402
from coevo.layouts.genome import Layout  # noqa: E402
from coevo.runs.folder import RunFolder  # noqa: E402
from coevo.runs.kinds import load_experiment, new_run  # noqa: E402
from coevo.runs.tables import read_table  # noqa: E402
from coevo.world.course import box_walls  # noqa: E402

TARGET_POOL1 = 0.80
TARGET_COEVO = 0.50
TARGET_DEAP = 30.0
TARGET_SEGS = 2.0
HAS_BRUTE = "brute" in inspect.signature(coevo.simulate_batch).parameters


def timed_run(path: str, seed: int, sets: list[str]) -> tuple[float, Path]:
    kind, cfg = load_experiment(path, seed, sets)
    folder = RunFolder(tempfile.mkdtemp(prefix="coevo-bench-"))
    run = new_run(kind, cfg, folder)
    t0 = time.perf_counter()
    run.run()
    return time.perf_counter() - t0, folder.path


def prepared(texts) -> list:
    progs = [coevo.parse(t) for t in texts]
    for p in progs:
        p.run_code  # noqa: B018 - the engine's bytecode before the clock
        p.code  # noqa: B018 - and the plain one (what brute=True runs)
    return progs


def work(res) -> int:
    return int(res.critter_steps)


def best_of(repeat: int, run, trials) -> tuple[float, float, list]:
    """The run and its trials alone, timed one after the other ``repeat`` times: the best
    of each (a shared machine only ever adds time), and every pair."""
    pairs = [(run(), trials()) for _ in range(repeat)]
    return min(w for w, _ in pairs), min(t for _, t in pairs), pairs


def pool1(individuals: int, repeat: int = 1) -> dict:
    timed_run("bilat-pool-1", 3, ["individuals=1100"])  # warm-up
    sets = [f"individuals={individuals}"]
    wall, out = timed_run("bilat-pool-1", 21, sets)
    births = read_table(out, "births")
    progs = prepared(births["program"])
    cases = coevo.course("bilateral")
    cfg_start = tuple(map(float, cases.starts[0]))  # bilat-pool-1's single start
    case = [(cases.segments, cfg_start)]
    res = coevo.simulate_batch(progs, case, threads=1)
    if not np.array_equal(res.steps[:, 0], births["case0_steps"].to_numpy()):
        raise SystemExit("pool1: the re-run's steps differ from the births table")

    def alone() -> float:
        t0 = time.perf_counter()
        coevo.simulate_batch(progs, case, threads=1)
        return time.perf_counter() - t0

    cpu: list[float] = []  # the calling thread's CPU seconds of each, in the pairs' order

    def on_cpu(f):
        def timed():
            c0 = time.thread_time()
            r = f()
            cpu.append(time.thread_time() - c0)
            return r
        return timed

    wall, trials, pairs = best_of(
        repeat, on_cpu(lambda: timed_run("bilat-pool-1", 21, sets)[0]), on_cpu(alone))
    cpu_pairs = list(zip(cpu[::2], cpu[1::2], strict=True))
    quarters = []
    q = len(progs) // 4
    for k in range(4):
        part = progs[k * q:(k + 1) * q] if k < 3 else progs[3 * q:]
        t0 = time.perf_counter()
        r = coevo.simulate_batch(part, case, threads=1)
        dt = time.perf_counter() - t0
        quarters.append((float(np.mean([len(p) for p in part])), work(r) / dt, dt))
    late = progs[3 * q:]
    late_speedup = 1.0
    if HAS_BRUTE:
        tb = tf = np.inf
        for _ in range(repeat):  # the best of each, taken in turns
            t0 = time.perf_counter()
            rb = coevo.simulate_batch(late, case, threads=1, brute=True)
            tb = min(tb, time.perf_counter() - t0)
            t0 = time.perf_counter()
            rf = coevo.simulate_batch(late, case, threads=1)
            tf = min(tf, time.perf_counter() - t0)
        if not np.array_equal(rb.steps, rf.steps):
            raise SystemExit("pool1: brute force and the default path differ")
        late_speedup = tb / tf
    return {"wall": wall, "trials": trials, "quarters": quarters, "late": late_speedup,
            "critter_steps": work(res), "pairs": pairs, "cpu_pairs": cpu_pairs}


def coevolve(sets: list[str], repeat: int = 1) -> dict:
    timed_run("hosts-parasites-mean", 3,
              ["epochs=1", "critters.pool_size=100", "layouts.pool_size=20"])  # warm-up
    _, out = timed_run("hosts-parasites-mean", 21, sets)
    births = read_table(out, "births")
    enc = read_table(out, "encounters")
    crit = births[births["pool"] == "critter"].set_index("id")["genome"]
    lays = births[births["pool"] == "layout"].set_index("id")["genome"]
    cids = np.unique(enc["critter_id"].to_numpy())
    prog_of = {int(c): i for i, c in enumerate(cids)}
    progs = prepared([crit[c] for c in cids])
    arena = (0.0, 0.0, 40.0, 40.0)
    cases, case_of = [], {}
    walled = {}
    t_case = np.empty(len(enc), dtype=np.int64)
    rows = zip(enc["layout_id"].to_numpy(), enc["start_x"].to_numpy(),
               enc["start_y"].to_numpy(), enc["start_heading"].to_numpy(), strict=True)
    for t, (lid, x, y, h) in enumerate(rows):
        key = (int(lid), x, y, h)
        if key not in case_of:
            if lid not in walled:
                segs = np.asarray(json.loads(lays[lid]), dtype=np.float64).reshape(-1, 4)
                walled[lid] = Layout(segs).with_walls(arena)
            case_of[key] = len(cases)
            cases.append((walled[lid], (x, y, h)))
        t_case[t] = case_of[key]
    pairs = np.column_stack([[prog_of[int(c)] for c in enc["critter_id"]], t_case])
    res = coevo.simulate_batch(progs, cases, pairs=pairs)
    if not np.array_equal(res.steps, enc["steps"].to_numpy()):
        raise SystemExit("coevolve: the re-run's steps differ from the encounters table")

    def alone() -> float:
        t0 = time.perf_counter()
        coevo.simulate_batch(progs, cases, pairs=pairs)
        return time.perf_counter() - t0

    wall, trials, timings = best_of(
        repeat, lambda: timed_run("hosts-parasites-mean", 21, sets)[0], alone)
    return {"wall": wall, "trials": trials, "encounters": len(enc), "pairs": timings}


# -- the steady-state loop, DEAP-style against coevo's ------------------------------------
def deap_loop(pool_programs, pool_fitness, births: int, seed: int) -> float:
    """Seconds for ``births`` steady-state births of a DEAP loop; DEAP's operators draw
    from Python's ``random`` module (DEAP's convention), seeded here."""
    if not hasattr(creator, "FitnessMax"):
        creator.create("FitnessMax", base.Fitness, weights=(1.0,))
        creator.create("Individual", gp.PrimitiveTree, fitness=creator.FitnessMax)
    random.seed(seed)
    course = coevo.course("bilateral-c2")  # the workload of the recorded rounds
    segments = [tuple(s) for s in course.segments.tolist()]
    start = (12.0, 2.0, 0.25)
    pop = []
    for p, f in zip(pool_programs, pool_fitness, strict=True):
        ind = creator.Individual(deap_peer.program_to_tree(p))
        ind.fitness.values = (float(f),)
        pop.append(ind)
    seen = {str(ind) for ind in pop}
    toolbox = base.Toolbox()
    toolbox.register("select", tools.selTournament, tournsize=7)
    toolbox.register("mate", gp.cxOnePoint)
    t0 = time.perf_counter()
    for _ in range(births):
        while True:
            mother, father = (toolbox.clone(i) for i in toolbox.select(pop, 2))
            child, _ = toolbox.mate(mother, father)
            if len(child) > 200 or str(child) in seen:
                continue
            break
        trial = deap_peer.evaluate(child, segments, start)
        child.fitness.values = (trial.fitness,)
        aspirants = [random.randrange(len(pop)) for _ in range(7)]
        slot = min(aspirants, key=lambda i: pop[i].fitness.values[0])
        seen.discard(str(pop[slot]))
        seen.add(str(child))
        pop[slot] = child
    return time.perf_counter() - t0


def steady_state(pool_size: int, births: int) -> dict:
    cfg = GPConfig(pool_size=pool_size, individuals=pool_size + births, batch_size=1,
                   generator=GeneratorConfig(max_size=50))
    course = coevo.course("bilateral-c2")  # the workload of the recorded rounds
    cases = [(course.segments, (12.0, 2.0, 0.25))]
    warm = SteadyStateGP(GPConfig(pool_size=50, individuals=80), cases, 2)
    while not warm.done:
        warm.step_many()
    gp_run = SteadyStateGP(cfg, cases, 21)
    gp_run.step()  # the initial pool
    progs, fit = list(gp_run.pool.genomes), gp_run.pool.fitness.copy()
    t0 = time.perf_counter()
    while not gp_run.done:
        gp_run.step_many()  # what a run calls (a compiled loop of births where it can)
    coevo_s = time.perf_counter() - t0
    deap_s = deap_loop(progs, fit, births, 21)
    return {"coevo_per": coevo_s / births, "deap_per": deap_s / births}


# -- clutter ------------------------------------------------------------------------------
def clutter(n_segments: int, rng: np.random.Generator) -> np.ndarray:
    """The 40 x 40 walls and ``n_segments - 4`` random segments of length 1..3 kept 2
    away from the start (20, 4)."""
    segs = [box_walls(0.0, 0.0, 40.0, 40.0)]
    while sum(len(s) for s in segs) < n_segments:
        m = rng.uniform(1.0, 39.0, 2)
        if np.hypot(m[0] - 20.0, m[1] - 4.0) < 5.0:
            continue
        a = rng.uniform(0, 2 * np.pi)
        h = 0.5 * rng.uniform(1.0, 3.0) * np.array([np.cos(a), np.sin(a)])
        segs.append(np.clip(np.concatenate([m - h, m + h]), 0.0, 40.0)[None])
    return np.ascontiguousarray(np.vstack(segs))


def segments(n_programs: int) -> dict:
    rng = np.random.default_rng(np.random.SeedSequence(7))
    progs = ramped_programs(rng, n_programs)
    for p in progs:
        p.run_code  # noqa: B018
    out = {}
    for n in (20, 132):
        case = [(clutter(n, rng), (20.0, 4.0, 0.25))]
        coevo.simulate_batch(progs[:5], case, threads=1)
        best = np.inf
        for _ in range(3):
            t0 = time.perf_counter()
            res = coevo.simulate_batch(progs, case, threads=1)
            best = min(best, time.perf_counter() - t0)
        out[n] = best / work(res)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a smoke run of every part")
    ap.add_argument("--coevolve-set", action="append", default=[], metavar="KEY=VALUE",
                    help="an override for the host-parasite run (repeatable), e.g. the "
                    "zero-sum race of before: virulence=1.0 and 'score=\"paper\"'")
    ap.add_argument("--repeat", type=int, default=3, metavar="N",
                    help="time each whole run and its trials alone N times, one after the "
                    "other, and report the best of each (default 3; 1 with --quick)")
    args = ap.parse_args(argv)
    q = args.quick
    rep = 1 if q else max(1, args.repeat)
    p1 = pool1(1500 if q else 40000, rep)
    print(f"bilat-pool-1: run {p1['wall']:.2f} s, its trials alone {p1['trials']:.2f} s "
          f"(one thread, {p1['critter_steps']:,} critter-steps): trials "
          f"{p1['trials'] / p1['wall']:.0%} of the run (target {TARGET_POOL1:.0%})")
    if rep > 1:
        print("  best of " + str(rep) + " (run s, trials s): "
              + ", ".join(f"({w:.2f}, {t:.2f})" for w, t in p1["pairs"]))
    shares = sorted(t / w for w, t in p1["pairs"])
    print(f"  trials' share within each pair (taken back to back): median "
          f"{float(np.median(shares)):.0%}, {shares[0]:.0%} to {shares[-1]:.0%}")
    cpu_shares = sorted(t / w for w, t in p1["cpu_pairs"])
    print(f"  the same on the run's thread's CPU clock (time.thread_time: the writer thread's "
          f"work and the machine's other tenants left out): median "
          f"{float(np.median(cpu_shares)):.0%}, {cpu_shares[0]:.0%} to {cpu_shares[-1]:.0%}")
    for k, (size, rate, dt) in enumerate(p1["quarters"]):
        print(f"  quarter {k + 1}: mean size {size:5.1f}, {rate / 1e6:.2f} M critter-steps/s "
              f"({dt:.2f} s)")
    co = coevolve((["epochs=1", "critters.pool_size=100", "layouts.pool_size=20"] if q
                   else ["epochs=20"]) + args.coevolve_set, rep)
    print(f"hosts-parasites-mean: run {co['wall']:.2f} s, its {co['encounters']:,} encounters "
          f"alone {co['trials']:.2f} s (all cores): trials {co['trials'] / co['wall']:.0%} "
          f"of the run (target {TARGET_COEVO:.0%})")
    if rep > 1:
        print("  best of " + str(rep) + " (run s, trials s): "
              + ", ".join(f"({w:.2f}, {t:.2f})" for w, t in co["pairs"]))
    ss = steady_state(100 if q else 1000, 40 if q else 2000)
    ratio = ss["deap_per"] / ss["coevo_per"]
    print(f"steady-state loop per birth: coevo {ss['coevo_per'] * 1e3:.3f} ms, DEAP-style "
          f"{ss['deap_per'] * 1e3:.3f} ms: {ratio:.1f}x (target {TARGET_DEAP:.0f}x)")
    sg = segments(50 if q else 1000)
    segs_ratio = sg[132] / sg[20]
    print(f"clutter, one thread, per critter-step: 20 segments {sg[20] * 1e9:.1f} ns, "
          f"132 segments {sg[132] * 1e9:.1f} ns: {segs_ratio:.2f}x (target <= "
          f"{TARGET_SEGS:.0f}x)")
    print(f"late_speedup: {'brute force over default path' if HAS_BRUTE else 'no brute-force path in this engine: 1.0, the engine against itself'}")  # noqa: E501
    print(f"pool1_s={p1['wall']:.3f} pool1_trials_s={p1['trials']:.3f} coevo_s={co['wall']:.3f} "
          f"coevo_trials_s={co['trials']:.3f} late_speedup={p1['late']:.2f} "
          f"ratio_vs_deap={ratio:.1f} segs132_vs_segs20={segs_ratio:.2f} "
          f"pool1_share_median={float(np.median(shares)):.3f} "
          f"pool1_cpu_share_median={float(np.median(cpu_shares)):.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
