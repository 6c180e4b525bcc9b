"""The first minute: tiny runs from an empty kernel cache, and warm, with compile seconds per
kernel (Numba's own compile events, through coevo.compile_clock).

    python benchmarks/startup.py            # prints a table, then the summary line
    python benchmarks/startup.py --json F   # also writes every compilation to F

Each cold measurement gets a fresh cache folder (``XDG_CACHE_HOME`` pointed at a new
temporary folder, ``NUMBA_CACHE_DIR`` unset) and a new process; the wall time is the whole
command, from the interpreter's start to the end of the run's first epoch (the tiny
host-parasite run has one) or of the tiny single-pool run. ``warm_coevo_s`` is the first
command again on the cache the cold one filled. Last line:
``cold_coevo_s=... cold_single_s=... warm_coevo_s=... compile_s=...`` (``compile_s``: the
seconds the cold host-parasite run spent compiling, by Numba's events).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent

COEVO = ["hosts-parasites-mean", "--set", "critters.pool_size=60", "--set",
         "layouts.pool_size=20", "--set", "epochs=1"]
SINGLE = ["bilat-pool-1", "--set", "pool_size=60", "--set", "individuals=120", "--set",
          "summary_every=60"]

_PROBE = """
import json, sys
from coevo.cli import main
from coevo.compile_clock import CLOCK
CLOCK.install()
code = main(["run", *sys.argv[2:], "--out", sys.argv[1] + "/run"])
json.dump({"code": code, "compiled": CLOCK.compiled}, open(sys.argv[1] + "/clock.json", "w"))
"""


def measure(args: list[str], cache: Path) -> tuple[float, list]:
    """Seconds for one run in a new process on ``cache``; its compilations."""
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(cache)
    env["PYTHONPATH"] = str(HERE)
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", _PROBE, out, *args], env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        dt = time.perf_counter() - t0
        data = json.loads(Path(out, "clock.json").read_text())
    if data["code"] != 0:
        raise SystemExit(f"run {args} exited {data['code']}")
    return dt, data["compiled"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", help="write every compilation (function, signature, s) here")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as c1, tempfile.TemporaryDirectory() as c2:
        cold_coevo, compiled = measure(COEVO, Path(c1))
        warm_coevo, _ = measure(COEVO, Path(c1))
        cold_single, compiled_single = measure(SINGLE, Path(c2))
    per: dict[str, float] = {}
    for name, _, sec in compiled:
        per[name] = per.get(name, 0.0) + sec
    print(f"{'kernel (cold host-parasite run)':60s} {'signatures':>10s} {'seconds':>8s}")
    for name, sec in sorted(per.items(), key=lambda kv: -kv[1]):
        n = sum(1 for c in compiled if c[0] == name)
        print(f"{name:60s} {n:10d} {sec:8.1f}")
    compile_s = sum(per.values())
    if a.json:
        Path(a.json).write_text(json.dumps({"coevo": compiled, "single": compiled_single},
                                           indent=1))
    print(f"cold_coevo_s={cold_coevo:.1f} cold_single_s={cold_single:.1f} "
          f"warm_coevo_s={warm_coevo:.1f} compile_s={compile_s:.1f}")


if __name__ == "__main__":
    main()
