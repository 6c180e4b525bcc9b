"""Constant folding: the engine's bytecode (``Program.run_code``) gives the trials of the
plain compilation (``Program.code``), bit for bit, and every folded constant is what the
interpreter computes for its subtree."""

from __future__ import annotations

import numpy as np
from engine.test_superinstructions import run_codes as run
from hypothesis import given, settings
from hypothesis import strategies as st

import coevo
from coevo.lang import kernels
from coevo.lang import opcodes as oc
from coevo.lang.generate import GeneratorConfig, random_program

ODD = (0.0, -0.0, 0.01, 2.0, -3.5, 1e-300, 123456789.0, 2.0 ** 60, 1 / 3, 1e300, -1e300)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([5, 8]))
def test_folded_bytecode_runs_the_same_trials(seed, depth):
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=depth, max_size=300)
    progs = [random_program(rng, cfg) for _ in range(60)]
    course = coevo.course("bilateral-c2")
    start = np.array([12.0, 2.0, 0.25])
    plain = run([p.code for p in progs], course.segments, start)
    folded = run([p.run_code for p in progs], course.segments, start)
    for a, b in zip(plain, folded, strict=True):
        assert a.dtype == b.dtype and np.array_equal(a.view(np.uint8), b.view(np.uint8))
    assert sum(len(p.run_code[0]) for p in progs) < sum(len(p.code[0]) for p in progs)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([4, 6, 9]))
def test_one_pass_folding_is_folding_by_the_interpreter(seed, depth):
    """The one right-to-left pass gives the constants the interpreter computes for each
    pure subtree's bytecode, bit for bit (nan and the signs of zeros included)."""
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=depth, max_size=400)
    for _ in range(20):
        p = random_program(rng, cfg)
        got = kernels.fold_pure(p.op, p.arity, p.value, p.size)
        want = kernels.fold_pure_by_bytecode(p.op, p.arity, p.value, p.size)
        for g, w in zip(got, want, strict=True):
            assert g.dtype == w.dtype and np.array_equal(g.view(np.uint8), w.view(np.uint8))


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_folded_constants_are_the_interpreters_values(seed):
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=6, max_size=200)
    for _ in range(20):
        p = random_program(rng, cfg)
        f_op, f_ar, f_val = kernels.fold_pure(p.op, p.arity, p.value, p.size)
        for a in (f_op, f_ar, f_val):  # read-only, as a Program's: one signature
            a.setflags(write=False)
        # no foldable subtree is left, and what is left of the program is its impure part
        size = kernels.subtree_sizes(f_ar)
        size.setflags(write=False)
        g_op, _, g_val = kernels.fold_pure(f_op, f_ar, f_val, size)
        assert np.array_equal(g_op, f_op) and np.array_equal(g_val.view(np.int64),
                                                             f_val.view(np.int64))
        impure = np.isin(p.op, [oc.LOOK, oc.TURN]).sum()
        # static branch selection drops the branches never taken, looks and turns included
        assert np.isin(f_op, [oc.LOOK, oc.TURN]).sum() <= impure
        if not impure:  # a pure program folds to one constant: its value
            assert len(f_op) == 1
            cop, cia, cfa = p.code
            assert np.float64(f_val[0]).tobytes() == np.float64(
                kernels.eval_pure(cop, cia, cfa)).tobytes()


def test_folding_every_arity_and_odd_value():
    texts = ["(+)", "(*)", "(- 3)", "(+ 1 2 3)", "(* 2 3 4)", "(- 1 2 3)", "(% 1 0)",
             "(% 0 -0.0)", "(% 1e300 1e-300)", "(- (* 1e300 1e300) (* 1e300 1e300))",
             "(iflte (- (* 1e300 1e300) (* 1e300 1e300)) 0 1 2)", "(iflte 1 2 3 4)",
             "(iflte 2 1 3 4)", "(abs -0.0)", "(- 0)", "(+ -0.0)", "(* -0.0 5)"]
    for t in texts:
        for wrap in ("{}", "(turn {})", "(look-for-obstacle (+ {} (turn 1) {}))"):
            p = coevo.parse(wrap.format(t, t))
            got = kernels.fold_pure(p.op, p.arity, p.value, p.size)
            want = kernels.fold_pure_by_bytecode(p.op, p.arity, p.value, p.size)
            for g, w in zip(got, want, strict=True):
                assert np.array_equal(g.view(np.uint8), w.view(np.uint8)), t


def test_brute_force_runs_the_plain_bytecode_and_matches():
    """``brute=True`` is the engine as it was: the plain bytecode (``Program.code``, never
    the engine's ``run_code``), no grid, no look reuse; the same trials, bit for bit."""
    rng = np.random.default_rng(5)
    cfg = GeneratorConfig(terminals=ODD, max_depth=7, max_size=300)
    course = coevo.course("bilateral-c2")
    texts = [str(random_program(rng, cfg)) for _ in range(40)]
    fresh = [coevo.parse(t) for t in texts]
    brute = coevo.simulate_batch(fresh, course, brute=True, threads=1)
    assert all("code" in p.__dict__ and "run_code" not in p.__dict__ for p in fresh)
    one = coevo.parse(texts[0])
    coevo.simulate(one, course, brute=True)
    assert "run_code" not in one.__dict__
    fast = coevo.simulate_batch([coevo.parse(t) for t in texts], course, threads=1)
    for f in ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells"):
        a, b = getattr(brute, f), getattr(fast, f)
        assert a.dtype == b.dtype and np.array_equal(a.view(np.uint8), b.view(np.uint8)), f
    assert sum(len(p.run_code[0]) for p in fresh) < sum(len(p.code[0]) for p in fresh)
