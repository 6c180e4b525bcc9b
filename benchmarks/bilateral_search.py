"""The search over the Bilateral family (``benchmarks/bilateral_family.py``) that chose the
shipped ``bilateral`` course; ``docs/bilateral.md`` tells its targets and outcome.

    python benchmarks/bilateral_search.py --candidates 40 --out benchmarks/bilateral_search.csv
    python benchmarks/bilateral_search.py --params '{"band": 2.2}' --seeds 3   # one member

Each candidate (drawn from the family's ranges by ``--seed``, or given by ``--params``) is
first checked for targets 1-3 and solvability from the single start (``bilateral_checks``);
one that passes is scored by short runs of bilat-pool-1 and bilat-repeat-1 (their paper
settings, ``--seeds`` seeds from ``--first-seed``, 70000 by default: the search's seeds,
apart from the confirmation's 71000 and on) recording the best fitness after
``--pool-individuals`` (22000) and ``--repeat-individuals`` (31000) individuals, and the
pool-1 champion's excess penalty. One row per candidate goes to ``--out`` (CSV), written
after every candidate.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, fields, replace
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bilateral_checks import (  # noqa: E402
    plan_witness,
    pool_bests,
    starts_on_segment_lines,
    turner_survivors,
)
from bilateral_family import BilateralParams, make_course  # noqa: E402

import coevo  # noqa: E402
from coevo.critters.gp import SteadyStateGP  # noqa: E402
from coevo.engine.batch import replay_turns  # noqa: E402
from coevo.runs.config import read_toml  # noqa: E402
from coevo.runs.single import load_evolve_config  # noqa: E402

EXP = ROOT / "coevo" / "experiments"

#: the ranges drawn from (uniform; a tuple of choices for the discrete ones)
RANGES: dict = {
    "band": (2.0, 2.5), "post_spacing": (3.0, 5.0), "post_length": (0.2, 0.9),
    "inner_length": (0.0, 0.6), "start_y": (0.75, 1.05), "apex_ahead": (2.0, 3.0),
    "apex_dx": (0.03, 0.22), "apex_angle": (25.0, 45.0), "arm_length": (1.5, 3.5),
    "opening": (1.9, 2.7), "bay": (1.6, 3.5), "right_post": (0.0, 1.0, 1.0),
    "closed": (False, False, False, True), "side_gap": (0.0, 0.0, 3.0),
    "grid": (0.0, 4.5, 5.5), "clutter": (0.0, 1.0),
}


def draw_params(rng: np.random.Generator) -> BilateralParams:
    kw = {}
    for k, r in RANGES.items():
        if isinstance(r[0], bool) or len(r) > 2:
            kw[k] = r[int(rng.integers(len(r)))]
        else:
            kw[k] = round(float(rng.uniform(*r)), 3)
    return BilateralParams(**kw)


def run_best(experiment: str, course, starts, seed: int, individuals: int) -> dict:
    """One run of ``experiment`` (its paper settings) on ``course`` from ``starts`` for
    ``individuals``: its best fitness, the best's case scores and penalties."""
    cfg, _ = load_evolve_config(read_toml(EXP / f"{experiment}.toml"), experiment)
    cfg = replace(cfg, individuals=individuals, seed=seed)
    cases = [(course, tuple(map(float, s))) for s in starts]
    gp = SteadyStateGP(cfg, [(c.segments, s) for c, s in cases], seed)
    while not gp.done:
        gp.step_many()
    best = gp.best_slot()
    prog = gp.member_text(best)
    trials = [coevo.simulate(prog, course.segments, start=s) for _, s in cases]
    return {"best": float(gp.fitness[best]), "program": prog,
            "cases": [round(t.score, 4) for t in trials],
            "excess": float(np.mean([t.excess_penalty for t in trials])),
            "unbalance": float(np.mean([t.unbalance_penalty for t in trials])),
            "raw": float(np.mean([t.steps / 300 for t in trials]))}


def cheap_checks(course) -> dict:
    bad = turner_survivors(course)
    rays = starts_on_segment_lines(course)
    pools = pool_bests(course)
    w = plan_witness(course, tuple(course.starts[0]), beam=150)
    solvable = w is not None and replay_turns(w, course, tuple(course.starts[0]))[1] == \
        "survived"
    return {"turner_survivors": len(bad), "rays_along": len(rays),
            "pool_best": round(max(pools), 4), "solvable_single": solvable,
            "passes_1_3": not bad and not rays and max(pools) < 0.64 and solvable}


def evaluate(p: BilateralParams, seeds: list[int], n_pool: int, n_repeat: int) -> dict:
    course = make_course(p)
    t0 = time.perf_counter()
    row: dict = {**asdict(p), **cheap_checks(course)}
    row["check_seconds"] = round(time.perf_counter() - t0, 1)
    if row["passes_1_3"]:
        t1 = time.perf_counter()
        pool = [run_best("bilat-pool-1", course, course.starts[:1], s, n_pool) for s in seeds]
        rep = [run_best("bilat-repeat-1", course, course.starts[1:], s, n_repeat)
               for s in seeds]
        bp, br = [r["best"] for r in pool], [r["best"] for r in rep]
        row.update({
            "seeds": " ".join(map(str, seeds)), "pool_individuals": n_pool,
            "repeat_individuals": n_repeat,
            "pool_bests": " ".join(f"{v:.3f}" for v in bp),
            "repeat_bests": " ".join(f"{v:.3f}" for v in br),
            "pool_median": float(np.median(bp)), "repeat_median": float(np.median(br)),
            "pool_excess_median": float(np.median([r["excess"] for r in pool])),
            "pool_unbalance_median": float(np.median([r["unbalance"] for r in pool])),
            "repeat_case_spread": float(np.median([max(r["cases"]) - min(r["cases"])
                                                   for r in rep])),
            "run_seconds": round(time.perf_counter() - t1, 1)})
        row["distance"] = distance(row)
    return row


def distance(row: dict) -> float:
    """How far a scored candidate is from target 4 (0 inside every band): the medians'
    distances from 0.64 and 0.22 (relative to the bands' half-widths, 0.1), the excess
    penalty's above 0.85, and a ratio below 2."""
    d = abs(row["pool_median"] - 0.64) / 0.1 + abs(row["repeat_median"] - 0.22) / 0.1
    d += max(0.0, row["pool_excess_median"] - 0.85) / 0.05
    ratio = row["pool_median"] / max(row["repeat_median"], 1e-9)
    return round(d + max(0.0, 2.0 - ratio), 3)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--candidates", type=int, default=0)
    ap.add_argument("--seed", type=int, default=0, help="seed of the candidates' draws")
    ap.add_argument("--params", action="append", default=[],
                    help="a candidate as JSON (the family's defaults for missing keys)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--first-seed", type=int, default=70000)
    ap.add_argument("--pool-individuals", type=int, default=22000)
    ap.add_argument("--repeat-individuals", type=int, default=31000)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    names = {f.name for f in fields(BilateralParams)}
    cands = []
    for text in args.params:
        kw = json.loads(text)
        unknown = set(kw) - names
        if unknown:
            print(f"--params: unknown keys {sorted(unknown)}", file=sys.stderr)
            return 2
        cands.append(BilateralParams(**kw))
    rng = np.random.default_rng(np.random.SeedSequence(args.seed))
    cands += [draw_params(rng) for _ in range(args.candidates)]
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    rows = []
    out = Path(args.out) if args.out else None
    if out is not None and out.exists():
        rows = pd.read_csv(out).to_dict("records")
    t0 = time.perf_counter()
    for i, p in enumerate(cands):
        row = {"candidate": len(rows), **evaluate(p, seeds, args.pool_individuals,
                                                  args.repeat_individuals)}
        rows.append(row)
        keys = ["candidate", "passes_1_3", "pool_best", "pool_median", "repeat_median",
                "pool_excess_median", "distance"]
        print(f"[{i + 1}/{len(cands)} {time.perf_counter() - t0:.0f}s] "
              + " ".join(f"{k}={row.get(k)}" for k in keys), flush=True)
        if out is not None:
            pd.DataFrame(rows).to_csv(out, index=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
