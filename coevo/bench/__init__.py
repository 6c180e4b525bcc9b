"""The generalisation benchmark (docs/benchmark.md): course families as seeded generators,
a witness planner, the frozen published splits and the training draws, and the measures.

``load_split("bench-v1/test")`` gives the test split's courses; ``evaluate_bench`` scores
critters on a split; ``train_course(family, index)`` and ``sample_train`` draw training
courses from seeds no split uses.
"""

from coevo.bench.families import FAMILIES
from coevo.bench.splits import (
    CURRENT,
    BenchCourse,
    BenchError,
    check_bench_course,
    load_split,
    make_course,
    replay,
    sample_train,
    train_course,
)

__all__ = ["CURRENT", "FAMILIES", "BenchCourse", "BenchError", "check_bench_course",
           "load_split", "make_course", "replay", "sample_train", "train_course"]
