"""coevo.lazy: a package's names load on first use, are listed before, and a name it does
not have is an AttributeError naming the package; ``coevo`` and ``coevo.studies`` use it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from helpers import ROOT

from coevo.lazy import lazy_names


def test_a_lazy_name_loads_its_module_when_read():
    namespace = {"here": 1}
    getattr_, dir_ = lazy_names("pkg", namespace, {"dumps": "json"})
    assert dir_() == ["dumps", "here"]
    assert getattr_("dumps") is json.dumps
    with pytest.raises(AttributeError, match="module 'pkg' has no attribute 'loads'"):
        getattr_("loads")


def test_importing_the_packages_does_not_import_pandas():
    code = ("import sys, coevo, coevo.studies, coevo.studies.command; "
            "before = 'pandas' in sys.modules; coevo.studies.read_study; coevo.read_table; "
            "print(before, 'pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout
    assert out.split() == ["False", "True"]
