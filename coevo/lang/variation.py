"""Variation on flat programs: Koza's subtree crossover and the mutations of Sims (1991).

A subtree is a contiguous slice of the prefix arrays, so every operator is an array splice
and every offspring is a well-formed program (closure) by construction.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from coevo import limits
from coevo.lang import kernels
from coevo.lang import opcodes as oc
from coevo.lang.generate import GeneratorConfig, random_tree
from coevo.lang.program import Program


def pick_point(rng: np.random.Generator, prog: Program, p_internal: float = 0.9) -> int:
    """A crossover point: with probability ``p_internal`` a function node (Koza's 90/10),
    otherwise a leaf; uniform within the chosen kind."""
    internal = np.flatnonzero(prog.arity > 0)
    leaves = np.flatnonzero(prog.arity == 0)
    if len(internal) and rng.random() < p_internal:
        return int(internal[rng.integers(len(internal))])
    return int(leaves[rng.integers(len(leaves))])


def crossover(rng: np.random.Generator, mother: Program, father: Program,
              p_internal: float = 0.9) -> Program:
    """One offspring: ``mother`` with a subtree replaced by one of ``father``'s."""
    i = pick_point(rng, mother, p_internal)
    j = pick_point(rng, father, p_internal)
    return mother.replace(i, father.subtree(j))


# -- Sims (1991) mutations -------------------------------------------------------------


def mutate_node(rng: np.random.Generator, prog: Program, cfg: GeneratorConfig) -> Program:
    """A node changes into another of its kind: a function into another that takes the same
    arguments (variadic functions among themselves), a constant into another terminal."""
    i = int(rng.integers(len(prog)))
    op, value = prog.op.copy(), prog.value.copy()
    if prog.op[i] == oc.CONST:
        value[i] = float(rng.choice(np.asarray(cfg.terminals)))
    else:
        n = int(prog.arity[i])
        ok = [oc.BY_NAME[f] for f in cfg.functions
              if (oc.FIXED_ARITY.get(oc.BY_NAME[f]) == n)
              or (oc.BY_NAME[f] in oc.MIN_ARITY and n >= oc.MIN_ARITY[oc.BY_NAME[f]])]
        if ok:
            op[i] = ok[int(rng.integers(len(ok)))]
    return Program(op, prog.arity, value)


def mutate_subtree(rng: np.random.Generator, prog: Program, cfg: GeneratorConfig) -> Program:
    """A subtree is replaced by a new random one (grow method, depth up to 3)."""
    i = int(rng.integers(len(prog)))
    return prog.replace(i, random_tree(rng, int(rng.integers(1, 4)), False, cfg))


def mutate_wrap(rng: np.random.Generator, prog: Program, cfg: GeneratorConfig) -> Program:
    """A node becomes an argument of a new random function (the other arguments random)."""
    i = int(rng.integers(len(prog)))
    fn = oc.BY_NAME[cfg.functions[int(rng.integers(len(cfg.functions)))]]
    n = cfg.arity_of(fn)
    slot = int(rng.integers(n))
    parts_op, parts_ar, parts_val = [np.array([fn], np.int8)], [np.array([n], np.int32)], \
        [np.zeros(1)]
    for k in range(n):
        sub = prog.subtree(i) if k == slot else random_tree(rng, 1, False, cfg)
        parts_op.append(sub.op)
        parts_ar.append(sub.arity)
        parts_val.append(sub.value)
    return prog.replace(i, Program(np.concatenate(parts_op), np.concatenate(parts_ar),
                                   np.concatenate(parts_val)))


def mutate_hoist(rng: np.random.Generator, prog: Program, cfg: GeneratorConfig) -> Program:
    """A function node is replaced by one of its own arguments."""
    internal = np.flatnonzero(prog.arity > 0)
    if not len(internal):
        return mutate_node(rng, prog, cfg)
    i = int(internal[rng.integers(len(internal))])
    children, j = [], i + 1
    for _ in range(int(prog.arity[i])):
        children.append(j)
        j += int(prog.size[j])
    return prog.replace(i, prog.subtree(children[int(rng.integers(len(children)))]))


def mutate_constant(rng: np.random.Generator, prog: Program, cfg: GeneratorConfig) -> Program:
    """A constant is perturbed by a relative Gaussian step (Sims' "parameters")."""
    consts = np.flatnonzero(prog.op == oc.CONST)
    i = int(consts[rng.integers(len(consts))])
    value = prog.value.copy()
    v = value[i]
    value[i] = v + rng.normal(0.0, 0.1 * max(abs(v), 0.01))
    return Program(prog.op, prog.arity, value)


MUTATIONS: dict[str, Callable[[np.random.Generator, Program, GeneratorConfig], Program]] = {
    "node": mutate_node,
    "subtree": mutate_subtree,
    "wrap": mutate_wrap,
    "hoist": mutate_hoist,
    "constant": mutate_constant,
}


@dataclass(frozen=True)
class VariationConfig:
    """How offspring are bred. ``mutation_rate`` is the chance that an offspring of crossover
    is also mutated, by one of ``mutations`` (uniformly); 0, as in the paper, by default."""

    p_internal: float = 0.9
    crossover_rate: float = 1.0
    mutation_rate: float = 0.0
    mutations: tuple[str, ...] = tuple(MUTATIONS)
    max_size: int = 200

    def __post_init__(self) -> None:
        for name in ("p_internal", "crossover_rate", "mutation_rate"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {v}")
        unknown = [m for m in self.mutations if m not in MUTATIONS]
        if unknown:
            raise ValueError(f"unknown mutation(s) {unknown}; known: {sorted(MUTATIONS)}")
        if self.max_size < 1:
            raise ValueError("max_size must be at least 1")
        limits.check_max("max_size", self.max_size, limits.MAX_PROGRAM_SIZE)


def breed(rng: np.random.Generator, mother: Program, father: Program, var: VariationConfig,
          gen: GeneratorConfig) -> Program:
    """One offspring of two parents: crossover (or a copy of ``mother``), then perhaps a
    mutation. The size limit and uniqueness are the caller's (the pool breeds again)."""
    if rng.random() < var.crossover_rate:
        child = crossover(rng, mother, father, var.p_internal)
    else:
        child = mother
    if var.mutation_rate > 0.0 and rng.random() < var.mutation_rate:
        name = var.mutations[int(rng.integers(len(var.mutations)))]
        child = MUTATIONS[name](rng, child, gen)
    return child


def breed_fast(rng: np.random.Generator, mother: Program, father: Program,
               var: VariationConfig, gen: GeneratorConfig) -> Program:
    """:func:`breed` with the crossover compiled: the same draws in the same order, the same
    offspring (tested); mutations, rare in the project's runs, stay in Python. The parents'
    arrays go in as writable copies: the crossover's one signature (``kernels.XOVER``, a
    program store's rows), not a second one for a Program's read-only arrays."""
    crossed, op, ar, val = kernels.crossover_arrays(
        rng, var.crossover_rate, var.p_internal,
        *(np.array(a) for a in (mother.op, mother.arity, mother.value, father.op,
                                father.arity, father.value)))
    child = Program.trusted(op, ar, val) if crossed else mother
    if var.mutation_rate > 0.0 and rng.random() < var.mutation_rate:
        name = var.mutations[int(rng.integers(len(var.mutations)))]
        child = MUTATIONS[name](rng, child, gen)
    return child
