"""Random programs: Koza's ramped half-and-half, under a size limit.

Every draw takes an explicit ``numpy.random.Generator``; nothing here touches a global RNG.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from coevo import limits
from coevo.fastrng import below, generator, pointers
from coevo.lang import opcodes as oc
from coevo.lang.program import Program, packed_arrays, print_texts
from coevo.limits import TriesExhaustedError


@dataclass(frozen=True)
class GeneratorConfig:
    """What the random generator draws from.

    ``variadic_arity`` is the number of arguments given to ``+ - *`` (the paper's language
    lets them take any number; the generator gives them two unless configured otherwise).
    """

    terminals: tuple[float, ...] = oc.TERMINALS
    functions: tuple[str, ...] = tuple(oc.NAMES[f] for f in oc.FUNCTIONS)
    variadic_arity: int = 2
    min_depth: int = 2
    max_depth: int = 6
    max_size: int = 50

    def __post_init__(self) -> None:
        unknown = [f for f in self.functions if f not in oc.BY_NAME]
        if unknown:
            raise ValueError(f"unknown function name(s) in generator config: {unknown}")
        if not self.terminals:
            raise ValueError("the generator needs at least one terminal")
        if not 1 <= self.min_depth <= self.max_depth:
            raise ValueError("need 1 <= min_depth <= max_depth")
        if self.max_size < 1:
            raise ValueError("max_size must be at least 1")
        if self.variadic_arity < 1:
            raise ValueError("variadic_arity must be at least 1")
        limits.check_max("max_size", self.max_size, limits.MAX_PROGRAM_SIZE)
        # a full tree of max_depth levels must stay countable: sum of a**k, k < max_depth
        a = max(self.arity_of(oc.BY_NAME[f]) for f in self.functions) if self.functions else 0
        limits.check_max("max_depth", self.max_depth, limits.MAX_TREE_NODES)
        nodes, level = 0, 1
        for _ in range(self.max_depth if a else 1):
            nodes += level
            level *= a
            if nodes > limits.MAX_TREE_NODES:
                raise ValueError(f"max_depth {self.max_depth} with arity {a} allows full trees "
                                 f"of more than {limits.MAX_TREE_NODES:_} nodes; lower "
                                 "max_depth (or variadic_arity)")

    def arity_of(self, op: int) -> int:
        return oc.FIXED_ARITY.get(op, self.variadic_arity)


def random_tree(rng: np.random.Generator, depth: int, full: bool,
                cfg: GeneratorConfig) -> Program:
    """One tree of at most ``depth`` levels, by Koza's *full* or *grow* method: nodes in
    prefix order, each argument slot drawn as it is reached (depth first), a function
    slot's arguments pushed in reverse order. Drawn by a compiled twin of
    :func:`random_tree_python` (the same draws from ``rng``, the same tree; tested)."""
    fn_ops, fn_arity, terms, cap = _tables(cfg, depth)
    out = (np.empty(cap, np.int8), np.empty(cap, np.int32), np.empty(cap, np.float64))
    n = _random_tree_at(pointers(rng), depth, full, fn_ops, fn_arity, terms, out)
    if n < 0:
        raise RuntimeError(f"a tree of depth {depth} outgrew its {cap} nodes")
    # well formed by construction (tested against the checked constructor); copies, so that
    # a small tree does not keep the buffers of the largest one alive
    return Program.trusted(out[0][:n].copy(), out[1][:n].copy(), out[2][:n].copy())


def random_tree_python(rng: np.random.Generator, depth: int, full: bool,
                       cfg: GeneratorConfig) -> Program:
    """:func:`random_tree` by its definition, in Python (the reference the tests hold the
    compiled one to)."""
    fn_ops = [oc.BY_NAME[f] for f in cfg.functions]
    terms = np.asarray(cfg.terminals, dtype=np.float64)
    n_f, n_t = len(fn_ops), len(terms)
    ops: list[int] = []
    arity: list[int] = []
    value: list[float] = []
    stack = [1]  # depth of each pending argument slot, pushed in reverse order
    while stack:
        d = stack.pop()
        leaf = d >= depth or not fn_ops
        if not leaf and not full and d > 1:
            # grow: any primitive, terminals and functions alike
            leaf = rng.integers(n_f + n_t) >= n_f
        if leaf:
            ops.append(oc.CONST)
            arity.append(0)
            value.append(float(terms[rng.integers(n_t)]))
        else:
            op = fn_ops[rng.integers(n_f)]
            n = cfg.arity_of(op)
            ops.append(op)
            arity.append(n)
            value.append(0.0)
            stack.extend([d + 1] * n)
    return Program(ops, arity, value)


_TABLES: dict[tuple[GeneratorConfig, int], tuple] = {}


def _tables(cfg: GeneratorConfig, depth: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The functions' opcodes and arities, the terminals, and the nodes of the largest
    tree of ``depth`` levels (the full one)."""
    t = _TABLES.get((cfg, depth))
    if t is None:
        ops = [oc.BY_NAME[f] for f in cfg.functions]
        arity = [cfg.arity_of(o) for o in ops]
        a = max(arity, default=0)
        cap = sum(a ** k for k in range(depth)) if a > 1 else depth
        t = _TABLES[(cfg, depth)] = (np.asarray(ops, dtype=np.int8),
                                     np.asarray(arity, dtype=np.int32),
                                     np.asarray(cfg.terminals, dtype=np.float64), cap)
    return t


@nb.njit(cache=True)
def _random_tree(rng, depth, full, fn_ops, fn_arity, terms, out):
    """:func:`random_tree_python`'s draws and nodes into ``out`` (op, arity, value);
    returns the node count (-1 if ``out`` is too small)."""
    o_op, o_ar, o_val = out
    n_f, n_t = fn_ops.shape[0], terms.shape[0]
    stack = np.empty(o_op.shape[0] + 1, np.int64)
    stack[0] = 1
    sp = 1
    m = 0
    while sp > 0:
        sp -= 1
        d = stack[sp]
        if m >= o_op.shape[0]:
            return -1
        leaf = d >= depth or n_f == 0
        if not leaf and not full and d > 1:
            leaf = below(rng, np.int64(n_f + n_t)) >= n_f
        if leaf:
            o_op[m] = oc.CONST
            o_ar[m] = 0
            o_val[m] = terms[below(rng, np.int64(n_t))]
        else:
            f = below(rng, np.int64(n_f))
            k = fn_arity[f]
            o_op[m] = fn_ops[f]
            o_ar[m] = k
            o_val[m] = 0.0
            if sp + k > stack.shape[0]:
                return -1
            for _ in range(k):
                stack[sp] = d + 1
                sp += 1
        m += 1
    return m


def random_program(rng: np.random.Generator, cfg: GeneratorConfig = GeneratorConfig(),
                   depth: int | None = None, full: bool | None = None,
                   max_tries: int = 10_000) -> Program:
    """A ramped half-and-half program no larger than ``cfg.max_size`` (drawn again if larger)."""
    for _ in range(max_tries):
        d = int(rng.integers(cfg.min_depth, cfg.max_depth + 1)) if depth is None else depth
        f = bool(rng.integers(2)) if full is None else full
        p = random_tree(rng, d, f, cfg)
        if len(p) <= cfg.max_size:
            return p
    raise TriesExhaustedError(f"no program of size <= {cfg.max_size} in {max_tries} draws; "
                       "lower max_depth or raise max_size")


def ramped_programs(rng: np.random.Generator, n: int, cfg: GeneratorConfig = GeneratorConfig(),
                    unique: bool = True, max_tries: int | None = None) -> list[Program]:
    """``n`` programs ramped over depths ``min_depth..max_depth``, half full and half grow.

    With ``unique`` no two programs print alike (the pool's rule). Depth and method cycle
    over the individuals, as in Koza (1992), so every depth is equally represented.

    Two programs print alike exactly when their opcodes, arities and constants' bits are
    equal (a function node's value is 0, a constant is finite, ``-0.0`` prints apart from
    ``0``), so the draws are compared by their arrays' bytes and printed at the end, in
    one compiled call, rather than one call per draw.
    """
    depths = list(range(cfg.min_depth, cfg.max_depth + 1))
    out: list[Program] = []
    seen: set[bytes] = set()
    tries = 0
    max_tries = 1000 * n + 1000 if max_tries is None else max_tries
    while len(out) < n:
        # the ramp advances with every draw, so a depth with few distinct trees (depth 1
        # has one per terminal) cannot stall the loop on duplicates
        d = depths[(tries // 2) % len(depths)]
        p = random_program(rng, cfg, depth=d, full=bool(tries % 2 == 0))
        tries += 1
        if tries > max_tries:
            raise TriesExhaustedError(f"could not draw {n} unique programs in {max_tries} tries")
        if unique:
            key = p.op.tobytes() + p.arity.tobytes() + p.value.tobytes()
            if key in seen:
                continue
            seen.add(key)
        out.append(p)
    if out:
        for p, t in zip(out, print_texts(*packed_arrays(out)), strict=True):
            p.__dict__["text"] = t
    return out


@nb.njit(cache=True)
def _random_tree_at(ptrs, depth, full, fn_ops, fn_arity, terms, out):
    """:func:`_random_tree` on ``generator(ptrs)`` (:mod:`coevo.fastrng`): the same draws,
    without unboxing the Generator at every tree."""
    return _random_tree(generator(ptrs), depth, full, fn_ops, fn_arity, terms, out)

