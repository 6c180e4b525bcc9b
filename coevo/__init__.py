"""coevo: Reynolds (1994) evolved vision-based obstacle avoidance, and coevolving obstacles.

The curated public API::

    prog = coevo.parse("(turn (look-for-obstacle 0.1))")
    course = coevo.course("bilateral")
    trial = coevo.simulate(prog, course.segments, start=course.starts[0], step_limit=300)
    batch = coevo.simulate_batch(programs, course)     # programs x cases, both cores
    coevo.read_table("results/hosts-parasites-mean-seed1", "epochs")   # a run's tables
    coevo.run_experiment("bilat-pool-1", "runs/pool1", sets=["individuals=2000"])
    coevo.evaluate_bench([prog], "bench-v1/test")      # the generalisation benchmark

A step-by-step walk through these is docs/tutorial.md (its code is run by the tests).

Layouts (``Layout``, ``LayoutConfig``, ``check_layout``) and ``read_table`` load on first use,
so ``import coevo`` does not pull in pandas.
"""

from coevo import _jitcache

_jitcache.install()  # before any compiled function is defined (see coevo/_jitcache.py)

from coevo.engine import CAUSES, BatchResult, Trial, simulate, simulate_batch  # noqa: E402
from coevo.lang import Program, ProgramError, ProgramSyntaxError, parse  # noqa: E402
from coevo.lazy import lazy_names  # noqa: E402
from coevo.world import Course, CourseError, course, load_course  # noqa: E402

__version__ = "0.1.0"

#: loaded on first use (coevo.lazy), so that ``import coevo`` does not pull in pandas
_LAZY = {
    "Layout": "coevo.layouts.genome",
    "LayoutConfig": "coevo.layouts.genome",
    "check_layout": "coevo.layouts.validity",
    "read_table": "coevo.runs.tables",
    "read_study": "coevo.studies.read",
    "run_experiment": "coevo.runs.kinds",
    "evaluate_bench": "coevo.bench.evaluate",
}
__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)

__all__ = [
    "CAUSES",
    "BatchResult",
    "Course",
    "CourseError",
    "Layout",
    "LayoutConfig",
    "Program",
    "ProgramError",
    "ProgramSyntaxError",
    "Trial",
    "check_layout",
    "course",
    "evaluate_bench",
    "load_course",
    "parse",
    "read_study",
    "read_table",
    "run_experiment",
    "simulate",
    "simulate_batch",
]
