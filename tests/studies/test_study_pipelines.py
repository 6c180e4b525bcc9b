"""Every committed study's pipeline on tiny settings: its file loads, each of its
conditions runs, and the analysis scripts read a tiny study folder into their tables
(the two script tests are end-to-end: a sweep on a local cluster, then the script in a
process of its own)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from coevo.runs.folder import RunFolder
from coevo.runs.kinds import close_run, load_experiment, new_run
from coevo.studies.command import main as sweep_main
from coevo.studies.study import load_study

ROOT = Path(__file__).resolve().parents[2]
STUDIES = sorted((ROOT / "experiments" / "studies").glob("*.toml"))
#: Overrides that make any run of either kind tiny; a train bank of two courses, as
#: ``coevo warmup`` draws (the generalists' arms would otherwise make the 192 of the full
#: bank, minutes on a fresh machine or after a change to the bank's courses).
TINY = {"evolve": ["pool_size=12", "individuals=24", "summary_every=12", "train.bank=2"],
        "coevolve": ["critters.pool_size=12", "layouts.pool_size=4", "epochs=1",
                     "critters.batch_size=4", "layouts.batch_size=2"]}


@pytest.mark.parametrize("path", STUDIES, ids=lambda p: p.stem)
def test_each_condition_of_each_study_runs_tiny(path, tmp_path):
    study = load_study(path)
    assert study.runs()
    for cond in study.conditions():
        spec = next(r for r in study.runs() if r.condition == cond)
        sets = [s for s in spec.sets if not s.startswith(("epochs=", "individuals="))]
        kind, _ = load_experiment(cond.experiment.path, spec.seed, sets)
        kind, cfg = load_experiment(cond.experiment.path, spec.seed, sets + TINY[kind.name])
        run = new_run(kind, cfg, RunFolder(tmp_path / cond.name.replace(",", "_")))
        try:
            run.run()
        finally:
            close_run(run)
        assert run.done, cond.name


def _sweep(study: Path, out: Path) -> None:
    """``coevo sweep`` in this process (its one local worker is a process of its own)."""
    assert sweep_main(["sweep", str(study), "--out", str(out), "--workers", "1"]) == 0


def _script(name: str):
    """An analysis script (``analysis/<name>.py``, not a package) loaded as a module."""
    spec = importlib.util.spec_from_file_location(f"analysis_{name}",
                                                  ROOT / "analysis" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_paper_replication_script_on_a_tiny_study(tmp_path):
    rep = tmp_path / "rep.toml"
    rep.write_text('study = "rep"\nexperiments = ["bilat-pool-1", "bilat-repeat-1", '
                   '"bilat-repeat-min"]\nseeds = 2\n[set]\npool_size = 12\nindividuals = 48\n'
                   'summary_every = 12\n')
    _sweep(rep, tmp_path / "rep")
    out = tmp_path / "rep-out"
    r = subprocess.run([sys.executable, "analysis/paper_replication.py", str(tmp_path / "rep"),
                        "--out", str(out), "--checkpoints", "24,36,48"], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    table = pd.read_csv(out / "best_fitness.csv")
    assert len(table) == 9 and set(table["n"]) == {2}
    assert (out / "figure2-trail-bilat-pool-1.png").is_file()
    assert not list(out.rglob("births*"))  # studies commit no births tables


@pytest.mark.slow
def test_engagement_script_on_a_tiny_study(tmp_path):
    eng = tmp_path / "eng.toml"
    eng.write_text('study = "eng"\nexperiments = ["hosts-parasites-mean"]\nseeds = 2\n[set]\n'
                   '"critters.pool_size" = 12\n"layouts.pool_size" = 4\nepochs = 2\n'
                   '[conditions.zero-sum]\nvirulence = 1.0\n'
                   '[conditions.virulence]\nvirulence = 0.75\n'
                   '[grid]\naggregate = ["mean", "min"]\n')
    _sweep(eng, tmp_path / "eng")
    out = tmp_path / "eng-out"
    r = subprocess.run([sys.executable, "analysis/engagement.py", str(tmp_path / "eng"),
                        "--out", str(out), "--baseline", "zero-sum,aggregate=mean"],
                       cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-2000:]
    runs = pd.read_csv(out / "runs.csv")
    assert len(runs) == 8 and runs["median_steps_last_fifth"].between(0, 300).all()
    tests = pd.read_csv(out / "tests.csv")
    assert set(tests["b"]) == {"zero-sum,aggregate=mean"} and len(set(tests["a"])) == 3
    curves = pd.read_csv(out / "curves.csv")
    assert set(curves["measure"]) == {"median_steps", "median_cells", "survived", "critter_best",
                                      "heldout_mean", "heldout_min"}
    assert set(curves["epoch"]) == {0, 1, 2} and (curves["q25"] <= curves["q75"]).all()
    assert (out / "curves.png").is_file()
    assert len(pd.read_csv(out / "times.csv")) == 8
    # the factorial family: each factor at each level of the other, 4 pairs (the script's
    # main in this process: its process of its own is shown above), into a second folder
    # with the tables only
    out = tmp_path / "eng-tables"
    assert _script("engagement").main([str(tmp_path / "eng"), "--out", str(out),
                                       "--pairs", "one-factor", "--no-figures"]) == 0
    assert (out / "curves.csv").is_file() and not [*out.glob("*.pdf"), *out.glob("*.png")]
    pairs = pd.read_csv(out / "tests.csv")[["a", "b"]].drop_duplicates()
    assert sorted(map(tuple, pairs.to_numpy().tolist())) == [
        ("virulence,aggregate=mean", "virulence,aggregate=min"),
        ("virulence,aggregate=mean", "zero-sum,aggregate=mean"),
        ("virulence,aggregate=min", "zero-sum,aggregate=min"),
        ("zero-sum,aggregate=mean", "zero-sum,aggregate=min")]
