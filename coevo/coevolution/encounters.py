"""Encounters, Hillis-style: one critter runs one layout from one start, and the trial is
scored once, here, for both sides."""

from __future__ import annotations

import numpy as np

from coevo.engine.batch import simulate_batch
from coevo.engine.scores import score_of
from coevo.engine.trial import CAUSES
from coevo.lang.program import Program
from coevo.layouts.genome import Layout

#: The roles of an encounter, in the column order of every score array: the host (a
#: critter, which runs) and the parasite (a layout, which is run on).
ROLES: tuple[str, str] = ("critter", "layout")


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
    ``arena`` gives the walls added to every layout.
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
        self._walled: dict[int, np.ndarray] = {}

    def _segments(self, ident: int, layout: Layout):
        """The layout's walled segments, or a Course of them when some segment moves."""
        segs = self._walled.get(ident)
        if segs is None:
            segs = self._walled[ident] = layout.walled_world(self.arena)
        return segs

    def _starts_of(self, layout: Layout) -> np.ndarray:
        return self.starts if layout.starts is None else layout.starts

    def play(self, members: list[list[tuple[int, object]]], pairs: np.ndarray, epoch: int,
             initiator: str) -> tuple[np.ndarray, np.ndarray, list[dict], int]:
        """Run every pair; ``members[r]`` lists ``(id, genome)`` of role ``r`` and
        ``pairs[t, r]`` indexes it. Returns ``scores`` ``(n, 2)`` (column ``r``: what role
        ``r`` scored), whether each critter survived, one encounters-table row per pair,
        and the critter-steps done."""
        programs: list[tuple[int, Program]] = members[0]
        layouts: list[tuple[int, Layout]] = members[1]
        starts = self.rng.integers(self.n_starts, size=len(pairs))
        cases = []
        case_of: dict[tuple[int, int], int] = {}
        task = np.empty((len(pairs), 2), dtype=np.int64)
        case_keys = []
        for t, ((ci, li), si) in enumerate(zip(pairs.tolist(), starts, strict=True)):
            key = (li, int(si))
            if key not in case_of:
                lid, lay = layouts[li]
                case_of[key] = len(cases)
                cases.append((self._segments(lid, lay), tuple(self._starts_of(lay)[si])))
                case_keys.append((lid, int(si)))
            task[t] = (ci, case_of[key])
        noise = {}
        if self.noise is not None and self.noise.on:
            # a trial's draws: (seed, critter id, layout id, start index), whatever the batch
            noise = {"sensor_noise": self.noise.sensor, "motor_noise": self.noise.motor,
                     "seed": self.seed, "program_keys": [i for i, _ in programs],
                     "case_keys": case_keys}
        res = simulate_batch([p for _, p in programs], cases, pairs=task,
                             step_limit=self.step_limit, cell=self.cell, **noise)
        critter = score_of(self.score, res, self.cell)
        scores = np.column_stack([critter, layout_score(critter, self.virulence)])
        rows = []
        for t, (ci, li) in enumerate(pairs.tolist()):
            st = self._starts_of(layouts[li][1])[starts[t]]
            rows.append({
                "encounter": self.count, "epoch": epoch, "initiator": initiator,
                "critter_id": programs[ci][0], "layout_id": layouts[li][0],
                "start_x": float(st[0]), "start_y": float(st[1]), "start_heading": float(st[2]),
                "steps": int(res.steps[t]), "cause": CAUSES[res.cause[t]],
                "cells": int(res.cells[t]),
                "score": float(scores[t, 0]), "layout_score": float(scores[t, 1])})
            self.count += 1
        return scores, res.steps == self.step_limit, rows, res.critter_steps

    def forget(self) -> None:
        """Drop the cached walled segments (after a checkpoint is loaded)."""
        self._walled.clear()
