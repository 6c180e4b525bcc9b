"""NumPy's pairwise summation, compiled: what ``np.add.reduce`` gives for a contiguous
float64 array, bit for bit (tested against it), for kernels whose results must equal a
NumPy sum (a fitness that is a mean, a layout's material)."""

from __future__ import annotations

import numba as nb
import numpy as np

_JIT = {"cache": True, "nogil": True}


@nb.njit(**_JIT)
def block_sum(a: np.ndarray, lo: int, n: int) -> float:
    """NumPy's pairwise sum of ``a[lo:lo + n]`` for ``n <= 128``: one loop below 8, else
    eight running sums combined as a tree, then the rest one by one."""
    if n < 8:
        res = -0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r0 = a[lo]
    r1 = a[lo + 1]
    r2 = a[lo + 2]
    r3 = a[lo + 3]
    r4 = a[lo + 4]
    r5 = a[lo + 5]
    r6 = a[lo + 6]
    r7 = a[lo + 7]
    i = 8
    stop = n - n % 8
    while i < stop:
        r0 += a[lo + i]
        r1 += a[lo + i + 1]
        r2 += a[lo + i + 2]
        r3 += a[lo + i + 3]
        r4 += a[lo + i + 4]
        r5 += a[lo + i + 5]
        r6 += a[lo + i + 6]
        r7 += a[lo + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@nb.njit(**_JIT)
def pairwise_sum(a: np.ndarray, lo: int, n: int) -> float:
    """``np.add.reduce(a[lo:lo + n])`` for ``n >= 1``, the same operations in the same
    order (NumPy's pairwise summation: above 128, the sum of the two halves, the first
    a multiple of 8), added to the identity +0.0 (so that a sum of -0.0 is +0.0, as
    NumPy's). The halving runs on an explicit stack: Numba's cache does not load a function
    that calls itself safely (a cached recursive version crashed with a segfault)."""
    if n <= 128:
        # from the identity +0.0; np.int64: a literal lo would compile a second signature
        return 0.0 + block_sum(a, np.int64(lo), n)
    f_lo = np.empty(64, np.int64)
    f_n = np.empty(64, np.int64)
    f_phase = np.empty(64, np.int64)
    vals = np.empty(64, np.float64)
    top = 0
    nv = 0
    f_lo[0], f_n[0], f_phase[0] = lo, n, 0
    while top >= 0:
        lo_t, n_t, ph = f_lo[top], f_n[top], f_phase[top]
        if n_t <= 128:
            vals[nv] = block_sum(a, lo_t, n_t)
            nv += 1
            top -= 1
            continue
        n2 = n_t // 2
        n2 -= n2 % 8
        if ph == 0:  # the first half
            f_phase[top] = 1
            top += 1
            f_lo[top], f_n[top], f_phase[top] = lo_t, n2, 0
        elif ph == 1:  # then the second
            f_phase[top] = 2
            top += 1
            f_lo[top], f_n[top], f_phase[top] = lo_t + n2, n_t - n2, 0
        else:  # both done: first + second
            nv -= 1
            vals[nv - 1] = vals[nv - 1] + vals[nv]
            top -= 1
    return 0.0 + vals[0]
