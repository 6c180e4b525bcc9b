"""Encounters, Hillis-style: one critter runs one layout from one start, and the trial is
scored once, here, for both sides."""

from __future__ import annotations

import numpy as np

from coevo.engine import numba_engine as ne
from coevo.engine.batch import BatchResult, check_noise, check_seed, coverage_origin, run_tasks
from coevo.engine.described import descriptors
from coevo.engine.scores import SCORES, score_of, score_pairs
from coevo.engine.trial import CAUSES
from coevo.lang.program import Program
from coevo.layouts.genome import Layout
from coevo.world.course import Course, check_segments

_CAUSE_NAMES = np.asarray(CAUSES, dtype=object)

#: The roles of an encounter, in the column order of every score array: the host (a
#: critter, which runs) and the parasite (a layout, which is run on). A species says which
#: it plays (its ``role``); a pool of the driver plays its species' role.
ROLES: tuple[str, str] = ("host", "parasite")


def layout_score(critter_score, virulence: float):
    """What a layout gains from an encounter: ``1 - s``, or with reduced virulence
    ``lambda < 1`` Cartlidge and Bullock's ``2x/lambda - x**2/lambda**2`` of ``x = 1 - s``,
    which peaks at ``x = lambda`` so that a total rout of the critter pays less."""
    x = 1.0 - critter_score
    if virulence >= 1.0:
        return x
    return 2.0 * x / virulence - (x * x) / (virulence * virulence)


class Encounters:
    """Plays batches of encounters on the run's starts and keeps the encounter count.

    ``starts`` are the poses a layout is run from (one drawn per encounter from ``rng``),
    unless the layout has poses of its own (``random_starts``: then ``n_starts`` of them);
    ``arena`` gives the walls added to every layout. With ``pool_columns`` (a run of more
    than one pool per role) every row also names its two pools (``critter_pool``,
    ``layout_pool``: see :data:`~coevo.runs.schema.ENCOUNTERS_OF_POOLS`).
    """

    def __init__(self, starts, arena, step_limit: int, virulence: float,
                 rng: np.random.Generator, n_starts: int = 0, score: str = "paper",
                 cell: float = 1.0, noise=None, seed: int = 0):
        self.score, self.cell = score, cell
        self.noise, self.seed = noise, seed
        self.starts = np.asarray(starts, dtype=np.float64).reshape(-1, 3)
        self.n_starts = n_starts or len(self.starts)
        self.arena = tuple(arena)
        self.step_limit, self.virulence, self.rng = step_limit, virulence, rng
        self.count = 0
        self.pool_columns = False
        #: each pair's behaviour descriptor ``(n, D)`` after a :meth:`play` with
        #: ``describe`` (:data:`~coevo.engine.described.DESCRIPTORS`), None otherwise
        self.descriptors: np.ndarray | None = None
        #: by parasite pool, by layout id
        self._walled: dict[str, dict[int, tuple[np.ndarray, object, tuple]]] = {}

    def _course(self, ident: int, layout: Layout,
                cache: dict | None = None) -> tuple[np.ndarray, object, tuple]:
        """The layout's walled segments, their motion (None if static) and the coverage
        grid's corner, cached by the layout's id (in ``cache``: its pool's)."""
        if cache is None:
            cache = self._walled.setdefault("", {})
        c = cache.get(ident)
        if c is None:
            world = layout.walled_world(self.arena)
            if isinstance(world, Course):
                segs, mot = world.segments, world.motion
            else:
                segs, mot = check_segments(world, f"layout {ident}"), None
            c = cache[ident] = (segs, mot, coverage_origin(segs))
        return c

    def _starts_of(self, layout: Layout) -> np.ndarray:
        return self.starts if layout.starts is None else layout.starts

    def play(self, members: list[list[tuple[int, object]]], pairs: np.ndarray, epoch: int,
             initiator: str, parasite_pool: str = "", host_pool: str = "",
             describe: bool = False
             ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray], int]:
        """Run every pair; ``members[r]`` lists ``(id, genome)`` of role ``r``
        (:data:`ROLES`: the host's programs, then the parasite's layouts) and
        ``pairs[t, r]`` indexes it. Returns ``scores`` ``(n, 2)`` (column ``r``: what role
        ``r`` scored), whether each critter survived, the encounters-table rows as columns
        (one entry per pair), and the critter-steps done. ``parasite_pool`` names the
        layouts' pool (their ids are its ids) and ``host_pool`` the programs'.

        Every layout of ``members[1]`` is one packed course (what ``simulate_batch`` would
        pack for the pairs' cases; the trials are those of ``simulate_batch``, bit for bit,
        through the same task runners). With ``describe`` the task runner also records
        each trial's end pose (the same trials, bit for bit) and :attr:`descriptors` holds
        each pair's behaviour descriptor (what a novelty or MAP-Elites critter pool reads:
        docs/diversity.md)."""
        programs: list[tuple[int, Program]] = members[0]
        layouts: list[tuple[int, Layout]] = members[1]
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        n = len(pairs)
        starts = self.rng.integers(self.n_starts, size=n)
        ci, li = pairs[:, 0], pairs[:, 1]
        pid = np.fromiter((i for i, _ in programs), np.int64, len(programs))
        lid = np.fromiter((i for i, _ in layouts), np.int64, len(layouts))
        walled = self._walled.setdefault(parasite_pool, {})
        courses = [walled.get(ident) or self._course(ident, lay, walled)
                   for ident, lay in layouts]
        seg_list = [c[0] for c in courses]
        mot_list = [c[1] for c in courses]
        origin = np.array([c[2] for c in courses], dtype=np.float64).reshape(-1, 2)
        own = any(lay.starts is not None for _, lay in layouts)
        if own:
            pose = np.array([self._starts_of(layouts[j][1])[s]
                             for j, s in zip(li.tolist(), starts.tolist(), strict=True)],
                            dtype=np.float64).reshape(-1, 3)
        else:
            pose = self.starts[starts]
        sig_s = sig_m = 0.0
        t_key = None
        if self.noise is not None and self.noise.on:
            # a trial's draws: (seed, critter id, layout id, start index), whatever the batch
            sig_s, sig_m = check_noise(self.noise.sensor, self.noise.motor)
            t_key = np.c_[pid[ci].astype(np.uint64), lid[li].astype(np.uint64),
                          starts.astype(np.int64).astype(np.uint64)]
        task = ([p for _, p in programs], seg_list, mot_list, ci, li, pose, origin[li], t_key,
                self.step_limit, self.cell, ne.GRID_FROM, True, sig_s, sig_m,
                check_seed(self.seed))
        self.descriptors = None
        if describe:
            end = np.zeros((len(ci), 3), np.float64)  # each trial's end pose
            outs = run_tasks(*task, None, end=end)
            self.descriptors = descriptors(outs[0], outs[6], outs[2], outs[3], outs[4],
                                           outs[5], pose, end, self.step_limit, self.cell)
        else:
            outs = run_tasks(*task, None)
        res = BatchResult(*outs[:6], step_limit=self.step_limit, cells=outs[6])
        if SCORES[self.score].code is not None:  # the same bits, one compiled call
            scores = score_pairs(self.score, res, self.cell, self.virulence)
        else:
            critter = np.asarray(score_of(self.score, res, self.cell), dtype=np.float64)
            scores = np.column_stack([critter, layout_score(critter, self.virulence)])
        rows = {
            "encounter": np.arange(self.count, self.count + n, dtype=np.int64),
            "epoch": np.full(n, epoch, dtype=np.int64),
            "initiator": np.full(n, initiator, dtype=object),
            "critter_id": pid[ci], "layout_id": lid[li],
            "start_x": pose[:, 0].copy(), "start_y": pose[:, 1].copy(),
            "start_heading": pose[:, 2].copy(),
            "steps": res.steps, "cause": _CAUSE_NAMES[res.cause],
            "cells": res.cells, "score": scores[:, 0].copy(),
            "layout_score": scores[:, 1].copy()}
        if self.pool_columns:
            rows["critter_pool"] = np.full(n, host_pool, dtype=object)
            rows["layout_pool"] = np.full(n, parasite_pool, dtype=object)
        self.count += n
        return scores, res.steps == self.step_limit, rows, res.critter_steps

    def forget(self) -> None:
        """Drop the cached walled segments (after a checkpoint is loaded)."""
        self._walled.clear()


class ColumnRows:
    """Table rows kept as chunks of columns: :meth:`extend` takes a dict of equal-length
    columns (what :meth:`Encounters.play` returns); iterating gives each row as a dict of
    Python scalars (as a list of row dicts would); :meth:`columns` gives the whole columns
    for a table writer."""

    def __init__(self) -> None:
        self._chunks: list[dict[str, np.ndarray]] = []
        self._n = 0

    def extend(self, cols: dict[str, np.ndarray]) -> None:
        n = len(next(iter(cols.values()))) if cols else 0
        if n:
            self._chunks.append(cols)
            self._n += n

    def __len__(self) -> int:
        return self._n

    def __iter__(self):
        for chunk in self._chunks:
            lists = {k: v.tolist() for k, v in chunk.items()}
            keys = list(lists)
            for i in range(len(lists[keys[0]])):
                yield {k: lists[k][i] for k in keys}

    def columns(self) -> dict[str, np.ndarray] | list:
        """The rows as ``{column: array}``; ``[]`` (no rows) when there are none."""
        if not self._chunks:
            return []
        return {k: np.concatenate([c[k] for c in self._chunks]) for k in self._chunks[0]}
