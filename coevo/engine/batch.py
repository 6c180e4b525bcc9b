"""Public entry points of the Numba engine: one trial, and many trials in one call."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numba as nb
import numpy as np

from coevo.engine import numba_engine as ne
from coevo.engine.trial import CAUSES, CELL, STEP_LIMIT, Trial, penalties, trial_score
from coevo.lang.program import Program, parse, prepare_code
from coevo.limits import MAX_STEP_LIMIT
from coevo.world.course import (
    Course,
    CourseError,
    check_motion,
    check_pose,
    check_segments,
    course,
)
from coevo.world.draws import M64

#: batches of fewer tasks run on the calling thread. With tasks taken from a shared counter
#: (numba_engine.run_range) the host-parasite run's layout batches of 25 trials gain from
#: both cores: 0.77-0.83 s serial against 0.5-0.6 s more of parallel work, in a 20-epoch run
SERIAL_BELOW = 8  # tasks


def as_program(prog: Program | str) -> Program:
    if isinstance(prog, Program):
        return prog
    if isinstance(prog, str):
        return parse(prog)
    raise TypeError(f"expected a Program or its Lisp text, got {type(prog).__name__}")


def programs_by_name(programs: Mapping[str, Program | str] | Sequence[Program | str]
                     ) -> dict[str, Program]:
    """``{name: Program}`` from a mapping (its keys) or a sequence (each program's text):
    how the suite and the benchmark take the critters they score."""
    if isinstance(programs, Mapping):
        return {str(k): as_program(v) for k, v in programs.items()}
    progs = [as_program(p) for p in programs]
    return {str(p): p for p in progs}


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


def _check_cell(cell) -> float:
    try:
        c = float(cell)
    except (TypeError, ValueError):
        raise ValueError(f"cell must be a positive number, got {cell!r}") from None
    if not (math.isfinite(c) and c > 0.0):
        raise ValueError(f"cell must be a positive finite number, got {cell!r}")
    return c


def _check_origin(origin) -> tuple[float, float] | None:
    if origin is None:
        return None
    try:
        x0, y0 = (float(v) for v in origin)
    except (TypeError, ValueError):
        raise ValueError(f"origin must be (x0, y0), got {origin!r}") from None
    if not (math.isfinite(x0) and math.isfinite(y0)):
        raise ValueError(f"origin must be finite, got {origin!r}")
    return x0, y0


def check_noise(sensor_noise, motor_noise) -> tuple[float, float]:
    """The two noise levels (standard deviations) as floats, finite and >= 0."""
    out = []
    for name, v in (("sensor_noise", sensor_noise), ("motor_noise", motor_noise)):
        try:
            f = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a number, got {v!r}") from None
        if not (math.isfinite(f) and f >= 0.0):
            raise ValueError(f"{name} must be a finite standard deviation >= 0, got {v!r}")
        out.append(f)
    return out[0], out[1]


def check_seed(seed) -> np.uint64:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    return np.uint64(int(seed) & M64)


def _key_words(key, n: int, where: str) -> np.ndarray:
    """``key`` as ``(rows, n)`` uint64 identity words (negative integers wrap)."""
    try:
        arr = np.asarray(key)
    except (TypeError, ValueError):
        arr = None
    if arr is None or not np.issubdtype(arr.dtype, np.integer):
        raise ValueError(f"{where} must be integers, got {key!r}")
    return np.ascontiguousarray(arr.astype(np.int64).astype(np.uint64).reshape(-1, n))


def _motion_of(course_or_segments, motion, n: int) -> np.ndarray | None:
    if motion is not None:
        return check_motion(motion, n)
    if isinstance(course_or_segments, Course):
        return course_or_segments.motion
    return None


def _grid_from(brute: bool, grid_from: int) -> int:
    return np.iinfo(np.int64).max if brute else int(grid_from)


def coverage_origin(segments: np.ndarray) -> tuple[float, float]:
    """The default corner of the coverage grid: the lower-left corner of the bounding box of
    the course's segments (the walls' corner on a walled course; ``(0, 0)`` with none).

    Taken from the segments rather than a Course's ``arena`` so that a course gives the same
    cells whether it is passed as a Course or as its segments array.
    """
    if len(segments) == 0:
        return 0.0, 0.0
    return (float(min(segments[:, 0].min(), segments[:, 2].min())),
            float(min(segments[:, 1].min(), segments[:, 3].min())))


def simulate(prog: Program | str, segments, start=None, step_limit: int = STEP_LIMIT, *,
             cell: float = CELL, origin=None, brute: bool = False,
             grid_from: int = ne.GRID_FROM, motion=None, sensor_noise: float = 0.0,
             motor_noise: float = 0.0, seed: int = 0, key=(0, 0, 0)) -> Trial:
    """Run one trial of ``prog`` on ``segments`` (an ``(n, 4)`` array, a Course, or a course's
    name) from
    ``start`` ``(x, y, heading)``; a Course's first start is the default.

    ``cells`` counts the coverage cells of side ``cell`` visited by the trail, laid from
    ``origin`` (default :func:`coverage_origin`). ``brute`` runs the engine as it was before
    its speed-ups: the plain bytecode :attr:`Program.code` (no folding, no superinstructions:
    the same interpreter running only the original opcodes), every segment for every ray
    and collision test (no grid), no look reuse. The same results, bit for bit, slower; it
    is kept for the tests and the benchmark (``late_speedup``). Courses of fewer than
    ``grid_from`` segments skip the broad phase's grid, which costs more than it saves
    there (0 forces it).

    Moving and blinking segments (docs/dynamics.md): ``motion`` ``(n, 8)`` (columns
    :data:`coevo.world.course.MOTION_COLUMNS`), by default a Course's own. Noise:
    ``sensor_noise`` and ``motor_noise`` are standard deviations (look value, revolutions);
    the draws are keyed by ``seed`` and the trial's identity ``key`` = ``(individual,
    opponent or case, start)`` (:mod:`coevo.world.draws`).
    """
    prog = as_program(prog)
    if isinstance(segments, str):  # a shipped course by name, or a course file
        segments = course(segments)
    if start is None:
        if not isinstance(segments, Course) or len(segments.starts) == 0:
            raise CourseError("simulate needs a start pose (x, y, heading)")
        start = segments.starts[0]
    segs = _segments_of(segments, "segments")
    mot = _motion_of(segments, motion, len(segs))
    sig_s, sig_m = check_noise(sensor_noise, motor_noise)
    seed_w = check_seed(seed)
    k1, k2, k3 = (np.uint64(w) for w in _key_words(key, 3, "key")[0])
    x, y, h = check_pose(start)
    steps = _check_step_limit(step_limit)
    cell = _check_cell(cell)
    ox, oy = _check_origin(origin) or coverage_origin(segs)
    # writable copies: the trial is compiled once for the task runner's (writable) arrays,
    # and a program's or a course's read-only arrays would compile it a second time
    cop, cia, cfa = (np.array(a) for a in (prog.code if brute else prog.run_code))
    segs = np.array(segs)
    trail = np.empty((steps + 1, 3), dtype=np.float64)
    stack = np.empty(len(cop) + 1, dtype=np.float64)
    grid = ne.build_broadphase(segs, np.array([0, len(segs)], dtype=np.int64))
    scratch = ne.new_scratch(len(segs), steps)
    n, cause, sabs, ssig, left, right, cells = ne.run_trial(
        cop, cia, cfa, 0, len(cop), segs, 0, len(segs), 0, grid, x, y, h, steps, trail, True,
        stack, scratch, _grid_from(brute, grid_from), not brute, ox, oy, cell,
        np.zeros((1, 8)) if mot is None else np.array(mot), mot is not None, sig_s, sig_m, seed_w,
        k1, k2, k3)
    trail = trail[: n + 1].copy()
    trail.setflags(write=False)
    return Trial(steps=int(n), cause=CAUSES[cause], trail=trail, sum_abs_turn=float(sabs),
                 sum_turn=float(ssig), left=int(left), right=int(right), step_limit=steps,
                 cells=int(cells))


def replay_turns(turns, segments, start) -> tuple[int, str]:
    """``(survived steps, cause)`` of the net-turn sequence ``turns`` (one per step) replayed
    on ``segments`` (an array or a Course) from ``start``: how a stored witness shows that a
    start can be survived (the reference is
    :func:`coevo.engine.reference.replay_reference`)."""
    t = np.ascontiguousarray(np.asarray(turns, dtype=np.float64).reshape(-1))
    if not np.isfinite(t).all():
        raise ValueError("turns must be finite")
    x, y, h = check_pose(start)
    n, cause = ne.replay_turns(_segments_of(segments, "segments"), x, y, h, t)
    return int(n), CAUSES[cause]


@dataclass(frozen=True, eq=False)
class BatchResult:
    """Per-trial outcomes of :func:`simulate_batch`, arrays of one shape.

    ``cause`` holds codes into :data:`coevo.engine.trial.CAUSES`; ``cause_names`` gives text.
    ``cells`` (int64) is each trial's count of distinct coverage cells (see :class:`Trial`).
    """

    steps: np.ndarray
    cause: np.ndarray
    sum_abs_turn: np.ndarray
    sum_turn: np.ndarray
    left: np.ndarray
    right: np.ndarray
    step_limit: int
    cells: np.ndarray | None = None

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


def pack_programs(programs: Sequence[Program], plain: bool = False) -> tuple[np.ndarray, ...]:
    """Concatenate bytecode; returns ``(op, iarg, farg, offsets, max_len)``: the engine's
    bytecode (:attr:`Program.run_code`), or with ``plain`` the plain one
    (:attr:`Program.code`, what ``brute=True`` runs)."""
    if not programs:
        return (np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0, np.float64),
                np.zeros(1, np.int64), 0)
    if plain:
        codes = [p.code for p in programs]
    else:
        prepare_code(programs)
        codes = [p.run_code for p in programs]
    lens = np.fromiter((c[0].shape[0] for c in codes), np.int64, len(codes))
    off = np.zeros(len(codes) + 1, dtype=np.int64)
    np.cumsum(lens, out=off[1:])
    cop = np.concatenate([c[0] for c in codes])
    cia = np.concatenate([c[1] for c in codes])
    cfa = np.concatenate([c[2] for c in codes])
    return cop, cia, cfa, off, int(lens.max())


def pack_segments(seg_list: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    off = np.zeros(len(seg_list) + 1, dtype=np.int64)
    np.cumsum([len(s) for s in seg_list], out=off[1:])
    segs = (np.ascontiguousarray(np.vstack(seg_list)) if seg_list
            else np.zeros((0, 4), np.float64))
    return segs, off


def pack_dyn(seg_list: Sequence[np.ndarray], motions: Sequence[np.ndarray | None],
             t_key: np.ndarray | None, sig_s: float, sig_m: float, seed: np.uint64):
    """The task runners' ``dyn`` argument: the motion rows of the packed courses (one
    ``(1, 8)`` dummy when none moves), which courses move, the tasks' identity words (a
    dummy without noise) and the noise."""
    moving = np.array([m is not None for m in motions] or [False], dtype=np.bool_)
    if moving.any():
        motion = np.ascontiguousarray(np.vstack(
            [np.zeros((len(s), 8)) if m is None else m
             for s, m in zip(seg_list, motions, strict=True)]))
    else:
        motion = np.zeros((1, 8), np.float64)
    if t_key is None or not (sig_s > 0.0 or sig_m > 0.0):
        t_key = np.zeros((1, 3), np.uint64)
    return motion, moving, np.ascontiguousarray(t_key), float(sig_s), float(sig_m), seed


def expand_cases(cases) -> list[tuple[np.ndarray, tuple[float, float, float], object]]:
    """``(segments, start, motion or None)`` per fitness case; a course (or a shipped
    course's name) gives one case per start."""
    if isinstance(cases, Course | str):
        cases = [cases]
    out = []
    for k, case in enumerate(cases):
        if isinstance(case, str):
            case = course(case)
        if isinstance(case, Course):
            out.extend((case.segments, tuple(map(float, s)), case.motion) for s in case.starts)
            continue
        try:
            segs, start = case
        except (TypeError, ValueError):
            raise CourseError(f"case {k}: a fitness case is (course or segments, start)") from None
        out.append((_segments_of(segs, f"case {k} segments"), check_pose(start, f"case {k} start"),
                    segs.motion if isinstance(segs, Course) else None))
    return out


def run_tasks(progs: Sequence[Program], seg_list: Sequence[np.ndarray],
              mot_list: Sequence[np.ndarray | None], t_prog: np.ndarray, t_course: np.ndarray,
              t_pose: np.ndarray, t_origin: np.ndarray, t_key: np.ndarray | None, steps: int,
              cell: float, grid_from: int, reuse: bool, sig_s: float, sig_m: float,
              seed: np.uint64, threads: int | None,
              plain: bool = False, end: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
    """The compiled task runners on checked inputs (what :func:`simulate_batch` does after
    its checks): task ``i`` runs ``progs[t_prog[i]]`` on course ``seg_list[t_course[i]]``
    (moving by ``mot_list``) from ``t_pose[i]``, coverage from ``t_origin[i]``, keyed by
    ``t_key[i]`` when noisy; ``plain``: the programs' plain bytecode (:func:`pack_programs`);
    ``end``, ``(n_tasks, 3)``: receives each task's end pose (the trial records its trail).
    Returns the output arrays ``(steps, cause, sum_abs_turn,
    sum_turn, left, right, cells)``."""
    n_tasks = len(t_prog)
    outs = (np.zeros(n_tasks, np.int64), np.zeros(n_tasks, np.int8),
            np.zeros(n_tasks, np.float64), np.zeros(n_tasks, np.float64),
            np.zeros(n_tasks, np.int64), np.zeros(n_tasks, np.int64),
            np.zeros(n_tasks, np.int64))
    if not n_tasks:
        return outs
    cop, cia, cfa, code_off, max_code = pack_programs(progs, plain)
    segs, seg_off = pack_segments(seg_list)
    max_segs = int(np.diff(seg_off).max())
    # no course has the grid's size: the trials never read it (same results)
    grid = ne.build_broadphase(segs, seg_off) if max_segs >= grid_from else _no_grid()
    dyn = pack_dyn(seg_list, mot_list, t_key, sig_s, sig_m, seed)
    args = (cop, cia, cfa, code_off, segs, seg_off, grid, np.ascontiguousarray(t_prog),
            np.ascontiguousarray(t_course), np.ascontiguousarray(t_pose),
            np.ascontiguousarray(t_origin), steps, max_code, max_segs, grid_from, reuse, cell,
            outs, dyn)
    # a few trials are not worth waking the thread pool for (same results either way)
    workers = (1 if n_tasks < SERIAL_BELOW else nb.get_num_threads()) if threads is None \
        else int(threads)
    if workers < 1:
        raise ValueError(f"threads must be at least 1, got {threads}")
    ne.run_tasks(args, workers, ne.NO_END if end is None else end)
    return outs


_NO_GRID: list = []


def _no_grid():
    """The broad phase of no course: what the task runners get when no course of a batch
    is large enough to use its grid (built once)."""
    if not _NO_GRID:
        _NO_GRID.append(ne.build_broadphase(np.zeros((0, 4), np.float64),
                                            np.zeros(1, np.int64)))
    return _NO_GRID[0]


def simulate_batch(programs: Sequence[Program | str], cases, *, pairs=None,
                   step_limit: int = STEP_LIMIT, threads: int | None = None, cell: float = CELL,
                   origin=None, brute: bool = False, grid_from: int = ne.GRID_FROM,
                   sensor_noise: float = 0.0, motor_noise: float = 0.0, seed: int = 0,
                   program_keys=None, case_keys=None) -> BatchResult:
    """Many trials in one compiled call, on ``threads`` cores (default: all).

    ``cases`` is a Course (each start is a case) or a sequence of fitness cases, each a
    Course or a ``(segments or Course, start)`` pair. Without ``pairs`` every program runs
    every case and arrays have shape ``(len(programs), n_cases)``; with ``pairs``, an
    ``(k, 2)`` array of ``(program index, case index)``, they have shape ``(k,)``.
    Results are identical whatever the thread count.

    ``cells`` counts coverage cells of side ``cell`` from ``origin`` (one corner for every
    case), by default each case's :func:`coverage_origin`. The broad phase of each distinct
    segments array is built once here and shared by all its trials; ``brute`` runs the
    engine as it was before its speed-ups instead (plain bytecode, no grid, no look reuse:
    see :func:`simulate`; same results); ``grid_from`` as in :func:`simulate`.

    A case on a Course with ``motion`` has moving or blinking segments. With noise (as in
    :func:`simulate`) the trial of program ``p`` on case ``c`` is keyed by ``(seed,
    program_keys[p], *case_keys[c])``: by default ``p`` and ``(c, 0)``; a coevolution passes
    the critter ids and ``(layout id, start index)``, so that a trial's draws do not depend
    on the batch it is played in.
    """
    if pairs is not None:
        pairs = _check_pairs(pairs)
    sig_s, sig_m = check_noise(sensor_noise, motor_noise)
    seed_w = check_seed(seed)
    progs = [as_program(p) for p in programs]
    steps = _check_step_limit(step_limit)
    cell = _check_cell(cell)
    origin = _check_origin(origin)
    flat = expand_cases(cases)
    # one packed course per distinct segments array
    seg_ids: dict[tuple[int, int], int] = {}
    seg_list: list[np.ndarray] = []
    mot_list: list[np.ndarray | None] = []
    case_course = np.empty(len(flat), dtype=np.int64)
    case_pose = np.empty((len(flat), 3), dtype=np.float64)
    case_origin = np.empty((len(flat), 2), dtype=np.float64)
    for k, (segs, start, mot) in enumerate(flat):
        key = (id(segs), id(mot))
        if key not in seg_ids:
            seg_ids[key] = len(seg_list)
            seg_list.append(segs)
            mot_list.append(mot)
        case_course[k] = seg_ids[key]
        case_pose[k] = start
        case_origin[k] = origin or coverage_origin(segs)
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
    t_key = None
    if len(t_prog) and (sig_s > 0.0 or sig_m > 0.0):
        pk = (np.arange(len(progs)) if program_keys is None
              else _key_words(program_keys, 1, "program_keys")[:, 0])
        ck = (np.c_[np.arange(len(flat)), np.zeros(len(flat), np.int64)]
              if case_keys is None else _key_words(case_keys, 2, "case_keys"))
        if len(pk) != len(progs) or len(ck) != len(flat):
            raise ValueError("program_keys and case_keys need one entry per program and "
                             "per case")
        t_key = np.c_[np.asarray(pk, np.uint64)[t_prog], np.asarray(ck, np.uint64)[t_case]]
    outs = run_tasks(progs, seg_list, mot_list, t_prog, case_course[t_case],
                     case_pose[t_case], case_origin[t_case], t_key, steps, cell,
                     _grid_from(brute, grid_from), not brute, sig_s, sig_m, seed_w, threads,
                     plain=brute)
    return BatchResult(*(o.reshape(shape) for o in outs[:6]), step_limit=steps,
                       cells=outs[6].reshape(shape))
