"""Compiling ahead in a second process (coevo.ahead): the run waits for a kernel only until
the other process has put it in the cache, not at all when that process failed, and a
kernel the run claims first is left to the run."""

from __future__ import annotations

import os
import sys
import time

import pytest

from coevo import _jitcache
from coevo.ahead import start

_KERNEL = '''
import numba as nb
import numpy as np

@nb.njit(cache=True)
def twice(a):
    out = np.empty_like(a)
    for i in range(a.shape[0]):
        out[i] = 2.0 * a[i]
    return out

@nb.njit(cache=True)
def thrice(a):
    out = np.empty_like(a)
    for i in range(a.shape[0]):
        out[i] = 3.0 * a[i]
    return out

SIGNATURES = {"twice": (nb.types.Array(nb.types.float64, 1, "C"),),
              "thrice": (nb.types.Array(nb.types.float64, 1, "C"),)}
'''


def _env(tmp_path):
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), *sys.path]),
            "NUMBA_CACHE_DIR": str(tmp_path / "cache")}


@pytest.mark.slow
def test_a_kernel_compiled_ahead_is_waited_for_then_found_in_the_cache(tmp_path):
    mod = "coevo_ahead_probe_ok"
    (tmp_path / f"{mod}.py").write_text(_KERNEL)
    proc = start([f"{mod}:twice"], env=_env(tmp_path), only_if_cold=False)
    assert proc is not None
    _jitcache.wait_ahead(f"{mod}:twice")
    # the wait returned once the kernel was cached: its index is there, the process is done
    # or closing
    assert list((tmp_path / "cache").rglob("*twice*.nbi"))
    assert proc.wait(timeout=60) == 0


@pytest.mark.slow
def test_a_kernel_the_run_claims_first_is_left_to_the_run(tmp_path):
    mod = "coevo_ahead_probe_shared"
    (tmp_path / f"{mod}.py").write_text(_KERNEL)
    proc = start([f"{mod}:twice", f"{mod}:thrice"], env=_env(tmp_path), only_if_cold=False)
    assert proc is not None
    # the background process holds the first kernel from its first line; it reaches the
    # second only after importing and compiling the first, long after this claim
    with _jitcache.claim(f"{mod}:thrice"):
        assert proc.wait(timeout=120) == 0
    cache = tmp_path / "cache"
    assert list(cache.rglob("*twice*.nbi")) and not list(cache.rglob("*thrice*.nbi"))


def test_a_failed_background_compile_releases_the_run(tmp_path):
    proc = start(["coevo_no_such_module:kernel"], env=_env(tmp_path), only_if_cold=False)
    assert proc is not None
    t0 = time.perf_counter()
    _jitcache.wait_ahead("coevo_no_such_module:kernel")
    assert proc.wait(timeout=60) == 1
    assert time.perf_counter() - t0 < 60
    _jitcache.wait_ahead("coevo_no_such_module:kernel")  # waited once: now at once


def test_nothing_starts_when_warm_or_already_ahead(monkeypatch, tmp_path):
    monkeypatch.setattr(_jitcache, "uncompiled_modules", lambda: [])
    assert start(["coevo.engine.numba_engine:run_trial"]) is None
    assert start([]) is None
    # a kernel another process already compiles for this one is not started again
    monkeypatch.setattr(_jitcache, "_AHEAD", {})
    _jitcache.expect_ahead("coevo_elsewhere:kernel", tmp_path / "held.lock")
    assert start(["coevo_elsewhere:kernel"], only_if_cold=False) is None


def test_a_compilation_waits_for_its_own_kernel_only(tmp_path, monkeypatch):
    import numba as nb

    free = tmp_path / "free.lock"
    free.write_bytes(b"")
    monkeypatch.setattr(_jitcache, "_AHEAD", {})
    _jitcache.hook_compile()

    @nb.njit
    def probe_kernel(x):
        return x + 1

    other = "coevo_elsewhere:kernel"
    mine = f"{__name__}:{probe_kernel.py_func.__qualname__}"
    _jitcache.expect_ahead(mine, free)
    _jitcache.expect_ahead(other, free)
    assert probe_kernel(1) == 2
    # its compilation asked for (and took) its own entry, and left the other one
    assert not _jitcache.ahead(mine) and _jitcache.ahead(other)
