"""How long Numba spends compiling, so that a run's clock can leave it out.

The first run on a machine (or after an edit to a kernel) compiles for about a minute; a
throughput or an ETA that counts it says nothing about the run. Numba announces every
compilation as a ``numba:compile`` event (not a load from the disk cache); :data:`CLOCK`
listens to them and sums the outermost ones (a kernel that compiles its callees nests
their events inside its own), per function and signature.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from numba.core import event


@dataclass
class CompileClock(event.Listener):
    """Seconds spent compiling since installed, and what was compiled."""

    seconds: float = 0.0
    #: ``(function, signature, seconds)`` of each outermost compilation, in order
    compiled: list[tuple[str, str, float]] = field(default_factory=list)
    _depth: int = 0
    _t0: float = 0.0
    _installed: bool = False
    _announce: Callable[[], None] | None = None

    def announce(self, say: Callable[[], None]) -> None:
        """Call ``say`` once, when the next compilation starts (nothing said if none does:
        a warm cache, or an error before any kernel runs)."""
        self.install()._announce = say

    def on_start(self, ev: event.Event) -> None:
        if self._depth == 0:
            if self._announce is not None:
                say, self._announce = self._announce, None
                say()
            self._t0 = time.perf_counter()
        self._depth += 1

    def on_end(self, ev: event.Event) -> None:
        self._depth -= 1
        if self._depth == 0:
            dt = time.perf_counter() - self._t0
            self.seconds += dt
            data = ev.data or {}
            disp = data.get("dispatcher")
            name = getattr(getattr(disp, "py_func", None), "__qualname__", repr(disp))
            module = getattr(getattr(disp, "py_func", None), "__module__", "")
            self.compiled.append((f"{module}.{name}", str(data.get("args", "")), dt))

    def install(self) -> CompileClock:
        """Start listening (once per process); returns the clock."""
        if not self._installed:
            event.register("numba:compile", self)
            self._installed = True
        return self


#: The process's clock, installed by the first run (or :func:`compile_seconds`).
CLOCK = CompileClock()


def compile_seconds() -> float:
    """Seconds this process has spent compiling kernels since the clock was installed."""
    return CLOCK.install().seconds
