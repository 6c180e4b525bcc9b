"""The critter model written the way a researcher would write it today with DEAP.

This is the peer that ``benchmarks/engine.py`` measures the Numba engine against. It follows
DEAP's own artificial-ant example (``examples/gp/ant.py``): the primitive set holds *closure
factories* -- each primitive, given its children (functions of no arguments), returns a
function of no arguments that does the work when called -- so ``iflte`` calls only the branch
it takes, and ``turn`` and ``look-for-obstacle`` act on one module-level critter, as the ant
example's primitives act on its ``AntSimulator``. ``gp.compile`` turns a tree into that
closure (DEAP evaluates the tree's string with ``eval``; that is what DEAP does). The world is a
plain list of segment tuples, and the ray cast and the point-segment distance are plain
Python loops over it (``math`` only, no numpy in the inner loop).

It implements the model of ``docs/model.md`` with the project's decisions
(the quadrant-exact heading vector; the pinned formula of the distance along the ray; a
collinear overlap is met at its nearer end; a non-finite argument to ``turn`` or
``look-for-obstacle`` ends the trial with cause ``error``), and nothing of coevo's engines:
the only coevo import is the opcode table, used by :func:`program_to_tree` to read the
project's programs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from deap import gp

# The model's constants (docs/model.md, "Units").
STEPS = 300
STEP_LENGTH = 0.5
RADIUS = 0.5
TURN_LIMIT = 0.05
WHIPLASH = 0.075
FOG = 15.0


# the project's pinned Taylor coefficients (coevo.world.geometry): 1/n! with alternating signs
_S = [(-1.0 if k % 2 else 1.0) / math.factorial(2 * k + 1) for k in range(1, 9)]
_C = [(-1.0 if k % 2 else 1.0) / math.factorial(2 * k) for k in range(1, 10)]
S3, S5, S7, S9, S11, S13, S15, S17 = _S
C2, C4, C6, C8, C10, C12, C14, C16, C18 = _C
TWO_PI = 2.0 * math.pi


def heading_vector(theta):
    """Unit vector of ``theta`` revolutions: the project's pinned function (reduced to the
    nearest quarter turn, so 0.25 is exactly +y, then Taylor polynomials by Horner's rule),
    copied from coevo.world.geometry in plain-float Python."""
    r = theta - math.floor(theta)
    k = math.floor(r * 4.0 + 0.5)
    a = TWO_PI * (r - k * 0.25)
    z = a * a
    s = a + a * z * (S3 + z * (S5 + z * (S7 + z * (S9 + z * (S11 + z * (
        S13 + z * (S15 + z * S17)))))))
    c = 1.0 + z * (C2 + z * (C4 + z * (C6 + z * (C8 + z * (C10 + z * (
        C12 + z * (C14 + z * (C16 + z * C18))))))))
    q = k % 4
    if q == 0:
        return c, s
    if q == 1:
        return -s, c
    if q == 2:
        return -c, -s
    return s, -c


# ---------------------------------------------------------------------------------------------
# The world: a ray cast and a clearance test over a list of segments
# ---------------------------------------------------------------------------------------------

def ray_distance(segments, px, py, dx, dy):
    """Distance from ``(px, py)`` along the unit direction ``(dx, dy)`` to the nearest point
    where the ray meets a segment; ``inf`` if it meets none.

    The project pins the formula (the trajectories are chaotic: one ulp in a look value can
    grow into another path): for a crossing ``d = cross(a - p, s) / cross(u, s)``, with
    ``s = b - a``; for a collinear overlap, its nearer end ``max(0, min(dot(a - p, u),
    dot(b - p, u)))``. The caller treats ``d >= FOG`` as nothing seen.
    """
    best = math.inf
    for ax, ay, bx, by in segments:
        sx = bx - ax
        sy = by - ay
        apx = ax - px
        apy = ay - py
        denom = dx * sy - dy * sx
        unum = apx * dy - apy * dx
        if denom != 0.0:
            t = (apx * sy - apy * sx) / denom     # along the ray
            u = unum / denom                      # along the segment
            if t >= 0.0 and 0.0 <= u <= 1.0 and t < best:
                best = t
        elif unum == 0.0:
            # parallel and on the ray's line: the overlap's nearer end, if there is an overlap
            ta = apx * dx + apy * dy
            tb = (apx + sx) * dx + (apy + sy) * dy
            if max(ta, tb) >= 0.0:
                best = min(best, max(min(ta, tb), 0.0))
    return best


def collides(segments, px, py):
    """Whether the point ``(px, py)`` is nearer than the critter's radius to a segment."""
    r2 = RADIUS * RADIUS
    for ax, ay, bx, by in segments:
        sx = bx - ax
        sy = by - ay
        wx = px - ax
        wy = py - ay
        l2 = sx * sx + sy * sy
        t = 0.0
        if l2 != 0.0:
            t = min(max((wx * sx + wy * sy) / l2, 0.0), 1.0)
        cx = wx - t * sx
        cy = wy - t * sy
        if cx * cx + cy * cy < r2:
            return True
    return False


# ---------------------------------------------------------------------------------------------
# The critter and the primitive set
# ---------------------------------------------------------------------------------------------

class CritterError(Exception):
    """A NaN or infinite argument to ``turn`` or ``look-for-obstacle``."""


class Critter:
    """Pose, the net turn of the current step, and the primitives that act on them."""

    def __init__(self):
        self.segments = []
        self.x = self.y = self.heading = 0.0
        self.net = 0.0

    def reset(self, segments, x, y, heading):
        self.segments = segments
        self.x, self.y, self.heading = x, y, heading
        self.net = 0.0

    def _turn(self, a):
        if not math.isfinite(a):
            raise CritterError(a)
        c = min(max(a, -TURN_LIMIT), TURN_LIMIT)
        self.heading += c
        self.net += c
        return c

    def _look(self, a):
        if not math.isfinite(a):
            raise CritterError(a)
        dx, dy = heading_vector(self.heading + a)
        d = ray_distance(self.segments, self.x, self.y, dx, dy)
        if d < FOG:
            g = 1.0 - d / FOG
            return g * g
        return 0.0

    # closure factories: each returns a function of no arguments
    def turn(self, a):
        return lambda: self._turn(a())

    def look_for_obstacle(self, a):
        return lambda: self._look(a())


critter = Critter()


def add(a, b):
    return lambda: a() + b()


def sub(a, b):
    return lambda: a() - b()


def mul(a, b):
    return lambda: a() * b()


def _protected_div(x, y):
    return 1.0 if y == 0.0 else x / y


def pdiv(a, b):
    return lambda: _protected_div(a(), b())


def fabs(a):
    return lambda: abs(a())


def iflte(a, b, c, d):
    def branch():
        return c() if a() <= b() else d()   # a, then b, then only the branch taken
    return branch


def constant(v):
    return lambda: v


pset = gp.PrimitiveSet("CRITTER", 0)
pset.addPrimitive(add, 2, name="add")
pset.addPrimitive(sub, 2, name="sub")
pset.addPrimitive(mul, 2, name="mul")
pset.addPrimitive(pdiv, 2, name="pdiv")
pset.addPrimitive(fabs, 1, name="fabs")
pset.addPrimitive(iflte, 4, name="iflte")
pset.addPrimitive(critter.turn, 1, name="turn")
pset.addPrimitive(critter.look_for_obstacle, 1, name="look_for_obstacle")
_CONSTANTS = {}   # repr of the value -> terminal name (repr keeps -0.0 apart from 0.0)


def constant_terminal(v):
    """The named terminal of the constant ``v``, added to the set the first time it is met."""
    name = _CONSTANTS.get(repr(v))
    if name is None:
        name = f"c{len(_CONSTANTS)}"
        pset.addTerminal(constant(v), name=name)
        _CONSTANTS[repr(v)] = name
    return pset.mapping[name]


for _v in (0.0, 0.01, 0.1, 0.5, 2.0):   # the paper's terminal set: c0 .. c4
    constant_terminal(_v)


# ---------------------------------------------------------------------------------------------
# A trial
# ---------------------------------------------------------------------------------------------

@dataclass
class DeapTrial:
    steps: int
    cause: str
    sum_abs_turn: float
    sum_turn: float

    @property
    def raw(self):
        return self.steps / STEPS

    @property
    def excess_penalty(self):
        if self.steps == 0:
            return 1.0
        return 1.0 - 0.5 * min(1.0, self.sum_abs_turn / (self.steps * TURN_LIMIT))

    @property
    def unbalance_penalty(self):
        if self.steps == 0:
            return 1.0
        return 1.0 - 0.5 * min(1.0, abs(self.sum_turn) / (self.steps * TURN_LIMIT))

    @property
    def fitness(self):
        return self.raw * self.excess_penalty * self.unbalance_penalty

    @property
    def score(self):
        """The trial's score, by the name of the engines' ``Trial.score``."""
        return self.fitness

    @property
    def critter_steps(self):
        """Steps simulated: the survived ones, plus the fatal one if the critter died."""
        return self.steps + (self.cause != "survived")


def run_trial(routine, segments, start, steps=STEPS):
    """Run the compiled program ``routine`` (what ``gp.compile`` returns) for ``steps`` steps
    among ``segments`` (a list of ``(x1, y1, x2, y2)`` tuples) from ``start``."""
    x, y, h = start
    critter.reset(segments, x, y, h)
    n = 0
    sum_abs = sum_net = 0.0
    cause = "survived"
    for _ in range(steps):
        critter.net = 0.0
        try:
            routine()
        except CritterError:
            cause = "error"
            break
        net = critter.net
        if abs(net) > WHIPLASH:
            cause = "whiplash"
            break
        dx, dy = heading_vector(critter.heading)
        critter.x += STEP_LENGTH * dx
        critter.y += STEP_LENGTH * dy
        if collides(segments, critter.x, critter.y):
            cause = "collision"
            break
        n += 1
        sum_abs += abs(net)
        sum_net += net
    return DeapTrial(n, cause, sum_abs, sum_net)


def evaluate(individual, segments, start, steps=STEPS):
    """What a DEAP ``toolbox.evaluate`` would do: compile the tree, run the trial."""
    return run_trial(gp.compile(individual, pset), segments, start, steps)


# ---------------------------------------------------------------------------------------------
# Reading the project's programs
# ---------------------------------------------------------------------------------------------

def program_to_tree(program):
    """The DEAP ``PrimitiveTree`` of a coevo ``Program`` (its prefix arrays, node by node).

    ``+ - *`` must have two arguments (what the project's generator gives them).
    """
    from coevo.lang import opcodes as oc

    names = {oc.ADD: "add", oc.SUB: "sub", oc.MUL: "mul", oc.DIV: "pdiv", oc.ABS: "fabs",
             oc.IFLTE: "iflte", oc.TURN: "turn", oc.LOOK: "look_for_obstacle"}
    nodes = []
    for o, n, v in zip(program.op.tolist(), program.arity.tolist(), program.value.tolist(),
                       strict=True):
        if o == oc.CONST:
            nodes.append(constant_terminal(v))
            continue
        prim = pset.mapping[names[o]]
        if prim.arity != n:
            raise ValueError(f"{names[o]} with {n} arguments has no DEAP primitive "
                             f"(the peer has {prim.arity})")
        nodes.append(prim)
    return gp.PrimitiveTree(nodes)
