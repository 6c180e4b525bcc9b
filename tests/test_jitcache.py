"""Numba's disk cache is keyed on what each kernel is built from (coevo/_jitcache.py): an
edit to a kernel's module, or to a module it imports, recompiles it; an edit elsewhere does
not; a copy of the same source in another folder uses the same cache."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from coevo import _jitcache

ROOT = Path(__file__).resolve().parent.parent


def _package(where: Path) -> Path:
    pkg = where / "kpkg"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text(textwrap.dedent("""\
        import numba as nb

        from kpkg.b import helper


        @nb.njit(cache=True)
        def kernel(x):
            return helper(x) + 1.0
    """))
    (pkg / "b.py").write_text(textwrap.dedent("""\
        import numba as nb


        @nb.njit(inline="always")
        def helper(x):
            return 2.0 * x
    """))
    (pkg / "c.py").write_text("VALUE = 1  # imported by nothing the kernel needs\n")
    return pkg


def test_the_digest_follows_the_imports_not_the_folder(tmp_path):
    pkg = _package(tmp_path / "one")
    first = _jitcache.kernel_digest(pkg, "kpkg.a")
    assert _jitcache.closure(pkg, "kpkg.a") == ["kpkg.a", "kpkg.b"]
    copy = tmp_path / "two" / "kpkg"
    shutil.copytree(pkg, copy)
    assert _jitcache.kernel_digest(copy, "kpkg.a") == first  # another folder, same source
    (copy / "c.py").write_text("VALUE = 2\n")
    _jitcache._graph.cache_clear()
    _jitcache.kernel_digest.cache_clear()
    assert _jitcache.kernel_digest(copy, "kpkg.a") == first  # unrelated module
    (copy / "b.py").write_text((copy / "b.py").read_text().replace("2.0", "3.0"))
    _jitcache._graph.cache_clear()
    _jitcache.kernel_digest.cache_clear()
    assert _jitcache.kernel_digest(copy, "kpkg.a") != first  # a callee in another file


def test_relative_and_parenthesised_imports_count(tmp_path):
    pkg = tmp_path / "rpkg"
    (pkg / "sub").mkdir(parents=True)
    for f in ("__init__.py", "sub/__init__.py", "x.py", "sub/y.py", "sub/z.py"):
        (pkg / f).write_text("")
    (pkg / "sub" / "w.py").write_text("from . import (\n    y,\n)\nfrom ..x import thing\n"
                                      "from .z import *\n")
    # ``from . import y`` needs y, not the package's __init__; ``from ..x import thing`` x
    assert _jitcache.closure(pkg, "rpkg.sub.w") == ["rpkg.sub.w", "rpkg.sub.y", "rpkg.sub.z",
                                                    "rpkg.x"]


def test_the_package_kernels_depend_on_what_they_inline_and_not_on_the_cli():
    fused = _jitcache.closure(_jitcache.ROOT, "coevo.critters.compiled")
    assert "coevo.engine.numba_engine" in fused and "coevo.lang.kernels" in fused
    for module in ("coevo.engine.numba_engine", "coevo.critters.compiled",
                   "coevo.layouts.compiled", "coevo.lang.kernels"):
        closure = _jitcache.closure(_jitcache.ROOT, module)
        assert not {"coevo.cli", "coevo", "coevo._jitcache"} & set(closure), closure


_PROBE = """
import json, sys
from pathlib import Path
sys.path.insert(0, sys.argv[1])
from coevo import _jitcache
_jitcache.install(Path(sys.argv[1]) / "kpkg")
import kpkg.a as a
v = a.kernel(1.0)
s = a.kernel.stats
print(json.dumps({"value": v, "hits": sum(s.cache_hits.values()),
                  "misses": sum(s.cache_misses.values()),
                  "path": a.kernel._cache._cache_path}))
"""


def _probe(where: Path, cache: Path) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(cache)
    env["PYTHONPATH"] = str(ROOT)
    # no bytecode cache: an edit of the same size within the second of the file's last
    # compile would be taken from the stale one (Python checks whole-second mtimes)
    env["PYTHONDONTWRITEBYTECODE"] = "1"
    out = subprocess.run([sys.executable, "-c", _PROBE, str(where)], env=env, check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


@pytest.mark.slow
def test_a_compiled_kernel_is_kept_across_copies_and_unrelated_edits(tmp_path):
    cache = tmp_path / "cache"
    one = tmp_path / "one"
    _package(one)
    first = _probe(one, cache)
    assert (first["value"], first["misses"], first["hits"]) == (3.0, 1, 0)
    assert Path(first["path"]).is_relative_to(cache / "coevo" / "numba" / "kpkg.a")
    two = tmp_path / "two"
    shutil.copytree(one, two)
    (two / "kpkg" / "c.py").write_text("VALUE = 2\n")
    again = _probe(two, cache)  # another folder, an edit the kernel does not import
    assert (again["value"], again["misses"], again["hits"]) == (3.0, 0, 1)
    b = two / "kpkg" / "b.py"
    b.write_text(b.read_text().replace("2.0", "3.0"))
    edited = _probe(two, cache)  # the callee, in another file, changed: compiled afresh
    assert (edited["value"], edited["misses"], edited["hits"]) == (4.0, 1, 0)
    assert edited["path"] != first["path"]


def test_a_cache_folder_the_user_chose_wins(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "mine"))
    assert _jitcache.cache_base() == tmp_path / "mine"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert _jitcache.cache_base() == tmp_path / "xdg" / "coevo" / "numba"


def test_importing_coevo_changes_no_environment_variable(tmp_path):
    code = ("import os, json; before = dict(os.environ); import coevo, coevo.engine.batch; "
            "print(json.dumps(dict(os.environ) == before))")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    assert json.loads(out.strip().splitlines()[-1]) is True


def test_a_numba_without_the_hooks_leaves_its_own_rule_and_says_so(monkeypatch, caplog):
    def missing():
        raise AttributeError("module 'numba.core.caching' has no attribute 'CacheImpl'")

    monkeypatch.setattr(_jitcache, "_impl_class", missing)
    assert _jitcache.install(Path("/nowhere/pkg")) is None
    assert any("Numba's own rule" in r.getMessage() for r in caplog.records)


def test_an_uncachable_result_is_warned_about_not_a_crash():
    """Numba refuses to cache a result with dynamic globals (under ``NUMBA_OPT=0`` most
    kernels have them) with a warning that names the kernel's file: the locator gives it
    the file, where an AttributeError from inside Numba had stopped the run."""
    import types
    import warnings

    from numba.core import caching
    from numba.core.errors import NumbaWarning

    import coevo.fastrng as fr

    cache = caching.FunctionCache(fr.below.py_func)
    result = types.SimpleNamespace(
        lifted=(), library=types.SimpleNamespace(has_dynamic_globals=True),
        fndesc=types.SimpleNamespace(qualname="below"))
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        assert cache._impl.check_cachable(result) is False
    assert [w.category for w in seen] == [NumbaWarning]
    assert Path(seen[0].filename) == Path(fr.__file__)
