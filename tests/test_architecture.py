"""The shape of the package: the driver knows no pool or role by name, the command line no
run kind, and imports run downward only."""

from __future__ import annotations

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "coevo"

#: Modules at the package's root that every layer may use (no coevo imports of their own).
BASE = {"registry", "limits", "fastrng", "compile_clock", "address", "arrays", "lazy"}

#: Each layer may import only the layers listed (and itself).
LAYERS = {
    "lang": set(),
    "world": set(),
    "engine": {"lang", "world"},
    "pools": {"engine", "lang", "world"},
    "critters": {"pools", "engine", "lang", "world"},
    "layouts": {"pools", "engine", "lang", "world"},
    "coevolution": {"critters", "layouts", "pools", "engine", "lang", "world"},
    "driver": {"coevolution", "critters", "layouts", "pools", "engine", "lang", "world"},
    "runs": {"driver", "coevolution", "critters", "layouts", "pools", "engine", "lang",
             "world"},
}


def _strings(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    docstrings = _docstrings(tree)
    return {n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
            and isinstance(n.value, str) and id(n) not in docstrings}


def _docstrings(tree) -> set[int]:
    """The ids of the nodes that open a body as a lone expression (docstrings), found in one
    walk (asking of each string constant in turn took seconds on cli.py)."""
    found = set()
    for n in ast.walk(tree):
        body = getattr(n, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr):
            found.add(id(body[0].value))
    return found


def test_driver_has_no_pool_name():
    for path in sorted((PKG / "driver").glob("*.py")):
        found = _strings(path) & {"critter", "layout", "critters", "layouts", "host",
                                  "parasite"}
        assert not found, f"driver/{path.name} names a pool or a role: {found}"


def test_cli_has_no_run_kind_and_no_run_folder_file_names():
    found = _strings(PKG / "cli.py") & {"evolve", "coevolve", "config.toml", "best.txt",
                                         "run.json", "births.parquet", "summary.parquet",
                                         "checkpoint", "champions"}
    assert not found, f"cli.py knows {found}"


def test_imports_run_downward():
    bad = []
    for layer, allowed in LAYERS.items():
        for path in (PKG / layer).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                if isinstance(node, ast.ImportFrom) and node.module:
                    mod = node.module
                elif isinstance(node, ast.Import):
                    mod = node.names[0].name
                else:
                    continue
                parts = mod.split(".")
                if parts[0] == "coevo" and len(parts) > 1 and parts[1] != layer \
                        and parts[1] not in allowed | BASE:
                    bad.append(f"{path.relative_to(PKG)} imports {mod}")
    assert not bad, "\n".join(bad)


def test_base_modules_import_nothing_of_the_project():
    for name in BASE:
        tree = ast.parse((PKG / f"{name}.py").read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom | ast.Import):
                mod = node.module if isinstance(node, ast.ImportFrom) else node.names[0].name
                assert not (mod or "").startswith("coevo"), f"{name}.py imports {mod}"


def test_every_package_folder_is_a_package_and_has_tests():
    tests = Path(__file__).resolve().parent
    for folder in PKG.iterdir():
        if folder.is_dir() and any(folder.glob("*.py")):
            assert (folder / "__init__.py").is_file(), f"{folder.name} has no __init__.py"
            assert (tests / folder.name).is_dir(), f"tests/{folder.name} is missing"
