"""Configuration errors, the CLI end to end, reproducibility, replay, resume."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
from helpers import checkpoint_value, run_and_kill

from coevo.cli import main
from coevo.runs.config import ConfigError, apply_overrides, dump_toml, read_toml
from coevo.runs.folder import RunFolder
from coevo.runs.replay import read_program, replay
from coevo.runs.single import EvolveConfig, load_evolve_config, load_run
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments"
QUICK = ["--set", "pool_size=30", "--set", "individuals=150", "--set", "summary_every=50",
         "--set", "batch_size=4"]


def run_cli(tmp_path: Path, name: str, *extra: str, config="bilat-repeat-1.toml") -> Path:
    out = tmp_path / name
    assert main(["run", str(EXP / config), "--out", str(out), *QUICK, *extra]) == 0
    return out


@pytest.mark.parametrize("name", ["bilat-pool-1", "bilat-repeat-1", "bilat-repeat-min"])
def test_shipped_experiments_load(name):
    cfg, cases = load_evolve_config(read_toml(EXP / f"{name}.toml"), name)
    assert cfg.experiment == name and cfg.pool_size == 1000 and cfg.individuals == 40000
    assert len(cases) == (1 if name == "bilat-pool-1" else 3)
    assert cfg.aggregate == ("min" if name.endswith("min") else "mean")
    assert cfg.variation.mutation_rate == 0.0 and cfg.generator.max_size == 50


def write(tmp_path, text: str) -> Path:
    p = tmp_path / "exp.toml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(("text", "sets", "match"), [
    ("pool_sise = 10\n", [], r"exp.toml: pool_sise: unknown key"),
    ("pool_size = 'ten'\n", [], r"exp.toml: pool_size: expected an integer"),
    ("pool_size = 10.5\n", [], r"exp.toml: pool_size: expected an integer"),
    ("aggregate = 'avg'\n", [], r"exp.toml: aggregate: unknown aggregate 'avg'; known: max"),
    ("[generator]\nmax_sise = 3\n", [], r"exp.toml: generator.max_sise: unknown key"),
    ("[variation]\nmutation_rate = 2.0\n", [], r"exp.toml: variation: mutation_rate must be"),
    ("[[cases]]\ncourse = 'nowhere'\nstart = [1, 2, 0]\n", [],
     r"exp.toml: cases\[0\].course: unknown course 'nowhere'"),
    ("[[cases]]\ncourse = 'bilateral'\nstart = [1, 2]\n", [],
     r"exp.toml: cases\[0\].start: expected 3 values"),
    ("pool_size = 10\n", ["individuals=abc"], r"exp.toml: individuals: expected an integer"),
    ("pool_size = 10\n", ["nonsense=1"], r"exp.toml: nonsense: unknown key"),
    ("pool_size = [\n", [], r"exp.toml: not valid TOML"),
    ("kind = 'dance'\n", [], r"exp.toml: kind: unknown experiment kind 'dance'"),
])
def test_configuration_errors_name_file_and_key(tmp_path, capsys, text, sets, match):
    path = write(tmp_path, text)
    argv = ["run", str(path), "--out", str(tmp_path / "out")]
    for s in sets:
        argv += ["--set", s]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert pytest.importorskip("re").search(match, err), err
    assert not (tmp_path / "out").exists()  # stopped before any work


def test_missing_configuration_file(tmp_path, capsys):
    assert main(["run", str(tmp_path / "nope.toml")]) == 2
    assert "nope.toml: no such configuration file" in capsys.readouterr().err


def test_overrides_and_resolved_config_round_trip(tmp_path):
    data = apply_overrides(read_toml(EXP / "bilat-pool-1.toml"),
                           ["pool_size=100", "variation.max_size=80", "aggregate=min"])
    cfg, _ = load_evolve_config(data, "x")
    assert (cfg.pool_size, cfg.variation.max_size, cfg.aggregate) == (100, 80, "min")
    p = tmp_path / "resolved.toml"
    from coevo.runs.config import to_dict
    p.write_text(dump_toml(to_dict(cfg)))
    again, _ = load_evolve_config(read_toml(p), str(p))
    assert again == cfg
    with pytest.raises(ConfigError, match="expected key=value"):
        apply_overrides({}, ["pool_size"])


def test_small_run_end_to_end(tmp_path, capsys):
    out = run_cli(tmp_path, "a")
    for name in ("config.toml", "births.parquet", "summary.parquet", "best.txt", "run.json"):
        assert (out / name).exists(), name
    births = pd.read_parquet(out / "births.parquet")
    assert len(births) == 150 and births["id"].tolist() == list(range(150))
    assert {"parent_a", "parent_b", "birth", "size", "program", "case0_score",
            "case2_score", "fitness", "inserted"} <= set(births.columns)
    assert (births.loc[:29, "parent_a"] == -1).all() and (births.loc[30:, "parent_a"] >= 0).all()
    summary = pd.read_parquet(out / "summary.parquet")
    assert summary["individuals"].tolist() == [50, 100, 150]
    assert (summary["best_fitness"] >= summary["mean_fitness"]).all()
    # the resolved configuration holds the overrides
    cfg, cases = load_run(out)
    assert cfg.pool_size == 30 and cfg.individuals == 150 and len(cases) == 3
    # the logged best fitness is what replay recomputes
    prog = read_program(out / "best.txt")
    _, value = replay(prog, cases, cfg.step_limit, cfg.aggregate)
    assert value == summary["best_fitness"].iloc[-1]
    row = births[births["program"] == str(prog)]
    assert row["fitness"].iloc[0] == value
    capsys.readouterr()
    assert main(["replay", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"{value:.10g}" in text and "cause" in text and text.count("bilateral") == 3


def test_same_seed_same_births_other_seed_differs(tmp_path):
    a = pd.read_parquet(run_cli(tmp_path, "a") / "births.parquet")
    b = pd.read_parquet(run_cli(tmp_path, "b") / "births.parquet")
    c = pd.read_parquet(run_cli(tmp_path, "c", "--seed", "2") / "births.parquet")
    pd.testing.assert_frame_equal(a, b)
    assert not a["program"].equals(c["program"])


def test_existing_run_folder_is_not_overwritten(tmp_path, capsys):
    run_cli(tmp_path, "a")
    out = tmp_path / "a"
    before = {p.relative_to(out): (p.read_bytes(), p.stat().st_mtime_ns)
              for p in out.rglob("*") if p.is_file()}
    capsys.readouterr()
    # another seed and other settings: a run that would write different tables
    assert main(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(out), *QUICK,
                 "--seed", "2", "--set", "individuals=120"]) == 2
    err = capsys.readouterr().err
    assert err == (f"coevo: error: {out} already holds a run; use `coevo resume {out}`, "
                   "another --out, or --force\n")
    after = {p.relative_to(out): (p.read_bytes(), p.stat().st_mtime_ns)
             for p in out.rglob("*") if p.is_file() and not p.name.startswith(".lock")}
    assert after == {k: v for k, v in before.items() if not k.name.startswith(".lock")}


def interrupted(full: Path, out: Path) -> Path:
    """A second run of ``full``'s configuration, stopped by hand after a few batches (past
    the first checkpoint at 50, not at the end)."""
    from coevo.runs.single import EvolveRun
    cfg, cases = load_run(full)
    run = EvolveRun(cfg, RunFolder(out), cases)
    run.start()
    run.run(stop_after=12)
    return out


def test_resume_after_interruption_gives_the_same_tables(tmp_path):
    full = run_cli(tmp_path, "full")
    part = interrupted(full, tmp_path / "part")
    assert not (part / "run.json").exists()
    assert main(["resume", str(part)]) == 0
    for table in ("births.parquet", "summary.parquet"):
        pd.testing.assert_frame_equal(pd.read_parquet(full / table),
                                      pd.read_parquet(part / table))
    assert (full / "best.txt").read_text() == (part / "best.txt").read_text()


def test_births_are_written_a_part_per_summary(tmp_path):
    out = run_cli(tmp_path, "parts")
    cfg, _ = load_run(out)
    parts = sorted((out / "births.parquet").glob("part-*.parquet"))
    summary = pd.read_parquet(out / "summary.parquet")
    assert len(parts) == len(summary)  # a flush writes its own rows, never the earlier ones
    ends = [0, *summary["individuals"].tolist()]
    for k, f in enumerate(parts):
        ids = pd.read_parquet(f)["id"]
        assert ids.min() == ends[k] and ids.max() == ends[k + 1] - 1
    assert len(read_table(out, "births")) == cfg.individuals


def test_resume_of_a_folder_with_births_in_one_file(tmp_path):
    """Folders written before the births table came in parts resume to the same tables."""
    import json

    full = run_cli(tmp_path, "full")
    old = interrupted(full, tmp_path / "old")
    births = read_table(old, "births")
    for f in (old / "births.parquet").iterdir():
        f.unlink()
    (old / "births.parquet").rmdir()
    births.to_parquet(old / "births.parquet", index=False)  # the one-file layout
    ck = RunFolder(old).checkpoint
    state = json.loads(ck.read_text())
    del state["births_parts"]
    ck.write_text(json.dumps(state))
    assert main(["resume", str(old)]) == 0
    pd.testing.assert_frame_equal(read_table(full, "births"), read_table(old, "births"))
    assert (old / "births.parquet").is_dir()


def test_resume_after_a_kill_during_the_layout_conversion(tmp_path):
    """A kill after the one-file table was moved aside (``births.parquet.old``), before or
    after its part 0 was written: the next resume converts it again, to the same tables."""
    import json

    full = run_cli(tmp_path, "full")
    for case in ("before part 0", "after part 0"):
        out = interrupted(full, tmp_path / case.replace(" ", "-"))
        rows = read_table(out, "births")
        for f in (out / "births.parquet").iterdir():
            f.unlink()
        rows.to_parquet(out / "births.parquet.old", index=False)
        if case == "before part 0":
            (out / "births.parquet").rmdir()
        else:
            rows.head(3).to_parquet(out / "births.parquet" / "part-00000.parquet")
        ck = RunFolder(out).checkpoint
        state = json.loads(ck.read_text())
        del state["births_parts"]
        ck.write_text(json.dumps(state))
        assert main(["resume", str(out)]) == 0, case
        pd.testing.assert_frame_equal(read_table(full, "births"), read_table(out, "births"))
        assert not (out / "births.parquet.old").exists()


def test_replay_program_file(tmp_path, capsys):
    p = tmp_path / "prog.lisp"
    p.write_text("(turn (look-for-obstacle 0.1))\n")
    assert main(["replay", str(p)]) == 0
    assert "look-for-obstacle" in capsys.readouterr().out
    p.write_text("(turn (look-for-obstacle 0.1)\n")
    assert main(["replay", str(p)]) == 2
    assert "prog.lisp" in capsys.readouterr().err


def test_default_config_is_the_paper():
    cfg = EvolveConfig()
    assert (cfg.pool_size, cfg.tournament_size, cfg.variation.p_internal,
            cfg.variation.mutation_rate, cfg.generator.max_size) == (1000, 7, 0.9, 0.0, 50)


@pytest.mark.slow
def test_sigkill_then_resume_gives_the_same_tables(tmp_path):
    sets = [*QUICK, "--set", "individuals=600", "--set", "summary_every=100"]
    reference = tmp_path / "reference"
    assert main(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(reference), *sets]) == 0
    for i, (after, delay) in enumerate(((-2, 0.0), (100, 0.007), (300, 0.0))):
        out = tmp_path / f"killed{i}"
        run_and_kill(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(out), *sets], out,
                     lambda out=out, after=after: checkpoint_value(out, "gp", "born") >= after,
                     delay)
        assert main(["resume", str(out)]) == 0
        for table in ("births.parquet", "summary.parquet"):
            pd.testing.assert_frame_equal(pd.read_parquet(reference / table),
                                          pd.read_parquet(out / table))
        assert (reference / "best.txt").read_text() == (out / "best.txt").read_text()


def test_noise_keys_load_and_are_checked(tmp_path, capsys):
    cfg, _ = load_evolve_config(read_toml(EXP / "bilat-noise-high.toml"), "x")
    assert (cfg.noise.sensor, cfg.noise.motor) == (0.1, 0.01)
    assert load_evolve_config(read_toml(EXP / "bilat-pool-1.toml"), "x")[0].noise.on is False
    with pytest.raises(ConfigError, match=r"noise: noise.sensor must be a finite"):
        load_evolve_config(apply_overrides(read_toml(EXP / "bilat-pool-1.toml"),
                                           ["noise.sensor=-1"]), "x.toml")


def test_noisy_run_is_reproducible_and_differs_from_noiseless(tmp_path):
    noisy = ["--set", "noise.sensor=0.1", "--set", "noise.motor=0.01"]
    a = pd.read_parquet(run_cli(tmp_path, "a", *noisy) / "births.parquet")
    b = pd.read_parquet(run_cli(tmp_path, "b", *noisy) / "births.parquet")
    c = pd.read_parquet(run_cli(tmp_path, "c") / "births.parquet")
    pd.testing.assert_frame_equal(a, b)
    assert list(a["program"][:30]) == list(c["program"][:30])  # the same initial pool
    assert not a["fitness"].equals(c["fitness"])
