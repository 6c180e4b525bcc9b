"""The package's import graph has no cycle, and no module uses another's private names.

Function-level imports count: an import inside a function is still an edge of the graph
(it only runs later), so a cycle cannot hide in a lazy import. Only imports under
``if TYPE_CHECKING:`` are left out, since they never run. An import of ``coevo.a.b`` is an
edge to the module ``coevo.a.b`` alone: Python also runs the ``__init__`` of ``coevo.a``
first, but a package's ``__init__`` that re-exports its own modules is not a cycle of the
design (and would otherwise make one of every package).
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "coevo"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(p): p for p in sorted(PKG.rglob("*.py"))}


def _type_checking_block(node: ast.AST) -> bool:
    test = getattr(node, "test", None)
    return isinstance(node, ast.If) and (
        isinstance(test, ast.Name) and test.id == "TYPE_CHECKING"
        or isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.AST):
    """Every import statement of ``tree``, at any depth, except under TYPE_CHECKING."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if _type_checking_block(node):
            stack.extend(node.orelse)
            continue
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node
        stack.extend(ast.iter_child_nodes(node))


def imported_modules(name: str, tree: ast.AST) -> set[str]:
    """The package's modules that module ``name`` imports."""
    is_pkg = MODULES[name].name == "__init__.py"
    found = set()
    for node in _imports(tree):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        else:
            base = node.module or ""
            if node.level:
                here = name.split(".") if is_pkg else name.split(".")[:-1]
                here = here[:len(here) - node.level + 1]
                base = ".".join(here + ([base] if base else []))
            # ``from pkg import mod`` imports the module pkg.mod; ``from mod import name`` mod
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base
                       for a in node.names]
        found.update(t for t in targets if t in MODULES and t != name)
    return found


@functools.cache
def parsed(name: str) -> ast.AST:
    """A module's tree, parsed once for all the tests of this file (none changes it)."""
    return ast.parse(MODULES[name].read_text())


def import_graph() -> dict[str, set[str]]:
    return {name: imported_modules(name, parsed(name)) for name in MODULES}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One cycle of ``graph`` as a path ``[a, b, ..., a]``, or None."""
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    path: list[str] = []

    def visit(n: str) -> list[str] | None:
        state[n] = 1
        path.append(n)
        for m in sorted(graph[n]):
            if state.get(m) == 1:
                return path[path.index(m):] + [m]
            if m not in state and (cycle := visit(m)):
                return cycle
        path.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state and (cycle := visit(n)):
            return cycle
    return None


def test_the_package_import_graph_has_no_cycle():
    graph = import_graph()
    assert "coevo.runs.kinds" in graph and graph["coevo.runs.kinds"]  # the graph is read
    cycle = find_cycle(graph)
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


def test_the_cycle_finder_finds_a_lazy_cycle():
    src = {"coevo.a": "def f():\n    import coevo.b\n", "coevo.b": "from coevo.a import f\n",
           "coevo.c": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import coevo.a\n"}
    saved = dict(MODULES)
    MODULES.update({k: PKG / "x.py" for k in src})
    try:
        graph = {k: imported_modules(k, ast.parse(v)) for k, v in src.items()}
    finally:
        MODULES.clear()
        MODULES.update(saved)
    assert graph["coevo.c"] == set()  # TYPE_CHECKING imports never run
    assert find_cycle(graph) == ["coevo.a", "coevo.b", "coevo.a"]


# -- private names ---------------------------------------------------------------------------

def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def _targets(node: ast.AST):
    if isinstance(node, ast.Tuple | ast.List):
        for e in node.elts:
            yield from _targets(e)
    elif isinstance(node, ast.Starred):
        yield from _targets(node.value)
    else:
        yield node


def defined_private_names(tree: ast.AST) -> set[str]:
    """Private names a module defines: functions, classes, module and class variables, and
    attributes it assigns (``obj._x = ...``)."""
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            names.add(node.name)
        targets = []
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, ast.AugAssign | ast.AnnAssign):
            targets = [node.target]
        for t in targets:
            for leaf in _targets(t):
                if isinstance(leaf, ast.Name):
                    names.add(leaf.id)
                elif isinstance(leaf, ast.Attribute):
                    names.add(leaf.attr)
    return {n for n in names if _private(n)}


def private_uses(tree: ast.AST) -> list[tuple[int, str, str]]:
    """``(line, kind, name)`` of every private name ``tree`` reaches for: imported from a
    module of the package, read as an attribute, or by ``getattr``/``setattr``/``hasattr``
    with a literal name."""
    uses = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("coevo") \
                or isinstance(node, ast.ImportFrom) and node.level:
            uses += [(node.lineno, "import", f"{node.module or ''}:{a.name}")
                     for a in node.names if _private(a.name)]
        elif isinstance(node, ast.Import):
            uses += [(node.lineno, "import", f":{a.name}") for a in node.names
                     if a.name.startswith("coevo") and any(map(_private, a.name.split(".")))]
        elif isinstance(node, ast.Attribute) and _private(node.attr):
            uses.append((node.lineno, "attribute", node.attr))
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) \
                and node.func.id in ("getattr", "setattr", "hasattr") and len(node.args) > 1 \
                and isinstance(node.args[1], ast.Constant) and isinstance(node.args[1].value, str) \
                and _private(node.args[1].value):
            uses.append((node.lineno, "attribute", node.args[1].value))
    return uses


def _private_module_of_own_package(importer: str, node_module: str, used: str) -> bool:
    """A private module (``coevo._jitcache``) is private to its package: its package's
    ``__init__`` and the modules directly in that package may import it."""
    full = f"{node_module}.{used}" if node_module else used
    if full not in MODULES:
        return False
    package = full.rsplit(".", 1)[0]
    return importer == package or importer.rsplit(".", 1)[0] == package


def crossings(trees: dict[str, ast.AST]) -> list[str]:
    defined = {name: defined_private_names(tree) for name, tree in trees.items()}
    anywhere = set().union(*defined.values())
    bad = []
    for name, tree in trees.items():
        for line, kind, used in private_uses(tree):
            if kind == "import":
                module, _, used = used.partition(":")
                if not _private_module_of_own_package(name, module, used):
                    bad.append(f"{name}:{line}: imports private {used}")
            elif used not in defined[name] and used in anywhere:
                # an attribute no module of the package defines is a library's (numba's
                # ``_getvalue``): not ours to rename
                owners = sorted(m for m, d in defined.items() if used in d)
                bad.append(f"{name}:{line}: uses {used} of {', '.join(owners)}")
    return bad


def test_no_private_name_is_used_outside_its_module():
    bad = crossings({name: parsed(name) for name in MODULES})
    assert not bad, "\n".join(bad)


def test_the_private_name_scan_finds_crossings():
    trees = {
        "coevo.a": ast.parse("_LIMIT = 3\ndef _helper():\n    pass\nclass A:\n"
                             "    def __init__(self):\n        self._x = 1\n"),
        "coevo.b": ast.parse("from coevo.a import _helper, A\n"
                             "def f(a: A, g):\n    return a._x, getattr(g, '_LIMIT'),"
                             " g._getvalue()\n"),
        "coevo.c": ast.parse("class C:\n    def __init__(self, o):\n        self._x = o._x\n"),
        "coevo.d": ast.parse("from coevo import _jitcache\n"),  # its own package's
        "coevo.runs.e": ast.parse("from coevo import _jitcache\n"),  # not its package
    }
    bad = crossings(trees)
    assert any("imports private _helper" in b for b in bad)
    assert any("uses _x of" in b and b.startswith("coevo.b") for b in bad)
    assert any("uses _LIMIT of coevo.a" in b for b in bad)
    assert not any("_getvalue" in b for b in bad)  # a library's name
    assert not any(b.startswith("coevo.c") for b in bad)  # its own _x
    assert not any(b.startswith("coevo.d") for b in bad)
    assert any(b.startswith("coevo.runs.e") and "_jitcache" in b for b in bad)


# -- one lock, one version -------------------------------------------------------------------

def test_filelock_is_the_one_lock():
    """Run folders and studies lock with :mod:`filelock` (``flock`` on POSIX), nothing else."""
    users = [name for name in MODULES for node in _imports(parsed(name))
             if any(a.name.split(".")[0] == "fcntl" for a in node.names)
             or isinstance(node, ast.ImportFrom) and (node.module or "").startswith("fcntl")]
    assert not users, f"lock with filelock, not fcntl: {users}"


def test_the_version_is_set_once():
    import tomllib

    project = tomllib.loads((PKG.parent / "pyproject.toml").read_text())
    assert "version" not in project["project"] and "version" in project["project"]["dynamic"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "coevo.__version__"}
    setters = [name for name in MODULES for node in ast.walk(parsed(name))
               if isinstance(node, ast.Assign)
               and any(isinstance(t, ast.Name) and t.id == "__version__" for t in node.targets)]
    assert setters == ["coevo"]
