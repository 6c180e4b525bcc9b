"""The fused ``kernels.run_bytecode`` held to a frozen copy of the pipeline it replaced
(``bytecode_ref``: sizes, fold, sizes again, compile): the same arrays, bit for bit (dtypes,
lengths, nan payloads and signed zeros), on generated programs, crossover children,
hypothesis programs, raw arrays with non-finite constants, and hand-made edge cases."""

from __future__ import annotations

import numpy as np
import pytest
from bytecode_ref import ref_run_bytecode
from engine.test_equivalence import programs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import coevo
from coevo.lang import kernels
from coevo.lang import opcodes as oc
from coevo.lang.generate import GeneratorConfig, ramped_programs, random_program
from coevo.lang.program import Program
from coevo.lang.variation import crossover
from coevo.limits import TriesExhaustedError

# odd literals: products of the large ones overflow to inf, their differences are nan
ODD = (0.0, -0.0, 0.01, 2.0, -3.5, 0.5, 1e-300, 5e-324, 1 / 3, 1e300, -1e300, 1.7e308, 15.0)
FUNCS = tuple(oc.NAMES[f] for f in oc.FUNCTIONS)
FUNC_SETS = [FUNCS, ("+", "-", "*", "%", "iflte"), ("iflte", "look-for-obstacle", "-"),
             ("iflte", "turn", "abs", "*"), ("iflte",), ("+", "*", "look-for-obstacle")]
SLOW = [HealthCheck.too_slow, HealthCheck.data_too_large]
L = "look-for-obstacle"
BIG = "(* 1e300 1e300)"  # inf
NAN = f"(- {BIG} {BIG})"  # nan


def assert_same(op: np.ndarray, arity: np.ndarray, value: np.ndarray) -> None:
    """The new pipeline's four arrays are the reference's: dtypes, lengths and bits (the
    kernel given writable copies, as ``Program.run_code`` gives it: its one signature; the
    reference too, so that it is compiled once)."""
    got = kernels.run_bytecode(*(np.array(a) for a in (op, arity, value)))
    want = ref_run_bytecode(*(np.array(a) for a in (op, arity, value)))
    assert len(got) == len(want) == 4
    for g, w in zip(got, want, strict=True):
        assert g.dtype == w.dtype and g.shape == w.shape
        assert np.array_equal(g.view(np.uint8), w.view(np.uint8))


def check(p: Program) -> None:
    assert_same(p.op, p.arity, p.value)


@settings(max_examples=60, deadline=None, suppress_health_check=SLOW)
@given(st.integers(0, 2**32 - 1), st.integers(1, 5), st.integers(6, 10),
       st.sampled_from(FUNC_SETS), st.integers(1, 4),
       st.lists(st.sampled_from(ODD), min_size=1, max_size=6))
def test_generated_programs(seed, depth, deep, funcs, variadic, terms):
    """Ramped half-and-half (full trees of arity 4 stay below 400 nodes to depth 5), then
    deeper grown ones."""
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=tuple(terms), functions=funcs, variadic_arity=variadic,
                          min_depth=1, max_depth=depth, max_size=400)
    for p in ramped_programs(rng, 12, cfg, unique=False):
        check(p)
    cfg = GeneratorConfig(terminals=tuple(terms), functions=funcs, variadic_arity=variadic,
                          min_depth=1, max_depth=deep, max_size=600)
    for _ in range(6):
        try:
            p = random_program(rng, cfg, full=False, max_tries=50)
        except TriesExhaustedError:  # a function set whose grown trees are mostly huge
            continue
        check(p)


@settings(max_examples=40, deadline=None, suppress_health_check=SLOW)
@given(st.integers(0, 2**32 - 1), st.sampled_from([3, 5, 7, 9]))
def test_crossover_children(seed, depth):
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=depth, max_size=300)
    parents = [random_program(rng, cfg) for _ in range(8)]
    for _ in range(30):
        a, b = rng.integers(len(parents), size=2)
        child = crossover(rng, parents[a], parents[b])
        check(child)
        parents[int(a)] = child  # children of children: deeper, stranger mixtures


@settings(max_examples=150, deadline=None, suppress_health_check=SLOW)
@given(programs)
def test_hypothesis_programs(p):
    """Every function, variadic forms of every length, odd literals."""
    check(p)


@settings(max_examples=60, deadline=None, suppress_health_check=SLOW)
@given(st.integers(0, 2**32 - 1), st.integers(2, 8))
def test_raw_arrays_with_non_finite_constants(seed, depth):
    """Arrays the program constructor refuses (nan, -nan with a payload, inf constants)
    still compile alike: the pipeline is a function of the arrays alone."""
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=depth, max_size=300)
    odd = np.array([np.nan, np.inf, -np.inf, -0.0, 0.0], np.float64)
    odd_bits = np.array([0x7FF8000000000001, -0x0007FFFFFFFFFFFF], np.int64).view(np.float64)
    pool = np.concatenate([odd, odd_bits])
    for _ in range(10):
        p = random_program(rng, cfg)
        value = p.value.copy()
        consts = np.flatnonzero(p.op == oc.CONST)
        pick = consts[rng.random(len(consts)) < 0.3]
        value[pick] = pool[rng.integers(len(pool), size=len(pick))]
        assert_same(p.op, p.arity, value)


@pytest.mark.parametrize("text", [
    "0", "-0.0", "1e300", "5e-324", f"({L} 0.5)", f"(turn ({L} 0.5))", "(turn 1)",
    "(+)", "(*)", "(- 2)", "(+ 3)", f"(+ ({L} 1))", f"(- ({L} 1))", f"(* ({L} 1))",
    BIG, NAN, f"(turn {NAN})", f"({L} {BIG})", f"(abs {NAN})",
    "(iflte 1 2 (turn 0.1) (turn 0.2))", "(iflte 2 1 (turn 0.1) (turn 0.2))",
    "(iflte 0 -0.0 (turn 0.1) (turn 0.2))", f"(iflte {NAN} 0 (turn 0.1) (turn 0.2))",
    f"(iflte {BIG} {BIG} (turn 0.1) (turn 0.2))",
    "(iflte (iflte 1 2 3 (turn 1)) 2.5 (turn 0.1) (turn 0.2))",
    f"(+ ({L} 1) (iflte 1 2 3 (turn 1)))", f"(+ ({L} 1) (iflte 2 1 3 (turn 1)))",
    "(iflte 1 2 (iflte 3 2 (turn 1) (iflte 0 0 (turn 2) 5)) 7)",
    "(iflte 1 2 (iflte 3 2 (turn 1) (iflte 0 0 5 (turn 2))) 7)",
    "(iflte 2 1 7 (iflte (+ 1 2) (* 1 3) (iflte 0 1 (turn 2) 5) 4))",
    f"(iflte 1 2 ({L} (iflte 0 0 0.5 (turn 1))) (turn 2))",
    f"(iflte ({L} 1) ({L} 1) (turn 0.1) (turn 0.2))",
    f"(iflte ({L} 1) 0.5 (iflte 1 2 0.1 (turn 1)) (turn 1))",
    f"(iflte (iflte 1 2 ({L} 1) 3) (iflte 2 1 3 0.5) (iflte 1 1 (turn 1) 2) 4)",
    f"(iflte ({L} (turn 1)) 2 0.5 (turn 1))", f"(iflte 0.1 ({L} 2) (turn 0.5) 0.01)",
    f"(iflte ({L} 2) 0.5 0.1 (turn 1))", f"(iflte ({L} 2) 0.5 (turn 1) 0.1)",
    f"(iflte ({L} 1) (turn 1) (iflte ({L} 2) 0.5 (turn 1) 0.1) 2)",
    f"(% 0.5 ({L} 1))", f"(% ({L} 1) 0)", f"(% ({L} 1) ({L} 2))", f"(% ({L} 1) (+ 1 1))",
    f"(+ 0.5 ({L} 2) 0.1 (turn 1))", f"(- 0.5 ({L} 1) (turn 1) 2)",
    f"(* (- 1 1) ({L} 1) (iflte 1 2 3 ({L} 2)) (iflte 2 1 3 ({L} 2)))",
    f"(abs ({L} (turn 1)))", f"(+ (turn 0.01) ({L} (- {BIG})))",
])
def test_edge_cases(text):
    check(coevo.parse(text))


def test_deep_chains():
    """Deep nesting (a chain of iflte whose static branches nest, and a deep look chain)."""
    text = "(turn 1)"
    for i in range(200):
        text = f"(iflte {i % 3} 1 {text} (turn {i}))" if i % 2 else f"(+ {text} ({L} 1))"
    check(coevo.parse(text))
    check(coevo.parse("(turn " + f"({L} " * 300 + "0.5" + ")" * 301))


def test_bytecode_many_matches_one_by_one():
    rng = np.random.default_rng(5)
    cfg = GeneratorConfig(terminals=ODD, max_depth=8, max_size=300)
    progs = [random_program(rng, cfg) for _ in range(50)]
    off = np.zeros(len(progs) + 1, np.int64)
    np.cumsum([len(p) for p in progs], out=off[1:])
    cat = (np.concatenate([getattr(p, f) for p in progs]) for f in ("op", "arity", "value"))
    size, cop, cia, cfa, code_off = kernels.bytecode_many(kernels.CODE.address(), *cat, off)
    for k, p in enumerate(progs):
        w_size, w_cop, w_cia, w_cfa = ref_run_bytecode(*(np.array(a) for a in (p.op, p.arity,
                                                                               p.value)))
        a, b = code_off[k], code_off[k + 1]
        assert np.array_equal(size[off[k]:off[k + 1]], w_size)
        assert np.array_equal(cop[a:b], w_cop) and np.array_equal(cia[a:b], w_cia)
        assert np.array_equal(cfa[a:b].view(np.int64), w_cfa.view(np.int64))
