"""Trials that also say what a critter did: behaviour descriptors for novelty search and
MAP-Elites (docs/diversity.md).

:mod:`coevo.engine.numba_engine`'s task runner gives one more output when asked, the end
pose (the pose after the last survived step, the start if none): each worker keeps a trail
of ``step_limit + 1`` poses and runs the trial with ``record=True`` (recording changes no
result). :class:`DescribedCases` is :class:`PreparedCases` with that
runner; :func:`descriptors` turns one trial's outcome into a compact vector, and
:func:`reference_descriptors` does the same from a :class:`~coevo.engine.trial.Trial` (the
reference engine's, for the tests).

The vector (:data:`DESCRIPTORS`), each entry in ``[0, 1]`` or ``[-1, 1]`` on any course:
survived share of the step limit, coverage (the ``coverage`` score), turn balance
``sum_turn / sum_abs_turn`` (0 for a critter that never turned), the shares of left and of
right steps among the survived ones, the end point relative to the start in the start's own
frame (forward, leftward) over the trial's reach (``step_limit * 0.5``), and the net change
of heading as its cosine and sine. Course coordinates never enter it, so behaviours on
different courses (cases drawn per newborn) are comparable.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.engine import numba_engine as ne
from coevo.engine.batch import SERIAL_BELOW, BatchResult, pack_programs
from coevo.engine.prepared import PreparedCases, trial_scores
from coevo.engine.trial import STEP_LENGTH, Trial

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}


#: names of the descriptor vector's entries, in order
DESCRIPTORS: tuple[str, ...] = ("survival", "coverage", "balance", "left", "right",
                                "forward", "sideways", "heading_cos", "heading_sin")
#: each descriptor's range
DESCRIPTOR_RANGES: dict[str, tuple[float, float]] = {
    "survival": (0.0, 1.0), "coverage": (0.0, 1.0), "balance": (-1.0, 1.0),
    "left": (0.0, 1.0), "right": (0.0, 1.0), "forward": (-1.0, 1.0),
    "sideways": (-1.0, 1.0), "heading_cos": (-1.0, 1.0), "heading_sin": (-1.0, 1.0)}


def descriptors(steps, cells, sum_abs_turn, sum_turn, left, right, start, end,
                step_limit: int, cell: float) -> np.ndarray:
    """The descriptor vectors (last axis: :data:`DESCRIPTORS`) of trials given as arrays
    of one shape (``start``, ``end``: that shape plus 3, the poses ``x, y, heading``)."""
    steps = np.asarray(steps, dtype=np.float64)
    lived = np.maximum(steps, 1.0)
    reach = step_limit * STEP_LENGTH
    sabs = np.asarray(sum_abs_turn, dtype=np.float64)
    ssig = np.asarray(sum_turn, dtype=np.float64)
    balance = np.divide(ssig, sabs, out=np.zeros_like(ssig), where=sabs > 0.0)
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    fx, fy = _unit(start[..., 2])  # the start's heading, and its left normal (-fy, fx)
    dx = end[..., 0] - start[..., 0]
    dy = end[..., 1] - start[..., 1]
    hx, hy = _unit(end[..., 2] - start[..., 2])
    out = np.stack([steps / step_limit,
                    np.minimum(1.0, (np.asarray(cells, dtype=np.float64) - 1.0)
                               / (reach / cell)),
                    balance, np.asarray(left) / lived, np.asarray(right) / lived,
                    (dx * fx + dy * fy) / reach, (dy * fx - dx * fy) / reach, hx, hy],
                   axis=-1)
    return out


@nb.njit(**_JIT)
def _heading_vectors(h, out):
    for i in range(h.shape[0]):
        dx, dy = ne.heading_vector(h[i])
        out[i, 0] = dx
        out[i, 1] = dy
    return out


def _unit(h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The shared heading vector (:func:`coevo.world.geometry.heading_vector`) of each
    heading (revolutions), as two arrays."""
    h = np.asarray(h, dtype=np.float64)
    flat = _heading_vectors(np.ascontiguousarray(h.ravel()), np.empty((h.size, 2)))
    return flat[:, 0].reshape(h.shape), flat[:, 1].reshape(h.shape)


def reference_descriptors(trial: Trial, start, cell: float) -> np.ndarray:
    """:func:`descriptors` of one :class:`Trial` (its trail's last pose is the end pose)."""
    return descriptors(trial.steps, trial.cells, trial.sum_abs_turn, trial.sum_turn,
                       trial.left, trial.right, np.asarray(start, dtype=np.float64),
                       trial.trail[-1], trial.step_limit, cell)


class DescribedCases(PreparedCases):
    """:class:`PreparedCases` whose :meth:`run_described` also gives every trial's end pose
    and descriptor vector (:meth:`run` is unchanged)."""

    def run_described(self, programs, ids=None, cases=None
                      ) -> tuple[BatchResult, np.ndarray, np.ndarray, np.ndarray]:
        """``(result, paper scores, end poses, descriptors)``: what :meth:`run` gives, the
        end pose of each trial ``(n, k, 3)`` and its descriptors ``(n, k, D)``."""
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
        end = np.zeros((n_tasks, 3), np.float64)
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
        ne.run_tasks(args, 1 if n_tasks < SERIAL_BELOW else nb.get_num_threads(), end)
        score = trial_scores(outs[0], self.step_limit, outs[2], outs[3],
                             np.empty(n_tasks, np.float64))
        shape = (n, width)
        res = BatchResult(*(o.reshape(shape) for o in outs[:6]), step_limit=self.step_limit,
                          cells=outs[6].reshape(shape))
        desc = descriptors(outs[0], outs[6], outs[2], outs[3], outs[4], outs[5], t_pose, end,
                           self.step_limit, self.cell)
        return (res, score.reshape(shape), end.reshape((*shape, 3)),
                desc.reshape((*shape, len(DESCRIPTORS))))
