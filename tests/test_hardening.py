"""Issue 28, the first table: what a new user met on a fresh clone, row by row (the sweep's
rows 2 and 3 are in ``tests/studies/test_sweep.py``), and the command-line survivors of the
mutation audit (``animate --start``'s bound, ``evaluate``'s default columns)."""

from __future__ import annotations

import logging
import warnings
from pathlib import Path

import pandas as pd
import pytest

from coevo.cli import main

QUICK = ["--set", "pool_size=30", "--set", "individuals=60", "--set", "summary_every=30",
         "--set", "batch_size=4"]
COQUICK = ["--set", "critters.pool_size=20", "--set", "layouts.pool_size=6", "--set",
           "epochs=1", "--set", "critters.batch_size=8", "--set", "layouts.batch_size=3"]
PROGRAM = "(turn 0.05)"


def refused(capsys, argv, *needles) -> str:
    """Exit status 2 and one line ``coevo: error: ...`` holding every needle."""
    try:
        rc = main(argv)
    except SystemExit as e:  # argparse's own refusals
        rc = e.code
    assert rc == 2
    err = capsys.readouterr().err
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1 and lines[0].startswith("coevo: error: "), err
    for n in needles:
        assert n in lines[0], (n, lines[0])
    return lines[0]


@pytest.fixture(scope="module")
def coevo_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("co") / "run"
    assert main(["run", "hosts-parasites-mean", "--out", str(out), *COQUICK]) == 0
    return out


# -- row 1: evaluate --aggregate bogus ------------------------------------------------------

def test_unknown_aggregate_is_one_line_naming_the_known(capsys):
    refused(capsys, ["evaluate", PROGRAM, "--aggregate", "bogus"], "--aggregate",
            "'bogus'", "mean", "median", "min")


def test_evaluate_prints_mean_and_min_by_default_and_the_aggregates_asked(capsys):
    """Mutant cli.py:158 (the default loses ``min``): the columns printed by default."""
    assert main(["evaluate", PROGRAM]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert [c.strip() for c in head.strip("|").split("|")] == [
        "program", "course", "mean", "min", "survived", "trials"]
    assert main(["evaluate", PROGRAM, "--aggregate", "median"]) == 0
    head = capsys.readouterr().out.splitlines()[0]
    assert [c.strip() for c in head.strip("|").split("|")] == [
        "program", "course", "median", "survived", "trials"]


# -- rows 5 and 6, and mutant cli.py:184: animate ------------------------------------------

def test_animate_every_below_one_is_refused_and_nothing_written(tmp_path, capsys):
    for every in ("0", "-3"):
        refused(capsys, ["animate", PROGRAM, "--every", every, "--out",
                         str(tmp_path / "a.gif")], f"--every {every}")
    assert not list(tmp_path.iterdir())


def test_animate_start_bounds(tmp_path, capsys):
    """Bilateral has starts 0..3: 4 (the count, the mutant's ``<=``) and -1 are refused,
    3 (the last) is drawn."""
    for k in ("4", "-1"):
        refused(capsys, ["animate", PROGRAM, "--start", k, "--out", str(tmp_path / "a.gif")],
                f"--start {k}", "starts 0..3")
    assert not list(tmp_path.iterdir())
    assert main(["animate", PROGRAM, "--start", "3", "--every", "1000", "--out",
                 str(tmp_path / "a.gif")]) == 0
    assert (tmp_path / "a.gif").stat().st_size > 0


def test_animate_a_coevolution_run_on_its_own_champion_layout(coevo_run, capsys):
    champion = sorted((coevo_run / "champions").glob("layout-epoch*.json"))[-1]
    assert main(["animate", str(coevo_run), "--every", "1000"]) == 0
    out = Path(capsys.readouterr().out.strip())
    import json

    name = "-".join(json.loads(champion.read_text())["name"].split())
    assert out == coevo_run / "analysis" / f"{name}-start0.gif" and out.is_file()
    assert "layout" in name and "bilateral" not in name
    assert main(["animate", str(coevo_run), "--every", "1000", "--course", "open-40"]) == 0
    assert Path(capsys.readouterr().out.strip()) == coevo_run / "analysis" / "open-40-start0.gif"


def test_animate_course_of_the_run_is_the_layout_it_names(coevo_run):
    from coevo.analysis.animate import run_course
    from coevo.world.course import course

    champion = sorted((coevo_run / "champions").glob("layout-epoch*.json"))[-1]
    c, expected = run_course(coevo_run), course(champion)
    assert c.name == expected.name
    assert (c.segments == expected.segments).all() and (c.starts == expected.starts).all()


# -- row 7: compare with one run per condition ---------------------------------------------

def test_compare_one_run_per_condition_writes_no_tests_and_says_why(tmp_path, capsys, caplog,
                                                                    monkeypatch):
    import coevo.analysis.compare as compare

    monkeypatch.setattr(compare, "save_figure", lambda fig, path: [])  # tables are the point
    runs = []
    for agg in ("mean", "min"):
        out = tmp_path / agg
        assert main(["run", "bilat-pool-1", "--out", str(out), *QUICK, "--set",
                     f"aggregate={agg!r}".replace("'", '"')]) == 0
        runs.append(str(out))
    capsys.readouterr()
    with caplog.at_level(logging.WARNING, logger="coevo"):
        assert main(["compare", *runs, "--out", str(tmp_path / "cmp")]) == 0
    written = capsys.readouterr().out
    assert "_tests" not in written and not list((tmp_path / "cmp").glob("*_tests*"))
    said = [r.getMessage() for r in caplog.records if r.levelno >= logging.WARNING]
    assert len(said) == 1 and "1/1 run(s) only" in said[0] and "at least 2 runs" in said[0]
    summary = pd.read_csv(tmp_path / "cmp" / "best_fitness_summary.csv")
    assert (summary["n"] == 1).all() and summary["median"].notna().all()
    assert summary[["iqr", "ci_low", "ci_high"]].isna().all().all()


# -- row 8: run --out into a folder of other files -----------------------------------------

@pytest.mark.parametrize("force", [False, True])
def test_run_into_a_folder_of_other_files_is_refused(tmp_path, capsys, force):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me\n")
    refused(capsys, ["run", "bilat-pool-1", "--out", str(out), *QUICK,
                     *(["--force"] if force else [])], str(out), "notes.txt",
            "empty or new folder")
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]


def test_run_into_an_empty_folder_or_again_with_force(tmp_path, capsys):
    out = tmp_path / "empty"
    out.mkdir()
    assert main(["run", "bilat-pool-1", "--out", str(out), *QUICK]) == 0
    capsys.readouterr()
    refused(capsys, ["run", "bilat-pool-1", "--out", str(out), *QUICK], "already holds a run")
    assert main(["run", "bilat-pool-1", "--out", str(out), *QUICK, "--force"]) == 0


# -- row 9: -h of analyze, evaluate, compare, animate --------------------------------------

@pytest.mark.parametrize(("command", "reads", "writes"), [
    ("analyze", "Reads DIR", "writes"), ("evaluate", "TARGET is", "written"),
    ("compare", "Reads the run folders", "writes to"),
    ("animate", "TARGET is", "Writes one"), ("run", "CONFIG is", "run folder"),
    ("sweep", "Reads the study file", "writes the study folder")])
def test_help_says_what_it_reads_writes_and_an_example(capsys, command, reads, writes):
    with pytest.raises(SystemExit) as e:
        main([command, "-h"])
    assert e.value.code == 0
    text = capsys.readouterr().out
    assert reads in text and writes in text, text
    if command != "run":
        assert "example" in text and f"coevo {command} " in text.split("example")[-1], text


# -- row 4: no warning the user did not cause ----------------------------------------------

def test_animate_writes_no_third_party_chatter(tmp_path, capsys):
    """matplotlib logs "Animation.save using ..." at INFO, and warns "Animation was deleted
    without rendering anything" when an MP4 is refused after the animation was built."""
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert main(["animate", PROGRAM, "--every", "1000", "--out",
                     str(tmp_path / "a.gif")]) == 0
        err = capsys.readouterr().err
        from matplotlib.animation import FFMpegWriter

        if not FFMpegWriter.isAvailable():
            refused(capsys, ["animate", PROGRAM, "--out", str(tmp_path / "a.mp4")],
                    "needs ffmpeg", "write a .gif instead")
        import gc

        gc.collect()  # the deleted-animation warning comes from a finaliser
    assert err == "", err
    assert not [w for w in seen if "matplotlib" in str(w.filename)], [str(w.message)
                                                                      for w in seen]
    assert not (tmp_path / "a.mp4").exists()


def test_a_figure_too_small_for_its_panels_is_saved_without_a_warning(tmp_path):
    from coevo.analysis.plots import new_figure, save_figure

    fig, axes = new_figure(0.6, 0.3, 1, 3)
    for ax in axes.flat:
        ax.set_ylabel("a long label " * 3)
        ax.set_title("a title " * 4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        paths = save_figure(fig, tmp_path / "tiny", dpi=20)
    assert all(p.stat().st_size > 0 for p in paths)


# -- row 10: the README's quick coevolution run shows the race -----------------------------

def _readme_quick_run() -> list[str]:
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    line = next(x for x in readme.splitlines()
                if x.strip().startswith("coevo run hosts-parasites-mean --set"))
    return line.split()[1:]


@pytest.mark.parametrize("seed", [1, 2])
def test_the_readme_quick_coevolution_run_engages(tmp_path, capsys, seed):
    """Seed 1 collapsed with the quick run of before (60 critters, 3 epochs): the critters'
    diversity 0 from epoch 2 and best = mean. The quick run must show a race: at its last
    epoch the critters differ and the best is clearly above the mean."""
    argv = _readme_quick_run()
    cli_epilog = __import__("coevo.cli", fromlist=["EPILOG"]).EPILOG.replace("\\\n", " ")
    assert " ".join(argv[2:]) in " ".join(cli_epilog.split())  # coevo -h says the same
    assert main([*argv, "--seed", str(seed), "--out", str(tmp_path / "q")]) == 0
    ep = pd.read_parquet(tmp_path / "q" / "epochs.parquet")
    crit = ep[ep["pool"] == "critter"].sort_values("epoch")
    last = crit.iloc[-1]
    assert (crit["diversity"].iloc[1:] > 1.0).all(), crit
    assert last["best"] - last["mean"] > 0.1, crit
    assert (ep[ep["pool"] == "layout"]["diversity"] > 0.5).all(), ep


def test_an_unreadable_configuration_is_not_blamed_on_out(tmp_path, capsys, monkeypatch):
    """Found by the generated fuzz test: permission denied on CONFIG advised --out."""
    import builtins
    import errno
    import io
    import os

    cfg = tmp_path / "exp.toml"
    cfg.write_text('experiment = "x"\n')
    real = io.open

    def open_(file, *a, **k):  # what the kernel says for a file of mode 0 (root reads it)
        if isinstance(file, str | os.PathLike) and os.fspath(file) == str(cfg):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(cfg))
        return real(file, *a, **k)

    monkeypatch.setattr(io, "open", open_)
    monkeypatch.setattr(builtins, "open", open_)
    line = refused(capsys, ["run", str(cfg), "--out", str(tmp_path / "o")], str(cfg),
                   "permission denied", "make it readable")
    assert "--out" not in line
