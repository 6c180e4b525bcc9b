"""Compile every kernel ahead: what CI, a sweep's workers and a new machine call first.

A kernel is compiled on its first call with the argument types of that call, so the sure way
to compile what the runs use is to run them: each shipped experiment, shrunk to a few births,
into a temporary folder. Afterwards every run of this version of the source loads its
kernels from the disk cache (``coevo/_jitcache.py``) in a second or two.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from coevo import _jitcache
from coevo.compile_clock import CLOCK

#: ``--set`` overrides that shrink a run of each kind to a few births
TINY: dict[str, list[str]] = {
    "coevolve": ["critters.pool_size=12", "layouts.pool_size=4", "epochs=1",
                 "critters.batch_size=6", "layouts.batch_size=2"],
    # a bank of two courses: the same kernels as the full train bank, without making it
    "evolve": ["pool_size=12", "individuals=24", "summary_every=12", "train.bank=2"],
}

#: a measured estimate for the line said before a cold start (benchmarks/startup.py: 26-45 s
#: on this 2-core machine, the tiny runs of both kinds, 2026-12-20)
COLD_SECONDS = 40


@dataclass(frozen=True)
class Warmup:
    """What a warm-up did: experiments run, seconds in all, seconds compiling, and the
    functions compiled (none when every kernel came from the cache)."""

    experiments: tuple[str, ...]
    seconds: float
    compile_seconds: float
    compiled: tuple[tuple[str, str, float], ...]


def cold() -> bool:
    """Whether this version's kernels still have to be compiled on this machine."""
    return bool(_jitcache.uncompiled_modules())


def warmup(experiments: list[str | Path] | None = None,
           progress: Callable[[str], None] | None = None) -> Warmup:
    """Run each shipped experiment (or those named: names or TOML files) tiny, in a
    temporary folder, and read each run back as a resume does."""
    from coevo.runs.experiments import shipped
    from coevo.runs.folder import RunFolder
    from coevo.runs.kinds import close_run, load_experiment, new_run, resume_run

    names = list(experiments) if experiments else sorted(shipped())
    kinds = [load_experiment(name)[0].name for name in names]
    # the kernels that later kinds need, compiled ahead while the first kind's runs compile
    from coevo.ahead import AHEAD, start

    first = set(AHEAD.get(kinds[0], ())) if kinds else set()
    start([k for kind in dict.fromkeys(kinds) for k in AHEAD.get(kind, ()) if k not in first])
    clock = CLOCK.install()
    c0, n0, t0 = clock.seconds, len(clock.compiled), time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="coevo-warmup-") as tmp:
        for i, (name, kind) in enumerate(zip(names, kinds, strict=True)):
            if progress is not None:
                progress(str(name))
            kind, cfg = load_experiment(name, None, TINY.get(kind, []))
            folder = RunFolder(Path(tmp) / f"run{i}")
            run = new_run(kind, cfg, folder)
            try:
                run.run()
            finally:
                close_run(run)
            # read back, as `coevo resume` does: the checkpoint's programs are parsed (the
            # program checker, which every command that reads a program's text compiles)
            close_run(resume_run(folder))
    return Warmup(tuple(names), time.perf_counter() - t0, clock.seconds - c0,
                  tuple(clock.compiled[n0:]))
