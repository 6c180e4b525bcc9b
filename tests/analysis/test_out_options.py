"""``--out`` on ``plot``, ``analyze`` and ``evaluate`` writes there and nowhere in the run
folder; ``compare`` writes by default into a folder of its own, never into a run's."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from coevo.analysis.compare import default_out
from coevo.cli import main

TINY = ["--set", "pool_size=12", "--set", "individuals=24", "--set", "summary_every=12"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("out-options")
    assert main(["run", "bilat-pool-1", "--out", str(root / "a"), *TINY]) == 0
    assert main(["run", "bilat-pool-1", "--out", str(root / "b"), "--seed", "2", *TINY]) == 0
    return root


def _tree(d: Path) -> set[str]:
    return {str(p.relative_to(d)) for p in d.rglob("*")}


def test_plot_and_evaluate_write_under_out_only(runs, tmp_path, capsys):
    before = _tree(runs / "a")
    assert main(["plot", str(runs / "a"), "--out", str(tmp_path / "figs")]) == 0
    assert {p.name for p in (tmp_path / "figs").iterdir()} == {
        "trails.pdf", "trails.png", "fitness.pdf", "fitness.png"}
    assert main(["evaluate", str(runs / "a"), "--out", str(tmp_path / "ev")]) == 0
    assert main(["evaluate", "(turn 0.05)", "--out", str(tmp_path / "ev2")]) == 0
    for d in ("ev", "ev2"):
        assert {p.name for p in (tmp_path / d).iterdir()} == {
            "evaluate-heldout.md", "evaluate-heldout.tex", "evaluate-heldout.csv"}
    assert _tree(runs / "a") == before
    printed = capsys.readouterr().out
    assert str(tmp_path / "figs" / "trails.png") in printed


def test_analyze_writes_under_out_only(runs, tmp_path):
    before = _tree(runs / "a")
    assert main(["analyze", str(runs / "a"), "--out", str(tmp_path / "ana")]) == 0
    assert {"heldout.csv", "coverage.png", "bench.csv"} <= {
        p.name for p in (tmp_path / "ana").iterdir()}
    assert _tree(runs / "a") == before


def test_compare_defaults_to_a_folder_of_its_own(runs, monkeypatch):
    monkeypatch.chdir(runs)
    assert default_out(["a", "b"]) == Path("compare-a+b")
    before = _tree(runs / "a")
    assert main(["compare", "a", "b"]) == 0
    assert (runs / "compare-a+b" / "runs.csv").is_file()
    assert _tree(runs / "a") == before
    study = runs / "study"
    study.mkdir()
    shutil.copytree(runs / "a", study / "a")
    assert default_out([str(study)]) == study / "compare"
    assert default_out(["a"]) == Path("compare-a")
    assert default_out([str(runs / "a"), str(runs / "b"), str(study / "a"), "b"]) == \
        runs / "compare-a+b+a+1-more"


@pytest.mark.parametrize("command", ["plot", "analyze", "evaluate"])
def test_out_that_is_a_file_is_one_line_before_any_work(runs, tmp_path, capsys, command):
    f = tmp_path / "file"
    f.write_text("x\n")
    for bad in (f, f / "sub"):
        assert main([command, str(runs / "a"), "--out", str(bad)]) == 2
        out, err = capsys.readouterr()
        assert not out and err.count("\n") == 1 and str(f) in err, err
