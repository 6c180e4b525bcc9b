"""``coevo run --dry-run``, ``coevo sweep --check`` and ``coevo config show|diff``: every
input checked as a launch checks it, the plan printed, nothing started."""

from __future__ import annotations

import re
import tomllib
from pathlib import Path

import pytest

import coevo.cli as cli
import coevo.studies.sweep as sweep
from coevo.cli import main
from coevo.runs.dryrun import trials
from coevo.runs.kinds import load_experiment
from coevo.runs.tables import read_table

EXP = Path(__file__).resolve().parents[2] / "coevo" / "experiments"
TINY_EVOLVE = ["pool_size=12", "individuals=30", "summary_every=10"]
TINY_COEVOLVE = ["critters.pool_size=12", "layouts.pool_size=4", "epochs=2",
                 "critters.batch_size=6", "layouts.batch_size=2", "encounters=3"]


def _sets(sets: list[str]) -> list[str]:
    return [x for kv in sets for x in ("--set", kv)]


@pytest.fixture
def nothing_starts(monkeypatch):
    def no(*a, **k):
        raise AssertionError("something was started")

    monkeypatch.setattr(cli, "_drive", no)
    monkeypatch.setattr(sweep, "_client", no)
    monkeypatch.setattr(sweep, "run_sweep", no)


@pytest.mark.parametrize("name,sets", [("bilat-repeat-1", TINY_EVOLVE),
                                       ("hosts-parasites-mean", TINY_COEVOLVE)])
def test_the_budget_is_the_trials_a_run_plays(tmp_path, name, sets):
    kind, cfg = load_experiment(name, None, sets)
    out = tmp_path / "run"
    assert main(["run", name, "--out", str(out), *_sets(sets)]) == 0
    if kind.name == "evolve":
        played = len(read_table(out, "births")) * len(cfg.cases)
    else:
        played = len(read_table(out, "encounters"))
    assert trials(kind.name, cfg) == played


def test_dry_run_prints_the_plan_and_writes_nothing(tmp_path, capsys, nothing_starts):
    out = tmp_path / "sub" / "run"
    assert main(["run", "bilat-pool-1", "--out", str(out), "--dry-run",
                 *_sets(TINY_EVOLVE)]) == 0
    text = capsys.readouterr().out
    assert f"new      {out}" in text and "seed 1" in text
    assert "budget: 30 critter trials" in text  # 30 individuals x 1 case
    assert re.search(r"time: \d+ s to \d+ s \(calibrated on 30 trials", text), text
    assert not (tmp_path / "sub").exists()


def test_calibrate_0_skips_the_estimate_and_needs_a_check(tmp_path, capsys, nothing_starts):
    argv = ["run", "bilat-pool-1", "--out", str(tmp_path / "r"), *_sets(TINY_EVOLVE)]
    assert main([*argv, "--dry-run", "--calibrate", "0"]) == 0
    text = capsys.readouterr().out
    assert "budget: 30 critter trials" in text and "time:" not in text
    assert main([*argv, "--calibrate", "1"]) == 2
    assert "only with --dry-run" in capsys.readouterr().err
    assert main(["sweep", "no-such.toml", "--calibrate", "1"]) == 2
    assert "only with --check" in capsys.readouterr().err


def test_dry_run_refuses_what_the_run_would(tmp_path, capsys, nothing_starts):
    held = tmp_path / "held"
    (held).mkdir()
    (held / "notes.txt").write_text("mine\n")
    for argv, needle in [
            (["--set", "pool_size=oops"], "pool_size"),
            (["--set", "no_such_key=1"], "no_such_key"),
            (["--out", str(held)], "holds files that are not a run's"),
            (["--out", str(held / "notes.txt")], "is a file")]:
        assert main(["run", "bilat-pool-1", "--dry-run", *argv]) == 2, argv
        out, err = capsys.readouterr()
        assert not out and err.count("\n") == 1 and err.startswith("coevo: error: "), err
        assert needle in err, err


def _study(tmp_path: Path, grid: str) -> Path:
    f = tmp_path / "checked.toml"
    f.write_text(f'study = "checked"\nexperiments = ["{EXP / "hosts-parasites-mean.toml"}"]\n'
                 "seeds = [1, 2]\n[set]\n" + "\n".join(
                     f'"{k}" = {v}' for k, v in (kv.split("=") for kv in TINY_COEVOLVE))
                 + f"\n[grid]\n{grid}\n")
    return f


def test_sweep_check_on_a_bad_grid_value_names_file_condition_and_key(
        tmp_path, capsys, monkeypatch):
    def no_cluster(*a, **k):
        raise AssertionError("a worker was started")

    monkeypatch.setattr(sweep, "_client", no_cluster)
    study = _study(tmp_path, 'aggregate = ["mean", "nosuch"]')
    out = tmp_path / "out"
    assert main(["sweep", str(study), "--out", str(out), "--check"]) == 2
    o, err = capsys.readouterr()
    assert not o and err.count("\n") == 1, err
    assert err.startswith(f"coevo: error: {study}: grid.aggregate: condition "
                          "aggregate=nosuch "), err
    assert not out.exists()


def test_sweep_check_on_a_good_study_prints_the_plan(tmp_path, capsys, nothing_starts):
    study = _study(tmp_path, 'aggregate = ["mean", "min"]')
    out = tmp_path / "out"
    assert main(["sweep", str(study), "--out", str(out), "--check", "--workers", "2"]) == 0
    text = capsys.readouterr().out
    _, cfg = load_experiment(EXP / "hosts-parasites-mean.toml", 1, TINY_COEVOLVE)
    each = trials("coevolve", cfg)
    assert text.startswith("checked: 2 condition(s) x 2 seed(s) = 4 coevolve run(s), "
                           "4 to run")
    for agg in ("mean", "min"):
        for seed in (1, 2):
            assert (f"new      {out / f'aggregate={agg}' / f'seed-{seed}'}  (condition "
                    f"aggregate={agg}, seed {seed}, {each:_} trials)") in text
    assert f"budget: {4 * each:_} critter trials" in text
    assert "on 2 workers about" in text
    assert not out.exists()


def test_config_show_is_the_config_a_run_writes(tmp_path, capsys):
    sets = ["critters.pool_size=12", "epochs=3"]
    assert main(["config", "show", "hosts-parasites-mean", *_sets(sets)]) == 0
    shown = capsys.readouterr().out
    kind, cfg = load_experiment("hosts-parasites-mean", None, sets)
    data = tomllib.loads(shown)
    assert data["critters"]["pool_size"] == 12 and data["epochs"] == 3
    assert kind.load(data, "shown") == cfg
    out = tmp_path / "run"
    assert main(["run", "bilat-pool-1", "--out", str(out), *_sets(TINY_EVOLVE)]) == 0
    capsys.readouterr()
    assert main(["config", "show", str(out)]) == 0
    assert capsys.readouterr().out == (out / "config.toml").read_text()


def test_config_diff_lists_the_differing_keys(tmp_path, capsys):
    assert main(["config", "diff", "hosts-parasites-mean", "hosts-parasites-min"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[:2] == ["--- hosts-parasites-mean", "+++ hosts-parasites-min"]
    assert 'aggregate: "mean" -> "min"' in lines
    assert {ln.split(":")[0] for ln in lines[2:]} == {"aggregate", "description", "experiment"}
    assert main(["config", "diff", "bilat-pool-1", "bilat-pool-1"]) == 0
    assert "the same resolved configuration" in capsys.readouterr().out
    assert main(["config", "diff", "bilat-pool-1", "hosts-parasites-mean"]) == 0
    out = capsys.readouterr().out
    assert 'kind: "evolve" -> "coevolve"' in out and "individuals: 40000 -> (absent)" in out


@pytest.mark.parametrize("argv,needle", [
    (["config", "show", "no-such-experiment"], "no-such-experiment"),
    (["config", "show", "bilat-pool-1", "--set", "pool_size=oops"], "pool_size"),
    (["config", "diff", "bilat-pool-1", "no-such-experiment"], "no-such-experiment"),
    (["config", "diff", "bilat-pool-1"], "the following arguments are required"),
    (["config", "nosuch"], "invalid choice"),
])
def test_config_bad_input_is_one_line(argv, needle, capsys):
    try:
        rc = main(argv)
    except SystemExit as e:  # argparse's usage errors
        rc = e.code
    assert rc == 2
    out, err = capsys.readouterr()
    assert not out and err.count("\n") == 1 and needle in err, err
