"""Conditions bound to one experiment (``base = ...``): arms of a study that differ in kind."""

from __future__ import annotations

from pathlib import Path

import pytest

from coevo.runs.config import ConfigError
from coevo.studies.study import load_study

ROOT = Path(__file__).resolve().parents[2]


def _study(tmp_path: Path, body: str) -> Path:
    p = tmp_path / "s.toml"
    p.write_text('study = "s"\nexperiments = ["bilat-pool-1", "hosts-parasites-mean"]\n'
                 "seeds = [1, 2]\n" + body)
    return p


def test_a_bound_condition_runs_its_own_experiment_only(tmp_path):
    s = load_study(_study(tmp_path, '[conditions.single]\nbase = "bilat-pool-1"\n'
                          'individuals = 2000\n[conditions.race]\n'
                          'base = "hosts-parasites-mean"\nepochs = 2\n'))
    conds = {c.name: (c.experiment.stem, c.overrides) for c in s.conditions()}
    assert conds == {"single": ("bilat-pool-1", (("individuals", 2000),)),
                     "race": ("hosts-parasites-mean", (("epochs", 2),))}
    assert [r.run_id for r in s.runs()] == ["single/seed-1", "single/seed-2",
                                            "race/seed-1", "race/seed-2"]


def test_a_base_must_be_one_of_the_studys_experiments(tmp_path):
    with pytest.raises(ConfigError, match=r"conditions\.x\.base"):
        load_study(_study(tmp_path, '[conditions.x]\nbase = "bilat-repeat-1"\n'))


def test_the_generalists_studies_name_one_condition_per_arm():
    screening = load_study(ROOT / "experiments/studies/generalists-screening.toml")
    assert {c.experiment.stem for c in screening.conditions()} == {
        "gen-fixed", "gen-fixed-many", "gen-randomised", "gen-coevolution",
        "gen-curriculum-band", "gen-curriculum-replay"}
    qd = load_study(ROOT / "experiments/studies/generalists-qd-coevolution.toml")
    assert {c.name: c.experiment.stem for c in qd.conditions()} == {
        "coevolution-novelty": "gen-coevolution-novelty",
        "coevolution-map-elites": "gen-coevolution-map-elites"}
    confirm = load_study(ROOT / "experiments/studies/generalists.toml")
    assert qd.seeds == confirm.seeds  # the confirmation's seeds, none of the screening's
