"""The train bank: a fixed, ordered set of training courses that runs draw fitness cases from.

Randomised training (each newborn meets ``k`` courses drawn fresh) needs many courses, and a
benchmark course costs about a second to make (its starts are checked and a witness is
planned for each, :func:`~coevo.bench.splits.make_course`): far too slow to make one per
trial. So training draws from a bank made once per machine, as Procgen's and PLR's finite
level sets are: course ``i`` of a bank is ``train_course(family, index)`` in the test split's
family mix (:data:`~coevo.bench.splits.COMPOSITION`, block after block), so its seeds are
the train range's (``TRAIN_BASE`` and up) and never a published split's.

A course is a pure function of its family, its index and the generators' source, so the bank
is cached on disk under a digest of that source (``$XDG_CACHE_HOME/coevo/bench-train/``),
each file written atomically; a changed generator gets a new folder. ``python -m coevo.bench
bank N`` builds the first ``N`` ahead (what a sweep of randomised runs calls first).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from coevo._jitcache import ROOT, cache_base, kernel_digest
from coevo.bench.splits import COMPOSITION, TRAIN_BASE, BenchCourse, read_course, train_course
from coevo.runs.single import TrainConfig
from coevo.world.course import Course

#: Courses in the bank by default: three copies of the test split's family mix (64 each);
#: one number with a single-pool run's default ``train.bank``, which is where it is set
BANK_SIZE = TrainConfig.bank


def bank_plan(size: int = BANK_SIZE) -> list[tuple[str, int]]:
    """``(family, index)`` of the bank's first ``size`` courses: block ``b`` holds each
    family's courses ``b * n .. b * n + n - 1`` (``n`` its count in the test split), so any
    prefix of whole blocks has the test split's mix."""
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise ValueError(f"bank size must be a positive integer, got {size!r}")
    plan: list[tuple[str, int]] = []
    block = 0
    while len(plan) < size:
        for family, n in COMPOSITION.items():
            for j in range(n):
                plan.append((family, block * n + j))
        block += 1
    return plan[:size]


def bank_seeds(size: int = BANK_SIZE) -> list[int]:
    """The generator seeds of the bank's courses (all ``TRAIN_BASE`` and up)."""
    return [TRAIN_BASE + i for _, i in bank_plan(size)]


def bank_dir() -> Path:
    """Where this source's bank courses are cached."""
    return cache_base().parent / "bench-train" / kernel_digest(ROOT, "coevo.bench.splits")


def _write_atomic(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def bank_course(family: str, index: int) -> BenchCourse:
    """Train course ``(family, index)``, from the cache or made (and cached) now."""
    path = bank_dir() / f"{family}-{index}.json"
    if path.is_file():
        try:
            return read_course(path)
        except (ValueError, OSError):  # a damaged file: make it again
            pass
    bc = train_course(family, index)
    _write_atomic(path, bc.to_json())
    return bc


def load_bank(size: int = BANK_SIZE) -> list[BenchCourse]:
    """The bank's first ``size`` courses, in :func:`bank_plan`'s order."""
    return [bank_course(f, i) for f, i in bank_plan(size)]


def bank_cases(size: int = BANK_SIZE) -> list[tuple[Course, tuple[float, float, float]]]:
    """Every ``(course, start)`` of the bank, course by course: the cases that training
    draws from (the default ``train.source`` of a single-pool run)."""
    return [(bc.course, tuple(map(float, bc.course.starts[s]))) for bc in load_bank(size)
            for s in range(len(bc.course.starts))]
