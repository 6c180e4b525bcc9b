"""Atomic files: a write that fails part-way leaves the old file whole and no temporary."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from coevo.runs import io


def test_a_failed_parquet_write_leaves_the_old_file(tmp_path):
    p = tmp_path / "t.parquet"
    good = pd.DataFrame({"a": [1, 2, 3]})
    io.write_parquet(p, good)
    bad = pd.DataFrame({"a": [1, "x", 3.5]})  # PyArrow refuses a column of mixed types
    with pytest.raises(Exception, match="Conversion failed|mixed|Expected"):
        io.write_parquet(p, bad)
    pd.testing.assert_frame_equal(pd.read_parquet(p), good)
    assert sorted(x.name for x in tmp_path.iterdir()) == ["t.parquet"]


def test_a_write_interrupted_part_way_leaves_the_old_file(tmp_path):
    p = tmp_path / "state.json"
    io.write_json(p, {"born": 50})

    def half_then_fail(f):
        f.write(b'{"born": 1')
        raise KeyboardInterrupt  # Ctrl-C, or a full disk, in the middle of the write

    with pytest.raises(KeyboardInterrupt):
        io.atomic_write(p, half_then_fail)
    assert json.loads(p.read_text()) == {"born": 50}
    assert sorted(x.name for x in tmp_path.iterdir()) == ["state.json"]


def test_the_new_content_replaces_the_old(tmp_path):
    p = tmp_path / "sub" / "best.txt"
    io.write_text(p, "(turn 0.05)\n")
    io.write_text(p, "0\n")
    assert p.read_text() == "0\n"
