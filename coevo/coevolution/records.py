"""Every member's recorded encounters, ``(opponent id, score)`` in the order met, held in
two arrays by slot, so that crediting a batch of encounters and re-aggregating the credited
members is one compiled call, not a Python loop over lists (issue 9).

A member's fitness is the aggregate of its whole record. The compiled mean is NumPy's own
pairwise sum (``np.add.reduce`` of a contiguous float64 row: eight running sums over blocks
of at most 128, halved above that) divided by the length, so it gives the bits that
``aggregate_1d`` gives (tested against it); the min is the running min the loop always used
(a min of the new scores and the old minimum is the minimum). Any other aggregate is
recomputed by its registered function over the member's row.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.arrays import readonly
from coevo.pools.aggregators import CODE_MEAN, CODE_MIN
from coevo.pools.pairwise import pairwise_sum

_JIT = {"cache": True, "nogil": True}

#: What :meth:`Records.credit` computes in the compiled call: an aggregator rule's ``code``
#: (``CODE_MEAN``, ``CODE_MIN``), or OTHER (nothing: the caller recomputes).
MEAN, MIN, OTHER = CODE_MEAN, CODE_MIN, -1


@nb.njit(**_JIT)
def _row_sum(row: np.ndarray, n: int) -> float:
    return pairwise_sum(row, 0, n)


@nb.njit(**_JIT)
def mean_rows(scores: np.ndarray) -> np.ndarray:
    """Per row of a C-contiguous ``(n, k)`` float64 array (``k >= 1``), what
    ``aggregate_1d(agg_mean, row)`` gives."""
    n, k = scores.shape
    out = np.empty(n, np.float64)
    for i in range(n):
        out[i] = _row_sum(scores[i], k) / k
    return out


@nb.njit(**_JIT)
def _credit(opp, val, count, slots, opponents, scores, fitness, mode, touched, new):
    """Append ``(opponents[j], scores[j])`` to the record of ``slots[j]`` (skipping -1),
    in order; return how many distinct slots were credited, listed in ``touched`` in first
    credited order, with their new fitness in ``new`` (MEAN, MIN; OTHER: not computed)."""
    m = 0
    at = np.full(count.shape[0], -1, np.int64)
    for j in range(slots.shape[0]):
        s = slots[j]
        if s < 0:
            continue
        c = count[s]
        opp[s, c] = opponents[j]
        val[s, c] = scores[j]
        count[s] = c + 1
        t = at[s]
        if t < 0:
            t = at[s] = m
            touched[m] = s
            new[m] = fitness[s]
            m += 1
        if mode == MIN and scores[j] < new[t]:
            new[t] = scores[j]
    if mode == MEAN:
        for t in range(m):
            s = touched[t]
            new[t] = _row_sum(val[s], count[s]) / count[s]
    return m


class Records:
    """The records of a pool's slots: ``opponents[slot, :n[slot]]`` and
    ``scores[slot, :n[slot]]``, each row growing as the member is met."""

    def __init__(self, width: int = 16):
        self.opponents = np.zeros((16, width), np.int64)
        self.scores = np.zeros((16, width), np.float64)
        self._n = np.zeros(16, np.int64)
        self.size = 0

    def __len__(self) -> int:
        return self.size

    @property
    def n(self) -> np.ndarray:
        """Each slot's record length."""
        return self._n[:self.size]

    def _fit(self, rows: int, width: int) -> None:
        """Room for ``rows`` slots of ``width`` scores each (doubling, so growth is rare)."""
        h, w = self.scores.shape
        if rows <= h and width <= w:
            return
        h2, w2 = h, w
        while h2 < rows:
            h2 *= 2
        while w2 < width:
            w2 *= 2
        opp = np.zeros((h2, w2), np.int64)
        val = np.zeros((h2, w2), np.float64)
        opp[:h, :w] = self.opponents
        val[:h, :w] = self.scores
        n = np.zeros(h2, np.int64)
        n[:h] = self._n
        self.opponents, self.scores, self._n = opp, val, n

    def append(self, record: list[tuple[int, float]]) -> None:
        """A new slot after the last, holding ``record``."""
        self._fit(self.size + 1, len(record))
        self.size += 1
        self.set(self.size - 1, record)

    def set(self, slot: int, record) -> None:
        """Slot ``slot`` now holds ``record`` alone (a newborn's first encounters): a list
        of ``(opponent id, score)`` pairs, or a tuple ``(opponent ids, scores)`` of two
        equal-length arrays."""
        if isinstance(record, tuple):
            opponents, scores = record
            k = len(scores)
        else:
            k = len(record)
            opponents, scores = [o for o, _ in record], [v for _, v in record]
        self._fit(self.size, k)
        if k:
            self.opponents[slot, :k] = opponents
            self.scores[slot, :k] = scores
        self._n[slot] = k

    def set_rows(self, slots: np.ndarray, opponents: np.ndarray, scores: np.ndarray) -> None:
        """:meth:`set` of ``(opponents[i], scores[i])`` in ``slots[i]`` for each ``i`` in
        order (``(n, k)`` arrays): a slot given twice holds its last row."""
        slots = np.asarray(slots, dtype=np.int64)
        k = scores.shape[1]
        self._fit(self.size, k)
        uniq, where = np.unique(slots[::-1], return_index=True)
        last = len(slots) - 1 - where
        if k:
            self.opponents[uniq, :k] = opponents[last]
            self.scores[uniq, :k] = scores[last]
        self._n[uniq] = k

    def record(self, slot: int) -> list[tuple[int, float]]:
        k = int(self._n[slot])
        return list(zip(self.opponents[slot, :k].tolist(), self.scores[slot, :k].tolist(),
                        strict=True))

    def flat(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Copies of every slot's record length, and of the opponents and scores of all
        records one after another (slot by slot, each in the order met)."""
        n = self.n.copy()
        mask = np.arange(self.scores.shape[1]) < n[:, None]
        return n, self.opponents[:self.size][mask], self.scores[:self.size][mask]

    def row(self, slot: int) -> np.ndarray:
        """The slot's scores, a contiguous read-only view (until the next change)."""
        view = self.scores[slot, :int(self._n[slot])]
        view.flags.writeable = False
        return view

    def credit(self, slots: np.ndarray, opponents: np.ndarray, scores: np.ndarray,
               fitness: np.ndarray, mode: int) -> tuple[np.ndarray, np.ndarray]:
        """Append the encounters (``slots[j]`` -1: the member has left, nothing is kept) and
        return the credited slots, first credited first, with their new fitness (for
        ``OTHER``, their old one: the caller recomputes)."""
        slots = np.ascontiguousarray(slots, dtype=np.int64)
        live = slots[slots >= 0]
        if len(live):
            need = np.bincount(live, minlength=self.size) + self.n
            self._fit(self.size, int(need.max()))
        touched = np.empty(len(slots), np.int64)
        new = np.empty(len(slots), np.float64)
        # read-only, as the pool's own view: the kernel's one signature
        fitness = readonly(np.ascontiguousarray(fitness, dtype=np.float64))
        m = _credit(self.opponents, self.scores, self._n, slots,
                    np.ascontiguousarray(opponents, dtype=np.int64),
                    np.ascontiguousarray(scores, dtype=np.float64),
                    fitness, mode, touched, new)
        return touched[:m], new[:m]


_I = nb.types.Array(nb.types.int64, 1, "C")
_F = nb.types.Array(nb.types.float64, 1, "C")
#: the argument types a coevolution calls ``_credit`` with (compiled ahead at a cold start:
#: coevo.ahead; tested against a run's)
SIGNATURES = {
    "mean_rows": (nb.types.Array(nb.types.float64, 2, "C"),),
    "_credit": (nb.types.Array(nb.types.int64, 2, "C"), nb.types.Array(nb.types.float64, 2, "C"),
                _I, _I, _I, _F, nb.types.Array(nb.types.float64, 1, "C", readonly=True),
                nb.types.int64, _I, _F),
}
