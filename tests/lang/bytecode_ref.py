"""A frozen copy of ``coevo.lang.kernels.run_bytecode`` as it was before its fast rewrite
(``subtree_sizes``, ``fold_pure``, ``_folded``, ``compile_run``, verbatim but renamed), so
the tests and ``benchmarks/bytecode.py`` can hold the new pipeline to it bit for bit."""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.lang import opcodes as oc

_JIT = {"cache": True, "nogil": True}

_C_FIRST = np.zeros(16, np.int32)  # by tree opcode: the form with a constant first argument
_C_LAST = np.zeros(16, np.int32)  # ... with a constant later argument
_TWO = np.zeros(16, np.int32)  # ... with two computed arguments
for _o, _cf, _cl, _t in ((oc.ADD, oc.CADD, oc.ADDC, oc.ADD2), (oc.SUB, oc.CSUB, oc.SUBC, oc.SUB2),
                         (oc.MUL, oc.CMUL, oc.MULC, oc.MUL2)):
    _C_FIRST[_o], _C_LAST[_o], _TWO[_o] = _cf, _cl, _t


@nb.njit(**_JIT)
def ref_subtree_sizes(arity):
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
def ref_fold_pure(op, arity, value, size):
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
        elif o == oc.ADD:
            if k == 0:
                v = 0.0
            else:
                v = stack[sp - 1]
                for a in range(2, k + 1):
                    v += stack[sp - a]
        elif o == oc.SUB:
            if k == 1:
                v = -stack[sp - 1]
            else:
                v = stack[sp - 1]
                for a in range(2, k + 1):
                    v -= stack[sp - a]
        elif o == oc.MUL:
            if k == 0:
                v = 1.0
            else:
                v = stack[sp - 1]
                for a in range(2, k + 1):
                    v *= stack[sp - a]
        elif o == oc.DIV:
            b = stack[sp - 2]
            v = 1.0 if b == 0.0 else stack[sp - 1] / b
        elif o == oc.ABS:
            v = abs(stack[sp - 1])
        elif o == oc.IFLTE:
            v = stack[sp - 3] if stack[sp - 1] <= stack[sp - 2] else stack[sp - 4]
        sp -= k
        stack[sp] = v
        sp += 1
        val[i] = v
    return ref_folded(op, arity, value, size, pure, val, sel)


@nb.njit(**_JIT)
def ref_folded(op, arity, value, size, pure, val, sel):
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
def ref_compile_run(op, arity, value, size):
    """The engine's bytecode of a (folded) prefix program: :func:`compile_code` with the
    superinstructions of :mod:`coevo.lang.opcodes` where they apply, each doing the
    operations of the plain instructions it replaces in their order:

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
    n = op.shape[0]
    cop = np.empty(2 * n + 2, dtype=np.int32)
    cia = np.zeros(2 * n + 2, dtype=np.int32)
    cfa = np.zeros(2 * n + 2, dtype=np.float64)
    # frames: node, state, next child, two slots (a pending opcode and its constant's
    # node; or the jump slots to patch)
    f_node = np.empty(n + 1, dtype=np.int64)
    f_state = np.empty(n + 1, dtype=np.int64)
    f_next = np.empty(n + 1, dtype=np.int64)
    f_a = np.empty(n + 1, dtype=np.int64)
    f_b = np.empty(n + 1, dtype=np.int64)
    top = 0
    f_node[0], f_state[0], f_next[0], f_a[0], f_b[0] = 0, 0, 1, -1, -1
    m = 0
    while top >= 0:
        i = f_node[top]
        o = op[i]
        k = arity[i]
        s = f_state[top]
        child = -1
        done = False
        if o == oc.CONST:
            cop[m] = oc.PUSH
            cfa[m] = value[i]
            m += 1
            done = True
        elif o == oc.LOOK or o == oc.TURN or o == oc.ABS:  # one argument
            if s == 0 and o != oc.ABS and op[i + 1] == oc.CONST:
                cop[m] = oc.LOOKC if o == oc.LOOK else oc.TURNC
                cfa[m] = value[i + 1]
                m += 1
                done = True
            elif s == 0:
                f_state[top] = 1
                child = i + 1
            else:
                cop[m] = o
                cia[m] = 1
                m += 1
                done = True
        elif o == oc.DIV:
            a = i + 1
            b = a + size[a]
            if s == 0:
                if op[b] == oc.CONST:
                    f_state[top] = 3
                    child = a
                elif op[a] == oc.CONST:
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
                m += 1
                done = True
            else:
                cop[m] = oc.DIVC if s == 3 else oc.CDIV
                cfa[m] = value[b] if s == 3 else value[a]
                m += 1
                done = True
        elif (o == oc.ADD or o == oc.SUB or o == oc.MUL) and k >= 1:
            if k == 1:
                if s == 0:
                    f_state[top] = 1
                    child = i + 1
                else:
                    if o == oc.SUB:
                        cop[m] = oc.NEG
                        m += 1
                    done = True
            elif s == 0:
                a = i + 1
                b = a + size[a]
                if op[a] == oc.CONST and op[b] != oc.CONST:
                    f_a[top] = _C_FIRST[o]
                    f_b[top] = a
                    f_state[top] = 2
                    f_next[top] = b + size[b]
                    child = b
                else:
                    f_state[top] = 1
                    f_next[top] = b
                    child = a
            else:
                if f_a[top] >= 0:  # the step of the child just compiled
                    cop[m] = f_a[top]
                    cfa[m] = value[f_b[top]] if f_b[top] >= 0 else 0.0
                    m += 1
                    f_a[top] = -1
                while child < 0 and f_state[top] < k:
                    ch = f_next[top]
                    f_next[top] += size[ch]
                    f_state[top] += 1
                    if op[ch] == oc.CONST:
                        cop[m] = _C_LAST[o]
                        cfa[m] = value[ch]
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
            if s == 0:
                if op[a] == oc.LOOK and op[a + 1] == oc.CONST and op[b] == oc.CONST:
                    f_a[top] = m
                    cop[m] = oc.LOOKCJ
                    cfa[m] = value[a + 1]
                    cop[m + 1] = oc.JMP  # the slot of the second constant; never run
                    cia[m + 1] = m + 2
                    cfa[m + 1] = value[b]
                    m += 2
                    s = 5
                elif op[b] == oc.CONST and op[a] != oc.CONST:
                    f_state[top] = 3
                    child = a
                elif op[a] == oc.CONST and op[b] != oc.CONST:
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
                cfa[m] = 0.0 if s == 2 else (value[b] if s == 3 else value[a])
                m += 1
                s = 5
            if s == 5:  # the comparison is compiled: the then-branch
                if op[c] == oc.CONST:  # PUSHJ: the then-branch and its jump in one
                    f_b[top] = m
                    cop[m] = oc.PUSHJ
                    cfa[m] = value[c]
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
    return cop[:m], cia[:m], cfa[:m]


@nb.njit(**_JIT)
def ref_run_bytecode(op, arity, value):
    """``(size, cop, cia, cfa)``: the subtree sizes and the bytecode the engine runs: the
    program with its pure subtrees folded and its static branches selected
    (:func:`fold_pure`), compiled with superinstructions (:func:`compile_run`)."""
    size = ref_subtree_sizes(arity)
    f_op, f_ar, f_val = ref_fold_pure(op, arity, value, size)
    cop, cia, cfa = ref_compile_run(f_op, f_ar, f_val, ref_subtree_sizes(f_ar))
    return size, cop, cia, cfa

