"""The language's arithmetic, once, for every compiled path: the engine's interpreter, the
constant folder and the compiler's folding all call these (inlined), so a change to what
``+`` means cannot reach one of them and not the others. The reference engine keeps its own
copy on purpose (``coevo/engine/reference.py``): it is the independent reading that the
tests hold these against.

``+ - *`` fold left over their arguments as in Common Lisp: ``(+)`` is 0, ``(*)`` is 1,
``(- a)`` is ``-a``, ``(- a b c)`` is ``(a - b) - c``; ``%`` is protected division, 1 where the
divisor is zero (``-0.0`` included). IEEE double arithmetic throughout.
"""

from __future__ import annotations

import numba as nb

from coevo.lang import opcodes as oc

_JIT = {"cache": True, "nogil": True}


@nb.njit(inline="always", **_JIT)
def nary(o: int, vals, first: int, k: int, step: int) -> float:
    """``o`` (ADD, SUB or MUL) of its ``k`` arguments ``vals[first]``, ``vals[first +
    step]``, ... (``step`` 1 for a stack that grows up from the first argument, -1 for one
    whose top is the first), folded left."""
    if o == oc.ADD:
        if k == 0:
            return 0.0
        acc = vals[first]
        for j in range(1, k):
            acc += vals[first + j * step]
        return acc
    if o == oc.SUB:
        acc = vals[first]
        if k == 1:
            return -acc
        for j in range(1, k):
            acc -= vals[first + j * step]
        return acc
    if k == 0:
        return 1.0
    acc = vals[first]
    for j in range(1, k):
        acc *= vals[first + j * step]
    return acc


@nb.njit(inline="always", **_JIT)
def protected_div(a: float, b: float) -> float:
    """``%``: ``a / b``, and 1.0 where ``b`` is zero."""
    if b == 0.0:
        return 1.0
    return a / b
