"""The Numba core: ray casting, clearance and a whole trial in one compiled call.

Compiled once (``cache=True``) for all programs: a program is data (its bytecode), never
compiled code. No ``fastmath`` anywhere: the trajectories decide fitness, and reassociated
floating point would change them. ``error_model="numpy"`` drops Python's division checks
(the ray cast divides by a determinant that may be zero; the result is then masked).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from coevo.engine.trial import (
    COLLISION,
    ERROR,
    FOG,
    RADIUS,
    STEP_LENGTH,
    SURVIVED,
    TURN_LIMIT,
    WHIPLASH,
    WHIPLASH_DEATH,
)
from coevo.lang import opcodes as oc
from coevo.world import geometry

_JIT = {"cache": True, "nogil": True, "error_model": "numpy"}

_PUSH, _ADD, _SUB, _MUL, _DIV, _ABS = oc.PUSH, oc.ADD, oc.SUB, oc.MUL, oc.DIV, oc.ABS
_TURN, _LOOK, _JNLE, _JMP = oc.TURN, oc.LOOK, oc.JNLE, oc.JMP
_R2 = RADIUS * RADIUS
_PAD = 16  # doubles: 128 bytes
_BLOCK = 16  # tasks dealt to a worker at a time


#: The shared heading vector (coevo.world.geometry), compiled from the same source.
heading_vector = nb.njit(**_JIT)(geometry.heading_vector)


@nb.njit(**_JIT)
def ray_distance(segs: np.ndarray, lo: int, hi: int, px: float, py: float, dx: float,
                 dy: float) -> float:
    """Distance from ``p`` along the unit direction ``(dx, dy)`` to the nearest point where
    the ray meets one of ``segs[lo:hi]``; ``inf`` if it meets none.

    The distance is pinned to one formula, shared with the reference engine, because the
    trajectories are chaotic (one ulp in a look value can become a different path):
    ``d = cross(a - p, s) / cross(u, s)`` for a crossing; for a collinear overlap the nearer
    end, ``max(0, min(dot(a - p, u), dot(b - p, u)))``. Whether the ray crosses a segment is
    decided by signs (``t >= 0`` and ``0 <= u <= 1`` without dividing), so the one division
    is paid only for the segments actually met.
    """
    best = np.inf
    for i in range(lo, hi):
        ax = segs[i, 0]
        ay = segs[i, 1]
        sx = segs[i, 2] - ax
        sy = segs[i, 3] - ay
        apx = ax - px
        apy = ay - py
        denom = dx * sy - dy * sx
        tnum = apx * sy - apy * sx
        unum = apx * dy - apy * dx
        if denom > 0.0:
            if tnum >= 0.0 and unum >= 0.0 and unum <= denom:
                best = min(best, tnum / denom)
        elif denom < 0.0:
            if tnum <= 0.0 and unum <= 0.0 and unum >= denom:
                best = min(best, tnum / denom)
        elif unum == 0.0:
            # collinear: parallel and on the ray's line; project both ends onto the ray
            ta = apx * dx + apy * dy
            tb = (apx + sx) * dx + (apy + sy) * dy
            if max(ta, tb) >= 0.0:
                best = min(best, max(min(ta, tb), 0.0))
    return best


@nb.njit(**_JIT)
def collides(segs: np.ndarray, lo: int, hi: int, px: float, py: float) -> bool:
    """Whether the centre ``p`` is nearer than the critter's radius to any of ``segs[lo:hi]``."""
    hit = False
    for i in range(lo, hi):
        ax = segs[i, 0]
        ay = segs[i, 1]
        sx = segs[i, 2] - ax
        sy = segs[i, 3] - ay
        wx = px - ax
        wy = py - ay
        l2 = sx * sx + sy * sy
        t = (wx * sx + wy * sy) / l2
        t = min(max(t, 0.0), 1.0)
        if l2 == 0.0:
            t = 0.0
        cx = wx - t * sx
        cy = wy - t * sy
        hit |= (cx * cx + cy * cy) < _R2
    return hit


@nb.njit(**_JIT)
def run_trial(cop, cia, cfa, c0: int, c1: int, segs, s0: int, s1: int, x: float, y: float,
              h: float, steps: int, trail, record: bool, stack):
    """One trial: ``steps`` evaluations of the bytecode ``cop/cia/cfa[c0:c1]`` on
    ``segs[s0:s1]`` from ``(x, y, h)``.

    Returns ``(survived steps, cause, sum |net turn|, sum net turn, left, right)``; with
    ``record``, ``trail[k]`` is the pose after survived step k (``trail[0]`` the start).
    """
    n = 0
    cause = SURVIVED
    sabs = 0.0
    ssig = 0.0
    left = 0
    right = 0
    if record:
        trail[0, 0] = x
        trail[0, 1] = y
        trail[0, 2] = h
    for _ in range(steps):
        net = 0.0
        sp = 0
        pc = c0
        err = False
        while pc < c1:
            o = cop[pc]
            if o == _PUSH:
                stack[sp] = cfa[pc]
                sp += 1
            elif o == _LOOK:
                a = stack[sp - 1]
                if not math.isfinite(a):
                    err = True
                    break
                dx, dy = heading_vector(h + a)
                d = ray_distance(segs, s0, s1, x, y, dx, dy)
                v = 0.0
                if d < FOG:
                    g = 1.0 - d / FOG
                    v = g * g
                stack[sp - 1] = v
            elif o == _TURN:
                a = stack[sp - 1]
                if not math.isfinite(a):
                    err = True
                    break
                c = min(max(a, -TURN_LIMIT), TURN_LIMIT)
                h += c
                net += c
                stack[sp - 1] = c
            elif o == _ADD:
                k = cia[pc]
                if k == 0:
                    stack[sp] = 0.0
                    sp += 1
                else:
                    base = sp - k
                    acc = stack[base]
                    for j in range(base + 1, sp):
                        acc += stack[j]
                    stack[base] = acc
                    sp = base + 1
            elif o == _SUB:
                k = cia[pc]
                base = sp - k
                if k == 1:
                    stack[base] = -stack[base]
                else:
                    acc = stack[base]
                    for j in range(base + 1, sp):
                        acc -= stack[j]
                    stack[base] = acc
                    sp = base + 1
            elif o == _MUL:
                k = cia[pc]
                if k == 0:
                    stack[sp] = 1.0
                    sp += 1
                else:
                    base = sp - k
                    acc = stack[base]
                    for j in range(base + 1, sp):
                        acc *= stack[j]
                    stack[base] = acc
                    sp = base + 1
            elif o == _DIV:
                b = stack[sp - 1]
                sp -= 1
                if b == 0.0:
                    stack[sp - 1] = 1.0
                else:
                    stack[sp - 1] = stack[sp - 1] / b
            elif o == _ABS:
                stack[sp - 1] = abs(stack[sp - 1])
            elif o == _JNLE:
                b = stack[sp - 1]
                a = stack[sp - 2]
                sp -= 2
                if not (a <= b):
                    pc = c0 + cia[pc]
                    continue
            elif o == _JMP:
                pc = c0 + cia[pc]
                continue
            pc += 1
        if err:
            cause = ERROR
            break
        if abs(net) > WHIPLASH:
            cause = WHIPLASH_DEATH
            break
        dx, dy = heading_vector(h)
        x += STEP_LENGTH * dx
        y += STEP_LENGTH * dy
        if collides(segs, s0, s1, x, y):
            cause = COLLISION
            break
        n += 1
        sabs += abs(net)
        ssig += net
        if net > 0.0:
            left += 1
        elif net < 0.0:
            right += 1
        if record:
            trail[n, 0] = x
            trail[n, 1] = y
            trail[n, 2] = h
    return n, cause, sabs, ssig, left, right


@nb.njit(**_JIT)
def _run_range(w, stride, cop, cia, cfa, code_off, segs, seg_off, t_prog, t_course, t_pose,
               steps, max_code, o_steps, o_cause, o_sabs, o_ssig, o_left, o_right):
    # Padded on both sides: two workers' stacks must not share a cache line (false sharing
    # on every push halved the parallel speed-up when they did).
    buf = np.empty(max_code + 1 + 2 * _PAD, dtype=np.float64)
    stack = buf[_PAD:]
    trail = np.empty((1, 3), dtype=np.float64)
    n_tasks = t_prog.shape[0]
    for b0 in range(w * _BLOCK, n_tasks, stride * _BLOCK):
        for i in range(b0, min(b0 + _BLOCK, n_tasks)):
            p = t_prog[i]
            c = t_course[i]
            n, cause, sabs, ssig, left, right = run_trial(
                cop, cia, cfa, code_off[p], code_off[p + 1], segs, seg_off[c], seg_off[c + 1],
                t_pose[i, 0], t_pose[i, 1], t_pose[i, 2], steps, trail, False, stack)
            o_steps[i] = n
            o_cause[i] = cause
            o_sabs[i] = sabs
            o_ssig[i] = ssig
            o_left[i] = left
            o_right[i] = right


@nb.njit(**_JIT)
def run_tasks_serial(cop, cia, cfa, code_off, segs, seg_off, t_prog, t_course, t_pose, steps,
                     max_code, o_steps, o_cause, o_sabs, o_ssig, o_left, o_right):
    """Every task on the calling thread."""
    _run_range(0, 1, cop, cia, cfa, code_off, segs, seg_off, t_prog, t_course, t_pose, steps,
               max_code, o_steps, o_cause, o_sabs, o_ssig, o_left, o_right)


@nb.njit(parallel=True, **_JIT)
def run_tasks_parallel(cop, cia, cfa, code_off, segs, seg_off, t_prog, t_course, t_pose, steps,
                       max_code, o_steps, o_cause, o_sabs, o_ssig, o_left, o_right, workers):
    """Tasks dealt round-robin to ``workers`` threads (trials differ in length by 300x; a
    round-robin deal balances them where contiguous chunks would not). Each task writes only
    its own output slots, so results do not depend on the thread count."""
    for w in nb.prange(workers):
        _run_range(w, workers, cop, cia, cfa, code_off, segs, seg_off, t_prog, t_course,
                   t_pose, steps, max_code, o_steps, o_cause, o_sabs, o_ssig, o_left, o_right)
