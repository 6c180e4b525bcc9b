"""Every command and every option of ``coevo``, generated from its own argparse parser:
wrong types, out-of-range numbers, a missing value, missing and unreadable files, folders of
the wrong kind, and TOML files (experiments, studies) with each key broken in turn. Each bad
input is answered with one line on stderr (``coevo: error: ...``), exit status 2, nothing on
stdout, and nothing written. Run in this process (``coevo.cli.main``), so it stays fast.

A new command or option fails :func:`test_every_option_has_bad_inputs` until its bad inputs
are listed here (:data:`ROLES`, :data:`RANGES`)."""

from __future__ import annotations

import argparse
import os
import time
import tomllib
from pathlib import Path

import pytest

import coevo.cli as cli
import coevo.studies.sweep as sweep
from coevo.cli import build_parser, main
from coevo.runs.experiments import shipped
from coevo.studies.study import toml_value

PARSER = build_parser()
SUB = next(a for a in PARSER._actions if isinstance(a, argparse._SubParsersAction))
COMMANDS: dict[str, argparse.ArgumentParser] = dict(SUB.choices)
BIG = str(2**64)

#: what each positional and each string option names: its bad inputs come from the role
ROLES = {
    ("run", "config"): "toml", ("run", "out"): "run_out", ("run", "set"): "set",
    ("resume", "run_dir"): "run_dir", ("plot", "run_dir"): "run_dir",
    ("replay", "target"): "target", ("replay", "program"): "program",
    ("replay", "config"): "toml", ("analyze", "run_dir"): "run_dir",
    ("analyze", "suite"): "name", ("evaluate", "target"): "target",
    ("evaluate", "suite"): "name", ("evaluate", "aggregate"): "name",
    ("compare", "dirs"): "run_dirs", ("compare", "out"): "out_dir",
    ("animate", "target"): "target", ("animate", "course"): "course",
    ("animate", "out"): "out_file", ("sweep", "study"): "study",
    ("sweep", "out"): "study_out", ("sweep", "scheduler"): "address",
    ("warmup", "experiments"): "experiment_names", ("config", "what"): "name",
    ("export", "tracker"): "name", ("report", "target"): "run_dir", ("report", "out"): "out_dir",
    ("plot", "out"): "out_dir", ("plot", "measure"): "name", ("plot", "by"): "name",
    ("analyze", "out"): "out_dir", ("evaluate", "out"): "out_dir",
}
#: out-of-range values of the numeric options (wrong types are generated from the type)
RANGES = {
    ("run", "seed"): ["-1", BIG], ("compare", "seed"): ["-1", BIG],
    ("animate", "start"): ["-1", "4", BIG], ("animate", "every"): ["0", "-1"],
    ("animate", "seed"): ["-1", BIG],
    ("animate", "sensor_noise"): ["-1", "nan", "inf"],
    ("animate", "motor_noise"): ["-0.5", "nan", "-inf"],
    ("sweep", "workers"): ["0", "-1", "1000000"],
    ("run", "calibrate"): ["-1", "nan", "inf", "1e9"], ("sweep", "calibrate"): ["-1", "nan"],
}
WRONG_TYPE = {int: ["abc", "1.5", "", "0x10"], float: ["abc", "", "1e", "1,5"]}


@pytest.fixture(scope="module")
def world(tmp_path_factory) -> dict[str, Path]:
    """The inputs, made once: a tiny run, a program, a study, and wrong things."""
    root = tmp_path_factory.mktemp("fuzz-cli")
    w = {"root": root, "run": root / "run"}
    assert main(["run", "bilat-pool-1", "--out", str(w["run"]), "--set", "pool_size=20",
                 "--set", "individuals=30", "--set", "summary_every=10"]) == 0
    files = {"program": "(turn 0.05)\n", "broken_program": "(turn (look-for-obstacle\n",
             "empty.toml": "", "study.toml": 'study = "s"\nexperiments = ["bilat-pool-1"]\n'
             'seeds = 1\n[set]\npool_size = 20\nindividuals = 30\n[grid]\n'
             'aggregate = ["mean", "min"]\n',
             "course.json": '{"segments": [[0, 0, 1]]}', "notes.txt": "mine\n"}
    for name, text in files.items():
        (root / name).write_text(text)
        w[name] = root / name
    w["binary"] = root / "binary"
    w["binary"].write_bytes(b"\xff\xfe\x00\x9c(turn")
    for d in ("empty_dir", "other_dir"):
        w[d] = root / d
        w[d].mkdir()
    (w["other_dir"] / "notes.txt").write_text("mine\n")
    w["missing"] = root / "no-such-thing"
    w["unreadable"] = root / "unreadable"  # mode 0; and refused by `guarded` for root
    w["unreadable"].write_text("x = 1\n")
    w["unreadable"].chmod(0)
    return w


def _bad_of_role(role: str, w: dict[str, Path]) -> list[str]:
    f, d = str(w["notes.txt"]), w
    common = [str(w["missing"]), str(w["binary"]), str(w["unreadable"])]
    return {
        "toml": [*common, str(d["empty_dir"]), str(d["empty.toml"]), str(d["course.json"]),
                 str(d["study.toml"])],
        "study": [*common, str(d["empty_dir"]), str(d["empty.toml"]),
                  str(shipped()["bilat-pool-1"])],
        "run_dir": [*common, str(d["empty_dir"]), str(d["other_dir"]), f],
        "run_dirs": [str(w["missing"]), str(d["empty_dir"]), str(d["other_dir"])],
        "target": [*common, str(d["empty_dir"]), str(d["other_dir"]),
                   str(d["broken_program"]), "(turn", "(iflte 1 2)", "no-such-program"],
        "program": [*common, str(d["empty_dir"]), str(d["broken_program"])],
        "run_out": [f, f"{f}/sub", str(d["other_dir"])],
        "study_out": [f, f"{f}/sub", str(d["other_dir"]), str(w["run"])],
        "out_dir": [f, f"{f}/sub"],
        "out_file": [str(w["root"] / "a.png"), f"{f}/a.gif", str(w["root"] / "a")],
        "course": [*common, str(d["empty_dir"]), str(d["course.json"]), "no-such-course"],
        "name": ["no-such-name", ""],
        "experiment_names": [*common, str(d["empty_dir"]), str(d["empty.toml"]),
                             "no-such-experiment"],
        "address": ["nonsense", "tcp://", "tcp://host:port"],
        "set": ["nokey", "=1", "pool_size=oops", "individuals=-1", "variation.mutation_rate=2",
                "no_such_key=1"],
    }[role]


def _base(command: str, dest: str, w: dict[str, Path]) -> list[str]:
    """A valid invocation of ``command`` to break one input of (``dest``)."""
    run, prog, new = str(w["run"]), str(w["program"]), str(w["root"] / "new")
    return {
        "run": ["run", "bilat-pool-1", "--out", new, "--set", "pool_size=20", "--set",
                "individuals=30"],
        "resume": ["resume", run], "plot": ["plot", run], "analyze": ["analyze", run],
        "replay": ["replay", run if dest == "program" else prog],
        "evaluate": ["evaluate", "(turn 0.05)"], "compare": ["compare", run],
        "animate": ["animate", "(turn 0.05)", "--every", "1000", "--out", f"{new}.gif"],
        "sweep": ["sweep", str(w["study.toml"]), "--out", new],
        "experiments": ["experiments"], "warmup": ["warmup"],
        "config": ["config", "show", "bilat-pool-1"], "report": ["report", run],
        "export": ["export", "mlflow", run, "--tracking-uri", f"file:{w['root']}/ml"],
    }[command]


def _positional_replaced(argv: list[str], command: str, value: str) -> list[str]:
    """``argv`` with the command's first positional replaced by ``value``."""
    return [command, value, *argv[2:]]


def _actions(command: str) -> list[argparse.Action]:
    return [a for a in COMMANDS[command]._actions if not isinstance(a, argparse._HelpAction)]


#: case -> the name its error line must hold (the file or folder given)
NAMED: dict[str, str] = {}


def generated_cases(w: dict[str, Path]) -> list[tuple[str, list[str]]]:
    """``(what, argv)`` for every bad input of every option of every command."""
    cases: list[tuple[str, list[str]]] = []
    for command in COMMANDS:
        cases.append((f"{command} --no-such-option", [command, "--no-such-option"]))
        for a in _actions(command):
            base = _base(command, a.dest, w)
            flag = a.option_strings[-1] if a.option_strings else None
            if a.nargs == 0:  # a flag: no value may be given
                cases.append((f"{command} {flag}=x", [*base, f"{flag}=x"]))
                continue
            if flag is not None:
                cases.append((f"{command} {flag} (no value)", [*base, flag]))
            values: list[str] = []
            if a.type in WRONG_TYPE:
                values += WRONG_TYPE[a.type] + RANGES[command, a.dest]
            else:
                values += _bad_of_role(ROLES[command, a.dest], w)
            for v in values:
                if flag is None:
                    argv = _positional_replaced(base, command, v)
                elif flag == "--program":
                    argv = [*base, flag, v]
                else:
                    argv = [*base, flag, v] if not v.startswith("-") else [*base, f"{flag}={v}"]
                cases.append((f"{command} {flag or a.dest} {v!r}", argv))
                if v.startswith(str(w["root"])) and v != str(w["run"]):
                    NAMED[cases[-1][0]] = Path(v).name
    cases.append(("warmup a good name, then a bad one",
                  ["warmup", "bilat-pool-1", "no-such-experiment"]))
    cases.append(("no command", []))
    cases.append(("unknown command", ["no-such-command"]))
    return cases


def broken_experiments(w: dict[str, Path]) -> list[tuple[str, list[str]]]:
    """Each key of the shipped experiments broken in turn (a value of the wrong type)."""
    cases = []
    for name in ("bilat-pool-1", "hosts-parasites-mean"):
        data = tomllib.loads(shipped()[name].read_text())
        for path in _leaves(data):
            text = "\n".join(f"{k} = {toml_value(v)}" for k, v in _broken(data, path).items())
            f = w["root"] / f"{name}-{'.'.join(map(str, path))}.toml"
            f.write_text(text + "\n")
            cases.append((f"{name}: {'.'.join(map(str, path))}",
                          ["run", str(f), "--out", str(w["root"] / "new")]))
            cases.append((f"{name}: {'.'.join(map(str, path))} (--dry-run)",
                          ["run", str(f), "--out", str(w["root"] / "new"), "--dry-run"]))
    return cases


def broken_studies(w: dict[str, Path]) -> list[tuple[str, list[str]]]:
    """Each key of a study file (its own keys, its [set], [grid] and a condition's
    overrides) broken in turn."""
    data = {"study": "s", "description": "d", "experiments": ["hosts-parasites-mean"],
            "seeds": [1, 2], "retries": 1,
            "set": {"critters": {"pool_size": 20}, "epochs": 1, "encounters": 2},
            "grid": {"aggregate": ["mean", "min"], "virulence": [0.75, 1.0]},
            "conditions": {"wide": {"layouts": {"pool_size": 6}}}}
    cases = []
    for path in _leaves(data):
        text = "\n".join(f"{k} = {toml_value(v)}" for k, v in _broken(data, path).items())
        f = w["root"] / f"study-{'.'.join(map(str, path))}.toml"
        f.write_text(text + "\n")
        cases.append((f"study: {'.'.join(map(str, path))}",
                      ["sweep", str(f), "--out", str(w["root"] / "new")]))
        cases.append((f"study: {'.'.join(map(str, path))} (--check)",
                      ["sweep", str(f), "--out", str(w["root"] / "new"), "--check"]))
    return cases


def _leaves(d, prefix=()) -> list[tuple]:
    out = []
    items = d.items() if isinstance(d, dict) else enumerate(d)
    for k, v in items:
        if isinstance(v, dict) or (isinstance(v, list) and v and isinstance(v[0], dict | list)
                                   and not all(isinstance(x, int | float) for x in v[0])):
            out += _leaves(v, (*prefix, k))
        elif isinstance(v, list) and v and isinstance(v[0], str | int | float) \
                and prefix and prefix[0] == "grid":
            out += [(*prefix, k, i) for i in range(len(v))]  # a grid value, each in turn
        else:
            out.append((*prefix, k))
    return out


def _broken(data: dict, path: tuple) -> dict:
    """``data`` with the value at ``path`` replaced by one of a wrong type."""
    import copy

    out = copy.deepcopy(data)
    node = out
    for k in path[:-1]:
        node = node[k]
    v = node[path[-1]]
    node[path[-1]] = (7 if isinstance(v, str) else "yes" if isinstance(v, bool)
                      else "many" if isinstance(v, int | float) else "oops")
    return out


def _tree(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def _one_line_exit_2(argv: list[str], capsys, root: Path, name: str | None = None
                     ) -> str | None:
    """None if ``argv`` is answered as it should be, else what went wrong."""
    before = _tree(root)
    try:
        rc = main(argv)
    except SystemExit as e:
        rc = e.code
    except AssertionError as e:  # let through to a run or a cluster
        capsys.readouterr()
        return f"accepted: {e}"
    except Exception as e:  # noqa: BLE001 - a traceback: what the test is for
        capsys.readouterr()
        return f"{type(e).__name__}: {e}"
    out, err = capsys.readouterr()
    lines = [x for x in err.splitlines() if x.strip()]
    written = _tree(root) - before
    if rc != 2 or out or len(lines) != 1 or not lines[0].startswith("coevo: error: ") \
            or written or (name is not None and name not in lines[0]):
        return f"rc={rc} out={out[:200]!r} err={err[-400:]!r} written={sorted(written)[:5]}"
    return None


@pytest.fixture
def guarded(monkeypatch, world):
    """No run may start and no cluster: a bad input that is let through fails here, fast."""
    def no_run(*a, **k):
        raise AssertionError("a run was started")

    def no_cluster(*a, **k):
        raise AssertionError("a cluster was started")

    monkeypatch.setattr(cli, "_drive", no_run)
    monkeypatch.setattr(sweep, "_client", no_cluster)
    if os.geteuid() == 0:  # root reads a file of mode 0: the kernel's answer, simulated
        import builtins
        import errno
        import io

        real_open = io.open
        locked = str(world["unreadable"])

        def open_(file, *a, **k):
            if isinstance(file, str | os.PathLike) and os.fspath(file) == locked:
                raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), locked)
            return real_open(file, *a, **k)

        monkeypatch.setattr(io, "open", open_)
        monkeypatch.setattr(builtins, "open", open_)
    monkeypatch.chdir(world["empty_dir"])
    return world


def test_every_option_has_bad_inputs():
    for command in COMMANDS:
        for a in _actions(command):
            if a.nargs == 0:
                continue
            key = (command, a.dest)
            assert (key in RANGES) if a.type in WRONG_TYPE else (key in ROLES), key


def _check_all(cases, capsys, root) -> dict[str, str]:
    import warnings

    failures = {}
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        warnings.simplefilter("ignore", DeprecationWarning)  # libraries' notes to us
        _run_cases(cases, capsys, root, failures)
        import gc

        gc.collect()  # an animation built and not saved warns from its finaliser
    for w in seen:
        failures[f"warning {w.category.__name__}"] = str(w.message)
    with capsys.disabled():
        for what, bad in failures.items():
            print(f"FUZZ {what}: {bad}")
    return failures


def _run_cases(cases, capsys, root, failures) -> None:
    for what, argv in cases:
        bad = _one_line_exit_2(argv, capsys, root, NAMED.get(what))
        if bad:
            failures[what] = bad


def test_fuzz_every_command_and_option(guarded, capsys):
    cases = generated_cases(guarded)
    t0 = time.perf_counter()
    failures = _check_all(cases, capsys, guarded["root"])
    n_opts = sum(1 for c in COMMANDS for a in _actions(c))
    print(f"\nCLI fuzz: {len(COMMANDS)} commands, {n_opts} options and positionals, "
          f"{len(cases)} inputs in {time.perf_counter() - t0:.1f} s")
    assert not failures, failures
    assert len(cases) > 150


def test_fuzz_each_experiment_key_broken_in_turn(guarded, capsys):
    cases = broken_experiments(guarded)
    t0 = time.perf_counter()
    failures = _check_all(cases, capsys, guarded["root"])
    print(f"\nexperiment keys broken: {len(cases)} files in {time.perf_counter() - t0:.1f} s")
    assert not failures, failures
    assert len(cases) > 40


def test_fuzz_each_study_key_broken_in_turn(guarded, capsys):
    cases = broken_studies(guarded)
    t0 = time.perf_counter()
    failures = _check_all(cases, capsys, guarded["root"])
    print(f"\nstudy keys broken: {len(cases)} files in {time.perf_counter() - t0:.1f} s")
    assert not failures, failures
    assert len(cases) > 10
