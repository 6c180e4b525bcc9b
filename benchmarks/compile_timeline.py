"""When each process compiles what, in one cold tiny run (a fresh cache folder).

    python benchmarks/compile_timeline.py            # the tiny host-parasite run
    python benchmarks/compile_timeline.py single     # the tiny single-pool run

One line per outermost compilation in the run (``main``), per kernel the background process
compiles (``ahead``, coevo.ahead) and per kernel of the shared list the run claimed
(``claim``: from when it asked to when it had the lock, so a long claim is a wait), as
seconds from the run's start. It shows whether the two processes overlap or wait for each
other (benchmarks/README.md, "The first minute, third round"). It patches coevo's internals
from outside (the background process's source, ``_jitcache.claim``): a measurement, not an
API.
"""

from __future__ import annotations

import contextlib
import io
import logging
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))
from startup import COEVO, SINGLE  # noqa: E402 - the same tiny runs as startup.py

RUNS = {"coevo": COEVO, "single": SINGLE}


def probe(kind: str, log: str) -> None:
    """The run, in this process, writing its timeline to ``log``."""
    from numba.core import event

    import coevo.ahead as ahead
    from coevo import _jitcache

    def write(line: str) -> None:
        with open(log, "a") as f:
            f.write(line + "\n")

    ahead._CHILD = ahead._CHILD.replace("from coevo.ahead import compile_each", f"""
import time
import coevo.ahead as _a
_plain = _a.compile_kernel
def _timed(k):
    t = time.time()
    _plain(k)
    with open({log!r}, "a") as f:
        f.write("ahead %.3f %.3f %s\\n" % (t, time.time(), k))
_a.compile_kernel = _timed
from coevo.ahead import compile_each""")

    class Outermost(event.Listener):
        depth = 0
        t0 = 0.0

        def on_start(self, ev):
            if self.depth == 0:
                self.t0 = time.time()
            self.depth += 1

        def on_end(self, ev):
            self.depth -= 1
            if self.depth == 0:
                fn = getattr((ev.data or {}).get("dispatcher"), "py_func", None)
                write(f"main {self.t0:.3f} {time.time():.3f} "
                      f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', '?')}")

    event.register("numba:compile", Outermost())
    plain_claim = _jitcache.claim

    @contextlib.contextmanager
    def claim(kernel):
        t, listed = time.time(), _jitcache.ahead(kernel)
        with plain_claim(kernel):
            if listed:
                write(f"claim {t:.3f} {time.time():.3f} {kernel}")
            yield

    _jitcache.claim = claim
    from coevo.cli import main

    logging.disable(logging.CRITICAL)
    write(f"start {time.time():.3f}")
    with tempfile.TemporaryDirectory() as d, contextlib.redirect_stderr(io.StringIO()):
        main(["run", *RUNS[kind], "--out", d + "/run"])
    write(f"end {time.time():.3f}")


def main() -> None:
    kind = sys.argv[1] if len(sys.argv) > 1 else "coevo"
    if kind not in RUNS:
        raise SystemExit(f"unknown run {kind!r}: one of {', '.join(RUNS)}")
    with tempfile.TemporaryDirectory() as tmp:
        log = str(Path(tmp) / "timeline.txt")
        env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
        env["XDG_CACHE_HOME"] = str(Path(tmp) / "cache")
        env["PYTHONPATH"] = str(HERE)
        subprocess.run([sys.executable, __file__, "--probe", kind, log], env=env, check=True,
                       stdout=subprocess.DEVNULL)
        rows = [line.split() for line in Path(log).read_text().splitlines()]
    t0 = float(rows[0][1])
    for r in rows[1:]:
        if r[0] == "end":
            print(f"end    {float(r[1]) - t0:6.1f}")
        else:
            print(f"{r[0]:<6} {float(r[1]) - t0:6.1f} {float(r[2]) - t0:6.1f}  {r[3]}")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--probe":
        probe(sys.argv[2], sys.argv[3])
    else:
        main()
