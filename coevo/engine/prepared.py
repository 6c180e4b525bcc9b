"""Fitness cases packed once for many engine calls: the single-pool GP's fast path.

:func:`coevo.engine.batch.simulate_batch` checks and packs its cases on every call, which
costs more than the trial itself when a steady-state run evaluates one offspring at a time
(40000 calls in bilat-pool-1). :class:`PreparedCases` does that work once and then calls
the same compiled task runners with the same arguments, so the results are those of
``simulate_batch`` bit for bit (tested); :func:`trial_scores` is
:func:`coevo.engine.trial.paper_scores`, the one definition of the paper's score.

Coupling: this module calls ``numba_engine.run_tasks`` with ``simulate_batch``'s
argument list; a change there must be made here too (the
equivalence test fails otherwise).
"""

from __future__ import annotations

from collections.abc import Sequence

import numba as nb
import numpy as np

from coevo.engine import numba_engine as ne
from coevo.engine.batch import (
    SERIAL_BELOW,
    BatchResult,
    check_noise,
    check_seed,
    coverage_origin,
    expand_cases,
    pack_dyn,
    pack_programs,
    pack_segments,
)
from coevo.engine.trial import CELL, paper_scores
from coevo.lang.program import Program

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}


#: the paper's score of each trial, into ``out`` (the one definition, in coevo.engine.trial)
trial_scores = paper_scores


class PreparedCases:
    """``cases`` (as :func:`simulate_batch` takes them) checked and packed once; then
    :meth:`run` evaluates programs on every case."""

    def __init__(self, cases, step_limit: int, cell: float = CELL, *,
                 sensor_noise: float = 0.0, motor_noise: float = 0.0, seed: int = 0):
        flat = expand_cases(cases)
        seg_ids: dict[tuple[int, int], int] = {}
        seg_list: list[np.ndarray] = []
        mot_list: list[np.ndarray | None] = []
        self.noise = check_noise(sensor_noise, motor_noise)
        self.seed = check_seed(seed)
        self.n_cases = len(flat)
        course = np.empty(self.n_cases, dtype=np.int64)
        pose = np.empty((self.n_cases, 3), dtype=np.float64)
        origin = np.empty((self.n_cases, 2), dtype=np.float64)
        for k, (segs, start, mot) in enumerate(flat):
            if (id(segs), id(mot)) not in seg_ids:
                seg_ids[id(segs), id(mot)] = len(seg_list)
                seg_list.append(segs)
                mot_list.append(mot)
            course[k] = seg_ids[id(segs), id(mot)]
            pose[k] = start
            origin[k] = coverage_origin(segs)
        self.segs, self.seg_off = pack_segments(seg_list)
        self.grid = ne.build_broadphase(self.segs, self.seg_off)
        self.max_segs = int(np.diff(self.seg_off).max()) if len(seg_list) else 0
        self.course, self.pose, self.origin = course, pose, origin
        self.noisy = self.noise[0] > 0.0 or self.noise[1] > 0.0
        self._seg_list, self._mot_list = seg_list, mot_list
        self.dyn = pack_dyn(seg_list, mot_list, None, *self.noise, self.seed)
        self.step_limit, self.cell = int(step_limit), float(cell)
        self._tasks: dict[int, tuple[np.ndarray, ...]] = {}

    def _task_arrays(self, n_programs: int) -> tuple[np.ndarray, ...]:
        t = self._tasks.get(n_programs)
        if t is None:
            t_prog = np.repeat(np.arange(n_programs, dtype=np.int64), self.n_cases)
            t_case = np.tile(np.arange(self.n_cases, dtype=np.int64), n_programs)
            t = self._tasks[n_programs] = (t_prog, np.ascontiguousarray(self.course[t_case]),
                                           np.ascontiguousarray(self.pose[t_case]),
                                           np.ascontiguousarray(self.origin[t_case]))
        return t

    def tasks(self, n: int, cases=None) -> tuple:
        """The task arrays of ``n`` programs: ``(t_prog, t_course, t_pose, t_origin,
        t_case, width)``, every program on every case (``t_case`` None, ``width`` the
        case count), or program ``p`` on the cases of row ``p`` of ``cases`` ``(n, k)``."""
        if cases is None:
            return (*self._task_arrays(n), None, self.n_cases)
        t_case = np.ascontiguousarray(cases, dtype=np.int64)
        if t_case.ndim != 2 or t_case.shape[0] != n:
            raise ValueError(f"cases must be ({n}, k) case indices, got {t_case.shape}")
        if t_case.size and not (t_case.min() >= 0 and t_case.max() < self.n_cases):
            raise ValueError(f"case indices must lie in [0, {self.n_cases})")
        width = t_case.shape[1]
        t_case = t_case.ravel()
        return (np.repeat(np.arange(n, dtype=np.int64), width),
                np.ascontiguousarray(self.course[t_case]),
                np.ascontiguousarray(self.pose[t_case]),
                np.ascontiguousarray(self.origin[t_case]), t_case, width)

    def run(self, programs: Sequence[Program], ids=None, cases=None
            ) -> tuple[BatchResult, np.ndarray]:
        """The :class:`BatchResult` that ``simulate_batch(programs, cases, step_limit=...,
        cell=..., program_keys=ids)`` gives, shape ``(len(programs), n_cases)``, and its
        paper scores. With noise, ``ids`` (default ``0 .. n - 1``) are the individuals'
        identities: the trial of ``ids[p]`` on case ``c`` is keyed ``(ids[p], c, 0)``.

        ``cases``, an ``(n, k)`` array of case indices, runs program ``p`` on the cases of
        its row only (shape ``(n, k)``): each newborn on the cases drawn for it."""
        n = len(programs)
        # packed (writable copies) even for one program: the task runner is compiled for
        # the packed arrays' types, and read-only ones would compile it again
        cop, cia, cfa, code_off, max_code = pack_programs(programs)
        t_prog, t_course, t_pose, t_origin, t_case, width = self.tasks(n, cases)
        n_tasks = t_prog.shape[0]
        outs = (np.zeros(n_tasks, np.int64), np.zeros(n_tasks, np.int8),
                np.zeros(n_tasks, np.float64), np.zeros(n_tasks, np.float64),
                np.zeros(n_tasks, np.int64), np.zeros(n_tasks, np.int64),
                np.zeros(n_tasks, np.int64))
        dyn = self.dyn
        if self.noisy:
            pid = np.arange(n) if ids is None else np.asarray(ids, dtype=np.int64)
            t_key = np.zeros((n_tasks, 3), np.uint64)
            t_key[:, 0] = pid.astype(np.uint64)[t_prog]
            t_key[:, 1] = (np.tile(np.arange(self.n_cases, dtype=np.uint64), n)
                           if t_case is None else t_case.astype(np.uint64))
            dyn = (*dyn[:2], t_key, *dyn[3:])
        args = (cop, cia, cfa, code_off, self.segs, self.seg_off, self.grid, t_prog, t_course,
                t_pose, t_origin, self.step_limit, max_code, self.max_segs, ne.GRID_FROM, True,
                self.cell, outs, dyn)
        ne.run_tasks(args, 1 if n_tasks < SERIAL_BELOW else nb.get_num_threads())
        score = trial_scores(outs[0], self.step_limit, outs[2], outs[3],
                             np.empty(n_tasks, np.float64))
        shape = (n, width)
        res = BatchResult(*(o.reshape(shape) for o in outs[:6]), step_limit=self.step_limit,
                          cells=outs[6].reshape(shape))
        return res, score.reshape(shape)
