"""Suite-wide: the files that hold ``slow`` tests run first, the most slow tests first.

With ``-n auto`` (the README's test command) each worker takes one file at a time
(``--dist loadfile``, in pyproject.toml), in collection order; putting the files with the
long end-to-end tests first lets the two workers share them instead of one worker ending
on them alone. Serially it only changes the order of the files.
"""

from __future__ import annotations

from collections import Counter

import pytest


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    slow = Counter(item.path for item in items if item.get_closest_marker("slow"))
    items.sort(key=lambda item: -slow[item.path])  # stable: the order within a file is kept
