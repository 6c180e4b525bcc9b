"""The repository explains itself: nothing outside ``docs/`` and ``results/`` points at
documents a clone does not have (the pages the project was first specified in, or the
folder they lived in); the project's own account is ``docs/``, and references go there."""

from __future__ import annotations

import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: Folders not scanned: the project's own pages, committed results (tables and READMEs of
#: past runs, kept as they were written), and what tools make.
SKIP_TOP = {"docs", "results"}
SKIP_ANY = {".git", ".venv", "venv", "__pycache__", ".hypothesis", ".pytest_cache",
            ".ruff_cache", "build", "dist"}

# The names are split so that this file does not match itself.
_PAGES = ("critter-model", "coevolution", "dynamics", "layout", "benchmark", "generalists")
FOREIGN = re.compile(
    r"\.\./" + "shared" + r"|" + "shared" + r"/spec|"
    + r"(?<![\w/.-])(?<!docs/)(?:" + "|".join(map(re.escape, _PAGES)) + r")\.md\b")


def _skipped(folder: str, top: bool) -> bool:
    return folder in SKIP_ANY or folder.endswith(".egg-info") or top and folder in SKIP_TOP


def scanned_files():
    for here, folders, files in os.walk(ROOT):
        top = Path(here) == ROOT
        folders[:] = sorted(f for f in folders if not _skipped(f, top))
        for name in sorted(files):
            path = Path(here) / name
            if path.stat().st_size > 2_000_000:
                continue
            try:
                yield path.relative_to(ROOT), path.read_text(encoding="utf-8")
            except UnicodeDecodeError:  # not text
                continue


def foreign_references(text: str) -> list[str]:
    return [m.group(0) for m in FOREIGN.finditer(text)]


def test_nothing_points_outside_the_repository():
    bad = []
    n = 0
    for rel, text in scanned_files():
        n += 1
        for i, line in enumerate(text.splitlines(), 1):
            if found := foreign_references(line):
                bad.append(f"{rel}:{i}: {', '.join(found)}")
    assert n > 100  # the scan reads the repository
    assert not bad, "point these at docs/ instead:\n" + "\n".join(bad)


def test_the_scan_knows_a_foreign_reference_from_a_docs_page():
    shared, spec, md = "shared", "/spec", ".md"
    assert foreign_references("see ../" + shared + spec + "/x") == ["../" + shared]
    assert foreign_references("in " + shared + spec) == [shared + spec]
    assert foreign_references("(critter-model" + md + ', "Units")') == ["critter-model" + md]
    assert foreign_references("`dynamics" + md + "`") == ["dynamics" + md]
    assert foreign_references("docs/dynamics.md and [x](docs/coevolution.md)") == []
    assert foreign_references("../docs/model.md, tests/layout_shapes.py, my-layout" + md) == []
