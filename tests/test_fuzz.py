"""Fuzz the command line and the loaders: generated configurations, ``--set`` values,
program texts and course JSON, each through the real entry points (``coevo.cli.main`` in
this process, and a few in a subprocess). Every outcome is exit status 0 or 2, and no
traceback reaches stderr."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from helpers import ROOT
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from coevo.cli import main

#: inputs tried by each test (its ``len`` is reported in the summary below)
TRIED: dict[str, int] = {}
SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                       HealthCheck.too_slow])

REAL_KEYS = {  # real keys of both kinds, nested where they are tables
    "": ["experiment", "kind", "description", "seed", "pool_size", "batch_size",
         "individuals", "aggregate", "insertion", "step_limit", "summary_every",
         "tournament_size", "replacement", "replacement_size", "selection", "epochs",
         "encounters", "virulence", "max_breed_tries", "cases"],
    "generator": ["max_size", "min_depth", "max_depth", "variadic_arity", "terminals",
                  "functions"],
    "variation": ["p_internal", "mutation_rate", "max_size", "mutations", "crossover_rate"],
    "critters": ["pool_size", "batch_size", "sampling", "births_per_epoch", "sampling_size"],
    "layouts": ["pool_size", "batch_size", "sampling"],
    "layouts.genome": ["arena", "starts", "min_segments", "max_segments", "min_length",
                       "max_length", "max_material", "min_free_area", "max_tries",
                       "escape_circle"],
}

scalars = st.one_of(
    st.integers(-3, 5), st.integers(1, 40), st.floats(0, 1), st.integers(-(2**70), 2**70),
    st.sampled_from([0, 1, 10**12, 2**63]),
    st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
    st.text(max_size=8), st.sampled_from(["mean", "min", "evolve", "coevolve", "bilateral",
                                          "uniform", "tournament", "if_better", "x/../y"]))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=5), inner, max_size=3)),
    max_leaves=8)


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return {"nan": "nan", "inf": "inf", "-inf": "-inf"}.get(repr(v), repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + "}"


#: the key lists, built once (a strategy made inside the draw is validated afresh each time)
TABLES = st.lists(st.sampled_from(sorted(REAL_KEYS)), max_size=3, unique=True)
KEYS_OF = {t: st.lists(st.sampled_from(keys), max_size=5, unique=True)
           for t, keys in REAL_KEYS.items()}


@st.composite
def configurations(draw) -> str:
    """TOML text: real keys with random values, random keys, sometimes broken text."""
    lines: list[str] = ['experiment = "fuzz"'] if draw(st.booleans()) else []
    tables = draw(TABLES)
    for table in ["", *[t for t in tables if t]]:
        if table:
            lines.append(f"[{table}]")
        keys = draw(KEYS_OF[table])
        if draw(st.booleans()):
            keys.append(draw(st.from_regex(r"[a-z_]{1,8}", fullmatch=True)))
        for k in keys:
            lines.append(f"{k} = {_toml_value(draw(values))}")
    text = "\n".join(lines) + "\n"
    if draw(st.integers(0, 9)) == 0:  # now and then, text that is not TOML or not UTF-8
        text = draw(st.sampled_from([text[: len(text) // 2], text + "[[", text + "\xff"]))
    return text


OUTCOMES: dict[tuple[str, int], int] = {}
_CURRENT = [""]


def _tried(name: str) -> None:
    TRIED[name] = TRIED.get(name, 0) + 1
    _CURRENT[0] = name


def _ok(rc: int, err: str) -> None:
    key = (_CURRENT[0], rc)
    OUTCOMES[key] = OUTCOMES.get(key, 0) + 1
    assert rc in (0, 2), (rc, err)
    assert "Traceback" not in err, err


def _main(capsys, argv: list[str]) -> tuple[int, str]:
    try:
        rc = main(argv)
    except SystemExit as e:  # argparse's usage errors
        rc = e.code
    return rc, capsys.readouterr().err


PROGRAM = "(turn 0.05)\n"


@settings(max_examples=150, **SETTINGS)
@given(text=configurations())
def test_fuzz_configurations_through_replay(tmp_path, capsys, text):
    """Loads and validates the whole configuration, then runs the program on its cases."""
    _tried("configurations (replay)")
    cfg = tmp_path / "exp.toml"
    cfg.write_bytes(text.encode("utf-8", "surrogatepass").replace(b"\xc3\xbf", b"\xff"))
    prog = tmp_path / "p.lisp"
    prog.write_text(PROGRAM)
    _ok(*_main(capsys, ["replay", str(prog), "--config", str(cfg)]))


CHEAP = {
    "evolve": ["--set", "pool_size=4", "--set", "individuals=8", "--set", "summary_every=4",
               "--set", "batch_size=2", "--set", "step_limit=20", "--set",
               "max_breed_tries=50"],
    "coevolve": ["--set", "critters.pool_size=4", "--set", "layouts.pool_size=2", "--set",
                 "epochs=1", "--set", "encounters=1", "--set", "critters.batch_size=2",
                 "--set", "layouts.batch_size=1", "--set", "step_limit=20", "--set",
                 "critters.max_breed_tries=50", "--set", "layouts.genome.max_tries=30"],
}


@settings(max_examples=60, **SETTINGS)
@given(text=configurations(), kind=st.sampled_from(sorted(CHEAP)))
def test_fuzz_configurations_through_run(tmp_path_factory, capsys, text, kind):
    """The same configurations really run, made cheap by overrides that come last."""
    _tried("configurations (run)")
    tmp = tmp_path_factory.mktemp("run")
    cfg = tmp / "exp.toml"
    cfg.write_text(f'experiment = "fuzz"\nkind = "{kind}"\n' + text.replace("\xff", ""))
    _ok(*_main(capsys, ["run", str(cfg), "--out", str(tmp / "out"), *CHEAP[kind]]))


set_texts = st.one_of(
    st.builds(lambda k, v: f"{k}={v}", st.sampled_from(
        [k if not t else f"{t}.{k}" for t, ks in REAL_KEYS.items() for k in ks]),
        st.one_of(st.text(max_size=12), values.map(_toml_value))),
    st.text(max_size=20))


@settings(max_examples=150, **SETTINGS)
@given(sets=st.lists(set_texts, min_size=1, max_size=3),
       name=st.sampled_from(["bilat-pool-1", "hosts-parasites-mean"]))
def test_fuzz_set_values(tmp_path, capsys, sets, name):
    _tried("--set values")
    # validated before any work is done
    run = ["run", name, "--out", str(tmp_path / "o"), "--seed", "1"]
    for s in sets:
        run += ["--set", s]
    rc, err = _main(capsys, [*run, "--set", "individuals=-1"] if name == "bilat-pool-1"
                    else [*run, "--set", "epochs=-1"])
    _ok(rc, err)
    assert rc == 2  # the last override is always refused, so nothing ran


programs = st.one_of(
    st.text(alphabet="()+-*%; \n\t.0123456789eE", max_size=60),
    st.text(max_size=40),
    st.builds(lambda a, b: f";; {a}\n(turn {b})", st.text(max_size=10),
              st.text(alphabet="0123456789.-e", max_size=8)),
    st.sampled_from(["(iflte 1 2 3)", "(look-for-obstacle)", "(turn 1e400)", "((turn 0))",
                     "(turn 0.05) extra", "", ";", "(turn 0.05 ; )\n)"]))


@settings(max_examples=200, **SETTINGS)
@given(text=programs)
def test_fuzz_program_texts(tmp_path, capsys, text):
    _tried("program texts")
    prog = tmp_path / "p.lisp"
    prog.write_bytes(text.encode("utf-8", "surrogateescape"))
    _ok(*_main(capsys, ["replay", str(prog)]))


json_values = st.recursive(
    st.one_of(st.none(), st.booleans(), st.integers(-(2**70), 2**70),
              st.floats(allow_nan=True), st.text(max_size=5)),
    lambda inner: st.one_of(st.lists(inner, max_size=5),
                            st.dictionaries(st.text(max_size=5), inner, max_size=4)),
    max_leaves=12)
segments = st.one_of(
    st.lists(st.lists(st.floats(0, 40), min_size=4, max_size=4), max_size=6),  # plausible
    st.lists(st.lists(st.one_of(st.floats(-5, 45), json_values), min_size=3, max_size=5),
             max_size=5))


@st.composite
def course_json(draw) -> bytes:
    data = {}
    for key, strat in (("segments", segments), ("starts", segments),
                       ("arena", st.lists(st.floats(-10, 50), min_size=3, max_size=5)),
                       ("walls", json_values), ("name", json_values), ("meta", json_values)):
        if draw(st.integers(0, 3)) == 0 or (key == "segments" and draw(st.booleans())):
            data[key] = draw(strat)
    text = json.dumps(draw(st.one_of(st.just(data), json_values)) if draw(st.integers(0, 5))
                      == 0 else data)
    if draw(st.integers(0, 9)) == 0:
        return text[: len(text) // 2].encode() + draw(st.sampled_from([b"", b"\xff\xfe"]))
    return text.encode()


@settings(max_examples=150, **SETTINGS)
@given(blob=course_json())
def test_fuzz_course_json(tmp_path, capsys, blob):
    _tried("course JSON")
    course = tmp_path / "c.json"
    course.write_bytes(blob)
    cfg = tmp_path / "exp.toml"
    cfg.write_text(f'experiment = "fuzz"\nstep_limit = 30\n[[cases]]\ncourse = "{course}"\n'
                   "start = [20.0, 4.0, 0.25]\n")
    prog = tmp_path / "p.lisp"
    prog.write_text(PROGRAM)
    _ok(*_main(capsys, ["replay", str(prog), "--config", str(cfg)]))


@pytest.mark.slow
@settings(max_examples=3, **SETTINGS)
@given(text=configurations(), program=programs)
def test_fuzz_in_a_subprocess(tmp_path_factory, text, program):
    """A few through the installed entry point, in a fresh process (two processes each, 2 s
    apiece: the generated inputs themselves are fuzzed by the tests above, in this process,
    through the same ``main``; what only a fresh process shows is its exit status and its
    stderr)."""
    _tried("subprocess")
    tmp = tmp_path_factory.mktemp("sub")
    (tmp / "exp.toml").write_text(text.replace("\xff", ""))
    (tmp / "p.lisp").write_text(program.encode("utf-8", "replace").decode())
    for argv in (["replay", str(tmp / "p.lisp"), "--config", str(tmp / "exp.toml")],
                 ["replay", str(tmp / "p.lisp")]):
        r = subprocess.run([sys.executable, "-m", "coevo", *argv], cwd=ROOT,
                           capture_output=True, text=True, timeout=120)
        _ok(r.returncode, r.stderr)


@pytest.fixture(scope="module", autouse=True)
def report_counts():
    """With ``-s``, prints how many inputs each test tried and the exit statuses seen."""
    yield
    print(f"\nfuzz inputs tried: {', '.join(f'{k}: {v}' for k, v in TRIED.items())}; "
          f"exit statuses: {dict(sorted(OUTCOMES.items()))}")
