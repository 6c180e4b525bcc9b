"""docs/tutorial.md runs: its Python blocks, in order, in one namespace, in a fresh folder."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def blocks() -> list[str]:
    text = (ROOT / "docs" / "tutorial.md").read_text()
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_tutorial_has_code():
    assert len(blocks()) >= 6


def test_the_tutorials_code_runs(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    for i, code in enumerate(blocks()):
        exec(compile(code, f"docs/tutorial.md block {i}", "exec"), namespace)  # noqa: S102
    out = capsys.readouterr().out
    assert "refused:" in out
    assert (tmp_path / "runs" / "race" / "run.json").is_file()
