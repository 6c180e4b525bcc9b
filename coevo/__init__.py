"""coevo: Reynolds (1994) evolved vision-based obstacle avoidance, and coevolving obstacles.

The curated public API::

    prog = coevo.parse("(turn (look-for-obstacle 0.1))")
    course = coevo.course("bilateral")
    trial = coevo.simulate(prog, course.segments, start=(20, 4, 0.25), steps=300)
    batch = coevo.simulate_batch(programs, course)     # programs x cases, both cores
"""

from coevo.engine import CAUSES, BatchResult, Trial, simulate, simulate_batch
from coevo.lang import Program, ProgramError, ProgramSyntaxError, parse
from coevo.world import Course, CourseError, course, load_course

__version__ = "0.1.0"

__all__ = [
    "CAUSES",
    "BatchResult",
    "Course",
    "CourseError",
    "Program",
    "ProgramError",
    "ProgramSyntaxError",
    "Trial",
    "course",
    "load_course",
    "parse",
    "simulate",
    "simulate_batch",
]
