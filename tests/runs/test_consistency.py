"""Runs combined by ``analyze`` and ``compare`` are checked for the code and configuration
that made them; a sweep's manifest and its study folder record provenance too."""

from __future__ import annotations

import json
import logging
import shutil
from pathlib import Path

import pandas as pd
import pytest

from coevo.cli import main
from coevo.runs.consistency import (
    check_analysis,
    check_combined,
    current_code,
    provenance_columns,
    read_provenance,
)

EXP = Path(__file__).resolve().parents[2] / "coevo" / "experiments"
TINY = ["--set", "pool_size=12", "--set", "individuals=24", "--set", "summary_every=12"]


@pytest.fixture(scope="module")
def tiny(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("consistency") / "run"
    assert main(["run", str(EXP / "bilat-pool-1.toml"), "--out", str(out), *TINY]) == 0
    return out


def _copy(run: Path, to: Path, **provenance) -> Path:
    shutil.copytree(run, to)
    data = json.loads((to / "run.json").read_text())
    data["provenance"].update(provenance)
    (to / "run.json").write_text(json.dumps(data))
    return to


def test_a_fresh_run_agrees_with_itself_and_with_the_code_here(tiny):
    assert check_analysis(tiny) == []
    assert check_combined([tiny, tiny]) == []
    cols = provenance_columns(tiny)
    prov = read_provenance(tiny)
    assert cols["coevo"] == prov["coevo"] == current_code()["coevo"]
    assert cols["config_sha256"] == prov["config_sha256"] and len(cols["config_sha256"]) == 64


def test_runs_of_other_code_are_named_in_one_warning(tiny, tmp_path):
    old = _copy(tiny, tmp_path / "old", coevo="0.0.1", commit="f" * 40, dirty=True)
    warnings = check_combined([tiny, old])
    assert len(warnings) == 1
    assert "different code" in warnings[0] and "coevo 0.0.1 at ffffffffff (dirty)" in \
        warnings[0] and str(old) in warnings[0] and str(tiny) in warnings[0]
    (w,) = check_analysis(old)
    assert "made by coevo 0.0.1" in w and "analysed by coevo " in w


def test_a_config_edited_after_the_run_is_named(tiny, tmp_path):
    edited = _copy(tiny, tmp_path / "edited")
    with (edited / "config.toml").open("a") as f:
        f.write("# edited\n")
    (w,) = check_analysis(edited)
    assert str(edited) in w and "config.toml has changed" in w
    assert any("config.toml has changed" in x for x in check_combined([tiny, edited]))


def test_a_run_without_provenance_is_unknown_code(tiny, tmp_path):
    bare = tmp_path / "bare"
    shutil.copytree(tiny, bare)
    data = json.loads((bare / "run.json").read_text())
    del data["provenance"]
    (bare / "run.json").write_text(json.dumps(data))
    assert check_analysis(bare) == []  # nothing known, nothing claimed
    (w,) = check_combined([tiny, bare])
    assert "unknown code" in w
    assert provenance_columns(bare) == {"coevo": "", "commit": "", "dirty": "",
                                        "config_sha256": ""}


def test_compare_warns_and_records_provenance_per_run(tiny, tmp_path, caplog):
    old = _copy(tiny, tmp_path / "runs" / "old", coevo="0.0.1")
    new = tmp_path / "runs" / "new"
    shutil.copytree(tiny, new)
    out = tmp_path / "cmp"
    with caplog.at_level(logging.WARNING, logger="coevo"):
        assert main(["compare", str(tmp_path / "runs"), "--out", str(out)]) == 0
    said = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert any("different code" in m and "coevo 0.0.1" in m for m in said), said
    runs = pd.read_csv(out / "runs.csv", dtype=str, keep_default_na=False)
    by_run = dict(zip(runs["run"], runs["coevo"], strict=True))
    assert by_run == {str(new): current_code()["coevo"], str(old): "0.0.1"}
    assert (runs["config_sha256"] == read_provenance(tiny)["config_sha256"]).all()


def test_the_manifest_carries_each_done_runs_provenance(tiny, tmp_path):
    from coevo.studies.manifest import PROVENANCE, Manifest
    from coevo.studies.study import load_study
    from coevo.studies.sweep import write_provenance

    study_file = tmp_path / "s.toml"
    study_file.write_text(f'study = "s"\nexperiments = ["{EXP / "bilat-pool-1.toml"}"]\n'
                          "seeds = [1, 2]\n")
    study = load_study(study_file)
    folder = tmp_path / "study"
    shutil.copytree(tiny, folder / "base" / "seed-1")
    m = Manifest(study, folder)
    m.rows["base/seed-1"]["status"] = "done"
    df = m.frame()
    assert list(df.columns[-len(PROVENANCE):]) == list(PROVENANCE)
    done, pending = df.iloc[0], df.iloc[1]
    prov = read_provenance(tiny)
    assert (done["coevo"], done["commit"], done["config_sha256"]) == (
        prov["coevo"], prov["commit"] or "", prov["config_sha256"])
    assert (pending[list(PROVENANCE)] == "").all()
    (folder / "study").mkdir()
    (folder / "study" / "resolved.json").write_text("{}\n")
    path = write_provenance(study, folder, "2026-01-01T00:00:00+00:00", None, 2)
    drove = json.loads(path.read_text())
    assert drove["coevo"] == prov["coevo"] and drove["cluster"] == "local, 2 worker(s)"
    assert drove["started"] == "2026-01-01T00:00:00+00:00" and len(drove["study_sha256"]) == 64
    assert set(prov) <= set(drove)
