"""Seed hygiene: a confirmation study names the screening it confirms, and a seed the
screening used is refused (the sweep loads the study, so it refuses it too)."""

from __future__ import annotations

from pathlib import Path

import pytest

from coevo.runs.config import ConfigError
from coevo.studies import load_study

EXP = "coevo/experiments/bilat-repeat-1.toml"
ROOT = Path(__file__).resolve().parents[2]


def _study(path: Path, name: str, seeds, confirms: str | None = None) -> Path:
    text = f'study = "{name}"\nexperiments = ["{ROOT / EXP}"]\nseeds = {seeds}\n'
    if confirms is not None:
        text += f'confirms = "{confirms}"\n'
    path.write_text(text)
    return path


def test_confirmation_on_new_seeds(tmp_path):
    _study(tmp_path / "screen.toml", "screen", [1, 2, 3])
    ok = load_study(_study(tmp_path / "confirm.toml", "confirm", [4, 5], "screen.toml"))
    assert ok.confirms == "screen.toml" and ok.seeds == (4, 5)
    assert load_study(tmp_path / "screen.toml").confirms == ""


def test_reused_seed_refused(tmp_path):
    _study(tmp_path / "screen.toml", "screen", 3)            # seeds 1, 2, 3
    bad = _study(tmp_path / "confirm.toml", "confirm", [7, 3, 2], "screen.toml")
    with pytest.raises(ConfigError, match=r"confirm.toml: seeds: seed 2 is also a seed of the "
                                          r"screening study screen.toml .*2 reused"):
        load_study(bad)


def test_bad_confirms(tmp_path):
    with pytest.raises(ConfigError, match="confirms: no such study file 'nope.toml'"):
        load_study(_study(tmp_path / "c.toml", "c", [1], "nope.toml"))
    with pytest.raises(ConfigError, match="confirms: expected the path"):
        (tmp_path / "d.toml").write_text(f'study = "d"\nexperiments = ["{ROOT / EXP}"]\n'
                                         'seeds = [1]\nconfirms = 3\n')
        load_study(tmp_path / "d.toml")
    _study(tmp_path / "a.toml", "a", [1], "b.toml")
    _study(tmp_path / "b.toml", "b", [2], "a.toml")
    with pytest.raises(ConfigError, match="this very study"):
        load_study(tmp_path / "a.toml")
