"""Compiled static-layout variation and canonical keys, drawing exactly what the NumPy code
drew (``tests/layout_ops_ref.py``, a frozen copy, is the definition they are tested against).

One :func:`vary_static` call replaces a dozen NumPy calls on arrays of a few rows; each
operation is written as NumPy evaluated it, so the offspring's float64 bits and the
generator's state after the call are the old ones:

* draws go through Numba's ``Generator`` methods (``random``, ``uniform``, ``normal``,
  ``integers(0, n)``), which advance the same bit generator as NumPy's, by the same
  formulas (``low + (high - low) * u``, ``loc + scale * z``), in the old order; the
  kernels take the generator as its bit generator's pointers (:func:`pointers`, read once
  per generator) and rebuild Numba's ``Generator`` from them (:func:`_generator`), as
  Numba's own unboxing of a Generator argument costs more than the whole offspring;
* ``math.cos``/``math.sin`` are the C library's, as in CPython; no fastmath, so LLVM
  neither fuses a multiply and an add nor reorders a sum;
* ``np.clip`` is ``lo if x < lo else x``, then ``hi if hi < x else x`` (NumPy's rule,
  down to the sign of a zero);
* the crossover's side test ``mid @ n <= c`` went through BLAS (a dot product that may
  fuse a multiply-add, by CPU): it is decided here only when the midpoint is farther from
  the line than any evaluation order of the two two-term dot products could move it
  (:data:`MARGIN`); otherwise :func:`vary_static` stops after the crossover's draws and the
  caller splits the parents with NumPy itself (:data:`CROSSOVER_IN_NUMPY`).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from coevo.fastrng import below
from coevo.fastrng import generator as _generator

_JIT = {"cache": True, "nogil": True}

#: statuses of :func:`vary_static` and :func:`mutate`
DONE, CROSSOVER_IN_NUMPY, NO_SEGMENT, NOT_FINITE = 0, 1, 2, 3

#: draws of :func:`random_segment` before it gives up (the old ``_SEGMENT_TRIES``)
SEGMENT_TRIES = 1000

#: relative margin of the compiled side test: a two-term dot product evaluated in any order,
#: fused or not, is within 2u(1 + 2u) of its exact value (u = 2**-53) times the sum of the
#: terms' magnitudes; two of them (row and threshold) against the same bound for the plain
#: evaluation here is 4u: 2**-50 (8u) leaves a factor of two for the margin's own rounding
MARGIN = 2.0 ** -50

# the parameter vector (:func:`params` in coevo.layouts.operators): indices
P_CROSS, P_END, P_SEG, P_ROT, P_ADD, P_DEL = 0, 1, 2, 3, 4, 5
SIGMA_MOVE, SIGMA_ROT, X0, Y0, X1, Y1, MIN_LEN, MAX_LEN = 6, 7, 8, 9, 10, 11, 12, 13
N_PARAMS = 14


@nb.njit(**_JIT)
def _uniform(rng, low, high):
    """``rng.uniform(low, high)`` with NumPy's refusals (same messages, before any draw)."""
    r = high - low
    if not math.isfinite(r):
        raise OverflowError("high - low range exceeds valid bounds")
    if r < 0:
        raise ValueError("high - low < 0")
    return rng.uniform(low, high)


@nb.njit(**_JIT)
def _clip(x, lo, hi):
    """NumPy's ``clip`` of one float64 (the sign of a zero included)."""
    if x < lo:
        x = lo
    if hi < x:
        x = hi
    return x


@nb.njit(**_JIT)
def random_segment(ptrs, p, out):
    """The old ``random_segment`` into ``out[0:4]`` (``ptrs``: :func:`pointers`); False
    after SEGMENT_TRIES misfits."""
    return _random_segment(_generator(ptrs), p, out)


@nb.njit(**_JIT)
def _random_segment(rng, p, out):
    x0, y0, x1, y1 = p[X0], p[Y0], p[X1], p[Y1]
    for _ in range(SEGMENT_TRIES):
        length = _uniform(rng, p[MIN_LEN], p[MAX_LEN])
        theta = _uniform(rng, 0.0, math.pi)
        hx = 0.5 * length * math.cos(theta)
        hy = 0.5 * length * math.sin(theta)
        ax, ay = abs(hx), abs(hy)
        if x1 - x0 < 2.0 * ax or y1 - y0 < 2.0 * ay:
            continue
        mx = _uniform(rng, x0 + ax, x1 - ax)
        my = _uniform(rng, y0 + ay, y1 - ay)
        out[0] = _clip(mx - hx, x0, x1)
        out[1] = _clip(my - hy, y0, y1)
        out[2] = _clip(mx + hx, x0, x1)
        out[3] = _clip(my + hy, y0, y1)
        return True
    return False


@nb.njit(**_JIT)
def random_segments(ptrs, p, k):
    """``k`` segments of :func:`random_segment` in a ``(k, 4)`` array, and whether all fit."""
    rng = _generator(ptrs)
    out = np.empty((k, 4), np.float64)
    for i in range(k):
        if not _random_segment(rng, p, out[i]):
            return out, False
    return out, True


@nb.njit(**_JIT)
def _sides(segs, nx, ny, c, c_size, margin, want):
    """Which rows have their midpoint's side (``mid @ n <= c``) equal to ``want``, and
    whether every row was farther from the line than the margin (else NumPy must decide:
    its BLAS dot product may round differently). ``c_size`` is the threshold's term sum."""
    keep = np.empty(segs.shape[0], np.bool_)
    for r in range(segs.shape[0]):
        mx = 0.5 * (segs[r, 0] + segs[r, 2])
        my = 0.5 * (segs[r, 1] + segs[r, 3])
        tx = mx * nx
        ty = my * ny
        diff = (tx + ty) - c
        if not abs(diff) > margin * (abs(tx) + abs(ty) + c_size) + 1e-300:
            return keep, False
        keep[r] = (diff < 0.0) == want
    return keep, True


@nb.njit(**_JIT)
def _crossover(rng, mother, father, p, margin):
    """The old ``_crossover``: its draws (returned) and, when every midpoint is clear of
    the line by the margin, the offspring's rows (``ok``); else NumPy must split."""
    theta = _uniform(rng, 0.0, 2.0 * math.pi)
    cx = _uniform(rng, p[X0], p[X1])
    cy = _uniform(rng, p[Y0], p[Y1])
    nx = math.cos(theta)
    ny = math.sin(theta)
    ux = cx * nx
    uy = cy * ny
    c = ux + uy
    c_size = abs(ux) + abs(uy)
    # np.bool_, not literals: one signature of _sides, not one per constant
    km, ok_m = _sides(mother, nx, ny, c, c_size, margin, np.bool_(True))
    kf, ok_f = _sides(father, nx, ny, c, c_size, margin, np.bool_(False))
    if not (ok_m and ok_f):
        return np.empty((0, 4), np.float64), False, theta, cx, cy
    kept = 0
    for r in range(km.shape[0]):
        kept += 1 if km[r] else 0
    for r in range(kf.shape[0]):
        kept += 1 if kf[r] else 0
    out = np.empty((kept, 4), np.float64)
    w = 0
    for r in range(mother.shape[0]):
        if km[r]:
            for c in range(4):  # element loops: see coevo/lang/kernels.py
                out[w, c] = mother[r, c]
            w += 1
    for r in range(father.shape[0]):
        if kf[r]:
            for c in range(4):
                out[w, c] = father[r, c]
            w += 1
    return out, True, theta, cx, cy


@nb.njit(**_JIT)
def _finite(segs):
    """Every coordinate finite (a loop: the array expression compiles a ufunc loop and a
    reduction, several tenths of a second of a cold start)."""
    for r in range(segs.shape[0]):
        for c in range(segs.shape[1]):
            if not math.isfinite(segs[r, c]):
                return False
    return True


@nb.njit(**_JIT)
def mutate(ptrs, segs, p):
    """The old ``vary`` after its crossover, on ``segs`` (changed in place, or replaced
    by the add and delete): the offspring and DONE, NO_SEGMENT (the added segment did not
    fit) or NOT_FINITE (a coordinate overflowed: the caller's Layout raises)."""
    return _mutate(_generator(ptrs), segs, p)


@nb.njit(**_JIT)
def _mutate(rng, segs, p):
    n = segs.shape[0]
    if rng.random() < p[P_END] and n:
        i = below(rng, np.int64(n))
        j = 2 * below(rng, np.int64(2))
        d0 = rng.normal(0.0, p[SIGMA_MOVE])
        d1 = rng.normal(0.0, p[SIGMA_MOVE])
        segs[i, j] += d0
        segs[i, j + 1] += d1
    if rng.random() < p[P_SEG] and n:
        i = below(rng, np.int64(n))
        d0 = rng.normal(0.0, p[SIGMA_MOVE])
        d1 = rng.normal(0.0, p[SIGMA_MOVE])
        segs[i, 0] += d0
        segs[i, 1] += d1
        segs[i, 2] += d0
        segs[i, 3] += d1
    if rng.random() < p[P_ROT] and n:
        i = below(rng, np.int64(n))
        a = 2.0 * math.pi * rng.normal(0.0, p[SIGMA_ROT])
        ca = math.cos(a)
        sa = math.sin(a)
        mx = 0.5 * (segs[i, 0] + segs[i, 2])
        my = 0.5 * (segs[i, 1] + segs[i, 3])
        for j in (0, 2):
            dx = segs[i, j] - mx
            dy = segs[i, j + 1] - my
            segs[i, j] = mx + (ca * dx - sa * dy)
            segs[i, j + 1] = my + (sa * dx + ca * dy)
    if rng.random() < p[P_ADD]:
        grown = np.empty((n + 1, 4), np.float64)
        for r in range(n):
            for c in range(4):
                grown[r, c] = segs[r, c]
        if not _random_segment(rng, p, grown[n]):
            return grown, NO_SEGMENT
        segs = grown
        n += 1
    if rng.random() < p[P_DEL] and n:
        i = below(rng, np.int64(n))
        kept = np.empty((n - 1, 4), np.float64)
        for r in range(n - 1):
            for c in range(4):
                kept[r, c] = segs[r if r < i else r + 1, c]
        segs = kept
    return segs, DONE if _finite(segs) else NOT_FINITE


@nb.njit(**_JIT)
def vary_static(ptrs, mother, father, p, margin):
    """The old static ``vary`` on segment arrays: ``(offspring, status, theta, cx, cy)``.

    With CROSSOVER_IN_NUMPY it stopped after the crossover's draws (``theta``, ``cx``,
    ``cy``): the caller splits the parents with NumPy and calls :func:`mutate`."""
    rng = _generator(ptrs)
    segs = np.empty((mother.shape[0], 4), np.float64)
    for r in range(mother.shape[0]):
        for c in range(4):
            segs[r, c] = mother[r, c]
    if rng.random() < p[P_CROSS]:
        segs, ok, theta, cx, cy = _crossover(rng, mother, father, p, margin)
        if not ok:
            return segs, CROSSOVER_IN_NUMPY, theta, cx, cy
    segs, status = _mutate(rng, segs, p)
    return segs, status, 0.0, 0.0, 0.0


@nb.njit(**_JIT)
def _row_less(a, b):
    for c in range(a.shape[0]):
        if a[c] != b[c]:
            return a[c] < b[c]
    return False


@nb.njit(**_JIT)
def canonical(rows, sort):
    """A copy of ``rows`` (``(k, w)``, a segment in columns 0..3) with -0.0 as 0.0, each
    segment's lexicographically smaller endpoint first and, with ``sort``, the rows in
    lexicographic order (insertion sort: for the few rows of a bred layout)."""
    k, w = rows.shape
    out = np.empty((k, w), np.float64)
    for r in range(k):
        for c in range(w):
            out[r, c] = rows[r, c] + 0.0
        x1, y1, x2, y2 = out[r, 0], out[r, 1], out[r, 2], out[r, 3]
        if x1 > x2 or (x1 == x2 and y1 > y2):
            out[r, 0], out[r, 1], out[r, 2], out[r, 3] = x2, y2, x1, y1
    if sort:
        tmp = np.empty(w, np.float64)
        for r in range(1, k):
            for c in range(w):  # element loops: see coevo/lang/kernels.py
                tmp[c] = out[r, c]
            q = r
            while q > 0 and _row_less(tmp, out[q - 1]):
                for c in range(w):
                    out[q, c] = out[q - 1, c]
                q -= 1
            for c in range(w):
                out[q, c] = tmp[c]
    return out


#: the argument types a run calls :func:`vary_static` with (compiled ahead at a cold start:
#: coevo.ahead; tested against a run's)
SIGNATURES = {
    "vary_static": (nb.types.UniTuple(nb.types.int64, 5),
                    nb.types.Array(nb.types.float64, 2, "C", readonly=True),
                    nb.types.Array(nb.types.float64, 2, "C", readonly=True),
                    nb.types.Array(nb.types.float64, 1, "C", readonly=True), nb.types.float64),
}
