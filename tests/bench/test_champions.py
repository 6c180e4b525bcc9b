"""A run's champion is chosen on the validation split among its last epochs' champions."""

from __future__ import annotations

import pytest

from coevo.analysis.suite import CRITTERS_DIR
from coevo.bench.champions import candidates, validation_champion
from coevo.runs.config import ConfigError
from coevo.runs.folder import RunFolder

FOLLOWER = (CRITTERS_DIR / "wall-follower.lisp").read_text()


def _run(tmp_path, programs: list[str]) -> RunFolder:
    folder = RunFolder(tmp_path / "run")
    folder.champions.mkdir(parents=True)
    for e, p in enumerate(programs):
        folder.champion("critter", e, "lisp").write_text(p)
    return folder


def test_the_best_of_the_last_fifth_on_validation(tmp_path):
    # ten epochs: the last fifth is epochs 8 and 9; the follower at 8 beats the circler at 9,
    # and the follower at epoch 3 is not a candidate
    progs = ["(turn 0)"] * 10
    progs[3] = progs[8] = FOLLOWER
    progs[9] = "(turn 2)"
    folder = _run(tmp_path, progs)
    assert [e for e, _ in candidates(folder).values()] == [8, 9]
    c = validation_champion(folder)
    assert (c.name, c.epoch) == ("critter-epoch0008", 8)
    assert c.generalisation == c.candidates.generalisation.max() > 0.3
    # ties go to the later epoch
    same = _run(tmp_path / "b", ["(turn 0)"] * 5)
    assert validation_champion(same, last=1.0).epoch == 4


def test_best_txt_alone_and_errors(tmp_path):
    folder = RunFolder(tmp_path)
    with pytest.raises(ConfigError, match="neither"):
        candidates(folder)
    folder.best.write_text("(turn 0)")
    c = validation_champion(folder)
    assert (c.name, c.epoch) == ("best", None)
    with pytest.raises(ConfigError, match="share"):
        candidates(folder, last=0)
