"""Static layout breeding: the compiled ``vary`` and byte keys against the NumPy code they
replaced (``tests/layout_ops_ref.py``, a frozen copy).

    python benchmarks/layout_breed.py [--seed 21] [--calls 2000] [--reps 5]

The layouts are those of a run of the experiment ``hosts-parasites-mean`` (its
``[layouts]`` configuration): an initial pool, then ``--births`` offspring bred by
``LayoutSpecies.breed`` on random fitness, each replacing a random member, so that the
timed parents have been bred. Then ``--calls`` (mother, father, seed) triples, timed
through the old and the new ``vary`` in turns (``--reps`` rounds each, one generator reset
to the same state each round, as a run draws from one; after checking they give the same
bits), and the keys of ``--calls`` offspring, old and new in turns (the new
one uncached). Prints the per-call best and median of each, and their ratio.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import layout_ops_ref as ref  # noqa: E402

from coevo.layouts.genome import Layout  # noqa: E402
from coevo.layouts.operators import vary  # noqa: E402
from coevo.layouts.species import LayoutSpecies  # noqa: E402
from coevo.pools.pool import Pool  # noqa: E402
from coevo.runs.kinds import load_experiment  # noqa: E402


def run_layouts(seed: int, births: int) -> tuple[list[Layout], object]:
    _, cfg = load_experiment("hosts-parasites-mean", seed, ["epochs=2"])
    species = LayoutSpecies(cfg.layouts, cfg.layouts.genome)
    rng = np.random.default_rng(seed)
    pool: Pool[Layout] = Pool(key=species.key)
    for i, lay in enumerate(species.initial(rng, cfg.layouts.pool_size)[0]):
        pool.add(lay, i, float(rng.random()))
    ident = len(pool)
    while ident < len(pool) + births:
        kids, _, _ = species.breed(rng, pool, cfg.layouts.batch_size)
        for kid in kids:
            if kid.key not in pool:
                pool.replace(int(rng.integers(len(pool))), kid, ident, float(rng.random()))
            ident += 1
    return list(pool.genomes), cfg.layouts.genome


def per_call(fn, n: int, reps: int) -> tuple[list[float], list[float]]:
    """Seconds per call of fn[0] and fn[1] (each a loop of n calls), in turns."""
    out: tuple[list[float], list[float]] = ([], [])
    for _ in range(reps):
        for k in (0, 1):
            t = time.perf_counter()
            fn[k]()
            out[k].append((time.perf_counter() - t) / n)
    return out


def report(name: str, old: list[float], new: list[float]) -> None:
    bo, bn = min(old), min(new)
    mo, mn = statistics.median(old), statistics.median(new)
    print(f"{name:8s} old best {bo * 1e6:7.2f} us  median {mo * 1e6:7.2f} us | "
          f"new best {bn * 1e6:7.2f} us  median {mn * 1e6:7.2f} us | "
          f"x{mo / mn:.1f} (median)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--births", type=int, default=300)
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    lays, cfg = run_layouts(a.seed, a.births)
    pick = np.random.default_rng(a.seed + 1)
    triples = [(lays[int(pick.integers(len(lays)))], lays[int(pick.integers(len(lays)))], s)
               for s in range(a.calls)]
    kids = [vary(np.random.default_rng(s), m, f, cfg) for m, f, s in triples]
    for (m, f, s), kid in zip(triples, kids, strict=True):  # the same bits, or no timing
        old = ref.vary(np.random.default_rng(s), m, f, cfg)
        assert old.shape == kid.segments.shape and old.tobytes() == kid.segments.tobytes()
    # one generator for all calls, as in a run (the new vary reads its pointers once)
    rng = np.random.default_rng(a.seed)
    start = rng.bit_generator.state
    pairs = [(m, f) for m, f, _ in triples]

    def old_vary() -> None:
        rng.bit_generator.state = start
        for m, f in pairs:
            Layout(ref.vary(rng, m, f, cfg))  # the old vary ended in Layout(segs) (which
            # copied twice then; once now: the old side is timed a little fast)

    def new_vary() -> None:
        rng.bit_generator.state = start
        for m, f in pairs:
            vary(rng, m, f, cfg)

    print(f"{len(lays)} layouts of a run ({np.mean([x.count for x in lays]):.1f} segments "
          f"on average), {a.calls} calls, {a.reps} rounds in turns")
    report("vary", *per_call((old_vary, new_vary), a.calls, a.reps))

    key = Layout.key.fget

    def old_key() -> None:
        for k in kids:
            ref.key(k)

    def new_key() -> None:
        for k in kids:
            k.__dict__.pop("_key", None)
            key(k)

    report("key", *per_call((old_key, new_key), a.calls, a.reps))
    segs = [np.array(k.segments) for k in kids]

    def user_layout() -> None:
        for s in segs:
            Layout(s)

    def checked_layout() -> None:
        for s in segs:
            Layout.from_checked(s.copy())  # a copy per call, as vary hands over a new array

    report("Layout", *per_call((user_layout, checked_layout), a.calls, a.reps))
    print("(Layout: Layout(segs), which checks and copies, against Layout.from_checked of a "
          "copy)")


if __name__ == "__main__":
    main()
