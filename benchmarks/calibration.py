"""Calibration figures of a Bilateral course (docs/bilateral.md).

    python benchmarks/calibration.py                  # the calibrated course, 5 pools
    python benchmarks/calibration.py --course open-40 --pools 5
    python benchmarks/calibration.py --pools 100      # how often a random pool reaches 0.64

Prints how long circlers live from each start, and the best fitness from the single start of
``--pools`` random initial pools of 1000 drawn as ``bilat-pool-1`` draws its pool with seeds
1, 2, ... (its generator settings, the first of the three streams spawned from the seed).
With ``--plain-rng`` the pools come from ``np.random.default_rng(seed)`` for seeds 0, 1, ...
instead.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import coevo  # noqa: E402
from coevo.lang.generate import ramped_programs  # noqa: E402
from coevo.runs.config import read_toml  # noqa: E402
from coevo.runs.single import load_evolve_config  # noqa: E402

CIRCLERS = ["(turn 2)", "(turn -2)", "(turn 0.03)", "(turn -0.03)",
            "(+ (turn 2) (turn 0.01))", "(+ (turn 2) (turn 0.02))"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--course", default="bilateral")
    ap.add_argument("--pools", type=int, default=5)
    ap.add_argument("--plain-rng", action="store_true")
    args = ap.parse_args(argv)
    c = coevo.course(args.course)
    cfg, _ = load_evolve_config(
        read_toml(ROOT / "coevo" / "experiments" / "bilat-pool-1.toml"), "pool")

    print(f"course {c.name}: steps survived (cause) from each start")
    print(" " * 26 + "".join(f"{str(tuple(s.tolist())):>22}" for s in c.starts))
    res = coevo.simulate_batch(CIRCLERS, c)
    for i, p in enumerate(CIRCLERS):
        cells = [f"{res.steps[i, k]} ({res.cause_names[i, k]})" for k in range(len(c.starts))]
        print(f"{p:26}" + "".join(f"{x:>22}" for x in cells))

    single = [(c, tuple(map(float, c.starts[0])))]
    bests = []
    for n in range(args.pools):
        if args.plain_rng:
            seed, rng = n, np.random.default_rng(n)
        else:
            seed = n + 1
            rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(3)[0])
        progs = ramped_programs(rng, cfg.pool_size, cfg.generator)
        fit = coevo.simulate_batch(progs, single, step_limit=cfg.step_limit).score[:, 0]
        i = int(np.argmax(fit))
        bests.append(float(fit[i]))
        if args.pools <= 10 or fit[i] >= 0.64:
            print(f"seed {seed}: best {fit[i]:.4f}  {progs[i].text}")
    b = np.array(bests)
    print(f"pool bests from {single[0][1]}: {b.min():.3f} to {b.max():.3f} (median "
          f"{np.median(b):.3f}); pools with a program at 0.64 or more: "
          f"{int((b >= 0.64).sum())} of {len(b)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
