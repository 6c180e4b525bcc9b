"""A study's report on the benchmark: validation champions scored on the test split."""

from __future__ import annotations

import json

import pytest

from coevo.analysis.suite import CRITTERS_DIR
from coevo.bench.evaluate import evaluate_bench
from coevo.bench.studies import study_report, study_runs
from coevo.runs.folder import RunFolder

FOLLOWER = (CRITTERS_DIR / "wall-follower.lisp").read_text()


def _study(tmp_path, programs: dict[tuple[str, int], list[str]], incomplete=()):
    runs = []
    for (cond, seed), progs in programs.items():
        rid = f"{cond}/seed-{seed}"
        f = RunFolder(tmp_path / rid)
        f.champions.mkdir(parents=True)
        for e, p in enumerate(progs):
            f.champion("critter", e, "lisp").write_text(p)
        status = "running" if (cond, seed) in incomplete else "complete"
        f.run_json.write_text(json.dumps({"status": status}))
        runs.append({"run": rid, "condition": cond, "seed": seed})
    (tmp_path / "study").mkdir()
    (tmp_path / "study" / "resolved.json").write_text(json.dumps({"runs": runs}))
    return tmp_path


def test_study_report(tmp_path):
    folder = _study(tmp_path, {("good", 1): ["(turn 0)", FOLLOWER],
                               ("good", 2): [FOLLOWER, "(turn 2)"],   # last fifth: epoch 1
                               ("bad", 1): ["(turn 2)", "(turn 0)"],
                               ("bad", 2): ["(turn 0)"] * 2},
                    incomplete={("bad", 2)})
    assert [(c, s) for c, s, _ in study_runs(folder)] == [("good", 1), ("good", 2), ("bad", 1)]
    rep = study_report(folder)
    r = rep.runs.set_index(["condition", "seed"])
    follower = evaluate_bench({"f": FOLLOWER}).headlines["f"]["generalisation"]
    assert r.loc[("good", 1), "generalisation"] == pytest.approx(follower)
    assert r.loc[("good", 2), "epoch"] == 1 and r.loc[("good", 2), "generalisation"] < 0.1
    assert rep.conditions.set_index("condition").loc["bad", "n"] == 1
    assert rep.tests[["a", "b"]].values.tolist() == [["bad", "good"]]
    refs = rep.references.set_index("critter")
    assert refs.loc["wall-follower", "generalisation"] == pytest.approx(follower)
    assert set(refs.index) == {"wall-follower", "wall-follower-v0", "circler-0.05", "straight"}
