"""Public entry points of the Numba engine: one trial, and many trials in one call."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numba as nb
import numpy as np

from coevo.engine import numba_engine as ne
from coevo.engine.trial import CAUSES, STEP_LIMIT, Trial, penalties, trial_score
from coevo.lang.program import Program, parse
from coevo.limits import MAX_STEP_LIMIT
from coevo.world.course import Course, CourseError, check_pose, check_segments

_SERIAL_BELOW = 32  # tasks


def as_program(prog: Program | str) -> Program:
    if isinstance(prog, Program):
        return prog
    if isinstance(prog, str):
        return parse(prog)
    raise TypeError(f"expected a Program or its Lisp text, got {type(prog).__name__}")


def _check_step_limit(step_limit: int) -> int:
    if isinstance(step_limit, bool) or not isinstance(step_limit, int | np.integer) \
            or step_limit < 0:
        raise ValueError(f"step_limit must be a non-negative integer, got {step_limit!r}")
    if step_limit > MAX_STEP_LIMIT:
        raise ValueError(f"step_limit {step_limit} is above the maximum {MAX_STEP_LIMIT:_} "
                         "(coevo.limits.MAX_STEP_LIMIT)")
    return int(step_limit)


def _check_pairs(pairs) -> np.ndarray:
    try:
        arr = np.asarray(pairs)
    except (TypeError, ValueError):
        arr = None
    if arr is not None and arr.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    if arr is None or arr.ndim != 2 or arr.shape[1] != 2 \
            or not np.issubdtype(arr.dtype, np.integer):
        shape = "ragged" if arr is None else f"shape {arr.shape}, dtype {arr.dtype}"
        raise ValueError("pairs must be a (k, 2) array of integer (program index, case index) "
                         f"rows, got {shape}")
    return arr.astype(np.int64)


def _segments_of(course_or_segments, where: str) -> np.ndarray:
    if isinstance(course_or_segments, Course):
        return course_or_segments.segments
    return check_segments(course_or_segments, where)


def simulate(prog: Program | str, segments, start=None, step_limit: int = STEP_LIMIT) -> Trial:
    """Run one trial of ``prog`` on ``segments`` (an ``(n, 4)`` array or a Course) from
    ``start`` ``(x, y, heading)``; a Course's first start is the default."""
    prog = as_program(prog)
    if start is None:
        if not isinstance(segments, Course) or len(segments.starts) == 0:
            raise CourseError("simulate needs a start pose (x, y, heading)")
        start = segments.starts[0]
    segs = _segments_of(segments, "segments")
    x, y, h = check_pose(start)
    steps = _check_step_limit(step_limit)
    cop, cia, cfa = prog.code
    trail = np.empty((steps + 1, 3), dtype=np.float64)
    stack = np.empty(len(cop) + 1, dtype=np.float64)
    n, cause, sabs, ssig, left, right = ne.run_trial(
        cop, cia, cfa, 0, len(cop), segs, 0, len(segs), x, y, h, steps, trail, True, stack)
    trail = trail[: n + 1].copy()
    trail.setflags(write=False)
    return Trial(steps=int(n), cause=CAUSES[cause], trail=trail, sum_abs_turn=float(sabs),
                 sum_turn=float(ssig), left=int(left), right=int(right), step_limit=steps)


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Per-trial outcomes of :func:`simulate_batch`, arrays of one shape.

    ``cause`` holds codes into :data:`coevo.engine.trial.CAUSES`; ``cause_names`` gives text.
    """

    steps: np.ndarray
    cause: np.ndarray
    sum_abs_turn: np.ndarray
    sum_turn: np.ndarray
    left: np.ndarray
    right: np.ndarray
    step_limit: int

    @property
    def raw(self) -> np.ndarray:
        return self.steps / self.step_limit if self.step_limit else np.zeros(self.steps.shape)

    @property
    def excess_penalty(self) -> np.ndarray:
        return penalties(self.steps, self.sum_abs_turn, self.sum_turn)[0]

    @property
    def unbalance_penalty(self) -> np.ndarray:
        return penalties(self.steps, self.sum_abs_turn, self.sum_turn)[1]

    @property
    def score(self) -> np.ndarray:
        """Each trial's score (the paper's: survival with the style penalties)."""
        return trial_score(self.steps, self.step_limit, self.sum_abs_turn, self.sum_turn)

    @property
    def cause_names(self) -> np.ndarray:
        return np.asarray(CAUSES, dtype=object)[self.cause]

    @property
    def critter_steps(self) -> int:
        """Steps simulated: survived steps plus the fatal one of each trial that died."""
        return int(self.steps.sum() + (self.cause != 0).sum())


def pack_programs(programs: Sequence[Program]) -> tuple[np.ndarray, ...]:
    """Concatenate bytecode; returns ``(op, iarg, farg, offsets, max_len)``."""
    if not programs:
        return (np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0, np.float64),
                np.zeros(1, np.int64), 0)
    packed = [p.packed for p in programs]
    lens = np.array([len(c) for c in packed], dtype=np.int64) // 2
    off = np.zeros(len(packed) + 1, dtype=np.int64)
    np.cumsum(lens, out=off[1:])
    allcode = np.concatenate(packed)
    word = allcode[0::2]
    cop = (word & 0xFF).astype(np.int32)
    cia = (word >> 8).astype(np.int32)
    cfa = np.ascontiguousarray(allcode[1::2]).view(np.float64)
    return cop, cia, cfa, off, int(lens.max())


def pack_segments(seg_list: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    off = np.zeros(len(seg_list) + 1, dtype=np.int64)
    np.cumsum([len(s) for s in seg_list], out=off[1:])
    segs = (np.ascontiguousarray(np.vstack(seg_list)) if seg_list
            else np.zeros((0, 4), np.float64))
    return segs, off


def _expand_cases(cases) -> list[tuple[np.ndarray, tuple[float, float, float]]]:
    if isinstance(cases, Course):
        cases = [cases]
    out = []
    for k, case in enumerate(cases):
        if isinstance(case, Course):
            out.extend((case.segments, tuple(map(float, s))) for s in case.starts)
            continue
        try:
            segs, start = case
        except (TypeError, ValueError):
            raise CourseError(f"case {k}: a fitness case is (course or segments, start)") from None
        out.append((_segments_of(segs, f"case {k} segments"), check_pose(start, f"case {k} start")))
    return out


def simulate_batch(programs: Sequence[Program | str], cases, *, pairs=None,
                   step_limit: int = STEP_LIMIT, threads: int | None = None) -> BatchResult:
    """Many trials in one compiled call, on ``threads`` cores (default: all).

    ``cases`` is a Course (each start is a case) or a sequence of fitness cases, each a
    Course or a ``(segments or Course, start)`` pair. Without ``pairs`` every program runs
    every case and arrays have shape ``(len(programs), n_cases)``; with ``pairs``, an
    ``(k, 2)`` array of ``(program index, case index)``, they have shape ``(k,)``.
    Results are identical whatever the thread count.
    """
    if pairs is not None:
        pairs = _check_pairs(pairs)
    progs = [as_program(p) for p in programs]
    steps = _check_step_limit(step_limit)
    flat = _expand_cases(cases)
    # one packed course per distinct segments array
    seg_ids: dict[int, int] = {}
    seg_list: list[np.ndarray] = []
    case_course = np.empty(len(flat), dtype=np.int64)
    case_pose = np.empty((len(flat), 3), dtype=np.float64)
    for k, (segs, start) in enumerate(flat):
        key = id(segs)
        if key not in seg_ids:
            seg_ids[key] = len(seg_list)
            seg_list.append(segs)
        case_course[k] = seg_ids[key]
        case_pose[k] = start
    if pairs is None:
        shape = (len(progs), len(flat))
        t_prog = np.repeat(np.arange(len(progs), dtype=np.int64), len(flat))
        t_case = np.tile(np.arange(len(flat), dtype=np.int64), len(progs))
    else:
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        if len(pairs) and (pairs[:, 0].min() < 0 or pairs[:, 0].max() >= len(progs)
                           or pairs[:, 1].min() < 0 or pairs[:, 1].max() >= len(flat)):
            raise IndexError("pairs refer to a program or case that does not exist")
        shape = (len(pairs),)
        t_prog = np.ascontiguousarray(pairs[:, 0])
        t_case = np.ascontiguousarray(pairs[:, 1])
    n_tasks = len(t_prog)
    outs = (np.zeros(n_tasks, np.int64), np.zeros(n_tasks, np.int8),
            np.zeros(n_tasks, np.float64), np.zeros(n_tasks, np.float64),
            np.zeros(n_tasks, np.int64), np.zeros(n_tasks, np.int64))
    if n_tasks:
        cop, cia, cfa, code_off, max_code = pack_programs(progs)
        segs, seg_off = pack_segments(seg_list)
        t_course = np.ascontiguousarray(case_course[t_case])
        t_pose = np.ascontiguousarray(case_pose[t_case])
        args = (cop, cia, cfa, code_off, segs, seg_off, t_prog, t_course, t_pose, steps,
                max_code, *outs)
        # a few trials are not worth waking the thread pool for (same results either way)
        workers = (1 if n_tasks < _SERIAL_BELOW else nb.get_num_threads()) if threads is None \
            else int(threads)
        if workers < 1:
            raise ValueError(f"threads must be at least 1, got {threads}")
        if workers == 1:
            ne.run_tasks_serial(*args)
        else:
            prev = nb.get_num_threads()
            nb.set_num_threads(min(workers, nb.config.NUMBA_NUM_THREADS))
            try:
                ne.run_tasks_parallel(*args, nb.get_num_threads())
            finally:
                nb.set_num_threads(prev)
    return BatchResult(*(o.reshape(shape) for o in outs), step_limit=steps)
