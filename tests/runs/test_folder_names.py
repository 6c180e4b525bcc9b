"""``RunFolder`` is the one place that knows a run folder's file names: no other module of
the package spells one (messages aside), and the champion files it names are found again
in epoch order."""

from __future__ import annotations

import ast
import re
from pathlib import Path

from coevo.runs.folder import CHAMPION_SUFFIX, RunFolder

PKG = Path(__file__).resolve().parents[2] / "coevo"

#: What only coevo/runs/folder.py may spell as a string of its own.
FILE_NAMES = {"config.toml", "run.json", "best.txt", "state.json", ".lock", ".lock.pid"}


#: A champion file's name or pattern being built (``f"{pool}-epoch{e:04d}"``, a glob).
CHAMPION = re.compile(r"-epoch(\{|\*|\d)|^-epoch$")


def spelled_file_names(tree: ast.AST) -> list[tuple[int, str]]:
    in_fstring = {id(v) for n in ast.walk(tree) if isinstance(n, ast.JoinedStr)
                  for v in n.values}
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str)
            and (n.value in FILE_NAMES and id(n) not in in_fstring or CHAMPION.search(n.value))]


def test_only_run_folder_spells_run_file_names():
    bad = [f"{p.relative_to(PKG)}:{line}: {value!r}"
           for p in sorted(PKG.rglob("*.py")) if p != PKG / "runs" / "folder.py"
           for line, value in spelled_file_names(ast.parse(p.read_text()))]
    assert not bad, "use coevo.runs.folder.RunFolder:\n" + "\n".join(bad)


def test_the_name_scan_finds_a_spelled_name():
    tree = ast.parse('a = run_dir / "config.toml"\nb = f"{pool}-epoch{e:04d}.lisp"\n'
                     'c = f"{run_id}.lock"\n')
    assert [v for _, v in spelled_file_names(tree)] == ["config.toml", "-epoch"]


def test_champion_files_round_trip_in_epoch_order(tmp_path):
    folder = RunFolder(tmp_path)
    folder.champions.mkdir()
    for e in (10000, 2, 9999):
        for pool, suffix in CHAMPION_SUFFIX.items():
            folder.champion(pool, e, suffix).write_text("x")
    folder.champion("critter", 5, "json").write_text("x")  # wrong suffix for its pool
    (folder.champions / "notes.txt").write_text("x")
    assert folder.champion("layout", 2, "json").name == "layout-epoch0002.json"
    assert list(folder.champion_files("critter")) == [2, 9999, 10000]
    assert list(folder.champion_files("layout")) == [2, 9999, 10000]
    assert folder.champion_files("critter")[10000].name == "critter-epoch10000.lisp"
    assert RunFolder(tmp_path / "none").champion_files("critter") == {}
