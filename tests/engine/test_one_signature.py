"""Each kernel a run calls is compiled for one signature: a second one (a literal argument,
a read-only array where another caller passes a writable one) compiles it again, and the
trial's compilation is a third of a cold start (benchmarks/README.md, "The first minute")."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

_PROBE = r"""
import json, sys, tempfile
from coevo.cli import main
import coevo
out = tempfile.mkdtemp()
main(["run", "bilat-pool-1", "--set", "pool_size=12", "--set", "individuals=24",
      "--set", "summary_every=12", "--out", out + "/single"])
main(["run", "hosts-parasites-mean", "--set", "critters.pool_size=12", "--set",
      "layouts.pool_size=4", "--set", "epochs=1", "--set", "critters.batch_size=6",
      "--set", "layouts.batch_size=2", "--out", out + "/coevo"])
main(["run", "hosts-parasites-novelty", "--set", "critters.pool_size=12", "--set",
      "layouts.pool_size=4", "--set", "epochs=1", "--set", "critters.batch_size=6",
      "--set", "layouts.batch_size=2", "--out", out + "/described"])
coevo.simulate("(turn 0.05)", "bilateral")
coevo.simulate_batch(["(turn 0.05)", "(look-for-obstacle 0.1)"], "bilateral")
from numba.core.registry import CPUDispatcher
from coevo.engine import numba_engine as ne
many = {}
for name, mod in sorted(sys.modules.items()):
    if name.startswith("coevo"):
        for fn, obj in vars(mod).items():
            if (isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == name
                    and len(obj.signatures) > 1):
                many[f"{name}.{fn}"] = [str(s) for s in obj.signatures]
import importlib
from coevo.ahead import AHEAD
ahead = {}
for k in sorted({k for ks in AHEAD.values() for k in ks}):
    mod, _, fn = k.partition(":")
    m = importlib.import_module(mod)
    ahead[k] = [str(s) for s in getattr(m, fn).signatures] == [str(m.SIGNATURES[fn])]
json.dump({"many": many, "trial": len(ne.run_trial.overloads),
           "runner": len(ne.run_range.overloads), "ahead": ahead}, sys.stdout)
"""


@pytest.mark.slow
def test_a_run_compiles_each_kernel_once_and_the_trial_once():
    done = subprocess.run([sys.executable, "-c", _PROBE], capture_output=True, text=True,
                          check=True)
    got = json.loads(done.stdout.strip().splitlines()[-1])
    assert got["trial"] == 1 and got["runner"] == 1
    assert got["many"] == {}
    # what a cold start compiles ahead, by declared signature, is what the runs call
    assert got["ahead"] and all(got["ahead"].values()), got["ahead"]
