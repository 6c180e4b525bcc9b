"""Every failure a user or the machine can cause ends in one line ``coevo: error: ...``,
exit status 2, no traceback (issue 8's table, row by row), and the command line's own
texts: --version, --help, experiments, the last line of a run, Ctrl-C."""

from __future__ import annotations

import errno
import os
import re
from pathlib import Path

import pandas as pd
import pytest

import coevo.runs.io as io
from coevo.cli import main
from coevo.runs.experiments import shipped
from coevo.runs.folder import RunFolder

ROOT = Path(__file__).resolve().parents[1]
EXP = ROOT / "coevo" / "experiments"
QUICK = ["--set", "pool_size=30", "--set", "individuals=90", "--set", "summary_every=30",
         "--set", "batch_size=4"]
COQUICK = ["--set", "critters.pool_size=20", "--set", "layouts.pool_size=6", "--set",
           "epochs=1", "--set", "critters.batch_size=8", "--set", "layouts.batch_size=3"]


def refused(capsys, argv, *needles) -> str:
    """Run ``coevo argv``: exit status 2, one line ``coevo: error: ...`` holding every
    needle, no traceback (the progress bar aside, if the run had started)."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = [x for x in err.splitlines() if x.strip() and "|" not in x]
    assert "Traceback" not in err
    assert len(lines) == 1 and lines[0].startswith("coevo: error: "), err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


def quick_run(out: Path, *extra: str, name: str = "bilat-pool-1") -> list[str]:
    return ["run", name, "--out", str(out), *QUICK, *extra]


# -- row 1: --out /proc/foo, a read-only folder, a full disk, --out naming a file ---------

def test_out_that_cannot_be_created(tmp_path, capsys):
    refused(capsys, quick_run(Path("/proc/foo")), "/proc/foo", "no such file or folder",
            "--out")


def test_out_naming_a_file(tmp_path, capsys):
    f = tmp_path / "a-file"
    f.write_text("mine\n")
    refused(capsys, quick_run(f), str(f), "is a file, not a folder")
    assert f.read_text() == "mine\n"


def test_out_under_a_file(tmp_path, capsys):
    f = tmp_path / "a-file"
    f.write_text("mine\n")
    refused(capsys, quick_run(f / "sub"), "a file stands where a folder is needed")


def test_read_only_output(tmp_path, capsys, monkeypatch):
    # root ignores permission bits, so the read-only file system is simulated where the
    # kernel would report it: creating the folder
    def mkdir(self, *a, **k):
        raise OSError(errno.EROFS, os.strerror(errno.EROFS), str(self))

    monkeypatch.setattr(Path, "mkdir", mkdir)
    out = tmp_path / "ro" / "run"
    refused(capsys, quick_run(out), str(out), "read-only file system",
            "choose a writable place with --out")


def test_permission_denied_output(tmp_path, capsys, monkeypatch):
    real = os.replace

    def replace(src, dst, *a, **k):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(dst))

    monkeypatch.setattr(io.os, "replace", replace)
    refused(capsys, quick_run(tmp_path / "run"), "permission denied", "config.toml")
    monkeypatch.setattr(io.os, "replace", real)
    assert not list((tmp_path / "run").rglob("*.tmp"))


def test_full_disk_mid_run_then_resume_gives_the_tables_of_a_run_left_alone(
        tmp_path, capsys, monkeypatch):
    reference = tmp_path / "reference"
    assert main(quick_run(reference)) == 0
    real, calls = os.fsync, []

    def fsync(fd):  # the 7th file written (inside the second flush) finds the disk full
        calls.append(fd)
        if len(calls) == 7:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(fd)

    monkeypatch.setattr(io.os, "fsync", fsync)
    out = tmp_path / "full"
    capsys.readouterr()
    line = refused(capsys, quick_run(out), "disk full", f"coevo resume {out}")
    assert str(out) in line
    monkeypatch.setattr(io.os, "fsync", real)
    assert not list(out.rglob("*.tmp"))
    assert main(["resume", str(out)]) == 0
    for t in ("births.parquet", "summary.parquet"):
        pd.testing.assert_frame_equal(pd.read_parquet(reference / t), pd.read_parquet(out / t))


# -- row 3: an absurd pool size; a run too large for the machine -------------------------

def test_absurd_pool_size_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "big"
    refused(capsys, ["run", "hosts-parasites-mean", "--out", str(out), "--set",
                     "critters.pool_size=1000000000000"],
            "critters", "pool_size is 1000000000000, above its maximum 100_000")
    assert not out.exists()


def test_run_larger_than_the_memory_is_refused_with_the_estimate(tmp_path, capsys,
                                                                 monkeypatch):
    import coevo.runs.memory as memory

    monkeypatch.setattr(memory, "available_bytes", lambda: 400 * 2**20)
    out = tmp_path / "big"
    line = refused(capsys, ["run", "hosts-parasites-mean", "--out", str(out), "--set",
                            "critters.pool_size=100000", "--set", "encounters=50"],
                   "needs an estimated", "more than the 400.0 MB available",
                   "critters.pool_size")
    assert re.search(r"estimated \d+\.\d GB", line), line
    assert not out.exists()  # no stub folder


def test_resume_of_a_folder_too_large_is_refused(tmp_path, capsys, monkeypatch):
    import coevo.runs.memory as memory

    out = tmp_path / "run"
    assert main(quick_run(out)) == 0
    capsys.readouterr()
    monkeypatch.setattr(memory, "available_bytes", lambda: 1000)
    refused(capsys, ["resume", str(out)], "needs an estimated", "1000 B available")


def test_resume_of_a_folder_whose_config_is_past_the_bounds(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "config.toml").write_text((EXP / "hosts-parasites-mean.toml").read_text()
                                     .replace("pool_size = 1000", "pool_size = 1000000000000"))
    refused(capsys, ["resume", str(out)], "config.toml: critters", "above its maximum")


def test_memory_estimates_of_the_shipped_experiments_are_modest():
    from coevo.runs.kinds import load_experiment

    for name in shipped():
        kind, cfg = load_experiment(name)
        estimate, _ = kind.memory(cfg)
        assert 300 * 2**20 < estimate < 2 * 2**30, (name, estimate)


# -- row 4: replay of a program with a coevolution experiment ----------------------------

def test_replay_program_with_a_coevolution_config(tmp_path, capsys):
    p = tmp_path / "prog.lisp"
    p.write_text(";; a circler\n(turn 0.05)\n")
    refused(capsys, ["replay", str(p), "--config", "hosts-parasites-mean"],
            "no fixed fitness cases", "coevo replay RUN_DIR --program")
    assert main(["replay", str(p), "--config", "bilat-pool-1"]) == 0
    # a circler dies on the calibrated course: 5 steps of 300, both penalties 0.5
    assert "mean fitness over 1 case(s): 0.00416666" in capsys.readouterr().out


# -- row 5: negative seeds -----------------------------------------------------------------

@pytest.mark.parametrize("argv", [["--seed", "-1"], ["--set", "seed=-3"]])
def test_negative_seed_is_refused(tmp_path, capsys, argv):
    refused(capsys, ["run", "bilat-pool-1", "--out", str(tmp_path / "o"), *argv],
            "seed must be at least 0")
    refused(capsys, ["run", "hosts-parasites-min", "--out", str(tmp_path / "o"), *argv],
            "seed must be at least 0")
    assert not (tmp_path / "o").exists()


# -- rows 9 and 10: an empty TOML file, a non-UTF-8 one ------------------------------------

def test_empty_configuration_is_refused(tmp_path, capsys):
    p = tmp_path / "empty.toml"
    p.write_text("")
    refused(capsys, ["run", str(p), "--out", str(tmp_path / "o")], "empty.toml: names no "
            "experiment", 'experiment = "')
    p.write_text("# only a comment\npool_size = 30\n")
    refused(capsys, ["run", str(p), "--out", str(tmp_path / "o")], "names no experiment")
    assert not (tmp_path / "o").exists()


def test_non_utf8_configuration(tmp_path, capsys):
    p = tmp_path / "latin1.toml"
    p.write_bytes('experiment = "café"\n'.encode("latin-1"))
    refused(capsys, ["run", str(p)], "latin1.toml: not UTF-8 text (byte 17)")


@pytest.mark.parametrize(("name", "match"), [
    ("../up", "cannot name a run folder"), ("", "cannot name a run folder"),
    (".hidden", "cannot name a run folder")])
def test_experiment_names_must_name_a_folder(tmp_path, capsys, name, match):
    p = tmp_path / "e.toml"
    p.write_text(f'experiment = "{name}"\n')
    refused(capsys, ["run", str(p)], match)


# -- row 11: a run killed before its first checkpoint leaves temporary files -------------

@pytest.mark.parametrize("how", ["resume", "force", "run-again"])
def test_stale_temporary_files_are_removed_when_a_run_starts_or_resumes(tmp_path, how):
    out = tmp_path / "run"
    assert main(quick_run(out)) == 0
    if how == "run-again":  # killed while writing config.toml: not a run folder yet
        for p in list(out.iterdir()):
            if p.is_file():
                p.unlink()
    stale = [out / ".config.toml.k1lled.tmp", out / "checkpoint" / ".state.json.x9.tmp",
             out / ".births.parquet.abc.tmp"]
    for p in stale:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(b"half")
    argv = {"resume": ["resume", str(out)], "force": quick_run(out, "--force"),
            "run-again": quick_run(out)}[how]
    assert main(argv) == 0
    assert not list(out.rglob("*.tmp"))


# -- row 12: Ctrl-C names the real folder --------------------------------------------------

def test_ctrl_c_names_the_default_run_folder(tmp_path, capsys, monkeypatch):
    from coevo.runs.single import EvolveRun

    real = EvolveRun._flush

    def flush_then_interrupt(self):
        real(self)
        raise KeyboardInterrupt

    monkeypatch.setattr(EvolveRun, "_flush", flush_then_interrupt)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "bilat-pool-1", *QUICK]) == 130
    err = capsys.readouterr().err
    assert "RUN_DIR" not in err
    assert "coevo resume results/bilat-pool-1-seed1 continues" in err.replace("`", "")
    monkeypatch.setattr(EvolveRun, "_flush", real)
    assert main(["resume", "results/bilat-pool-1-seed1"]) == 0  # and the lock is released


def test_ctrl_c_before_anything_is_saved(tmp_path, capsys, monkeypatch):
    import coevo.runs.kinds as kinds

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(kinds, "new_run", interrupted)
    assert main(quick_run(tmp_path / "o")) == 130
    assert "interrupted before anything was saved" in capsys.readouterr().err


# -- row 14: files follow the umask ----------------------------------------------------------

@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_written_files_follow_the_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        out = tmp_path / "run"
        assert main(quick_run(out)) == 0
    finally:
        os.umask(old)
    files = [p for p in out.rglob("*") if p.is_file() and p.name not in (".lock", ".lock.pid")]
    assert len(files) >= 5
    for p in files:
        assert p.stat().st_mode & 0o777 == 0o666 & ~umask, p


# -- row 15: the shipped experiments, by name, from anywhere ---------------------------------

def test_shipped_experiments_are_package_data():
    from importlib import resources

    names = {"bilat-pool-1", "bilat-repeat-1", "bilat-repeat-min", "hosts-parasites-mean",
             "hosts-parasites-min", "bilat-noise-low", "bilat-noise-high",
             "bilat-repeat-noise-low", "bilat-repeat-noise-high", "hosts-parasites-moving",
             "gen-fixed", "gen-fixed-many", "gen-randomised", "gen-coevolution",
             "gen-curriculum-band", "gen-curriculum-replay", "gen-novelty", "gen-map-elites",
             "hosts-parasites-novelty", "hosts-parasites-map-elites",
             "gen-coevolution-novelty", "gen-coevolution-map-elites"}
    assert set(shipped()) == names
    folder = resources.files("coevo") / "experiments"
    assert {p.name for p in folder.iterdir() if p.name.endswith(".toml")} == \
        {f"{n}.toml" for n in names}
    # the build ships them: the package-data globs cover every file
    import tomllib

    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert "experiments/*.toml" in data["tool"]["setuptools"]["package-data"]["coevo"]
    # one source of truth: no second copy at the top level
    assert not list((ROOT / "experiments").glob("*.toml"))


def test_run_a_shipped_experiment_by_name_from_another_folder(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "hosts-parasites-mean", *COQUICK]) == 0
    out = capsys.readouterr().out
    assert RunFolder(tmp_path / "results" / "hosts-parasites-mean-seed1").is_complete()
    assert out.splitlines()[-1] == "plot it: coevo plot results/hosts-parasites-mean-seed1"


def test_a_path_wins_over_a_shipped_name(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("bilat-pool-1").write_text('experiment = "mine"\npool_size = 30\nindividuals = 60\n'
                                    "summary_every = 30\n")
    assert main(["run", "bilat-pool-1"]) == 0
    assert (tmp_path / "results" / "mine-seed1" / "run.json").exists()


def test_a_missing_path_names_the_shipped_experiment(tmp_path, capsys):
    refused(capsys, ["run", str(tmp_path / "bilat-pool-1.toml")],
            "no such configuration file, nor a shipped experiment",
            "`coevo run bilat-pool-1`")


def test_experiments_lists_names_and_descriptions(capsys):
    assert main(["experiments"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [x.split()[0] for x in lines] == list(shipped())
    assert any("mean over encounters" in x for x in lines if x.startswith("hosts-parasites-mean"))


# -- --version, --help, the last line of a run ------------------------------------------

def test_version(capsys):
    import coevo

    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0
    assert capsys.readouterr().out.strip() == f"coevo {coevo.__version__}"


@pytest.mark.parametrize("argv", [[], ["run"], ["resume"], ["plot"], ["replay"],
                                  ["experiments"]])
def test_help_is_written_for_users(capsys, argv):
    with pytest.raises(SystemExit):
        main([*argv, "--help"])
    text = capsys.readouterr().out
    assert "Only this module prints" not in text and "registry" not in text
    assert len(text.splitlines()) >= 5
    if argv:
        desc = text.split("\n\n")[1]  # the description, after the usage
        assert desc[0].isupper() and desc.rstrip().endswith("."), desc


def test_usage_errors_are_one_line(capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", "bilat-pool-1", "--seed", "one"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("coevo: error: argument --seed: invalid int value: 'one'")
    assert len(err.strip().splitlines()) == 1


def test_last_line_of_a_run_says_how_to_plot_it(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(quick_run(out)) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-2:] == [f"run folder: {out}", f"plot it: coevo plot {out}"]


# -- other faults of the same kind -----------------------------------------------------

def test_resume_of_something_that_is_not_a_run(tmp_path, capsys):
    refused(capsys, ["resume", str(tmp_path / "nowhere")], "no such run folder")
    refused(capsys, ["resume", str(tmp_path)], "not a run folder (no config.toml)")
    assert not (tmp_path / ".lock").exists()  # not locked, so not touched
    f = tmp_path / "f.txt"
    f.write_text("x")
    refused(capsys, ["resume", str(f)], "not a run folder")


def test_damaged_checkpoint_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(quick_run(out, "--set", "individuals=60")) == 0
    (out / "run.json").unlink()
    (out / "checkpoint" / "state.json").write_text("{not json")
    refused(capsys, ["resume", str(out)], "state.json: damaged", "--force")


def test_plot_and_replay_of_a_folder_that_is_not_a_run(tmp_path, capsys):
    refused(capsys, ["plot", str(tmp_path)], "not a run folder")
    refused(capsys, ["replay", str(tmp_path)], "not a run folder")


def test_programming_errors_still_have_tracebacks(monkeypatch, tmp_path):
    import coevo.runs.kinds as kinds

    def bug(*a, **k):
        raise TypeError("a bug")

    monkeypatch.setattr(kinds, "new_run", bug)
    with pytest.raises(TypeError, match="a bug"):
        main(quick_run(tmp_path / "o"))
