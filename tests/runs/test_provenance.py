"""Every run.json says what produced the run: code, environment, command, machine, times."""

from __future__ import annotations

import hashlib
import importlib.metadata as md
import json
import os
import socket
import sys
from pathlib import Path

import coevo
from coevo.cli import main
from coevo.runs.provenance import KEYS, dependencies

EXP = Path(__file__).resolve().parents[2] / "coevo" / "experiments"


def test_a_tiny_runs_provenance_matches_the_environment(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(EXP / "bilat-pool-1.toml"), "--out", str(out), "--set",
                 "pool_size=12", "--set", "individuals=24", "--set", "summary_every=12"]) == 0
    prov = json.loads((out / "run.json").read_text())["provenance"]
    assert set(prov) == set(KEYS)
    assert prov["coevo"] == coevo.__version__
    assert set(prov["packages"]) == set(dependencies())
    assert {"numpy", "numba", "shapely", "pandas"} <= set(prov["packages"])
    for name, version in prov["packages"].items():
        assert version == md.version(name), name
    assert prov["python"] == ".".join(map(str, sys.version_info[:3]))
    assert prov["host"] == socket.gethostname() and prov["cpus"] == os.cpu_count()
    assert prov["threads"] >= 1
    assert prov["command"] == sys.argv
    assert prov["started"] <= prov["finished"] and prov["finished"].endswith("+00:00")
    assert prov["config_sha256"] == hashlib.sha256((out / "config.toml").read_bytes()
                                                   ).hexdigest()
    if (Path(coevo.__file__).resolve().parents[1] / ".git").exists():
        assert len(prov["commit"]) == 40 and isinstance(prov["dirty"], bool)
