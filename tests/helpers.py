"""What several test files share: the paper's printed programs, and a run killed for real."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: The paper's two hand-simplified programs, as printed (whitespace and all).
CIRCUMNAVIGATOR = """(turn (- 0.1
      0.02
      (% 0.02
        (look-for-obstacle 0.01))
      1
      (look-for-obstacle 0.1)
      (* (look-for-obstacle 0)
        (look-for-obstacle 0.01))
      0.1))"""

BILAT_REPEAT_1 = """(iflte (look-for-obstacle (look-for-obstacle 0.01))
  (* 2
    (look-for-obstacle 2)
    (look-for-obstacle -0.001))
  (turn (* (look-for-obstacle -0.01)
    (look-for-obstacle 0.1)))
  (+ (turn (+ (look-for-obstacle 0.1)
    (look-for-obstacle 0.1)))
    (turn 0.01)))"""


def checkpoint_value(out: Path, *path: str, default=-1):
    """A value read from ``out/checkpoint/state.json`` (``default`` while there is none)."""
    try:
        value = json.loads((out / "checkpoint" / "state.json").read_text())
        for key in path:
            value = value[key]
        return value
    except (FileNotFoundError, ValueError, KeyError):
        return default


def run_and_kill(argv: list[str], out: Path, ready: Callable[[], bool], delay: float) -> None:
    """Start ``python -m coevo *argv`` writing ``out``; SIGKILL it ``delay`` s after
    ``ready()`` holds (polled once ``out/config.toml`` exists). Fails if the run ended first,
    since then the kill shows nothing."""
    proc = subprocess.Popen([sys.executable, "-m", "coevo", *argv], cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while proc.poll() is None and time.time() < deadline:
            if (out / "config.toml").exists() and ready():
                break
            time.sleep(0.002)
        time.sleep(delay)
        alive = proc.poll() is None
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    assert alive, "the run finished before it could be killed"
