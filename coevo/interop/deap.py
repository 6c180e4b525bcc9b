"""DEAP interop: our critter programs as ``deap.gp.PrimitiveTree`` and back, and DEAP
individuals scored by our engine, so that DEAP's algorithms (``eaSimple``,
``eaMuPlusLambda``, ...) can evolve critters here.

DEAP is an optional extra (``pip install 'coevo[deap]'``). A program and a DEAP tree are
the same prefix list of nodes, so the conversion is node for node:

* ``+ - *`` take any number of arguments in our language and a DEAP primitive has one
  arity, so each arity is its own primitive: ``add2`` is ``(+ a b)``, ``sub1`` is
  ``(- a)``. The primitive set holds the arities the random generator uses
  (``GeneratorConfig.variadic_arity``, 2 by default); a program with another arity still
  converts (its primitive is made for it) and converts back.
* ``%`` is ``pdiv``; ``abs``, ``iflte`` and ``turn`` keep their names;
  ``look-for-obstacle`` is ``look_for_obstacle``.
* A constant is a DEAP terminal holding the float itself (``Terminal.value``): the paper's
  five terminals are in the set, any other value (from a mutation, or a parsed file)
  becomes a terminal of its own, bit for bit (``-0.0`` stays ``-0.0``).

A DEAP tree is not evaluated as Python here (``iflte`` is lazy and ``turn`` steers a
critter): :class:`Evaluator` converts it and runs our compiled engine, a whole population
in one :func:`coevo.simulate_batch` call when registered as the toolbox's ``map``. Its
score is the one ``coevo evaluate`` reports: the aggregate (default mean) of the trial
scores over every start of every course.

DEAP draws from Python's global :mod:`random` module (its generators, crossover and
selection): seed it (``random.seed(n)``) for a repeatable DEAP run. Nothing here draws.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

try:
    from deap import gp
except ImportError as e:  # pragma: no cover - the extra not installed
    raise ImportError("coevo.interop.deap needs DEAP: pip install 'coevo[deap]'") from e

from coevo.engine.trial import STEP_LIMIT
from coevo.lang import opcodes as oc
from coevo.lang.generate import GeneratorConfig
from coevo.lang.program import Program, ProgramError
from coevo.world.course import Course

__all__ = ["Evaluator", "from_tree", "primitive_set", "to_individual", "to_tree"]

#: Our fixed-arity functions by their DEAP names.
FIXED_NAMES = {oc.DIV: "pdiv", oc.ABS: "abs", oc.IFLTE: "iflte", oc.TURN: "turn",
               oc.LOOK: "look_for_obstacle"}
#: Our variadic functions: the DEAP name is the stem and the arity, ``add2``.
VARIADIC_STEMS = {oc.ADD: "add", oc.SUB: "sub", oc.MUL: "mul"}
_BY_FIXED = {name: op for op, name in FIXED_NAMES.items()}
_BY_STEM = {stem: op for op, stem in VARIADIC_STEMS.items()}
_VARIADIC = re.compile(r"(add|sub|mul)(\d+)\Z")
_TYPE = object  # DEAP's type of an untyped primitive set


def _not_python(name: str):
    def call(*args):
        raise TypeError(f"{name}: a critter program steers a critter and is not run as "
                        "Python; score DEAP individuals with coevo.interop.deap.Evaluator")
    call.__name__ = name
    return call


def primitive_set(generator: GeneratorConfig | None = None,
                  variadic_arities: Iterable[int] | None = None) -> gp.PrimitiveSet:
    """A DEAP primitive set of our language: the generator's functions (the paper's by
    default) and terminals, ``+ - *`` at ``variadic_arities`` (default: the generator's
    ``variadic_arity``). Critter programs take no arguments."""
    gen = GeneratorConfig() if generator is None else generator
    arities = sorted(set(variadic_arities if variadic_arities is not None
                         else (gen.variadic_arity,)))
    if any(a < 1 for a in arities):
        raise ValueError(f"variadic_arities: a DEAP primitive takes at least one argument, "
                         f"got {arities}")
    pset = gp.PrimitiveSet("critter", 0)
    for name in gen.functions:
        op = oc.BY_NAME[name]
        if op in VARIADIC_STEMS:
            for a in arities:
                if a >= oc.MIN_ARITY[op]:
                    n = f"{VARIADIC_STEMS[op]}{a}"
                    pset.addPrimitive(_not_python(n), a, name=n)
        else:
            n = FIXED_NAMES[op]
            pset.addPrimitive(_not_python(n), oc.FIXED_ARITY[op], name=n)
    for value in dict.fromkeys(float(t) for t in gen.terminals):
        pset.addTerminal(value)
    return pset


def _nodes_of(pset: gp.PrimitiveSet) -> tuple[dict, dict]:
    """The set's primitives by name, and its constant terminals by the bits of their value
    (so that ``0.0`` and ``-0.0`` stay apart)."""
    prims = {p.name: p for ps in pset.primitives.values() for p in ps}
    terms = {}
    for t in (t for ts in pset.terminals.values() for t in ts):
        v = getattr(t, "value", None)
        if isinstance(v, float):
            terms[np.float64(v).tobytes()] = t
    return prims, terms


def to_tree(program: Program | str, pset: gp.PrimitiveSet | None = None) -> gp.PrimitiveTree:
    """``program`` (a Program or its Lisp text) as a DEAP tree over ``pset`` (default:
    :func:`primitive_set`)."""
    from coevo.engine.batch import as_program

    prog = as_program(program)
    pset = primitive_set() if pset is None else pset
    prims, terms = _nodes_of(pset)
    nodes = []
    for op, arity, value in zip(prog.op.tolist(), prog.arity.tolist(), prog.value.tolist(),
                                strict=True):
        if op == oc.CONST:
            key = np.float64(value).tobytes()
            nodes.append(terms.get(key) or gp.Terminal(float(value), False, _TYPE))
            continue
        name = (f"{VARIADIC_STEMS[op]}{arity}" if op in VARIADIC_STEMS else FIXED_NAMES[op])
        nodes.append(prims.get(name) or gp.Primitive(name, [_TYPE] * arity, _TYPE))
    return gp.PrimitiveTree(nodes)


def to_individual(program: Program | str, cls: type, pset: gp.PrimitiveSet | None = None):
    """``program`` as an individual of ``cls`` (a ``creator``-made PrimitiveTree class)."""
    return cls(to_tree(program, pset))


def from_tree(tree: Sequence[Any]) -> Program:
    """A DEAP tree (a ``PrimitiveTree`` or any prefix list of its nodes) as our Program;
    a node that is not of our language raises :class:`~coevo.ProgramError` naming it."""
    n = len(tree)
    op = np.empty(n, np.int8)
    arity = np.empty(n, np.int32)
    value = np.zeros(n, np.float64)
    for i, node in enumerate(tree):
        if isinstance(node, gp.Primitive):
            name = node.name
            m = _VARIADIC.match(name)
            if m and int(m.group(2)) == node.arity:
                op[i] = _BY_STEM[m.group(1)]
            elif name in _BY_FIXED and oc.FIXED_ARITY[_BY_FIXED[name]] == node.arity:
                op[i] = _BY_FIXED[name]
            else:
                raise ProgramError(f"DEAP node {i} {name!r} (arity {node.arity}) is not a "
                                   "function of the critter language")
            arity[i] = node.arity
        else:
            v = getattr(node, "value", None)
            if isinstance(v, bool) or not isinstance(v, int | float):
                raise ProgramError(f"DEAP node {i} {getattr(node, 'name', node)!r} is not "
                                   "a numeric constant")
            op[i], arity[i], value[i] = oc.CONST, 0, float(v)
    return Program(op, arity, value)


def _courses(courses: str | Course | Sequence[str | Course]) -> list[Course]:
    from coevo.analysis.suite import SUITES, suite_courses
    from coevo.world.course import course

    if isinstance(courses, Course):
        return [courses]
    if isinstance(courses, str):
        return suite_courses(courses) if courses in SUITES else [course(courses)]
    return [c if isinstance(c, Course) else course(c) for c in courses]


class Evaluator:
    """DEAP's ``evaluate``: an individual's fitness ``(score,)``, the ``aggregate`` (a name
    of :data:`coevo.pools.aggregators.AGGREGATORS`, default ``mean``) of its trial scores
    on every start of ``courses``: a suite's name (``"heldout"``, what ``coevo evaluate``
    scores on), a course's name or file, a Course, or a list of them.

    Register it as ``toolbox.evaluate`` and its :meth:`map` as ``toolbox.map``: DEAP's
    algorithms evaluate a generation with ``toolbox.map(toolbox.evaluate, individuals)``,
    which then plays the whole generation in one compiled call.
    """

    def __init__(self, courses: str | Course | Sequence[str | Course] = "heldout",
                 aggregate: str = "mean", step_limit: int = STEP_LIMIT):
        from coevo.pools.aggregators import AGGREGATORS

        self.courses = _courses(courses)
        self.aggregate = AGGREGATORS[aggregate]
        self.step_limit = step_limit
        self.cases = [(c, tuple(map(float, s))) for c in self.courses for s in c.starts]

    def scores(self, individuals: Sequence[Sequence[Any]]) -> np.ndarray:
        """Each individual's score, in one :func:`coevo.simulate_batch` call."""
        from coevo.engine.batch import simulate_batch

        if not len(individuals):
            return np.empty(0)
        res = simulate_batch([from_tree(t) for t in individuals], self.cases,
                             step_limit=self.step_limit)
        return np.asarray([float(self.aggregate(row)) for row in res.score])

    def __call__(self, individual: Sequence[Any]) -> tuple[float]:
        return (float(self.scores([individual])[0]),)

    def map(self, func, individuals: Iterable[Any]) -> list:
        """``map(func, individuals)``, batched when ``func`` is this evaluator (as
        registered in a toolbox, a ``functools.partial`` of it without arguments)."""
        individuals = list(individuals)
        target = getattr(func, "func", func)
        if target is self and not getattr(func, "args", ()) and not getattr(func, "keywords",
                                                                              None):
            return [(float(s),) for s in self.scores(individuals)]
        return list(map(func, individuals))
