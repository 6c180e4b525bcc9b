"""The benchmark's reference critters: the wall followers, constant turners (one call and
two calls), the straight runner and random programs (docs/benchmark.md, "Reference
critters")."""

from __future__ import annotations

import numpy as np

from coevo.analysis.suite import reference_critters as _shipped
from coevo.lang.generate import random_program
from coevo.lang.program import Program, parse

#: Constant turners by name: net turn per step 0.005 to 0.05 by one call, 0.07 and 0.074 by
#: two (0.05 + 0.025 would be whiplash: the sum rounds above 0.075).
CONSTANT_TURNERS: dict[str, str] = {
    "circler-0.005": "(turn 0.005)",
    "circler-0.01": "(turn 0.01)",
    "circler-0.02": "(turn 0.02)",
    "circler-0.05": "(turn 2)",
    "two-call-0.07": "(+ (turn 0.05) (turn 0.02))",
    "two-call-0.074": "(+ (turn 0.05) (turn 0.024))",
}
#: Seed of the random programs' Generator.
RANDOM_SEED = 19940601
RANDOM_PROGRAMS = 5


def random_programs(n: int = RANDOM_PROGRAMS, seed: int = RANDOM_SEED) -> dict[str, Program]:
    """``n`` random programs of the initial population's generator (ramped half and half)."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
    return {f"random-{i + 1}": random_program(rng) for i in range(n)}


def bench_critters(random: int = RANDOM_PROGRAMS) -> dict[str, Program]:
    """The reference critters of the benchmark's table, in its order."""
    shipped = _shipped()
    out = {"wall-follower": shipped["wall-follower"],
           "wall-follower-v0": shipped["wall-follower-v0"],
           "straight": shipped["straight"]}
    out.update({k: parse(v) for k, v in CONSTANT_TURNERS.items()})
    out.update(random_programs(random))
    return out


def reference_table(split: str = "bench-v1/test", extra: dict | None = None):
    """The reference critters' table on ``split`` (docs/benchmark.md): per critter the
    headline, survival, survival on the ring and network courses, the worst family and its
    mean, then each family's mean. ``extra`` adds programs by name."""
    from coevo.bench.evaluate import evaluate_bench, summary_table

    crit = {**bench_critters(), **(extra or {})}
    ev = evaluate_bench(crit, split)
    tab = summary_table(ev)
    t = ev.trials
    corr = t[t.family.isin(("ring", "network"))].groupby("program", sort=False).survived.mean()
    tab.insert(3, "ring+network survival", tab.program.map(corr))
    return tab
