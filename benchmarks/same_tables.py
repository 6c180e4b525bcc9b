"""Same seed, same tables: run the bit-identity workload on two code trees and compare.

    python benchmarks/same_tables.py --base /tmp/loop-base            # base tree vs this one
    python benchmarks/same_tables.py --base-out DIR                   # vs tables kept in DIR

Each run goes through ``python -m coevo run`` in a subprocess whose ``PYTHONPATH`` is the
code tree, so the two sides import different ``coevo`` packages. Every table of every run
is compared with ``pandas.testing.assert_frame_equal`` (exact: ``check_exact=True``), and
the text files a run writes (``best.txt``, champions) byte for byte. Exit status 1 on any
difference. The random streams decide every result, so a change that draws one number
more, or in another order, shows here.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

from pandas.testing import assert_frame_equal

HERE = Path(__file__).resolve().parent.parent

RUNS: dict[str, list[str]] = {
    "pool1": ["bilat-pool-1", "--set", "individuals=6000"],
    "repeat1": ["bilat-repeat-1", "--set", "individuals=4000",
                "--set", "batch_size=7"],
    "hp-mean": ["hosts-parasites-mean", "--set", "epochs=5"],
    "hp-min": ["hosts-parasites-min", "--set", "epochs=3",
               "--set", "virulence=0.75",
               "--set", 'critters.sampling="uniform:0.5,hall_of_fame:0.5"'],
    # the generalists arms (trees that have them), shrunk
    "gen-band": ["gen-curriculum-band", "--set", "epochs=2", "--set", "critters.pool_size=200",
                 "--set", "layouts.pool_size=30"],
    "gen-replay": ["gen-curriculum-replay", "--set", "epochs=2",
                   "--set", "critters.pool_size=200", "--set", "layouts.pool_size=30"],
    "gen-randomised": ["gen-randomised", "--set", "pool_size=200", "--set", "individuals=800",
                       "--set", "summary_every=200", "--set", "train.bank=12"],
    "gen-fixed-many": ["gen-fixed-many", "--set", "pool_size=200", "--set", "individuals=800",
                       "--set", "summary_every=200", "--set", "train.bank=12"],
    # the diversity pools (trees that have them): the described runner's end poses
    "gen-novelty": ["gen-novelty", "--set", "pool_size=200", "--set", "individuals=800",
                    "--set", "summary_every=200", "--set", "train.bank=12"],
    "gen-map-elites": ["gen-map-elites", "--set", "pool_size=200", "--set", "individuals=800",
                       "--set", "summary_every=200", "--set", "train.bank=12"],
    # the coevolution's diversity critter pools (trees that have them)
    "hp-novelty": ["hosts-parasites-novelty", "--set", "epochs=3"],
    "hp-map-elites": ["hosts-parasites-map-elites", "--set", "epochs=3"],
}


def run_all(tree: Path, out: Path, only: list[str]) -> dict[str, float]:
    """Run each workload with the ``coevo`` of ``tree`` into ``out/<name>``; wall seconds."""
    tree, out = Path(tree).resolve(), Path(out).resolve()
    env = dict(os.environ, PYTHONPATH=str(tree))
    # run from the tree itself: ``python -m`` puts the working folder first on sys.path,
    # ahead of PYTHONPATH (from this checkout every run imported this checkout's coevo)
    where = subprocess.run([sys.executable, "-c", "import coevo; print(coevo.__file__)"],
                           cwd=tree, env=env, check=True, capture_output=True,
                           text=True).stdout.strip()
    if not Path(where).resolve().is_relative_to(Path(tree).resolve()):
        raise SystemExit(f"{tree}: the subprocess imports coevo from {where}, not from the tree")
    times = {}
    for name in only:
        dest = out / name
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "coevo", "run", *RUNS[name], "--out", str(dest),
                        "--force"], cwd=tree, env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times[name] = time.perf_counter() - t0
    return times


def tables(run_dir: Path) -> list[str]:
    return sorted(p.name[: -len(".parquet")] for p in run_dir.glob("*.parquet"))


def compare(a: Path, b: Path) -> list[str]:
    """Differences between two run folders (empty: identical)."""
    sys.path.insert(0, str(HERE))
    from coevo.runs.tables import read_table

    problems = []
    if tables(a) != tables(b):
        problems.append(f"tables differ: {tables(a)} vs {tables(b)}")
    for name in tables(a):
        try:
            assert_frame_equal(read_table(a, name), read_table(b, name), check_exact=True)
        except AssertionError as e:
            problems.append(f"{a.name}/{name}: {str(e).splitlines()[0:6]}")
    texts = sorted(p.relative_to(a) for p in a.rglob("*") if p.suffix in (".txt", ".lisp",
                                                                           ".json")
                   and p.name not in ("run.json", "checkpoint.json")
                   and "checkpoint" not in p.parts)
    for rel in texts:
        if not (b / rel).exists() or (a / rel).read_bytes() != (b / rel).read_bytes():
            problems.append(f"{a.name}/{rel} differs")
    ra, rb = a / "run.json", b / "run.json"
    if ra.exists() and rb.exists():
        ja, jb = json.loads(ra.read_text()), json.loads(rb.read_text())
        for j in (ja, jb):  # wall clocks: what a warm or cold kernel cache changes
            j.pop("compute_seconds", None)
            j.pop("compile_seconds", None)
            j.pop("provenance", None)  # times, host, command: what produced it, not its result
        if ja != jb:
            problems.append(f"{a.name}/run.json differs: {ja} vs {jb}")
    return problems


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", type=Path, help="code tree to compare against (runs it)")
    ap.add_argument("--base-out", type=Path, help="folder of the base runs (kept or reused)")
    ap.add_argument("--out", type=Path, default=Path("/tmp/same-tables"))
    ap.add_argument("--only", nargs="*", default=list(RUNS),
                    help="workloads (the gen-* ones need trees with the generalists arms)")
    args = ap.parse_args(argv)
    base_out = args.base_out or args.out / "base"
    if args.base is not None:
        print("base:", run_all(args.base, base_out, args.only))
    print("this:", run_all(HERE, args.out / "this", args.only))
    problems = []
    for name in args.only:
        problems += compare(base_out / name, args.out / "this" / name)
    for p in problems:
        print("DIFFERENT:", p)
    print("identical" if not problems else f"{len(problems)} difference(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
