"""Compiled helpers for programs: well-formedness, subtree sizes, bytecode.

Every offspring passes through these three, so they are Numba loops over the prefix arrays
rather than Python ones (a GP run breeds tens of thousands of programs).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.lang import opcodes as oc

_JIT = {"cache": True, "nogil": True}

#: fixed arity by opcode (-1: variadic or constant), least arity of variadic ones
FIXED = np.full(16, -1, dtype=np.int32)
MINIMUM = np.zeros(16, dtype=np.int32)
for _op, _n in oc.FIXED_ARITY.items():
    FIXED[_op] = _n
for _op, _n in oc.MIN_ARITY.items():
    MINIMUM[_op] = _n
_N_OPS = max(oc.NAMES) + 1

# problems reported by check_program (the caller words the message)
OK, AFTER_END, CONST_ARITY, NOT_FINITE, BAD_ARITY, UNKNOWN_OP, INCOMPLETE = range(7)


@nb.njit(**_JIT)
def check_program(op, arity, value, fixed, minimum):
    """``(problem, index, need)``: the first problem and where, or ``(OK, -1, 0)``."""
    need = 1
    for i in range(op.shape[0]):
        if need == 0:
            return AFTER_END, i, need
        o = op[i]
        n = arity[i]
        if o == oc.CONST:
            if n != 0:
                return CONST_ARITY, i, need
            if not np.isfinite(value[i]):
                return NOT_FINITE, i, need
        elif 0 < o < _N_OPS:
            if fixed[o] >= 0:
                if n != fixed[o]:
                    return BAD_ARITY, i, need
            elif n < minimum[o]:
                return BAD_ARITY, i, need
        else:
            return UNKNOWN_OP, i, need
        need += n - 1
    if need != 0:
        return INCOMPLETE, -1, need
    return OK, -1, 0


@nb.njit(**_JIT)
def subtree_sizes(arity):
    """Size of the subtree rooted at each node of a prefix program (right to left, a stack)."""
    n = arity.shape[0]
    size = np.empty(n, dtype=np.int32)
    stack = np.empty(n, dtype=np.int64)
    sp = 0
    for i in range(n - 1, -1, -1):
        s = 1
        for _ in range(arity[i]):
            sp -= 1
            s += stack[sp]
        size[i] = s
        stack[sp] = s
        sp += 1
    return size


@nb.njit(**_JIT)
def compile_code(op, arity, value, size):
    """Postfix bytecode ``(op, iarg, farg)`` with jumps; see ``Program.code``."""
    n = op.shape[0]
    cop = np.empty(2 * n, dtype=np.int32)
    cia = np.zeros(2 * n, dtype=np.int32)
    cfa = np.zeros(2 * n, dtype=np.float64)
    # explicit stack of frames: node, next child, children done, slot to patch
    f_node = np.empty(n, dtype=np.int64)
    f_next = np.empty(n, dtype=np.int64)
    f_done = np.empty(n, dtype=np.int64)
    f_patch = np.empty(n, dtype=np.int64)
    top = 0
    f_node[0], f_next[0], f_done[0], f_patch[0] = 0, 1, 0, -1
    m = 0
    while top >= 0:
        i = f_node[top]
        o = op[i]
        k = arity[i]
        if o == oc.CONST:
            cop[m] = oc.PUSH
            cfa[m] = value[i]
            m += 1
            top -= 1
            continue
        if f_done[top] < k:
            if o == oc.IFLTE and f_done[top] == 2:
                f_patch[top] = m
                cop[m] = oc.JNLE
                m += 1
            elif o == oc.IFLTE and f_done[top] == 3:
                cia[f_patch[top]] = m + 1  # the else-branch starts after the JMP
                f_patch[top] = m
                cop[m] = oc.JMP
                m += 1
            child = f_next[top]
            f_next[top] += size[child]
            f_done[top] += 1
            top += 1
            f_node[top], f_next[top], f_done[top], f_patch[top] = child, child + 1, 0, -1
            continue
        if o == oc.IFLTE:
            cia[f_patch[top]] = m
        else:
            cop[m] = o
            cia[m] = k
            m += 1
        top -= 1
    return cop[:m].copy(), cia[:m].copy(), cfa[:m].copy()
