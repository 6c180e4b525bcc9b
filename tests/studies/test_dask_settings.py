"""The local cluster is made with dask's background chores off or slowed (``QUIET_DASK``),
and the environment variables given to hand-started ``dask`` processes say the same."""

from __future__ import annotations

import dask
import distributed
import pytest

from coevo.studies import sweep


class _ClusterMadeError(Exception):
    """Raised by the stand-in cluster once it has seen the settings it was made under."""


def test_the_local_cluster_is_made_under_the_quiet_settings(monkeypatch):
    seen = {}

    def cluster(**kw):
        seen.update({k: dask.config.get(k) for k in sweep.QUIET_DASK})
        seen["env"] = kw.get("env")
        raise _ClusterMadeError

    monkeypatch.setattr(distributed, "LocalCluster", cluster)
    with pytest.raises(_ClusterMadeError), sweep._client(None, 1):
        pass
    assert {k: seen[k] for k in sweep.QUIET_DASK} == sweep.QUIET_DASK
    assert seen["env"] == {"NUMBA_NUM_THREADS": "1"}
    # and only while it is made and used: the caller's own settings are back afterwards
    assert dask.config.get("distributed.worker.profile.enabled") is not False


def test_the_environment_variables_are_the_settings():
    got = dask.config.collect_env(sweep.quiet_dask_env())
    for key, value in sweep.QUIET_DASK.items():
        node = got
        for part in key.split("."):
            node = node[part.replace("-", "_")] if part not in node else node[part]
        assert node == value, key
