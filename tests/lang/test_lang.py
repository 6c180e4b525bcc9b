"""The GP language: parse, print, flat arrays, bytecode, generator."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import BILAT_REPEAT_1, CIRCUMNAVIGATOR
from hypothesis import given, settings
from hypothesis import strategies as st

import coevo
from coevo.lang import opcodes as oc
from coevo.lang.generate import (
    GeneratorConfig,
    ramped_programs,
    random_program,
    random_tree,
    random_tree_python,
)
from coevo.lang.program import Program, ProgramError, ProgramSyntaxError, format_number, parse


def test_paper_programs_parse_and_print_back():
    for text in (CIRCUMNAVIGATOR, BILAT_REPEAT_1):
        p = parse(text)
        assert parse(str(p)) == p
        assert str(parse(str(p))) == str(p)
        assert " ".join(text.split()).replace("( ", "(") == str(p)
    assert str(parse(CIRCUMNAVIGATOR)).startswith("(turn (- 0.1 0.02 (% 0.02 (look-for-obstacle")
    assert len(parse(CIRCUMNAVIGATOR)) == 17


def test_flat_prefix_arrays_and_subtree_sizes():
    p = parse("(iflte 1 2 (turn (abs 3)) (+ 4 5 6))")
    assert p.op.tolist() == [oc.IFLTE, 0, 0, oc.TURN, oc.ABS, 0, oc.ADD, 0, 0, 0]
    assert p.arity.tolist() == [4, 0, 0, 1, 1, 0, 3, 0, 0, 0]
    assert p.size.tolist() == [10, 1, 1, 3, 2, 1, 4, 1, 1, 1]
    assert str(p.subtree(6)) == "(+ 4 5 6)"
    assert str(p.replace(3, parse("(look-for-obstacle 0.1)"))) == \
        "(iflte 1 2 (look-for-obstacle 0.1) (+ 4 5 6))"
    assert p.depth == 4
    with pytest.raises(ValueError):
        p.op[0] = 1  # read-only: programs are immutable


def test_iflte_compiles_lazily():
    cop, cia, _ = parse("(iflte 1 2 (turn 1) (turn 2))").code
    # a b JNLE(->else) c JMP(->end) d
    assert cop.tolist() == [oc.PUSH, oc.PUSH, oc.JNLE, oc.PUSH, oc.TURN, oc.JMP, oc.PUSH, oc.TURN]
    assert cia[2] == 6 and cia[5] == 8


@pytest.mark.parametrize("text", ["1", "-0.001", "1e-3", ".5", "2.", "-0.0", "+3", "1E+2",
                                  "123456789012345678901234567890", "0.30000000000000004"])
def test_any_finite_literal(text):
    p = parse(text)
    assert p.value[0] == float(text)
    assert parse(str(p)).value[0] == p.value[0]
    assert np.signbit(parse(str(p)).value[0]) == np.signbit(float(text))


def test_variadic_forms():
    for text in ["(+)", "(*)", "(- 1)", "(- 1 2 3)", "(+ 1 2 3 4 5)", "(* 2)"]:
        assert str(parse(text)) == text


def test_case_and_whitespace_are_free():
    assert str(parse("  (TURN\n\t(Look-For-Obstacle   0.1) )  ")) == \
        "(turn (look-for-obstacle 0.1))"


@pytest.mark.parametrize(
    ("text", "token", "position"),
    [
        ("", None, None),
        ("   ", None, None),
        ("(turn 1", "turn", 1),
        ("(turn 1))", ")", 8),
        (")", ")", 0),
        ("(foo 1)", "foo", 1),
        ("(turn 1 2)", "turn", 1),
        ("(abs)", "abs", 1),
        ("(% 1)", "%", 1),
        ("(iflte 1 2 3)", "iflte", 1),
        ("(look-for-obstacle)", "look-for-obstacle", 1),
        ("(-)", "-", 1),
        ("()", "()", 0),
        ("(turn x)", "x", 6),
        ("(turn 1e999)", "1e999", 6),
        ("(turn nan)", "nan", 6),
        ("(turn inf)", "inf", 6),
        ("(1 2)", "1", 1),
        ("((turn 1) 2)", "(", 1),
        ("(turn 1) 2", "2", 9),
        ("(turn turn)", "turn", 6),
        ("(turn 1_0)", "1_0", 6),
        ("(", "(", 0),
    ],
)
def test_parse_errors_name_token_and_position(text, token, position):
    with pytest.raises(ProgramSyntaxError) as e:
        parse(text)
    assert isinstance(e.value, ValueError)
    assert e.value.token == token
    assert e.value.position == position
    if token is not None:
        assert repr(token) in str(e.value)
        assert f"position {position}" in str(e.value)


def test_parse_rejects_non_text():
    with pytest.raises(ProgramSyntaxError):
        parse(None)  # type: ignore[arg-type]


def test_program_arrays_are_validated():
    with pytest.raises(ProgramError, match="incomplete"):
        Program([oc.ADD], [2], [0.0])
    with pytest.raises(ProgramError, match="after the end"):
        Program([oc.CONST, oc.CONST], [0, 0], [1.0, 2.0])
    with pytest.raises(ProgramError, match="not finite"):
        Program([oc.CONST], [0], [np.nan])
    with pytest.raises(ProgramError, match="turn takes 1"):
        Program([oc.TURN, oc.CONST, oc.CONST], [2, 0, 0], [0, 1, 2])


def test_deep_programs_do_not_recurse():
    depth = 5000
    text = "(abs " * depth + "1" + ")" * depth
    p = parse(text)
    assert p.depth == depth + 1 and str(p) == text and len(p.code[0]) == depth + 1


def test_generator_respects_size_and_function_set():
    rng = np.random.default_rng(np.random.SeedSequence(3))
    progs = ramped_programs(rng, 500)
    assert len({str(p) for p in progs}) == 500
    assert max(len(p) for p in progs) <= 50
    assert {p.depth for p in progs} >= {2, 3, 4, 5, 6}
    consts = {float(v) for p in progs for v, o in zip(p.value, p.op, strict=True) if o == oc.CONST}
    assert consts <= set(oc.TERMINALS)
    for p in progs:
        for o, n in zip(p.op, p.arity, strict=True):
            if o in (oc.ADD, oc.SUB, oc.MUL):
                assert n == 2


def test_generator_is_seeded():
    a = ramped_programs(np.random.default_rng(np.random.SeedSequence(9)), 50)
    b = ramped_programs(np.random.default_rng(np.random.SeedSequence(9)), 50)
    c = ramped_programs(np.random.default_rng(np.random.SeedSequence(10)), 50)
    assert [str(p) for p in a] == [str(p) for p in b] != [str(p) for p in c]


def test_generator_config_errors():
    with pytest.raises(ValueError, match="unknown function"):
        GeneratorConfig(functions=("+", "sqrt"))
    cfg = GeneratorConfig(functions=("+", "turn"), variadic_arity=3, max_size=10)
    p = random_program(np.random.default_rng(0), cfg)
    assert len(p) <= 10


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_print_parse_round_trip_on_random_programs(seed):
    p = random_program(np.random.default_rng(seed))
    q = parse(str(p))
    assert np.array_equal(p.op, q.op) and np.array_equal(p.arity, q.arity)
    assert np.array_equal(p.value, q.value)


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_number_format_round_trips(v):
    assert float(format_number(v)) == v
    assert np.signbit(float(format_number(v))) == np.signbit(v)


def test_public_api_exports():
    for name in coevo.__all__:
        assert getattr(coevo, name) is not None, name
    with pytest.raises(AttributeError, match="no attribute 'nonesuch'"):
        coevo.nonesuch  # noqa: B018


def test_comments_run_to_the_end_of_the_line():
    text = (";; critter 372, epoch 0\n(turn ; the only function\n"
            "  (look-for-obstacle 0.1)) ; done\n;")
    assert str(parse(text)) == "(turn (look-for-obstacle 0.1))"
    assert str(parse("(turn;glued\n0.1)")) == "(turn 0.1)"
    assert str(parse("0.5 ; a constant program")) == "0.5"
    with pytest.raises(ProgramSyntaxError, match="empty program"):
        parse(";; nothing but a comment\n")


def test_positions_in_errors_count_in_the_original_text():
    text = ";; header\n(turn ; c\n  (foo 1))"
    with pytest.raises(ProgramSyntaxError) as e:
        parse(text)
    assert e.value.position == text.index("foo") and e.value.token == "foo"
    assert "line 3, column 4" in str(e.value)
    # a ';' inside what would be an atom starts a comment there
    with pytest.raises(ProgramSyntaxError, match="missing closing parenthesis for 'turn'"):
        parse("(turn;0.1)")


def test_every_committed_champion_file_reads_back():
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    files = sorted(root.glob("results/reference/*/champions/critter-epoch*.lisp"))
    files += sorted((root / "coevo" / "analysis" / "critters").glob("*.lisp"))
    assert len(files) >= 20
    for f in files:
        text = f.read_text()
        body = "\n".join(x for x in text.splitlines() if not x.lstrip().startswith(";"))
        assert parse(text) == parse(body), f  # what stripping the comment lines gave
        if text.startswith(";;"):
            assert str(parse(text)) == body.strip(), f  # a champion file: one printed line


@settings(max_examples=200, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), depth=st.integers(1, 7), full=st.booleans(),
       arity=st.integers(1, 3),
       functions=st.sampled_from([tuple(oc.NAMES[f] for f in oc.FUNCTIONS),
                                  ("+", "turn", "look-for-obstacle"), ("abs",), ("iflte",)]))
def test_compiled_random_tree_is_the_python_one(seed, depth, full, arity, functions):
    """The compiled generator draws what the Python definition draws, in the same order:
    the same tree and the generator left in the same state."""
    cfg = GeneratorConfig(functions=functions, variadic_arity=arity, max_depth=max(depth, 2))
    a, b = np.random.default_rng(seed), np.random.default_rng(seed)
    p, q = random_tree(a, depth, full, cfg), random_tree_python(b, depth, full, cfg)
    assert p.text == q.text
    assert a.bit_generator.state == b.bit_generator.state
    # the arrays the checked constructor made of the Python tree: the compiled one's
    # Program skips those checks, so it must be these arrays exactly (and own them)
    for name in ("op", "arity", "value"):
        x, y = getattr(p, name), getattr(q, name)
        assert x.dtype == y.dtype and x.flags.c_contiguous and not x.flags.writeable
        assert np.array_equal(x.view(np.uint8), y.view(np.uint8))
        assert x.base is None or x.base.nbytes == x.nbytes  # not a view of a larger buffer


def test_program_many_makes_the_programs_of_arrays_stored_back_to_back():
    texts = ["(turn (look-for-obstacle 0.1))", "(+ 0.5 (abs -2))", "0.01"]
    progs = [parse(t) for t in texts]
    off = np.cumsum([0] + [len(p) for p in progs])
    arrays = [np.concatenate([getattr(p, a) for p in progs]) for a in ("op", "arity", "value")]
    for a in arrays:
        a.setflags(write=False)
    made = Program.many(*arrays, off)
    assert [p.text for p in made] == texts  # printed from the arrays
    assert all(np.shares_memory(m.op, arrays[0]) for m in made)
    given = Program.many(*arrays, off, texts=["a", "b", "c"])
    assert [p.text for p in given] == ["a", "b", "c"]  # the texts given are taken
    with pytest.raises(ValueError, match="read-only"):
        Program.many(np.array(arrays[0]), *arrays[1:], off)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(-2**63, 2**63 - 1), max_size=40, unique=True),
       st.integers(-2**63, 2**63 - 1))
def test_the_printers_bisection_is_searchsorted(keys, b):
    """The printer finds a constant's text slot by bisection: numpy's left side, for every
    key and between them."""
    from coevo.lang.kernels import _lower_bound

    arr = np.array(sorted(keys), dtype=np.int64)  # writable, as the printer's own table
    for probe in [b, *keys]:
        assert _lower_bound(arr, np.int64(probe)) == np.searchsorted(arr, probe)
