"""The engine's bytecode (``Program.run_code``: folding, static branch selection and
superinstructions) against the plain bytecode (``Program.code``, only the original
opcodes): the same trials, bit for bit, on random programs with non-finite folded
constants, sensor and motor noise, moving and blinking segments and the broad phase; and
static branch selection on hand-made cases, nan comparisons included."""

from __future__ import annotations

import numpy as np
import pytest
from engine.test_dynamics import motions
from engine.test_equivalence import programs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import coevo
from coevo.engine import numba_engine as ne
from coevo.engine.batch import pack_dyn
from coevo.engine.trial import ERROR
from coevo.lang import kernels
from coevo.lang import opcodes as oc
from coevo.lang.generate import GeneratorConfig, random_program
from coevo.world.course import box_walls

# odd literals: products of the large ones overflow to inf, their differences are nan
ODD = (0.0, -0.0, 0.01, 2.0, -3.5, 0.5, 1e-300, 1 / 3, 1e300, -1e300, 15.0)
NAMES = {v: k for k, v in vars(oc).items() if k.isupper() and isinstance(v, int)
         and k != "CONST"}
SLOW = [HealthCheck.too_slow, HealthCheck.data_too_large]
OUTS = ("steps", "cause", "sum_abs_turn", "sum_turn", "left", "right", "cells")


def run_codes(codes, segs, start, *, motion=None, sig_s=0.0, sig_m=0.0, seed=0, steps=300,
              grid_from=ne.GRID_FROM, reuse=True):
    """Every bytecode of ``codes`` on one course from ``start`` through the engine's serial
    runner, task ``i`` keyed ``(i, 7, 1)`` when noisy; the seven output arrays."""
    off = np.zeros(len(codes) + 1, np.int64)
    np.cumsum([len(c[0]) for c in codes], out=off[1:])
    cop, cia, cfa = (np.concatenate([c[i] for c in codes]) for i in range(3))
    n = len(codes)
    outs = (np.zeros(n, np.int64), np.zeros(n, np.int8), np.zeros(n), np.zeros(n),
            np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n, np.int64))
    seg_off = np.array([0, len(segs)], np.int64)
    segs = np.array(segs)  # writable, as the engine's batches pass them (one signature)
    grid = ne.build_broadphase(segs, seg_off)
    keys = np.c_[np.arange(n), np.full(n, 7), np.ones(n, np.int64)].astype(np.uint64)
    dyn = pack_dyn([segs], [motion], keys, sig_s, sig_m, np.uint64(seed))
    ne.run_tasks((cop, cia, cfa, off, segs, seg_off, grid, np.arange(n),
                  np.zeros(n, np.int64), np.tile(start, (n, 1)), np.zeros((n, 2)),
                  steps, int(np.diff(off).max()), len(segs), grid_from, reuse, 1.0, outs,
                  dyn))
    return outs


def assert_identical(a, b):
    for name, x, y in zip(OUTS, a, b, strict=True):
        assert x.dtype == y.dtype and np.array_equal(x.view(np.uint8), y.view(np.uint8)), name


def clutter(seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    a = rng.uniform(3, 37, (n, 2))
    ang = rng.uniform(0, 2 * np.pi, n)
    ln = rng.uniform(1, 3, n)
    segs = np.c_[a, a + np.c_[np.cos(ang), np.sin(ang)] * ln[:, None]]
    return np.ascontiguousarray(np.vstack([box_walls(0, 0, 40, 40), segs]))


BILAT = coevo.course("bilateral-c2")
CASES = {
    "bilateral": (BILAT.segments, np.array([12.0, 2.0, 0.25])),
    "clutter-grid": (clutter(3, 60), np.array([20.0, 1.5, 0.25])),
}


@settings(max_examples=30, deadline=None, suppress_health_check=SLOW)
@given(st.integers(0, 2**32 - 1), st.sampled_from([4, 6, 9]), st.sampled_from(sorted(CASES)),
       st.sampled_from([(0.0, 0.0), (0.1, 0.0), (0.0, 0.02), (0.3, 0.03)]),
       st.integers(0, 2**63 - 1))
def test_engine_bytecode_runs_the_plain_bytecodes_trials(seed, depth, case, noise, nseed):
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=depth, max_size=300)
    progs = [random_program(rng, cfg) for _ in range(40)]
    segs, start = CASES[case]
    sig_s, sig_m = noise
    kw = {"sig_s": sig_s, "sig_m": sig_m, "seed": nseed}
    plain = run_codes([p.code for p in progs], segs, start, **kw)
    assert_identical(run_codes([p.run_code for p in progs], segs, start, **kw), plain)
    # and the plain bytecode as brute force runs it (no grid, no look reuse)
    brute = run_codes([p.code for p in progs], segs, start, grid_from=10**9, reuse=False, **kw)
    assert_identical(brute, plain)


@settings(max_examples=25, deadline=None, suppress_health_check=SLOW)
@given(st.integers(0, 2**32 - 1), motions(len(BILAT.segments)),
       st.sampled_from([(0.0, 0.0), (0.2, 0.01)]), st.integers(0, 2**63 - 1))
def test_engine_bytecode_on_a_moving_course(seed, motion, noise, nseed):
    rng = np.random.default_rng(seed)
    cfg = GeneratorConfig(terminals=ODD, max_depth=7, max_size=300)
    progs = [random_program(rng, cfg) for _ in range(30)]
    segs, start = CASES["bilateral"]
    kw = {"motion": motion, "sig_s": noise[0], "sig_m": noise[1], "seed": nseed}
    plain = run_codes([p.code for p in progs], segs, start, **kw)
    assert_identical(run_codes([p.run_code for p in progs], segs, start, **kw), plain)


@settings(max_examples=60, deadline=None, suppress_health_check=SLOW)
@given(st.lists(programs, min_size=1, max_size=8),
       st.sampled_from([(0.0, 0.0), (0.1, 0.02)]))
def test_engine_bytecode_on_hypothesis_programs(progs, noise):
    """Every function, variadic forms of every length (``+`` and ``*`` of none or one, ``-``
    of one), odd literals."""
    segs, start = CASES["bilateral"]
    kw = {"sig_s": noise[0], "sig_m": noise[1], "seed": 11}
    plain = run_codes([p.code for p in progs], segs, start, **kw)
    assert_identical(run_codes([p.run_code for p in progs], segs, start, **kw), plain)


def test_the_plain_bytecode_has_only_the_original_opcodes():
    rng = np.random.default_rng(2)
    cfg = GeneratorConfig(terminals=ODD, max_depth=8, max_size=300)
    plain, run = set(), set()
    for _ in range(300):
        p = random_program(rng, cfg)
        plain |= set(p.code[0].tolist())
        run |= set(p.run_code[0].tolist())
    assert plain <= set(oc.PLAIN)
    assert run - set(oc.PLAIN)  # superinstructions are used
    assert run <= set(NAMES)


def listing(text: str) -> list[tuple[str, int, float]]:
    cop, cia, cfa = coevo.parse(text).run_code
    return [(NAMES[int(o)], int(i), float(f)) for o, i, f in zip(cop, cia, cfa, strict=True)]


L = "look-for-obstacle"


@pytest.mark.parametrize(("text", "want"), [
    (f"(turn ({L} 0.5))", [("LOOKC", 0, 0.5), ("TURN", 1, 0.0)]),
    (f"(iflte ({L} 0.5) 0.1 (turn 2) (turn -2))",
     [("LOOKCJ", 4, 0.5), ("JMP", 2, 0.1), ("TURNC", 0, 2.0), ("JMP", 5, 0.0),
      ("TURNC", 0, -2.0)]),
    (f"(iflte 0.1 ({L} 2) (turn 0.5) 0.01)",
     [("LOOKC", 0, 2.0), ("CJNLE", 4, 0.1), ("TURNC", 0, 0.5), ("JMP", 5, 0.0),
      ("PUSH", 0, 0.01)]),
    (f"(iflte ({L} 2) 0.5 0.1 (turn 1))",
     [("LOOKCJ", 3, 2.0), ("JMP", 2, 0.5), ("PUSHJ", 4, 0.1), ("TURNC", 0, 1.0)]),
    (f"(+ 0.5 ({L} 2) 0.1 (turn 1))",
     [("LOOKC", 0, 2.0), ("CADD", 0, 0.5), ("ADDC", 0, 0.1), ("TURNC", 0, 1.0),
      ("ADD2", 0, 0.0)]),
    (f"(- 0.5 ({L} 1) (turn 1) 2)",
     [("LOOKC", 0, 1.0), ("CSUB", 0, 0.5), ("TURNC", 0, 1.0), ("SUB2", 0, 0.0),
      ("SUBC", 0, 2.0)]),
    (f"(* ({L} 1) 3)", [("LOOKC", 0, 1.0), ("MULC", 0, 3.0)]),
    (f"(* 3 ({L} 1))", [("LOOKC", 0, 1.0), ("CMUL", 0, 3.0)]),
    (f"(- ({L} 1))", [("LOOKC", 0, 1.0), ("NEG", 0, 0.0)]),
    (f"(+ ({L} 1))", [("LOOKC", 0, 1.0)]),
    (f"(% 0.5 ({L} 1))", [("LOOKC", 0, 1.0), ("CDIV", 0, 0.5)]),
    (f"(% ({L} 1) 0)", [("LOOKC", 0, 1.0), ("DIVC", 0, 0.0)]),
    (f"(% ({L} 1) ({L} 2))", [("LOOKC", 0, 1.0), ("LOOKC", 0, 2.0), ("DIV", 2, 0.0)]),
    (f"(abs ({L} (turn 1)))", [("TURNC", 0, 1.0), ("LOOK", 1, 0.0), ("ABS", 1, 0.0)]),
    (f"(iflte ({L} 1) (turn 1) 0.5 0.1)",
     [("LOOKC", 0, 1.0), ("TURNC", 0, 1.0), ("JNLE", 4, 0.0), ("PUSHJ", 5, 0.5),
      ("PUSH", 0, 0.1)]),
])
def test_superinstructions(text, want):
    assert listing(text) == want


def test_jumps_to_jumps_are_threaded():
    got = listing(f"(iflte ({L} 1) (turn 1) (iflte ({L} 2) 0.5 (turn 1) 0.1) 2)")
    assert got == [("LOOKC", 0, 1.0), ("TURNC", 0, 1.0), ("JNLE", 9, 0.0),
                   ("LOOKCJ", 7, 2.0), ("JMP", 5, 0.5), ("TURNC", 0, 1.0), ("JMP", 10, 0.0),
                   ("PUSH", 0, 0.1), ("JMP", 10, 0.0), ("PUSH", 0, 2.0)]


BIG = "(* 1e300 1e300)"  # inf
NAN = f"(- {BIG} {BIG})"  # nan


@pytest.mark.parametrize(("text", "want"), [
    ("(iflte 1 2 (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.1)]),
    ("(iflte 2 1 (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.2)]),
    ("(iflte 1 1 (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.1)]),
    ("(iflte 0 -0.0 (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.1)]),  # 0 <= -0
    (f"(iflte {NAN} 0 (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.2)]),  # nan: else
    (f"(iflte 0 {NAN} (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.2)]),
    (f"(iflte {NAN} {NAN} (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.2)]),
    (f"(iflte {BIG} {BIG} (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.1)]),  # inf <= inf
    (f"(iflte (- {BIG}) {BIG} (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.1)]),
    # comparisons that are themselves pure iflte (with a branch that would turn)
    ("(iflte (iflte 1 2 3 (turn 1)) 2.5 (turn 0.1) (turn 0.2))", [("TURNC", 0, 0.2)]),
    # a pure iflte (pure comparison, pure branch taken) is a constant
    (f"(+ ({L} 1) (iflte 1 2 3 (turn 1)))", [("LOOKC", 0, 1.0), ("ADDC", 0, 3.0)]),
    (f"(+ ({L} 1) (iflte 2 1 3 (turn 1)))",
     [("LOOKC", 0, 1.0), ("TURNC", 0, 1.0), ("ADD2", 0, 0.0)]),
    # nested selections inside a selected branch
    ("(iflte 1 2 (iflte 3 2 (turn 1) (iflte 0 0 (turn 2) 5)) 7)", [("TURNC", 0, 2.0)]),
    # the comparison is not pure: no selection
    (f"(iflte ({L} 1) ({L} 1) (turn 0.1) (turn 0.2))",
     [("LOOKC", 0, 1.0), ("LOOKC", 0, 1.0), ("JNLE", 5, 0.0), ("TURNC", 0, 0.1),
      ("JMP", 6, 0.0), ("TURNC", 0, 0.2)]),
])
def test_static_branch_selection(text, want):
    assert listing(text) == want
    p = coevo.parse(text)
    for fold in (kernels.fold_pure, kernels.fold_pure_by_bytecode):
        got = fold(p.op, p.arity, p.value, p.size)
        want_arrays = kernels.fold_pure(p.op, p.arity, p.value, p.size)
        for g, w in zip(got, want_arrays, strict=True):
            assert np.array_equal(g.view(np.uint8), w.view(np.uint8))
    segs, start = CASES["bilateral"]
    assert_identical(run_codes([p.run_code], segs, start), run_codes([p.code], segs, start))


@pytest.mark.parametrize("text", [
    f"({L} {BIG})", f"(turn {BIG})", f"(turn {NAN})", f"({L} {NAN})",
    f"(iflte ({L} 0) 2 (turn {BIG}) 0.1)", f"(iflte ({L} {BIG}) 0.5 1 2)",
    f"(+ (turn 0.01) ({L} (- {BIG})))", f"(iflte 1 2 ({L} {NAN}) 3)",
])
def test_non_finite_constants_still_raise_the_engines_error(text):
    p = coevo.parse(text)
    assert set(p.run_code[0].tolist()) - set(oc.PLAIN)  # a superinstruction carries it
    segs, start = CASES["bilateral"]
    a = run_codes([p.run_code], segs, start)
    assert_identical(a, run_codes([p.code], segs, start))
    assert a[1][0] == ERROR
