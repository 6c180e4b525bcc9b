"""``coevo export mlflow``: a tiny run and a tiny study into a temporary local MLflow store,
read back with MLflow's own client: the same parameters, metrics, tags and artifacts."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

# the [mlflow] extra (the test and dev extras install it); looked for, not imported, so that
# collecting this file (every pytest-xdist worker collects every file) costs no mlflow import
if importlib.util.find_spec("mlflow") is None:
    pytest.skip("mlflow is not installed", allow_module_level=True)

from coevo.cli import main  # noqa: E402
from coevo.export.mlflow import client, params  # noqa: E402
from coevo.runs.config import read_toml  # noqa: E402
from coevo.runs.tables import read_table  # noqa: E402

EXP = Path(__file__).resolve().parents[2] / "coevo" / "experiments"
TINY_CO = ["critters.pool_size=12", "layouts.pool_size=4", "epochs=2",
           "critters.batch_size=6", "layouts.batch_size=2"]


def _sets(sets):
    return [x for kv in sets for x in ("--set", kv)]


def test_a_run_reads_back_with_its_parameters_metrics_tags_and_artifacts(tmp_path, capsys):
    run = tmp_path / "co"
    assert main(["run", "hosts-parasites-mean", "--out", str(run), *_sets(TINY_CO)]) == 0
    store = f"file:{tmp_path / 'mlruns'}"
    capsys.readouterr()
    assert main(["export", "mlflow", str(run), "--tracking-uri", store]) == 0
    line = capsys.readouterr().out.strip()
    run_id = line.rsplit(" ", 1)[1]
    c = client(store)
    got = c.get_run(run_id)
    assert c.get_experiment(got.info.experiment_id).name == "hosts-parasites-mean"
    want = params(read_toml(run / "config.toml"))
    assert got.data.params == want
    assert got.data.params["critters.pool_size"] == "12" and got.data.params["epochs"] == "2"
    ep = read_table(run, "epochs")
    for pool in ("critter", "layout"):
        for col in ("best", "median", "mean", "mean_size"):
            hist = sorted((m.step, m.value) for m in c.get_metric_history(run_id,
                                                                          f"{pool}.{col}"))
            rows = ep[ep["pool"] == pool].sort_values("epoch")
            assert hist == list(zip(rows["epoch"].tolist(), rows[col].tolist(), strict=True))
    info = json.loads((run / "run.json").read_text())
    prov = info["provenance"]
    assert got.data.tags["coevo.version"] == prov["coevo"]
    assert got.data.tags["coevo.commit"] == (prov["commit"] or "")
    assert got.data.tags["package.numba"] == prov["packages"]["numba"]
    assert got.data.tags["config_sha256"] == prov["config_sha256"]
    assert got.data.tags["coevo.kind"] == "coevolve"
    arts = {a.path for a in c.list_artifacts(run_id)}
    assert {"config.toml", "run.json", "champions", "figures"} <= arts
    champs = {a.path for a in c.list_artifacts(run_id, "champions")}
    assert "champions/critter-epoch0002.lisp" in champs
    assert "figures/fitness.png" in {a.path for a in c.list_artifacts(run_id, "figures")}
    assert got.info.status == "FINISHED" and got.info.end_time >= got.info.start_time
    # exported again: found, not duplicated
    assert main(["export", "mlflow", str(run), "--tracking-uri", store]) == 0
    assert "already there" in capsys.readouterr().out
    assert len(c.search_runs([got.info.experiment_id])) == 1


def test_a_study_is_one_experiment_with_a_run_per_condition_and_seed(tmp_path, capsys):
    from coevo.studies.study import load_study
    from coevo.studies.sweep import prepare_folder

    f = tmp_path / "s.toml"
    f.write_text(f'study = "tiny-study"\nexperiments = ["{EXP / "bilat-pool-1.toml"}"]\n'
                 "seeds = [1, 2]\n[set]\npool_size = 12\nindividuals = 24\n"
                 'summary_every = 12\n[grid]\naggregate = ["mean", "min"]\n')
    study = load_study(f)
    folder = tmp_path / "study"
    prepare_folder(study, folder)
    for spec in study.runs():
        assert main(["run", spec.condition.experiment.path, "--out", str(folder / spec.run_id),
                     "--seed", str(spec.seed),
                     *(x for s in spec.sets for x in ("--set", s))]) == 0
    store = f"file:{tmp_path / 'mlruns'}"
    capsys.readouterr()
    assert main(["export", "mlflow", str(folder), "--tracking-uri", store]) == 0
    c = client(store)
    exp = c.get_experiment_by_name("tiny-study")
    runs = c.search_runs([exp.experiment_id])
    names = sorted(r.data.tags["mlflow.runName"] for r in runs)
    assert names == sorted(s.run_id for s in study.runs())
    for r in runs:
        cond = r.data.tags["coevo.condition"]
        assert r.data.params["aggregate"] == cond.split("=")[1]
        assert r.data.tags["grid.aggregate"] == json.dumps(cond.split("=")[1])
        summary = read_table(folder / r.data.tags["mlflow.runName"], "summary")
        hist = sorted((m.step, m.value) for m in c.get_metric_history(r.info.run_id,
                                                                      "best_fitness"))
        assert hist == list(zip(summary["individuals"], summary["best_fitness"], strict=True))


def test_bad_targets_are_one_line_and_nothing_is_written(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    for target in (tmp_path / "empty", tmp_path / "missing"):
        assert main(["export", "mlflow", str(target), "--tracking-uri",
                     f"file:{tmp_path / 'mlruns'}"]) == 2
        out, err = capsys.readouterr()
        assert not out and err.count("\n") == 1 and str(target) in err
    assert not (tmp_path / "mlruns").exists()
