"""``kernels.run_bytecode`` against its frozen pre-rewrite copy (``tests/lang/bytecode_ref.py``)
on the programs a real run breeds late: the last quarter of a bilat-pool-1 run's births,
the programs' bytecode built by the old and the new pipeline in turns (one compiled pass
over all the programs each, as the births loop calls it: a call from Python would time
Numba's dispatch instead), best of ``--repeats``; also checks that both give the same
arrays, bit for bit.

    python benchmarks/bytecode.py                      # bilat-pool-1, seed 21, 20000 births
    python benchmarks/bytecode.py --individuals 5000   # a shorter run
    python benchmarks/bytecode.py --keep progs.npz     # keep the programs, reuse them
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numba as nb
import numpy as np

import coevo
from coevo.lang import kernels
from coevo.runs.folder import RunFolder
from coevo.runs.kinds import load_experiment, new_run
from coevo.runs.tables import read_table

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "lang"))
from bytecode_ref import ref_run_bytecode  # noqa: E402


def late_programs(individuals: int, seed: int) -> list[tuple[np.ndarray, ...]]:
    """The prefix arrays of the last quarter of a bilat-pool-1 run's births."""
    kind, cfg = load_experiment("bilat-pool-1", seed, [f"individuals={individuals}"])
    with tempfile.TemporaryDirectory() as tmp:
        new_run(kind, cfg, RunFolder(Path(tmp) / "run")).run()
        texts = list(read_table(Path(tmp) / "run", "births")["program"])
    progs = [coevo.parse(t) for t in texts[len(texts) * 3 // 4:]]
    return [(p.op, p.arity, p.value) for p in progs]


def _same(a: tuple[np.ndarray, ...], b: tuple[np.ndarray, ...]) -> bool:
    """Equal dtypes, lengths and bits (floats compared as integers)."""
    return all(x.dtype == y.dtype and x.shape == y.shape
               and np.array_equal(x.view(np.uint8), y.view(np.uint8))
               for x, y in zip(a, b, strict=True))


def _pass(fn):
    """A compiled loop calling ``fn`` on each program stored back to back (``off``)."""

    @nb.njit(nogil=True)
    def run(op, ar, val, off):
        total = 0
        for p in range(off.shape[0] - 1):
            a, b = off[p], off[p + 1]
            _, cop, _, _ = fn(op[a:b], ar[a:b], val[a:b])
            total += cop.shape[0]
        return total

    return run


OLD, NEW = _pass(ref_run_bytecode), _pass(kernels.run_bytecode)


def time_per_program(run, flat: tuple[np.ndarray, ...]) -> float:
    """Seconds per program of one compiled pass over the programs."""
    t0 = time.perf_counter()
    run(*flat)
    return (time.perf_counter() - t0) / (flat[3].shape[0] - 1)


def load_or_make(keep: str | None, individuals: int, seed: int) -> list[tuple[np.ndarray, ...]]:
    """The late programs, from ``keep`` if it exists (else made and saved there)."""
    if keep and Path(keep).is_file():
        with np.load(keep) as z:
            op, ar, val, off = z["op"], z["ar"], z["val"], z["off"]
        return [(op[a:b], ar[a:b], val[a:b]) for a, b in zip(off[:-1], off[1:], strict=True)]
    progs = late_programs(individuals, seed)
    if keep:
        np.savez(keep, **dict(zip(("op", "ar", "val", "off"), flatten(progs), strict=True)))
    return progs


def flatten(progs: list[tuple[np.ndarray, ...]]) -> tuple[np.ndarray, ...]:
    """The programs back to back, with their offsets."""
    off = np.zeros(len(progs) + 1, np.int64)
    np.cumsum([len(p[0]) for p in progs], out=off[1:])
    return (*(np.concatenate([p[i] for p in progs]) for i in range(3)), off)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--individuals", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--keep", help="an .npz file for the programs (read if it exists)")
    args = ap.parse_args()
    progs = load_or_make(args.keep, args.individuals, args.seed)
    flat = flatten(progs)
    sizes = np.array([len(p[0]) for p in progs])
    bad = sum(not _same(ref_run_bytecode(*p), kernels.run_bytecode(*p)) for p in progs)
    assert OLD(*flat) == NEW(*flat)  # and compiled before the clocks start
    old, new = [], []
    for _ in range(args.repeats):  # in turns, so that drifts of the machine hit both
        old.append(time_per_program(OLD, flat))
        new.append(time_per_program(NEW, flat))
    o, n = min(old), min(new)
    print(f"{len(progs)} programs (last quarter of {args.individuals} births), "
          f"size mean {sizes.mean():.1f}, max {sizes.max()}; {bad} differ")
    print(f"old run_bytecode: {o * 1e6:.2f} us/program (best of {args.repeats})")
    print(f"new run_bytecode: {n * 1e6:.2f} us/program (best of {args.repeats})")
    print(f"speed-up: {o / n:.2f}x")


if __name__ == "__main__":
    main()
