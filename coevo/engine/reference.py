"""The reference engine: the critter model of ``docs/model.md``, read as literally as possible.

This engine exists to be *obviously* right rather than fast. It is written from the model's rules
alone (plus the project decisions listed below) in plain Python, with Shapely doing the
geometry, and it shares nothing with the Numba engine except :func:`heading_vector` and the
constants of :mod:`coevo.engine.trial`. The test-suite runs both engines on the same cases, so
a disagreement between them points at a bug in one of them (or at a gap in the model's rules).

How each rule is implemented, and why:

* **Programs** are walked in prefix order straight from ``Program.op/arity/value/size`` (not
  from the Numba bytecode ``Program.code``, so that a bug in the compiler cannot hide in both
  engines). The walk is iterative, with an explicit stack, so deep programs do not hit
  Python's recursion limit. Arguments are evaluated left to right; ``iflte`` evaluates ``a``,
  then ``b``, then *only* the branch taken (``a <= b`` is false with a NaN, so NaN goes to
  ``d``).
* **Arithmetic** is IEEE double arithmetic on Python floats: ``+ - *`` never raise (overflow
  gives ``inf``, ``inf - inf`` gives ``nan``). ``+ - *`` fold left over their arguments as in
  Common Lisp: ``(+)`` is 0, ``(*)`` is 1, ``(- a)`` is ``-a``, ``(- a b c)`` is
  ``(a - b) - c``. ``%`` is protected: 1.0 where ``b == 0`` (``-0.0`` included), else
  ``a / b`` (Python's ``/`` only raises for a zero divisor, which never reaches it).
  ``abs`` is ``math.fabs``.
* **Heading** is kept unwrapped (``heading += clamped turn``, no modulo), and every direction,
  moving or looking, is ``heading_vector(angle)``: the quadrant-exact unit vector shared by
  both engines, so that a heading of 0.25 is exactly +y.
* ``(turn a)``: a non-finite ``a`` is an error; otherwise ``c = min(max(a, -0.05), 0.05)``,
  the heading and the step's net turn both change by ``c`` at once, and the value is ``c``.
* ``(look-for-obstacle a)``: a non-finite ``a`` is an error; otherwise the ray is the segment
  from the centre ``p`` to ``q = p + 15 * heading_vector(heading + a)`` (nothing beyond the
  fog range matters). Shapely's intersection says which segments the ray meets, and how;
  ``d``, the distance to the nearest meeting, is the project's pinned formula (see
  ``_World.sight``; a collinear overlap meets at its nearer end) and the value
  is ``(1 - d/15)**2`` where ``d < 15``, else 0 (no intersection: 0).
  Segments are closed, with ends decided by a tolerance (the endpoint rule): a segment whose
  end lies within ``END_TOLERANCE`` (1e-10) of the ray is met, which Shapely's intersection of
  the rounded ray can miss; the Numba engine's sign test carries the same tolerance.
* **One step**: net turn 0; evaluate the program once (an error ends the trial, the step not
  counted); ``abs(net) > 0.075`` is whiplash (step not counted); move 0.5 along the heading;
  a centre nearer than 0.5 (less ``CONTACT_TOLERANCE``, 1e-10) to any segment is a collision
  (step not counted); otherwise the
  step is survived and its net turn goes into the sums and the left/right counts.

* **Coverage** (``Trial.cells``): the poses of the finished trail, start included, mapped to
  ``(floor((x - x0) / cell), floor((y - y0) / cell))`` and counted once each (a set), with
  ``(x0, y0)`` the lower-left corner of the segments' bounding box unless given (the Numba
  engine's default too: the walls' corner on a walled course).

Zero-length segments (which :func:`check_segments` accepts) are point obstacles: GEOS ignores a
degenerate line in an intersection, so they are kept apart as a ``MultiPoint``.

* **Moving and blinking segments** (docs/dynamics.md): the world is rebuilt for each time it is
  seen: the looks of step ``t`` see the segments at time ``t``, the collision test after the
  move the segments at ``t + 1``; at time ``t`` a segment is displaced by ``A * sin(2 pi (t /
  P + phi)) * (dx, dy)``, the sine being the y of ``heading_vector(t / P + phi)``, and exists
  only where ``frac(t / Q + psi) < D`` (``_positions``; the same operations as the Numba
  engine's ``world_at``).
* **Noise**: the ``j``-th look of step ``t`` adds ``sigma_s * gauss(seed, k1, k2, k3, t, j)``
  to its value, clipped to [0, 1]; after the program, the step's net turn (the sum of its
  clamped turns) and the heading both get ``sigma_m * gauss(seed, k1, k2, k3, t, MOTOR)``,
  before the whiplash test; the draws are :func:`coevo.world.draws.gauss`, shared with the
  Numba engine.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import LineString, MultiLineString, MultiPoint, Point

from coevo.engine.trial import (
    CELL,
    CONTACT_TOLERANCE,
    END_TOLERANCE,
    FOG,
    RADIUS,
    STEP_LENGTH,
    STEP_LIMIT,
    TURN_LIMIT,
    WHIPLASH,
    Trial,
)
from coevo.lang import opcodes as oc
from coevo.lang.program import Program, parse
from coevo.world.course import check_motion, check_pose, check_segments
from coevo.world.draws import MOTOR, gauss, trial_key
from coevo.world.geometry import heading_vector

__all__ = ["replay_reference", "simulate_reference"]


class _CritterError(Exception):
    """A NaN or infinite argument to ``turn`` or ``look-for-obstacle``: the trial ends."""


class _World:
    """The obstacle segments as Shapely geometry, built once per trial."""

    def __init__(self, segments: np.ndarray):
        lines = [((x1, y1), (x2, y2)) for x1, y1, x2, y2 in segments.tolist()
                 if (x1, y1) != (x2, y2)]
        points = [(x1, y1) for x1, y1, x2, y2 in segments.tolist() if (x1, y1) == (x2, y2)]
        self.parts = [g for g in (MultiLineString(lines) if lines else None,
                                  MultiPoint(points) if points else None) if g is not None]
        # one geometry per segment, for the ray: a line, or a point where both ends agree
        self.ends = segments.tolist()
        self.pieces = np.array([Point(x1, y1) if (x1, y1) == (x2, y2)
                                else LineString([(x1, y1), (x2, y2)])
                                for x1, y1, x2, y2 in self.ends], dtype=object)
        self.heads = shapely.points(segments[:, :2]) if len(segments) else np.empty(0, object)
        self.tails = shapely.points(segments[:, 2:]) if len(segments) else np.empty(0, object)
        self.coincidences = 0  # looks that passed within END_TOLERANCE of a segment's end

    def clearance(self, x: float, y: float) -> float:
        """Distance from ``(x, y)`` to the nearest segment (inf in a world without any)."""
        c = Point(x, y)
        return min((c.distance(g) for g in self.parts), default=math.inf)

    def sight(self, x: float, y: float, dx: float, dy: float) -> float:
        """Distance along the ray ``(x, y) + t (dx, dy)``, ``0 <= t <= FOG``, to the nearest
        obstacle point it meets; ``inf`` when it meets none within the fog range.

        Shapely decides which segments the ray meets, and whether a meeting is a crossing or
        a collinear overlap. The distance itself is the project's pinned formula, the same
        in both engines, because the trajectories are chaotic and one ulp in a look value
        can grow into a different path: for a crossing ``cross(a - p, s) / cross(u, s)``
        (``u`` the unit direction, ``s = b - a``); for an overlap, the distance along the ray
        to its nearer end.

        Segments are closed (the endpoint rule, ``docs/model.md``): a segment whose end lies
        within ``END_TOLERANCE`` of the ray is met, even where Shapely's intersection of the
        rounded ray is empty (its far end ``p + FOG u`` is rounded, so an end exactly on the
        true ray can fall an ulp beside it). Such a look is counted in ``coincidences``: the
        tests can tell a disagreement at the tolerance's own edge (an end at 1e-10, a
        measure-zero event) from a bug.
        """
        ray = LineString([(x, y), (x + FOG * dx, y + FOG * dy)])
        hits = shapely.intersection(ray, self.pieces)
        near_end = (shapely.dwithin(ray, self.heads, END_TOLERANCE)
                    | shapely.dwithin(ray, self.tails, END_TOLERANCE))
        if near_end.any():
            self.coincidences += 1
        best = math.inf
        for k in np.flatnonzero(~shapely.is_empty(hits) | near_end):
            ax, ay, bx, by = self.ends[k]
            hit = hits[k]
            sx, sy = bx - ax, by - ay
            denom = dx * sy - dy * sx
            if hit.is_empty:  # an end within the tolerance, beside the rounded ray
                if denom != 0.0:
                    d = ((ax - x) * sy - (ay - y) * sx) / denom
                    if d < 0.0:  # the lines cross behind the critter: not met
                        continue
                else:
                    d = min((ax - x) * dx + (ay - y) * dy, (bx - x) * dx + (by - y) * dy)
            elif hit.geom_type == "Point" and denom != 0.0:
                d = ((ax - x) * sy - (ay - y) * sx) / denom
            else:  # an overlap along the ray (a point, where it only touches an end)
                d = min((cx - x) * dx + (cy - y) * dy
                        for cx, cy in shapely.get_coordinates(hit).tolist())
            best = min(best, max(d, 0.0))
        return best


def _positions(segments: np.ndarray, motion: np.ndarray, t: float) -> np.ndarray:
    """The segments that exist at time ``t``, at their positions then (docs/dynamics.md)."""
    out = []
    for (x1, y1, x2, y2), (dx, dy, amp, per, ph, q, duty, bph) in zip(
            segments.tolist(), motion.tolist(), strict=True):
        if q > 0.0:
            b = t / q + bph
            if not (b - math.floor(b)) < duty:
                continue
        if per > 0.0:
            off = amp * heading_vector(t / per + ph)[1]
            ox, oy = off * dx, off * dy
            x1, y1, x2, y2 = x1 + ox, y1 + oy, x2 + ox, y2 + oy
        out.append((x1, y1, x2, y2))
    return np.asarray(out, dtype=np.float64).reshape(-1, 4)


class _Critter:
    """The critter's pose and the net turn of the current step; ``turn`` and ``look``."""

    def __init__(self, world: _World, x: float, y: float, heading: float,
                 sigma_s: float = 0.0, draw=None):
        self.world = world
        self.x, self.y, self.heading = x, y, heading
        self.net = 0.0
        self.sigma_s, self.draw = sigma_s, draw  # draw(j): the j-th look draw of this step
        self.looks = 0

    def turn(self, a: float) -> float:
        if not math.isfinite(a):
            raise _CritterError(f"turn of a non-finite angle {a!r}")
        c = min(max(a, -TURN_LIMIT), TURN_LIMIT)
        self.heading += c
        self.net += c
        return c

    def look(self, a: float) -> float:
        if not math.isfinite(a):
            raise _CritterError(f"look-for-obstacle in a non-finite direction {a!r}")
        dx, dy = heading_vector(self.heading + a)
        d = self.world.sight(self.x, self.y, dx, dy)
        v = 0.0
        if d < FOG:
            t = 1.0 - d / FOG
            v = t * t
        if self.sigma_s > 0.0:
            v = min(max(v + self.sigma_s * self.draw(self.looks), 0.0), 1.0)
            self.looks += 1
        return v

    def move(self) -> None:
        dx, dy = heading_vector(self.heading)
        self.x += STEP_LENGTH * dx
        self.y += STEP_LENGTH * dy


class _Tree:
    """A program unpacked into Python lists for the tree walk.

    ``kids[i]`` are the indices of node ``i``'s children, left to right; ``first[i]`` are the
    children evaluated unconditionally (all of them, except for ``iflte``: only ``a`` and
    ``b``, the branch being chosen afterwards).
    """

    def __init__(self, program: Program):
        self.ops = [int(o) for o in program.op]
        self.consts = [float(v) for v in program.value]
        arity = [int(n) for n in program.arity]
        size = [int(s) for s in program.size]
        self.kids: list[tuple[int, ...]] = []
        for i, n in enumerate(arity):
            ks, k = [], i + 1
            for _ in range(n):
                ks.append(k)
                k += size[k]
            self.kids.append(tuple(ks))
        self.first = [ks[:2] if o == oc.IFLTE else ks for o, ks in zip(self.ops, self.kids,
                                                                       strict=True)]


def _apply(op: int, args: list[float], critter: _Critter) -> float:
    """The value of a function node (not ``iflte``) from its evaluated arguments."""
    if op == oc.ADD:
        if not args:
            return 0.0
        acc = args[0]
        for v in args[1:]:
            acc = acc + v
        return acc
    if op == oc.SUB:
        if len(args) == 1:
            return -args[0]
        acc = args[0]
        for v in args[1:]:
            acc = acc - v
        return acc
    if op == oc.MUL:
        if not args:
            return 1.0
        acc = args[0]
        for v in args[1:]:
            acc = acc * v
        return acc
    if op == oc.DIV:
        a, b = args
        return 1.0 if b == 0.0 else a / b
    if op == oc.ABS:
        return math.fabs(args[0])
    if op == oc.TURN:
        return critter.turn(args[0])
    if op == oc.LOOK:
        return critter.look(args[0])
    raise AssertionError(f"opcode {op} has no value rule")  # Program validates opcodes


def _evaluate(tree: _Tree, critter: _Critter) -> float:
    """Evaluate the program once (one step), left to right, ``iflte`` lazily.

    Each frame is ``[node, children to evaluate, how many done, their values]``. When an
    ``iflte`` has its ``a`` and ``b``, its frame is given the one branch taken as its only
    remaining child, and that branch's value becomes the ``iflte``'s value.
    """
    ops, consts, kids, first = tree.ops, tree.consts, tree.kids, tree.first
    if ops[0] == oc.CONST:
        return consts[0]
    stack: list[list] = [[0, first[0], 0, []]]
    result = 0.0
    while stack:
        frame = stack[-1]
        node, todo, k, args = frame
        if k < len(todo):
            frame[2] = k + 1
            child = todo[k]
            if ops[child] == oc.CONST:
                args.append(consts[child])
            else:
                stack.append([child, first[child], 0, []])
            continue
        op = ops[node]
        if op == oc.IFLTE:
            if len(args) == 2:
                a, b = args
                frame[1] = (kids[node][2] if a <= b else kids[node][3],)
                frame[2] = 0
                continue
            value = args[2]
        else:
            value = _apply(op, args, critter)
        stack.pop()
        if stack:
            stack[-1][3].append(value)
        else:
            result = value
    return result


def trail_cells(trail: np.ndarray, cell: float, origin: tuple[float, float]) -> int:
    """Distinct cells ``(floor((x - x0) / cell), floor((y - y0) / cell))`` among the poses
    of ``trail`` (floats, so that a pose far off the arena cannot overflow anything)."""
    x0, y0 = origin
    return len({(float(np.floor((x - x0) / cell)), float(np.floor((y - y0) / cell)))
                for x, y in trail[:, :2].tolist()})


def simulate_reference(program: Program | str, segments, start,
                       step_limit: int = STEP_LIMIT, *, cell: float = CELL,
                       origin=None, motion=None, sensor_noise: float = 0.0,
                       motor_noise: float = 0.0, seed: int = 0, key=(0, 0, 0),
                       coincidences: list[int] | None = None) -> Trial:
    """Run ``program`` for up to ``step_limit`` steps among ``segments`` from pose ``start``.

    ``segments`` is ``(n, 4)`` ``(x1, y1, x2, y2)`` (walls included), ``start`` is
    ``(x, y, heading in revolutions)``; both are checked first (:class:`CourseError`).
    Returns the :class:`Trial`: steps survived, cause (``survived``, ``collision``,
    ``whiplash`` or ``error``), the trail (the start pose, then the pose after each survived
    step), the sums of the survived steps' net turns and their left/right counts, and the
    coverage cells of side ``cell`` from ``origin`` (default: the lower-left corner of the
    segments' bounding box, ``(0, 0)`` without segments) that the trail visits.

    ``motion`` ``(n, 8)`` makes segments move and blink; ``sensor_noise`` and ``motor_noise``
    are the standard deviations of the noise, drawn for ``seed`` and the trial's ``key``
    ``(individual, opponent or case, start)`` (see the module's note).

    ``coincidences``, if a list, receives each step whose looks passed within
    ``END_TOLERANCE`` of a segment's end (see :meth:`_World.sight`).
    """
    if isinstance(program, str):
        program = parse(program)
    segs = check_segments(segments)
    motion = check_motion(motion, len(segs))
    sigma_s, sigma_m = float(sensor_noise), float(motor_noise)
    k1, k2, k3 = trial_key(*key)
    seed = int(seed)
    x, y, heading = check_pose(start)
    if isinstance(step_limit, bool) or not isinstance(step_limit, int | np.integer) \
            or step_limit < 1:
        raise ValueError(f"step_limit must be a positive integer, got {step_limit!r}")
    step_limit = int(step_limit)

    world = _World(segs if motion is None else _positions(segs, motion, 0.0))
    tree = _Tree(program)
    step = [0]
    critter = _Critter(world, x, y, heading, sigma_s,
                       lambda j: gauss(seed, k1, k2, k3, step[0], j))
    trail = [(x, y, heading)]
    sum_abs = sum_signed = 0.0
    left = right = 0
    cause = "survived"
    for t in range(step_limit):
        step[0] = t
        critter.net = 0.0
        critter.looks = 0
        seen = world.coincidences
        try:
            _evaluate(tree, critter)
        except _CritterError:
            cause = "error"
            break
        finally:
            if coincidences is not None and world.coincidences > seen:
                coincidences.append(t)
        if sigma_m > 0.0:
            eps = sigma_m * gauss(seed, k1, k2, k3, t, MOTOR)
            critter.net += eps
            critter.heading += eps
        net = critter.net
        if math.fabs(net) > WHIPLASH:
            cause = "whiplash"
            break
        critter.move()
        if motion is not None:
            world = critter.world = _World(_positions(segs, motion, t + 1.0))
        if world.clearance(critter.x, critter.y) < RADIUS - CONTACT_TOLERANCE:
            cause = "collision"
            break
        trail.append((critter.x, critter.y, critter.heading))
        sum_abs += math.fabs(net)
        sum_signed += net
        left += net > 0.0
        right += net < 0.0
    if origin is None:
        ends = segs.tolist()  # the segments as given (their positions at no particular time)
        origin = ((min(min(s[0], s[2]) for s in ends), min(min(s[1], s[3]) for s in ends))
                  if ends else (0.0, 0.0))
    trail_arr = np.array(trail, dtype=np.float64).reshape(-1, 3)
    return Trial(steps=len(trail) - 1, cause=cause, trail=trail_arr,
                 sum_abs_turn=sum_abs, sum_turn=sum_signed, left=int(left), right=int(right),
                 step_limit=step_limit, cells=trail_cells(trail_arr, float(cell), tuple(origin)))


def replay_reference(turns, segments, start) -> tuple[int, str]:
    """``(steps survived, cause)`` of a critter that makes the net turn ``turns[t]`` at step
    ``t`` instead of running a program (the benchmark's solvability witnesses): the step of
    :func:`simulate_reference` with the program's net turn replaced. The poses are plain
    Python (the heading changes by the turn, the centre moves 0.5 along
    :func:`heading_vector`); Shapely gives every pose's distance to the segments at once,
    and the first pose nearer than ``0.5 - CONTACT_TOLERANCE`` is the collision. The Numba
    engine's ``replay_turns`` is the same rule."""
    segs = check_segments(segments)
    x, y, heading = check_pose(start)
    xs, ys = [], []
    cause, n = "survived", 0
    for a in (float(v) for v in turns):
        if not math.isfinite(a):
            cause = "error"
            break
        if math.fabs(a) > WHIPLASH:
            cause = "whiplash"
            break
        heading += a
        dx, dy = heading_vector(heading)
        x += STEP_LENGTH * dx
        y += STEP_LENGTH * dy
        xs.append(x)
        ys.append(y)
        n += 1
    if xs and len(segs):
        world = _World(segs)
        pts = shapely.points(np.asarray(xs), np.asarray(ys))
        clear = np.min([shapely.distance(pts, g) for g in world.parts], axis=0)
        hit = np.flatnonzero(clear < RADIUS - CONTACT_TOLERANCE)
        if len(hit):
            return int(hit[0]), "collision"
    return n, cause
