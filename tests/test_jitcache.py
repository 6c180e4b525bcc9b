"""Numba's disk cache follows the whole package's source (coevo/_jitcache.py): a cached
function is never run against another version of a function it calls in another file."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from coevo import _jitcache

ROOT = Path(__file__).resolve().parent.parent


def test_the_digest_changes_with_any_file_of_the_package(tmp_path):
    pkg = tmp_path / "pkg"
    (pkg / "engine").mkdir(parents=True)
    (pkg / "a.py").write_text("x = 1\n")
    (pkg / "engine" / "b.py").write_text("y = 2\n")
    first = _jitcache.source_digest(pkg)
    assert _jitcache.source_digest(pkg) == first
    (pkg / "engine" / "b.py").write_text("y = 3\n")  # a dependency, in another file
    assert _jitcache.source_digest(pkg) != first
    (pkg / "engine" / "b.py").write_text("y = 2\n")
    assert _jitcache.source_digest(pkg) == first
    (pkg / "c.py").write_text("")  # a new file
    assert _jitcache.source_digest(pkg) != first


def _cache_of_the_births_loop(env: dict) -> list[str]:
    code = ("import numba, coevo.critters.compiled as c; "
            "print(numba.config.CACHE_DIR); print(c.births_loop._cache._cache_path)")
    out = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout.split("\n")
    return out[:2]


def test_the_compiled_loop_is_cached_under_the_digest_of_the_source(tmp_path):
    env = {k: v for k, v in os.environ.items()
           if k not in ("NUMBA_CACHE_DIR", "COEVO_NUMBA_CACHE")}
    env["XDG_CACHE_HOME"] = str(tmp_path)
    want = tmp_path / "coevo" / "numba" / _jitcache.source_digest(ROOT / "coevo")
    config, path = _cache_of_the_births_loop(env)
    assert Path(config) == want
    assert Path(path).is_relative_to(want)


def test_a_cache_folder_the_user_chose_wins(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "mine")}
    env.pop("COEVO_NUMBA_CACHE", None)
    config, path = _cache_of_the_births_loop(env)
    assert Path(config) == tmp_path / "mine"
    assert Path(path).is_relative_to(tmp_path / "mine")


def test_a_child_of_another_coevo_takes_its_own_folder(tmp_path):
    # the parent's coevo chose this folder (marked as coevo's): a child whose source
    # differs (another tree) must not use it
    other = str(tmp_path / "coevo" / "numba" / "another-source")
    env = {**os.environ, "NUMBA_CACHE_DIR": other, "COEVO_NUMBA_CACHE": other,
           "XDG_CACHE_HOME": str(tmp_path)}
    config, _ = _cache_of_the_births_loop(env)
    assert Path(config) == tmp_path / "coevo" / "numba" / _jitcache.source_digest(
        ROOT / "coevo")
