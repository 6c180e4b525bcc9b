"""Compiling ahead: at a cold start, a second process compiles the kernels a run needs last
while the run compiles those it needs first (docs/workflow.md, "The first minute").

Numba compiles one kernel at a time in a process (its compiler lock), and a cold run spends
most of its first minute compiling, on one core of two. The kernels named in :data:`AHEAD`
have their argument types declared next to them (``SIGNATURES`` in their module, held to a
run's by ``tests/engine/test_one_signature.py``), so another process can compile them
without the run's data, into the shared disk cache (``coevo._jitcache``). The run waits
for such a kernel only where it would compile it itself (``_jitcache.wait_ahead``, called
from Numba's ``Dispatcher.compile``, before it looks in the cache): each
lock file is held by the background process until that kernel is in the cache, and a
process that dies releases its locks, so the run goes on and compiles it. Results cannot
differ: the cache holds the same machine code whichever process compiled it.
"""

from __future__ import annotations

import fcntl
import importlib
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from coevo import _jitcache

#: per kind of run, the kernels compiled ahead, in the order the background process takes
#: them (the run needs the trial about a third of the way into its compiling)
AHEAD: dict[str, tuple[str, ...]] = {
    "evolve": ("coevo.engine.numba_engine:run_trial", "coevo.critters.compiled:births_loop"),
    "coevolve": ("coevo.engine.numba_engine:run_trial", "coevo.critters.compiled:breed_batch",
                 "coevo.pools.kernels:uniform_rows_at", "coevo.coevolution.records:_credit",
                 "coevo.pools.kernels:replace_slots_at", "coevo.pools.kernels:select_pair_at",
                 "coevo.layouts.compiled:vary_static"),
}

_ENV = "COEVO_AHEAD_FDS"


def start(kernels: tuple[str, ...] | list[str], env: dict | None = None,
          only_if_cold: bool = True) -> subprocess.Popen | None:
    """Compile ``kernels`` (``module:function``, each with a declared signature) in a
    background process, if this version is cold on this machine (or regardless, without
    ``only_if_cold``); returns the process (None when nothing is to be done). Each kernel's
    first call here waits for it (``_jitcache.wait_ahead``)."""
    from coevo.warmup import cold

    kernels = [k for k in dict.fromkeys(kernels) if k not in _jitcache._AHEAD]
    if not kernels or (only_if_cold and not cold()):
        return None
    folder = Path(tempfile.mkdtemp(prefix="coevo-ahead-"))
    fds: list[int] = []
    try:
        for i in range(len(kernels)):
            fd = os.open(folder / f"{i}.lock", os.O_RDWR | os.O_CREAT, 0o600)
            fcntl.flock(fd, fcntl.LOCK_EX)  # held by the child from here on
            fds.append(fd)
        child_env = dict(os.environ if env is None else env)
        child_env[_ENV] = ",".join(map(str, fds))
        proc = subprocess.Popen([sys.executable, "-m", "coevo.ahead", *kernels],
                                pass_fds=fds, env=child_env, stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    except OSError:
        return None  # no second process: the run compiles everything itself
    finally:
        for fd in fds:
            os.close(fd)  # the child's copies keep the locks
    for i, k in enumerate(kernels):
        _jitcache._AHEAD[k] = folder / f"{i}.lock"
    _jitcache.hook_compile()
    return proc


def compile_kernel(kernel: str) -> None:
    """Compile (or load from the cache) ``kernel`` for its declared signature."""
    module, _, name = kernel.partition(":")
    mod = importlib.import_module(module)
    getattr(mod, name).compile(mod.SIGNATURES[name])


def main(argv: list[str]) -> int:
    """The background process: each kernel in turn, releasing its lock when it is cached."""
    fds = [int(x) for x in os.environ.get(_ENV, "").split(",") if x]
    status = 0
    for i, kernel in enumerate(argv):
        try:
            compile_kernel(kernel)
        except Exception:  # noqa: BLE001 - the run compiles it itself then
            status = 1
        finally:
            if i < len(fds):
                os.close(fds[i])
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
