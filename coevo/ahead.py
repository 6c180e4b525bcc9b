"""Compiling ahead: at a cold start, a second process compiles kernels a run needs while
the run compiles others (docs/workflow.md, "The first minute").

Numba compiles one kernel at a time in a process (its compiler lock), and a cold run spends
most of its first minute compiling, on one core of two. The kernels named in :data:`AHEAD`
have their argument types declared next to them (``SIGNATURES`` in their module, held to a
run's by ``tests/engine/test_one_signature.py``), so another process can compile them
without the run's data, into the shared disk cache (``coevo._jitcache``). The two share
the list: each kernel has a lock file, held by whichever process compiles it. The
background process takes them in order and passes over one the run holds; the run, where
it would compile such a kernel itself (``_jitcache.claim``, called from Numba's
``Dispatcher.compile``, before it looks in the cache), waits while the background process
compiles it and otherwise compiles it itself. The first kernel is taken before the run
goes on, so the longest one starts at once. A process that dies releases its locks.
Results cannot differ: the cache holds the same machine code whichever process compiled it.
"""

from __future__ import annotations

import importlib
import subprocess
import sys
import tempfile
from pathlib import Path

from coevo import _jitcache

#: per kind of run, the kernels compiled ahead, in the order the background process takes
#: them: first the ones the run needs after a long compile of its own (a single-pool run
#: the trial; a host-parasite run, which compiles its layouts' kernels first, the bytecode
#: compiler and then the trial), then the rest in the reverse of the order the run needs
#: them, so that the two processes meet in the middle rather than the run waiting for each
#: in turn (benchmarks/README.md, "The first minute, third round")
AHEAD: dict[str, tuple[str, ...]] = {
    "evolve": ("coevo.engine.numba_engine:run_trial", "coevo.critters.compiled:births_loop",
               "coevo.lang.kernels:crossover_arrays", "coevo.critters.compiled:_new_child"),
    "coevolve": ("coevo.lang.kernels:run_bytecode", "coevo.engine.numba_engine:run_trial",
                 "coevo.critters.compiled:put_rows", "coevo.lang.kernels:crossover_arrays",
                 "coevo.layouts.compiled:vary_static",
                 "coevo.pools.kernels:select_pair_at", "coevo.pools.kernels:replace_slots_at",
                 "coevo.coevolution.records:mean_rows", "coevo.coevolution.records:_credit",
                 "coevo.pools.kernels:uniform_rows_at", "coevo.critters.compiled:breed_batch",
                 "coevo.critters.compiled:_new_child"),
}

# The background process takes the first kernel's lock before it imports the package (a
# second), says so, and only then compiles: the run goes on from that line, never before.
_CHILD = """
import sys
from filelock import FileLock
locks = [FileLock(p) for p in sys.argv[2::2]]
locks[0].acquire()
print("locked", flush=True)
from coevo.ahead import compile_each
sys.exit(compile_each(sys.argv[1::2], locks))
"""


def start(kernels: tuple[str, ...] | list[str], env: dict | None = None,
          only_if_cold: bool = True) -> subprocess.Popen | None:
    """Compile ``kernels`` (``module:function``, each with a declared signature) in a
    background process, if this version is cold on this machine (or regardless, without
    ``only_if_cold``); returns the process (None when nothing is to be done). Each kernel's
    compilation here claims it first (``_jitcache.claim``)."""
    kernels = [k for k in dict.fromkeys(kernels) if not _jitcache.ahead(k)]
    if not kernels or (only_if_cold and not _jitcache.uncompiled_modules()):
        return None
    folder = Path(tempfile.mkdtemp(prefix="coevo-ahead-"))
    locks = [folder / f"{i}.lock" for i in range(len(kernels))]
    args = [a for k, lock in zip(kernels, locks, strict=True) for a in (k, str(lock))]
    try:
        proc = subprocess.Popen([sys.executable, "-c", _CHILD, *args], env=env,
                                stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.DEVNULL, text=True)
        said = proc.stdout.readline() if proc.stdout else ""
        if proc.stdout:
            proc.stdout.close()
    except OSError:
        return None  # no second process: the run compiles everything itself
    if said.strip() != "locked":
        proc.kill()
        return None
    for k, lock in zip(kernels, locks, strict=True):
        _jitcache.expect_ahead(k, lock)
    return proc


def compile_kernel(kernel: str) -> None:
    """Compile (or load from the cache) ``kernel`` for its declared signature."""
    module, _, name = kernel.partition(":")
    mod = importlib.import_module(module)
    getattr(mod, name).compile(mod.SIGNATURES[name])


def compile_each(kernels: list[str], locks: list) -> int:
    """The background process: each kernel in turn that the run does not hold (the first is
    held already), compiled with its lock held and released once it is cached (or has
    failed: then the run compiles it itself). Exit status 1 if any failed."""
    from filelock import Timeout

    status = 0
    for i, (kernel, lock) in enumerate(zip(kernels, locks, strict=True)):
        if i > 0:
            try:
                lock.acquire(timeout=0)
            except Timeout:
                continue  # the run compiles it (or has): on to the next
        try:
            compile_kernel(kernel)
        except Exception:  # noqa: BLE001 - the run compiles it itself then
            status = 1
        finally:
            lock.release()
    return status
