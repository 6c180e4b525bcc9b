"""``python -m coevo.bench [SPLIT ...]``: the reference critters' table (Markdown) on each
split (default both of the current version), with the committed bilat champions.

``python -m coevo.bench bank [N] [--workers W]``: make (and cache) the train bank's first
``N`` courses ahead of the runs that draw from it (:mod:`coevo.bench.bank`), ``W`` at once.
"""

import sys


def _bank(args: list[str]) -> int:
    import argparse
    from concurrent.futures import ProcessPoolExecutor

    from coevo.bench.bank import BANK_SIZE, bank_course, bank_dir, bank_plan

    p = argparse.ArgumentParser(prog="python -m coevo.bench bank")
    p.add_argument("size", nargs="?", type=int, default=BANK_SIZE)
    p.add_argument("--workers", type=int, default=1)
    a = p.parse_args(args)
    if a.size < 1 or a.workers < 1:
        p.error("size and --workers must be positive")
    plan = bank_plan(a.size)
    todo = [(f, i) for f, i in plan if not (bank_dir() / f"{f}-{i}.json").is_file()]
    if a.workers == 1:
        for f, i in todo:
            bank_course(f, i)
    else:
        with ProcessPoolExecutor(a.workers) as ex:
            list(ex.map(bank_course, *zip(*todo, strict=True))) if todo else None
    print(f"train bank: {len(plan)} courses in {bank_dir()} ({len(todo)} made now)")
    return 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["bank"]:
        raise SystemExit(_bank(sys.argv[2:]))
    from coevo.analysis.stats import to_markdown
    from coevo.analysis.suite import reference_critters
    from coevo.bench.critters import reference_table
    from coevo.bench.splits import CURRENT

    champions = {k: v for k, v in reference_critters().items() if k.startswith("bilat")}
    for split in sys.argv[1:] or [f"{CURRENT}/test", f"{CURRENT}/validation"]:
        print(f"### {split}\n")
        print(to_markdown(reference_table(split, champions)))
