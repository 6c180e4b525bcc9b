"""Compiled helpers for programs: well-formedness, subtree sizes, bytecode.

Every offspring passes through these three, so they are Numba loops over the prefix arrays
rather than Python ones (a GP run breeds tens of thousands of programs).

No kernel of the package assigns to an array slice (``a[i:j] = b``, ``rows[r] = row``):
Numba compiles each such statement with a shape-mismatch error path whose message
formatting costs most of a second of compiling *per statement* (Numba 0.68); the 33 of
them were a fifth of a cold start. Element loops make the same copy
(``tests/test_kernel_style.py`` holds the package to it).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.address import Callee
from coevo.fastrng import below
from coevo.lang import opcodes as oc
from coevo.lang.arith import nary, protected_div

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
    size = np.empty(n, np.int32)
    stack = np.empty(n, np.int64)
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
    cop = np.empty(2 * n, np.int32)
    cia = np.zeros(2 * n, np.int32)
    cfa = np.zeros(2 * n, np.float64)
    # explicit stack of frames: node, next child, children done, slot to patch
    f_node = np.empty(n, np.int64)
    f_next = np.empty(n, np.int64)
    f_done = np.empty(n, np.int64)
    f_patch = np.empty(n, np.int64)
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
    return cop[:m], cia[:m], cfa[:m]


# -- printing ------------------------------------------------------------------------------
_OPEN, _CLOSE, _SPACE = 40, 41, 32


@nb.njit(**_JIT)
def _lower_bound(keys, b):
    """The first ``j`` with ``keys[j] >= b`` in sorted ``keys`` (``np.searchsorted``'s left
    side), by bisection: Numba's ``searchsorted`` costs half a second of compiling."""
    lo = 0
    hi = keys.shape[0]
    while lo < hi:
        mid = (lo + hi) >> 1
        if keys[mid] < b:
            lo = mid + 1
        else:
            hi = mid
    return lo


@nb.njit(**_JIT)
def print_program(op, arity, bits, name_buf, name_off, const_keys, const_slot, const_buf,
                  const_off, out):
    """The Lisp text of a prefix program as ASCII into ``out``; returns its length, or
    ``-1 - i`` when the constant at node ``i`` (by its bits) is not in ``const_keys``
    (sorted bits; ``const_slot[j]``: the text slot of ``const_keys[j]``; sorted arrays, not
    a typed dict, whose methods Numba compiles afresh in every process).

    The same tokens as the Python printer: one per node, ``(name`` for a function (``(name)``
    without arguments), the constant's text for a literal, the closing parentheses glued to
    the token that completes them, joined by single spaces.
    """
    n = op.shape[0]
    pending = np.empty(n, np.int64)
    sp = 0
    m = 0
    for i in range(n):
        if i:
            out[m] = _SPACE
            m += 1
        o = op[i]
        k = arity[i]
        if o == oc.CONST:
            b = bits[i]
            j = _lower_bound(const_keys, b)
            if j == const_keys.shape[0] or const_keys[j] != b:
                return -1 - i
            j = const_slot[j]
            for c in range(const_off[j], const_off[j + 1]):
                out[m] = const_buf[c]
                m += 1
        else:
            out[m] = _OPEN
            m += 1
            for c in range(name_off[o], name_off[o + 1]):
                out[m] = name_buf[c]
                m += 1
            if k == 0:
                out[m] = _CLOSE
                m += 1
        if k:
            pending[sp] = k
            sp += 1
        else:
            while sp:
                pending[sp - 1] -= 1
                if pending[sp - 1]:
                    break
                sp -= 1
                out[m] = _CLOSE
                m += 1
    return m


@nb.njit(**_JIT)
def print_many(op, arity, bits, off, name_buf, name_off, const_keys, const_slot, const_buf,
               const_off, out, out_off, start):
    """:func:`print_program` of programs ``start, start + 1, ...`` (program ``p``: nodes
    ``off[p]:off[p + 1]``) one after another into ``out``, program ``p``'s text at
    ``out[out_off[p]:out_off[p + 1]]`` (``out_off[start]`` set by the caller). Returns
    ``(p, i)``: the number of programs when all are printed, else the program whose
    constant at node ``i`` (its own index) is not in ``const_keys`` yet."""
    n = off.shape[0] - 1
    for p in range(start, n):
        a = off[p]
        b = off[p + 1]
        m = print_program(op[a:b], arity[a:b], bits[a:b], name_buf, name_off, const_keys,
                          const_slot, const_buf, const_off, out[out_off[p]:])
        if m < 0:
            return p, -1 - m
        out_off[p + 1] = out_off[p] + m
    return n, 0


# -- crossover -----------------------------------------------------------------------------
@nb.njit(**_JIT)
def pick_point(rng, arity, p_internal):
    """``coevo.lang.variation.pick_point`` over the arity array, drawing the same numbers:
    ``random()`` only when there are function nodes, then one bounded integer."""
    n = arity.shape[0]
    n_int = 0
    for i in range(n):
        if arity[i] > 0:
            n_int += 1
    internal = n_int > 0 and rng.random() < p_internal
    want = below(rng, np.int64(n_int)) if internal else below(rng, np.int64(n - n_int))
    seen = 0
    for i in range(n):
        if (arity[i] > 0) == internal:
            if seen == want:
                return i
            seen += 1
    return -1  # unreachable for a well-formed program


@nb.njit(**_JIT)
def subtree_end(arity, i):
    """One past the last node of the subtree rooted at ``i``."""
    need = 1
    while need:
        need += arity[i] - 1
        i += 1
    return i


@nb.njit(**_JIT)
def crossover_arrays(rng, crossover_rate, p_internal, m_op, m_ar, m_val, f_op, f_ar, f_val):
    """``coevo.lang.variation.breed`` up to the mutation: with probability
    ``crossover_rate`` the mother with a subtree replaced by one of the father's (Koza's
    crossover points), else the mother unchanged (``crossed`` False, arrays empty).

    Returns ``(crossed, op, arity, value)``; the draws are those of the Python functions.
    """
    if not rng.random() < crossover_rate:
        return False, m_op[:0].copy(), m_ar[:0].copy(), m_val[:0].copy()
    i = pick_point(rng, m_ar, p_internal)
    j = pick_point(rng, f_ar, p_internal)
    ie = subtree_end(m_ar, i)
    je = subtree_end(f_ar, j)
    n = i + (je - j) + (m_op.shape[0] - ie)
    op = np.empty(n, m_op.dtype)
    ar = np.empty(n, m_ar.dtype)
    val = np.empty(n, m_val.dtype)
    for q in range(i):  # element loops: see the module's note on slice assignment
        op[q] = m_op[q]
        ar[q] = m_ar[q]
        val[q] = m_val[q]
    d = je - j
    for q in range(d):
        op[i + q] = f_op[j + q]
        ar[i + q] = f_ar[j + q]
        val[i + q] = f_val[j + q]
    for q in range(m_op.shape[0] - ie):
        op[i + d + q] = m_op[ie + q]
        ar[i + d + q] = m_ar[ie + q]
        val[i + d + q] = m_val[ie + q]
    return True, op, ar, val


@nb.njit(**_JIT)
def bytecode(op, arity, value):
    """``(size, cop, cia, cfa)``: subtree sizes and the bytecode, in one call."""
    size = subtree_sizes(arity)
    cop, cia, cfa = compile_code(op, arity, value, size)
    return size, cop, cia, cfa


@nb.njit(**_JIT)
def bytecode_many(code, op, arity, value, off):
    """:func:`run_bytecode` (at address ``code``: ``CODE.address()``) of programs stored
    back to back (program ``p``: nodes ``off[p]:off[p + 1]``): ``(size, cop, cia, cfa,
    code_off)``, the sizes at the nodes' places and program ``p``'s bytecode at
    ``code_off[p]:code_off[p + 1]``."""
    n = off.shape[0] - 1
    size = np.empty(op.shape[0], np.int32)
    cop = np.empty(2 * op.shape[0], np.int32)
    cia = np.empty(2 * op.shape[0], np.int32)
    cfa = np.empty(2 * op.shape[0], np.float64)
    code_off = np.zeros(n + 1, np.int64)
    for p in range(n):
        a = off[p]
        b = off[p + 1]
        sz, c_op, c_ia, c_fa = run_bytecode_at(code, (op[a:b], arity[a:b], value[a:b]))
        for q in range(b - a):
            size[a + q] = sz[q]
        m = c_op.shape[0]
        c0 = code_off[p]
        for q in range(m):
            cop[c0 + q] = c_op[q]
            cia[c0 + q] = c_ia[q]
            cfa[c0 + q] = c_fa[q]
        code_off[p + 1] = c0 + m
    e = code_off[n]
    return size, cop[:e].copy(), cia[:e].copy(), cfa[:e].copy(), code_off


# -- constant folding (the bytecode the engine runs) -----------------------------------------
@nb.njit(**_JIT)
def eval_pure(cop, cia, cfa):
    """The value the engine's interpreter leaves on its stack for bytecode without ``look``
    or ``turn``: the same instructions, the same operations in the same order (the
    interpreter of ``coevo.engine.numba_engine.run_trial``)."""
    stack = np.empty(cop.shape[0] + 1, np.float64)
    sp = 0
    pc = 0
    n = cop.shape[0]
    while pc < n:
        o = cop[pc]
        if o == oc.PUSH:
            stack[sp] = cfa[pc]
            sp += 1
        elif o == oc.ADD or o == oc.SUB or o == oc.MUL:  # noqa: SIM109
            base = sp - cia[pc]
            stack[base] = nary(o, stack, base, cia[pc], 1)
            sp = base + 1
        elif o == oc.DIV:
            sp -= 1
            stack[sp - 1] = protected_div(stack[sp - 1], stack[sp])
        elif o == oc.ABS:
            stack[sp - 1] = abs(stack[sp - 1])
        elif o == oc.JNLE:
            b = stack[sp - 1]
            a = stack[sp - 2]
            sp -= 2
            if not (a <= b):
                pc = cia[pc]
                continue
        elif o == oc.JMP:
            pc = cia[pc]
            continue
        pc += 1
    return stack[0]


@nb.njit(**_JIT)
def fold_pure(op, arity, value, size):
    """The prefix program with every subtree that neither looks nor turns (and is not a
    lone constant) replaced by one constant node holding the value the interpreter
    computes for it, and every ``iflte a b c d`` whose ``a`` and ``b`` are such subtrees
    replaced by the branch it always takes (static branch selection: ``c`` if ``a <= b``,
    else ``d``, nan comparisons included). Such a subtree has no effect and the same value
    at every step, and the branch not taken is never run, so the folded program's trials
    are the program's, bit for bit; the folded constants may be non-finite (then they are
    what the subtree gives, as the interpreter would). An ``iflte`` whose comparison is
    pure and whose branch taken is pure is itself pure (its other branch may look or turn:
    it never runs).

    The values come from one right-to-left pass over the nodes with the interpreter's
    operations in its order (``+``, ``-`` and ``*`` left to right from the first argument,
    unary ``-`` a negation, ``+`` and ``*`` of nothing 0 and 1, protected ``%``, ``iflte``
    the value of the branch it takes): :func:`eval_pure` of the subtree's bytecode, which
    the tests hold it to."""
    n = op.shape[0]
    pure = np.ones(n, np.bool_)
    sel = np.full(n, -1, np.int64)  # the branch an iflte always takes, or -1
    val = np.empty(n, np.float64)
    stack = np.empty(n + 1, np.float64)  # values of the subtrees to the right, top last
    sp = 0
    for i in range(n - 1, -1, -1):
        o = op[i]
        k = arity[i]
        if o == oc.LOOK or o == oc.TURN:
            pure[i] = False
        elif o == oc.IFLTE:
            ja = i + 1
            jb = ja + size[ja]
            jc = jb + size[jb]
            jd = jc + size[jc]
            if pure[ja] and pure[jb]:
                sel[i] = jc if stack[sp - 1] <= stack[sp - 2] else jd
                pure[i] = pure[sel[i]]
            else:
                pure[i] = False
        else:
            j = i + 1
            for _ in range(k):
                if not pure[j]:
                    pure[i] = False
                j += size[j]
        # the arguments, first to last, are stack[sp - 1], stack[sp - 2], ...
        v = 0.0
        if not pure[i]:
            v = 0.0
        elif o == oc.CONST:
            v = value[i]
        elif o == oc.ADD or o == oc.SUB or o == oc.MUL:  # noqa: SIM109
            v = nary(o, stack, sp - 1, k, -1)  # the first argument on top
        elif o == oc.DIV:
            v = protected_div(stack[sp - 1], stack[sp - 2])
        elif o == oc.ABS:
            v = abs(stack[sp - 1])
        elif o == oc.IFLTE:
            v = stack[sp - 3] if stack[sp - 1] <= stack[sp - 2] else stack[sp - 4]
        sp -= k
        stack[sp] = v
        sp += 1
        val[i] = v
    return _folded(op, arity, value, size, pure, val, sel)


@nb.njit(**_JIT)
def _folded(op, arity, value, size, pure, val, sel):
    """The program with each maximal pure subtree (``pure``, not already a constant)
    replaced by the constant ``val`` of its root, and each ``iflte`` at ``i`` with
    ``sel[i] >= 0`` by its child subtree at ``sel[i]`` (itself folded)."""
    n = op.shape[0]
    f_op = np.empty(n, op.dtype)
    f_ar = np.empty(n, arity.dtype)
    f_val = np.empty(n, value.dtype)
    skip = np.zeros(n, np.bool_)  # roots of subtrees left out
    m = 0
    i = 0
    while i < n:
        if skip[i]:
            i += size[i]
            continue
        if pure[i] and op[i] != oc.CONST:
            f_op[m] = oc.CONST
            f_ar[m] = 0
            f_val[m] = val[i]
            i += size[i]
            m += 1
        elif sel[i] >= 0:
            a = i + 1
            b = a + size[a]
            c = b + size[b]
            d = c + size[c]
            skip[a] = True
            skip[b] = True
            skip[d if sel[i] == c else c] = True
            i += 1
        else:
            f_op[m] = op[i]
            f_ar[m] = arity[i]
            f_val[m] = value[i]
            i += 1
            m += 1
    return f_op[:m], f_ar[:m], f_val[:m]


@nb.njit(**_JIT)
def _taken_by_bytecode(op, arity, value, size, a, b):
    """Whether ``iflte`` takes its then-branch when its first two arguments are the pure
    subtrees at ``a`` and ``b``: their bytecode one after the other, then a JNLE over a
    constant 1 (else 0), run by :func:`eval_pure`."""
    c = b + size[b]
    op1, ia1, fa1 = compile_code(op[a:b], arity[a:b], value[a:b], size[a:b])
    op2, ia2, fa2 = compile_code(op[b:c], arity[b:c], value[b:c], size[b:c])
    e1 = op1.shape[0]
    e = e1 + op2.shape[0]
    t_op = np.empty(e + 4, np.int32)
    t_ia = np.zeros(e + 4, np.int32)
    t_fa = np.zeros(e + 4, np.float64)
    for q in range(e1):
        t_op[q] = op1[q]
        t_ia[q] = ia1[q]
        t_fa[q] = fa1[q]
    for q in range(e - e1):
        t_op[e1 + q] = op2[q]
        t_ia[e1 + q] = ia2[q]
        t_fa[e1 + q] = fa2[q]
    for p in range(e1, e):  # b's jumps, moved by a's length
        if t_op[p] == oc.JNLE or t_op[p] == oc.JMP:
            t_ia[p] += e1
    t_op[e], t_ia[e] = oc.JNLE, e + 3
    t_op[e + 1], t_fa[e + 1] = oc.PUSH, 1.0
    t_op[e + 2], t_ia[e + 2] = oc.JMP, e + 4
    t_op[e + 3], t_fa[e + 3] = oc.PUSH, 0.0
    return eval_pure(t_op, t_ia, t_fa) == 1.0


@nb.njit(**_JIT)
def fold_pure_by_bytecode(op, arity, value, size):
    """:func:`fold_pure` by its definition: the comparison of each ``iflte`` whose first two
    arguments are pure, and each maximal pure subtree, compiled and run by
    :func:`eval_pure` (slower; kept for the tests)."""
    n = op.shape[0]
    pure = np.ones(n, np.bool_)
    sel = np.full(n, -1, np.int64)
    for i in range(n - 1, -1, -1):
        if op[i] == oc.LOOK or op[i] == oc.TURN:
            pure[i] = False
        elif op[i] == oc.IFLTE:
            a = i + 1
            b = a + size[a]
            c = b + size[b]
            d = c + size[c]
            if pure[a] and pure[b]:
                sel[i] = c if _taken_by_bytecode(op, arity, value, size, a, b) else d
                pure[i] = pure[sel[i]]
            else:
                pure[i] = False
        else:
            j = i + 1
            for _ in range(arity[i]):
                if not pure[j]:
                    pure[i] = False
                j += size[j]
    val = np.zeros(n, np.float64)
    i = 0
    while i < n:  # only the maximal pure subtrees' roots are read by _folded
        if pure[i] and op[i] != oc.CONST:
            e = i + size[i]
            cop, cia, cfa = compile_code(op[i:e], arity[i:e], value[i:e], size[i:e])
            val[i] = eval_pure(cop, cia, cfa)
            i = e
        else:
            i += 1
    return _folded(op, arity, value, size, pure, val, sel)


# -- the engine's bytecode: superinstructions -------------------------------------------------
_C_FIRST = np.zeros(16, np.int32)  # by tree opcode: the form with a constant first argument
_C_LAST = np.zeros(16, np.int32)  # ... with a constant later argument
_TWO = np.zeros(16, np.int32)  # ... with two computed arguments
for _o, _cf, _cl, _t in ((oc.ADD, oc.CADD, oc.ADDC, oc.ADD2), (oc.SUB, oc.CSUB, oc.SUBC, oc.SUB2),
                         (oc.MUL, oc.CMUL, oc.MULC, oc.MUL2)):
    _C_FIRST[_o], _C_LAST[_o], _TWO[_o] = _cf, _cl, _t


@nb.njit(**_JIT)
def _fold_marks(op, arity, value, size, res, kop, val, sstack, pstack, vstack):
    """:func:`subtree_sizes` and :func:`fold_pure`'s analysis in one right-to-left pass, the
    folded program left in place rather than copied out: ``size`` the subtree sizes,
    ``val[i]`` the value of a pure subtree (its folded constant), ``kop[i]`` the opcode node
    ``i`` has after folding (CONST if pure), and ``res[i]`` the node that stands at ``i``'s
    place in the folded program (``i`` itself, or for an ``iflte`` with a static branch
    that is not pure, that branch's ``res``). The arithmetic is :func:`fold_pure`'s, in its
    order; ``sstack``, ``pstack`` and ``vstack`` (``n + 1`` slots) hold the sizes,
    purities and values of the subtrees to the right, top last."""
    n = op.shape[0]
    sp = 0  # the stacks' slots: the subtrees to the right, the first argument on top
    for i in range(n - 1, -1, -1):
        o = op[i]
        if o == oc.CONST:  # half the nodes: nothing to pop
            v = value[i]
            sstack[sp] = 1
            pstack[sp] = 1
            vstack[sp] = v
            sp += 1
            size[i] = 1
            res[i] = i
            kop[i] = oc.CONST
            val[i] = v
            continue
        res[i] = i
        if o == oc.LOOK or o == oc.TURN:
            s = sstack[sp - 1] + 1
            sstack[sp - 1] = s
            pstack[sp - 1] = 0
            size[i] = s
            kop[i] = o
            continue
        if o == oc.ABS:
            s = sstack[sp - 1] + 1
            sstack[sp - 1] = s
            size[i] = s
            if pstack[sp - 1] != 0:
                v = abs(vstack[sp - 1])
                vstack[sp - 1] = v
                val[i] = v
                kop[i] = oc.CONST
            else:
                kop[i] = o
            continue
        if o == oc.DIV:
            s = sstack[sp - 1] + sstack[sp - 2] + 1
            sp -= 1
            sstack[sp - 1] = s
            size[i] = s
            if pstack[sp] != 0 and pstack[sp - 1] != 0:
                v = protected_div(vstack[sp], vstack[sp - 1])
                vstack[sp - 1] = v
                val[i] = v
                kop[i] = oc.CONST
            else:
                pstack[sp - 1] = 0
                kop[i] = o
            continue
        if o == oc.IFLTE:
            s1 = sstack[sp - 1]
            s = s1 + sstack[sp - 2] + sstack[sp - 3] + sstack[sp - 4] + 1
            size[i] = s
            pure = False
            if pstack[sp - 1] != 0 and pstack[sp - 2] != 0:
                jc = i + 1 + s1 + sstack[sp - 2]
                if vstack[sp - 1] <= vstack[sp - 2]:  # the branch taken, and its value
                    t = sp - 3
                else:
                    t = sp - 4
                    jc += sstack[sp - 3]
                pure = pstack[t] != 0
                if pure:
                    v = vstack[t]
                    vstack[sp - 4] = v
                    val[i] = v
                else:
                    res[i] = res[jc]
            sp -= 3
            sstack[sp - 1] = s
            pstack[sp - 1] = 1 if pure else 0
            kop[i] = oc.CONST if pure else o
            continue
        # + - * of any number of arguments, first to last vstack[sp - 1], vstack[sp - 2], ...
        k = arity[i]
        s = 1
        pure = True
        for a in range(1, k + 1):
            s += sstack[sp - a]
            if pstack[sp - a] == 0:
                pure = False
        v = 0.0
        if pure:
            v = nary(o, vstack, sp - 1, k, -1)  # the first argument on top
            val[i] = v
        sp -= k
        sstack[sp] = s
        pstack[sp] = 1 if pure else 0
        vstack[sp] = v
        sp += 1
        size[i] = s
        kop[i] = oc.CONST if pure else o


@nb.njit(**_JIT)
def _compile_marked(arity, size, res, kop, val, cop, cia, cfa, f_node, f_state, f_next, f_a,
                    f_b):
    """The engine's bytecode of the folded program :func:`_fold_marks` marked, read in
    place: every node reached through ``res`` (a static branch stands for its ``iflte``),
    its opcode ``kop`` and its constant ``val``; the children found by the original sizes.
    Writes the bytecode into ``cop``, ``cia``, ``cfa`` and returns its length; every slot
    it emits has all three written (an argument it has not is 0), so the arrays need no
    zeroing. It is the plain compilation (:func:`compile_code`) with the superinstructions
    of :mod:`coevo.lang.opcodes` where they apply, each doing the operations of the plain
    instructions it replaces in their order (the pipeline before, ``compile_run``, is kept
    frozen in ``tests/lang/bytecode_ref.py``):

    * ``look`` and ``turn`` of a constant: LOOKC, TURNC (the constant's finiteness is still
      checked when the instruction runs, as LOOK and TURN check their argument);
    * ``+``, ``-``, ``*`` of two or more arguments as a chain of two-argument steps from the
      first argument (``(a + b) + c``, as the variadic loop), a constant argument folded
      into its step (ADDC, or CADD when the constant is the first argument and the second
      is computed: ``c + b``, the same operands in the same order); ``+`` and ``*`` of one
      argument are that argument (no instruction), ``-`` of one its negation (NEG);
    * ``%`` with a constant divisor or dividend: DIVC, CDIV (still protected);
    * ``iflte`` with a constant ``b`` or ``a``: JNLEC, CJNLE; with ``a`` a ``look`` of a
      constant and ``b`` a constant: LOOKCJ (two slots); a constant then-branch: PUSHJ.

    The order of the looks and turns that run is the program's (arguments left to right),
    so the noise draws, numbered by look, are the same. Jumps to jumps are then threaded.
    """
    top = 0
    f_node[0], f_state[0], f_next[0], f_a[0], f_b[0] = res[0], 0, res[0] + 1, -1, -1
    m = 0
    while top >= 0:
        i = f_node[top]
        o = kop[i]
        k = arity[i]
        s = f_state[top]
        child = -1
        done = False
        if o == oc.CONST:
            cop[m] = oc.PUSH
            cia[m] = 0
            cfa[m] = val[i]
            m += 1
            done = True
        elif o == oc.LOOK or o == oc.TURN or o == oc.ABS:  # one argument
            a = res[i + 1]
            if s == 0 and o != oc.ABS and kop[a] == oc.CONST:
                cop[m] = oc.LOOKC if o == oc.LOOK else oc.TURNC
                cia[m] = 0
                cfa[m] = val[a]
                m += 1
                done = True
            elif s == 0:
                f_state[top] = 1
                child = a
            else:
                cop[m] = o
                cia[m] = 1
                cfa[m] = 0.0
                m += 1
                done = True
        elif o == oc.DIV:
            a = i + 1
            b = a + size[a]
            a = res[a]
            b = res[b]
            if s == 0:
                if kop[b] == oc.CONST:
                    f_state[top] = 3
                    child = a
                elif kop[a] == oc.CONST:
                    f_state[top] = 4
                    child = b
                else:
                    f_state[top] = 1
                    child = a
            elif s == 1:
                f_state[top] = 2
                child = b
            elif s == 2:
                cop[m] = oc.DIV
                cia[m] = 2
                cfa[m] = 0.0
                m += 1
                done = True
            else:
                cop[m] = oc.DIVC if s == 3 else oc.CDIV
                cia[m] = 0
                cfa[m] = val[b] if s == 3 else val[a]
                m += 1
                done = True
        elif (o == oc.ADD or o == oc.SUB or o == oc.MUL) and k >= 1:
            if k == 1:
                if s == 0:
                    f_state[top] = 1
                    child = res[i + 1]
                else:
                    if o == oc.SUB:
                        cop[m] = oc.NEG
                        cia[m] = 0
                        cfa[m] = 0.0
                        m += 1
                    done = True
            elif s == 0:
                a = i + 1
                b = a + size[a]
                ra = res[a]
                rb = res[b]
                if kop[ra] == oc.CONST and kop[rb] != oc.CONST:
                    f_a[top] = _C_FIRST[o]
                    f_b[top] = ra
                    f_state[top] = 2
                    f_next[top] = b + size[b]
                    child = rb
                else:
                    f_state[top] = 1
                    f_next[top] = b
                    child = ra
            else:
                if f_a[top] >= 0:  # the step of the child just compiled
                    cop[m] = f_a[top]
                    cia[m] = 0
                    cfa[m] = val[f_b[top]] if f_b[top] >= 0 else 0.0
                    m += 1
                    f_a[top] = -1
                while child < 0 and f_state[top] < k:
                    ch = f_next[top]
                    f_next[top] += size[ch]
                    f_state[top] += 1
                    ch = res[ch]
                    if kop[ch] == oc.CONST:
                        cop[m] = _C_LAST[o]
                        cia[m] = 0
                        cfa[m] = val[ch]
                        m += 1
                    else:
                        f_a[top] = _TWO[o]
                        f_b[top] = -1
                        child = ch
                done = child < 0
        elif o == oc.IFLTE:
            a = i + 1
            b = a + size[a]
            c = b + size[b]
            d = c + size[c]
            a = res[a]
            b = res[b]
            c = res[c]
            d = res[d]
            if s == 0:
                if kop[a] == oc.LOOK and kop[res[a + 1]] == oc.CONST and kop[b] == oc.CONST:
                    f_a[top] = m
                    cop[m] = oc.LOOKCJ
                    cia[m] = 0
                    cfa[m] = val[res[a + 1]]
                    cop[m + 1] = oc.JMP  # the slot of the second constant; never run
                    cia[m + 1] = m + 2
                    cfa[m + 1] = val[b]
                    m += 2
                    s = 5
                elif kop[b] == oc.CONST and kop[a] != oc.CONST:
                    f_state[top] = 3
                    child = a
                elif kop[a] == oc.CONST and kop[b] != oc.CONST:
                    f_state[top] = 4
                    child = b
                else:
                    f_state[top] = 1
                    child = a
            elif s == 1:
                f_state[top] = 2
                child = b
            elif s == 10:
                f_b[top] = m
                cop[m] = oc.JMP
                cia[m] = 0
                cfa[m] = 0.0
                m += 1
                cia[f_a[top]] = m
                f_state[top] = 12
                child = d
            elif s == 12:
                cia[f_b[top]] = m
                done = True
            if 2 <= s <= 4:  # both arguments compiled (or one, the other a constant)
                f_a[top] = m
                cop[m] = oc.JNLE if s == 2 else (oc.JNLEC if s == 3 else oc.CJNLE)
                cia[m] = 0
                cfa[m] = 0.0 if s == 2 else (val[b] if s == 3 else val[a])
                m += 1
                s = 5
            if s == 5:  # the comparison is compiled: the then-branch
                if kop[c] == oc.CONST:  # PUSHJ: the then-branch and its jump in one
                    f_b[top] = m
                    cop[m] = oc.PUSHJ
                    cia[m] = 0
                    cfa[m] = val[c]
                    m += 1
                    cia[f_a[top]] = m
                    f_state[top] = 12
                    child = d
                else:
                    f_state[top] = 10
                    child = c
        else:  # + and * of no argument (folded before this, kept for completeness)
            cop[m] = o
            cia[m] = k
            cfa[m] = 0.0
            m += 1
            done = True
        if done:
            top -= 1
        elif child >= 0:
            top += 1
            f_node[top], f_state[top], f_next[top], f_a[top], f_b[top] = child, 0, child + 1, -1, -1
    # thread jumps to unconditional jumps (never to a PUSHJ: it pushes)
    for p in range(m):
        q = cop[p]
        if q == oc.JMP or q == oc.JNLE or q == oc.JNLEC or q == oc.CJNLE or q == oc.PUSHJ \
                or q == oc.LOOKCJ:
            t = cia[p]
            while t < m and cop[t] == oc.JMP:
                t = cia[t]
            cia[p] = t
    return m


@nb.njit(**_JIT)
def run_bytecode(op, arity, value):
    """``(size, cop, cia, cfa)``: the subtree sizes and the bytecode the engine runs: the
    program with its pure subtrees folded and its static branches selected
    (:func:`fold_pure`), compiled with superinstructions (:func:`_compile_marked`).

    It runs once per offspring, so it is those steps fused: one right-to-left pass for the
    sizes and the folding (:func:`_fold_marks`), then the compiler walking the folded
    program in place (:func:`_compile_marked`). Allocations cost as much as a pass at these
    sizes, so there are two: one scratch array (float64, its tail viewed as int32) sliced
    into the temporaries, and one for the four results, sliced likewise. The result is the
    step-by-step pipeline's, bit for bit (the tests hold it to a frozen copy of it)."""
    n = op.shape[0]
    cap = 64  # the scratch rounded up to a power of two: the allocator then reuses the
    while cap < n:  # block freed by the last call (an exact size varies with every call)
        cap *= 2
    w = np.empty(10 * cap + 8, np.float64)
    val = w[:n]
    vstack = w[n:2 * n + 1]
    w_fa = w[2 * n + 1:4 * n + 3]
    iw = w[4 * n + 3:].view(np.int32)  # 12 n + 10 slots
    size = iw[:n]
    res = iw[n:2 * n]
    kop = iw[2 * n:3 * n]
    q = 3 * n
    r = n + 1  # a stack's or frame array's slots
    _fold_marks(op, arity, value, size, res, kop, val, iw[q:q + r], iw[q + r:q + 2 * r],
                vstack)
    # the compiler's frames reuse the fold's stacks (free again)
    w_op = iw[q + 5 * r:q + 5 * r + 2 * n + 2]
    w_ia = iw[q + 5 * r + 2 * n + 2:q + 5 * r + 4 * n + 4]
    m = _compile_marked(arity, size, res, kop, val, w_op, w_ia, w_fa, iw[q:q + r],
                        iw[q + r:q + 2 * r], iw[q + 2 * r:q + 3 * r], iw[q + 3 * r:q + 4 * r],
                        iw[q + 4 * r:q + 5 * r])
    out = np.empty(m + (2 * m + n + 1) // 2, np.float64)
    cfa = out[:m]
    io = out[m:].view(np.int32)
    cop = io[:m]
    cia = io[m:2 * m]
    o_size = io[2 * m:2 * m + n]
    for j in range(m):
        cfa[j] = w_fa[j]
        cop[j] = w_op[j]
        cia[j] = w_ia[j]
    for j in range(n):
        o_size[j] = size[j]
    return o_size, cop, cia, cfa


_A = {t: nb.types.Array(t, 1, "C") for t in (nb.types.int8, nb.types.int32, nb.types.float64)}
#: :func:`run_bytecode`'s one signature, and its results
CODE_ARGS = (_A[nb.types.int8], _A[nb.types.int32], _A[nb.types.float64])
CODE_RETURNS = nb.types.Tuple((_A[nb.types.int32], _A[nb.types.int32], _A[nb.types.int32],
                               _A[nb.types.float64]))
#: :func:`run_bytecode` by its address (coevo.address): compiled once, not into each of the
#: kernels that compile programs (this module's :func:`bytecode_many`, the births loop)
CODE = Callee(run_bytecode, CODE_ARGS, CODE_RETURNS)
#: ``run_bytecode_at(CODE.address(), (op, arity, value))``
run_bytecode_at = CODE.call
#: :func:`crossover_arrays`' one signature (writable arrays: a program store's rows, or the
#: copies of a Program's arrays that ``variation.breed_fast`` passes), and its results
XOVER_ARGS = (nb.typeof(np.random.default_rng(0)), nb.types.float64, nb.types.float64,
              *CODE_ARGS, *CODE_ARGS)
XOVER_RETURNS = nb.types.Tuple((nb.types.boolean, *CODE_ARGS))
#: :func:`crossover_arrays` by its address: compiled once, on its own (the breeding of one
#: child reaches it so, and a cold start compiles the two in two processes at once)
XOVER = Callee(crossover_arrays, XOVER_ARGS, XOVER_RETURNS)
#: ``crossover_at(XOVER.address(), (rng, rate, p_internal, m_op, ..., f_val))``
crossover_at = XOVER.call
#: the argument types of the kernels compiled ahead at a cold start (coevo.ahead)
SIGNATURES = {"run_bytecode": CODE_ARGS, "crossover_arrays": XOVER_ARGS}
