"""The first minute: the compile clock, the cold-cache check and `coevo warmup`."""

from __future__ import annotations

import numba as nb

from coevo import _jitcache
from coevo.cli import main
from coevo.compile_clock import CLOCK, compile_seconds
from coevo.warmup import cold, warmup


def test_the_clock_counts_each_outermost_compilation_once():
    @nb.njit
    def inner(x):
        return x * 2.0

    @nb.njit
    def outer(x):
        return inner(x) + 1.0

    before, n = compile_seconds(), len(CLOCK.compiled)
    assert outer(1.0) == 3.0
    new = CLOCK.compiled[n:]
    assert [name.rsplit(".", 1)[-1] for name, _, _ in new] == ["outer"]  # inner nested in it
    assert compile_seconds() - before == sum(sec for _, _, sec in new) > 0
    outer(2.0)  # compiled: nothing more
    assert len(CLOCK.compiled) == n + 1


def test_an_empty_cache_is_cold(tmp_path, monkeypatch):
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert _jitcache.uncompiled_modules() == list(_jitcache.KEY_MODULES)
    assert cold()
    for m in _jitcache.KEY_MODULES:  # an index for this version of each: warm
        d = _jitcache.cache_dir(m)
        d.mkdir(parents=True)
        (d / "kernel-1.py311.nbi").write_bytes(b"")
    assert not cold()
    # a folder of another version of a module's source does not count
    other = _jitcache.cache_base() / "coevo.engine.numba_engine" / "0123456789abcdef"
    assert not other.exists()


def test_the_announcement_comes_with_the_first_compilation_only():
    said = []
    CLOCK.announce(lambda: said.append(1))

    @nb.njit
    def f(x):
        return x + 1

    assert said == []  # nothing compiled yet
    f(1)
    f(2.0)  # a second compilation: said once
    assert said == [1]


def test_warmup_runs_each_named_experiment_tiny_and_writes_nothing_here(tmp_path,
                                                                        monkeypatch):
    monkeypatch.chdir(tmp_path)
    w = warmup(["bilat-pool-1", "hosts-parasites-mean"])
    assert w.experiments == ("bilat-pool-1", "hosts-parasites-mean")
    assert w.seconds >= w.compile_seconds >= 0
    assert list(tmp_path.iterdir()) == []


def test_warmup_of_an_unknown_experiment_is_one_line(capsys):
    assert main(["warmup", "no-such-experiment"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no-such-experiment" in err[0]
