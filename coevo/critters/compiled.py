"""The single-pool steady-state loop compiled: many births of batch size 1 in one call.

Each birth is the paper's algorithm exactly as :meth:`SteadyStateGP.step` runs it: two
parents by the compiled selection, the compiled crossover (no mutation), bred again while
the child is over the size limit or already in the pool; the child run on every fitness
case by the engine's :func:`~coevo.engine.numba_engine.run_trial` with the arguments
:class:`~coevo.engine.prepared.PreparedCases` gives it; its paper score
(:func:`~coevo.engine.prepared.trial_scores`); the replacement draw; the insertion. Same
draws in the same order on the same two generators, so the same run (tested against
``step``, and by ``benchmarks/same_tables.py``).

Uniqueness without the text: two programs print the same Lisp text exactly when their
opcodes, arities and the bits of their constants are equal (the printer writes a function
node's name and arity and a constant's shortest round-trip text, ``-0.0`` apart from
``0``), so the loop compares those arrays against the pool's (a 64-bit hash per slot
first). The caller keeps the pool's text index; :meth:`Pool.replace` raises on a text
duplicate, so a disagreement could not pass silently.

One call unboxes the two ``Generator`` objects once (Numba does it through ``ctypes`` on
every call, a few microseconds each: as long as a small trial).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from coevo.address import Callee
from coevo.engine import numba_engine as ne
from coevo.engine.prepared import trial_scores
from coevo.lang import kernels as lk
from coevo.lang import opcodes as oc
from coevo.pools import kernels as pk

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}
_FNV_OFFSET = np.uint64(0xCBF29CE484222325)
_FNV_PRIME = np.uint64(0x100000001B3)


@nb.njit(**_JIT)
def program_hash(op, ar, bits, n):
    """FNV-1a over the first ``n`` nodes' opcode and arity, and a constant's bits."""
    h = _FNV_OFFSET
    for i in range(n):
        h = (h ^ np.uint64((np.int64(op[i]) & 0xFF) | (np.int64(ar[i]) << 8))) * _FNV_PRIME
        if op[i] == oc.CONST:
            h = (h ^ np.uint64(bits[i])) * _FNV_PRIME
    return h


@nb.njit(**_JIT)
def hash_rows(ops, ars, bits, lens, out):
    """:func:`program_hash` of every row of a program store into ``out``."""
    for s in range(lens.shape[0]):
        out[s] = program_hash(ops[s], ars[s], bits[s], lens[s])


@nb.njit(**_JIT)
def put_rows(ops, ars, vals, lens, hashes, hashed, slots, op, ar, val, off):
    """Program ``k`` (nodes ``off[k]:off[k + 1]`` of ``op, ar, val``) into row
    ``slots[k]`` of a program store, its hash too when the store keeps them."""
    bits = val.view(np.int64)
    for k in range(slots.shape[0]):
        s = slots[k]
        a = off[k]
        m = off[k + 1] - a
        for i in range(m):
            ops[s, i] = op[a + i]
            ars[s, i] = ar[a + i]
            vals[s, i] = val[a + i]
        lens[s] = m
        if hashed:
            hashes[s] = program_hash(op[a:a + m], ar[a:a + m], bits[a:a + m], m)


@nb.njit(**_JIT)
def _same(op, ar, bits, n, s_op, s_ar, s_bits, m):
    """Whether the two programs print the same text: equal opcodes, arities and constants'
    bits."""
    if n != m:
        return False
    for i in range(n):
        if op[i] != s_op[i] or ar[i] != s_ar[i]:
            return False
        if op[i] == oc.CONST and bits[i] != s_bits[i]:
            return False
    return True


@nb.njit(**_JIT)
def _in_pool(op, ar, bits, n, h, hashes, ops, ars, sbits, lens):
    for s in range(lens.shape[0]):
        if hashes[s] == h and _same(op, ar, bits, n, ops[s], ars[s], sbits[s], lens[s]):
            return True
    return False


@nb.njit(**_JIT)
def births_loop(fns, rng_b, rng_r, n_births, first_id, pool, breed, cases, outs):
    """Up to ``n_births`` births (ids ``first_id, ...``); returns how many were made (fewer:
    no new unique child within the tries, at the next one).

    ``pool`` = ``(fitness, ids, hashes, ops, ars, vals, lens)``, updated in place by every
    insertion (rows of width at least the size limit); ``breed`` = ``(select code,
    tournament size, crossover rate, p_internal, size limit, tries, replace code,
    replacement size, if_better)``; ``cases`` = the prepared cases ``(segs, seg_off, grid,
    course, pose, origin, step_limit, max_segs, cell, motion, moving, sig_s, sig_m, seed)``;
    ``outs`` = ``(child op, arity, value, offsets, parents, steps, cause, sum |turn|, sum
    turn, left, right, cells, score, fitness, inserted, replaced id, slot)`` per birth (per
    birth and case for the trial columns). ``fns`` = the addresses of the trial, the
    bytecode compiler, the breeding of one child and the crossover (:func:`addresses`).
    """
    trial, code, child, xover = fns
    fitness, ids, hashes, ops, ars, vals, lens = pool
    sel_code, tsize, xrate, p_int, max_size, max_tries, rep_code, rsize, if_better = breed
    (segs, seg_off, grid, course, pose, origin, step_limit, max_segs, cell, motion, moving,
     sig_s, sig_m, seed) = cases
    (o_op, o_ar, o_val, o_off, o_par, o_steps, o_cause, o_sabs, o_ssig, o_left, o_right,
     o_cells, o_score, o_fit, o_ins, o_rep, o_slot) = outs
    sbits = vals.view(np.int64)
    n_cases = course.shape[0]
    noisy = sig_s > 0.0 or sig_m > 0.0
    stack = np.empty(2 * max_size + 2, np.float64)
    trail = np.empty((1, 3), np.float64)
    scratch = ne.new_scratch(max_segs, step_limit)
    t_steps = np.zeros(1, np.int64)
    t_sabs = np.zeros(1, np.float64)
    t_ssig = np.zeros(1, np.float64)
    t_score = np.zeros(1, np.float64)
    no_hash = np.zeros(0, np.uint64)
    no_off = np.zeros(1, np.int64)
    no_bits = vals[0, :0].view(np.int64)
    for k in range(n_births):
        found, op, ar, val, h, a, b = new_child_at(child, (
            xover, rng_b, fitness, hashes, ops, ars, vals, sbits, lens, sel_code, tsize, xrate,
            p_int, max_size, max_tries, no_hash, ops[0, :0], ars[0, :0], no_bits, no_off,
            np.int64(0)))
        if not found:
            return k
        n = op.shape[0]
        o0 = o_off[k]
        o_off[k + 1] = o0 + n
        for q in range(n):  # element loops, not slice assignments: see lang/kernels.py
            o_op[o0 + q] = op[q]
            o_ar[o0 + q] = ar[q]
            o_val[o0 + q] = val[q]
        o_par[k, 0] = ids[a]
        o_par[k, 1] = ids[b]
        ident = first_id + k
        _, cop, cia, cfa = lk.run_bytecode_at(code, (op, ar, val))  # the engine's bytecode
        for c in range(n_cases):
            cc = course[c]
            k1 = np.uint64(ident) if noisy else np.uint64(0)
            k2 = np.uint64(c) if noisy else np.uint64(0)
            st, cause, sabs, ssig, left, right, cells = ne.trial_at(trial, (
                cop, cia, cfa, 0, cop.shape[0], segs, seg_off[cc], seg_off[cc + 1], cc, grid,
                pose[c, 0], pose[c, 1], pose[c, 2], step_limit, trail, False, stack, scratch,
                ne.GRID_FROM, True, origin[c, 0], origin[c, 1], cell, motion, moving[cc],
                sig_s, sig_m, seed, k1, k2, np.uint64(0)))
            o_steps[k, c] = st
            o_cause[k, c] = cause
            o_sabs[k, c] = sabs
            o_ssig[k, c] = ssig
            o_left[k, c] = left
            o_right[k, c] = right
            o_cells[k, c] = cells
            t_steps[0] = st
            t_sabs[0] = sabs
            t_ssig[0] = ssig
            trial_scores(t_steps, step_limit, t_sabs, t_ssig, t_score)
            o_score[k, c] = t_score[0]
        fit = o_score[k, 0]  # one case: its score is every built-in aggregate
        o_fit[k] = fit
        slot = pk.replace_slot(rng_r, fitness, rsize, rep_code)
        o_slot[k] = slot
        if if_better and not fit > fitness[slot]:
            o_ins[k] = False
            o_rep[k] = -1
            continue
        o_ins[k] = True
        o_rep[k] = ids[slot]
        fitness[slot] = fit
        ids[slot] = ident
        hashes[slot] = h
        for q in range(n):
            ops[slot, q] = op[q]
            ars[slot, q] = ar[q]
            vals[slot, q] = val[q]
        lens[slot] = n
    return n_births


@nb.njit(**_JIT)
def _in_batch(op, ar, bits, n, h, o_hash, o_op, o_ar, o_bits, o_off, k):
    for j in range(k):
        a = o_off[j]
        b = o_off[j + 1]
        if o_hash[j] == h and _same(op, ar, bits, n, o_op[a:b], o_ar[a:b], o_bits[a:b], b - a):
            return True
    return False


@nb.njit(**_JIT)
def _new_child(xover, rng, fitness, hashes, ops, ars, vals, sbits, lens, sel_code, tsize,
               xrate, p_int, max_size, max_tries, o_hash, o_op, o_ar, o_bits, o_off, k):
    """One child as ``breed_unique`` breeds it: select twice, crossover, again while over
    the size limit, in the pool or among the batch's first ``k`` children, at most
    ``max_tries`` times. ``(found, op, arity, value, hash, mother slot, father slot)``;
    ``xover`` is the crossover's address (``kernels.XOVER.address()``)."""
    a = b = 0
    op = ops[0, :0].copy()
    ar = ars[0, :0].copy()
    val = vals[0, :0].copy()
    h = np.uint64(0)
    for _ in range(max_tries):
        a = pk.select(rng, fitness, tsize, sel_code)
        b = pk.select(rng, fitness, tsize, sel_code)
        la = lens[a]
        lb = lens[b]
        crossed, op, ar, val = lk.crossover_at(xover, (
            rng, xrate, p_int, ops[a, :la], ars[a, :la], vals[a, :la], ops[b, :lb],
            ars[b, :lb], vals[b, :lb]))
        if not crossed:  # the mother: over the limit, or in the pool
            continue
        m = op.shape[0]
        if m > max_size:
            continue
        bits = val.view(np.int64)
        h = program_hash(op, ar, bits, m)
        if _in_pool(op, ar, bits, m, h, hashes, ops, ars, sbits, lens) or _in_batch(
                op, ar, bits, m, h, o_hash, o_op, o_ar, o_bits, o_off, k):
            continue
        return True, op, ar, val, h, a, b
    return False, op, ar, val, h, a, b


@nb.njit(**_JIT)
def breed_batch(fns, rng, n, pool, breed):
    """``n`` children new to the pool and to each other, each as ``breed_unique`` breeds it
    (select twice, crossover, bred again while over the size limit or a duplicate, at most
    ``tries`` times a child). ``pool`` = ``(fitness, ids, hashes, ops, ars, vals, lens)``
    (not changed), ``breed`` = ``(select code, tournament size, crossover rate,
    p_internal, size limit, tries)``. Returns ``(made, op, arity, value, offsets,
    parents)``: ``made < n`` when child ``made`` found no new program within the tries.
    ``fns`` is :func:`breed_addresses`."""
    child, xover = fns
    fitness, ids, hashes, ops, ars, vals, lens = pool
    sel_code, tsize, xrate, p_int, max_size, max_tries = breed
    sbits = vals.view(np.int64)
    o_op = np.empty(n * max_size, ops.dtype)
    o_ar = np.empty(n * max_size, ars.dtype)
    o_val = np.empty(n * max_size, vals.dtype)
    o_bits = o_val.view(np.int64)
    o_off = np.zeros(n + 1, np.int64)
    o_hash = np.zeros(n, np.uint64)
    o_par = np.empty((n, 2), np.int64)
    for k in range(n):
        found, op, ar, val, h, a, b = new_child_at(child, (
            xover, rng, fitness, hashes, ops, ars, vals, sbits, lens, sel_code, tsize, xrate, p_int,
            max_size, max_tries, o_hash, o_op, o_ar, o_bits, o_off, k))
        if not found:
            return k, o_op, o_ar, o_val, o_off, o_par
        m = op.shape[0]
        o0 = o_off[k]
        for q in range(m):
            o_op[o0 + q] = op[q]
            o_ar[o0 + q] = ar[q]
            o_val[o0 + q] = val[q]
        o_off[k + 1] = o0 + m
        o_hash[k] = h
        o_par[k, 0] = ids[a]
        o_par[k, 1] = ids[b]
    return n, o_op, o_ar, o_val, o_off, o_par


# -- the signatures compiled ahead at a cold start (coevo.ahead; tested against a run's) -------

def _a(dtype, ndim: int = 1):
    return nb.types.Array(dtype, ndim, "C")


_t = nb.types
_GEN = nb.typeof(np.random.default_rng(0))
_POOL = _t.Tuple((_a(_t.float64), _a(_t.int64), _a(_t.uint64), _a(_t.int8, 2),
                  _a(_t.int32, 2), _a(_t.float64, 2), _a(_t.int64)))
#: :func:`_new_child`'s one signature, and its results
CHILD_ARGS = (_t.int64, _GEN, _a(_t.float64), _a(_t.uint64), _a(_t.int8, 2), _a(_t.int32, 2),
              _a(_t.float64, 2), _a(_t.int64, 2), _a(_t.int64), _t.int64, _t.int64, _t.float64,
              _t.float64, _t.int64, _t.int64, _a(_t.uint64), _a(_t.int8), _a(_t.int32),
              _a(_t.int64), _a(_t.int64), _t.int64)
CHILD_RETURNS = _t.Tuple((_t.boolean, _a(_t.int8), _a(_t.int32), _a(_t.float64), _t.uint64,
                          _t.int64, _t.int64))
#: :func:`_new_child` by its address (coevo.address): compiled once, not into both loops
CHILD = Callee(_new_child, CHILD_ARGS, CHILD_RETURNS)
#: ``new_child_at(CHILD.address(), (rng, fitness, ...))``
new_child_at = CHILD.call


def addresses() -> tuple[int, int, int, int]:
    """:func:`births_loop`'s ``fns``: the trial's, the bytecode compiler's,
    :func:`_new_child`'s and the crossover's addresses (each compiled, or loaded, once per
    process)."""
    return ne.trial_address(), lk.CODE.address(), CHILD.address(), lk.XOVER.address()


def breed_addresses() -> tuple[int, int]:
    """:func:`breed_batch`'s ``fns``: :func:`_new_child`'s and the crossover's addresses."""
    return CHILD.address(), lk.XOVER.address()


#: the argument types a run calls :func:`births_loop` and :func:`breed_batch` with
SIGNATURES = {
    "_new_child": CHILD_ARGS,
    "put_rows": (_a(_t.int8, 2), _a(_t.int32, 2), _a(_t.float64, 2), _a(_t.int64),
                 _a(_t.uint64), _t.boolean, _a(_t.int64), _a(_t.int8), _a(_t.int32),
                 _a(_t.float64), _a(_t.int64)),
    "births_loop": (
        _t.UniTuple(_t.int64, 4), _GEN, _GEN, _t.int64, _t.int64, _POOL,
        _t.Tuple((_t.int64, _t.int64, _t.float64, _t.float64, _t.int64, _t.int64, _t.int64,
                  _t.int64, _t.boolean)),
        _t.Tuple((_a(_t.float64, 2), _a(_t.int64), ne.TRIAL_ARGS[9], _a(_t.int64),
                  _a(_t.float64, 2), _a(_t.float64, 2), _t.int64, _t.int64, _t.float64,
                  _a(_t.float64, 2), _a(_t.boolean), _t.float64, _t.float64, _t.uint64)),
        _t.Tuple((_a(_t.int8), _a(_t.int32), _a(_t.float64), _a(_t.int64), _a(_t.int64, 2),
                  _a(_t.int64, 2), _a(_t.int8, 2), _a(_t.float64, 2), _a(_t.float64, 2),
                  _a(_t.int64, 2), _a(_t.int64, 2), _a(_t.int64, 2), _a(_t.float64, 2),
                  _a(_t.float64), _a(_t.boolean), _a(_t.int64), _a(_t.int64)))),
    "breed_batch": (
        _t.UniTuple(_t.int64, 2), _GEN, _t.int64, _POOL,
        _t.Tuple((_t.int64, _t.int64, _t.float64, _t.float64, _t.int64, _t.int64))),
}
