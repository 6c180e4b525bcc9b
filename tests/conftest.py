"""Suite-wide: how pytest-xdist shares the files out, and the files that hold ``slow``
tests first, the most slow tests first.

With ``-n auto`` (the README's test command) and no ``--dist`` of one's own, each worker
takes one file at a time (``--dist loadfile``: a module's shared tiny run is made once), in
collection order (``--no-loadscope-reorder``); putting the files with the long end-to-end
tests first lets the workers share them instead of one worker ending on them alone. Set
here rather than in pyproject.toml's ``addopts`` so that pytest still runs where
pytest-xdist is not installed. Serially only the order of the files changes.
"""

from __future__ import annotations

import os
import sys
from collections import Counter

import pytest

# Bytecode is cached even where PYTHONDONTWRITEBYTECODE is set (this machine sets it): the
# suite starts dozens of Python processes (runs, sweeps' workers, scripts), and each
# compiled the package's sources again, and each pytest worker its test files. Set before
# the workers start, so that they and every process they start inherit it.
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
sys.dont_write_bytecode = False


@pytest.hookimpl(tryfirst=True)
def pytest_cmdline_main(config: pytest.Config) -> None:
    opt = config.option
    if getattr(opt, "numprocesses", None) and opt.dist == "no":
        opt.dist = "loadfile"
        opt.loadscopereorder = False


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    slow = Counter(item.path for item in items if item.get_closest_marker("slow"))
    items.sort(key=lambda item: -slow[item.path])  # stable: the order within a file is kept
