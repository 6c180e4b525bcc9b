"""Table parts written straight through Arrow (``Table.arrow``) are the files the pandas
path (``Table.frame(rows).to_parquet``) wrote: byte for byte, read back to the same frames,
with the same SchemaErrors for rows that do not match their declaration."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

import coevo.runs.coevolve as coevolve
import coevo.runs.single as single
from coevo.cli import main
from coevo.runs.schema import SchemaError, Table, table
from coevo.runs.tables import read_table, write_part, write_rows

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments"


def old_bytes(tab: Table, rows, n_cases: int = 0) -> bytes:
    buf = io.BytesIO()
    tab.frame(rows, n_cases).to_parquet(buf, index=False)
    return buf.getvalue()


def new_bytes(tab: Table, rows, n_cases: int = 0) -> bytes:
    buf = io.BytesIO()
    pq.write_table(tab.arrow(rows, n_cases), buf, compression="snappy")
    return buf.getvalue()


def read(data: bytes) -> pd.DataFrame:
    return pd.read_parquet(io.BytesIO(data))


def assert_same_file(tab: Table, rows, n_cases: int = 0) -> None:
    old, new = old_bytes(tab, rows, n_cases), new_bytes(tab, rows, n_cases)
    a, b = read(old), read(new)
    assert list(a.columns) == list(b.columns) == tab.names(n_cases)
    assert a.dtypes.to_dict() == b.dtypes.to_dict()
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    assert old == new


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The rows a tiny run of each kind handed to its table writer, and its folder."""
    tmp = tmp_path_factory.mktemp("writer")
    kept: list = []
    mp = pytest.MonkeyPatch()
    real_part, real_rows = coevolve.write_part, single.write_rows

    def part(out, tab, e, rows):
        kept.append((tab, rows, 0))
        real_part(out, tab, e, rows)

    def rows_(path, tab, rows, n_cases=0):
        kept.append((tab, rows, n_cases))
        real_rows(path, tab, rows, n_cases)

    mp.setattr(coevolve, "write_part", part)
    mp.setattr(single, "write_rows", rows_)
    try:
        co, sg = tmp / "co", tmp / "single"
        assert main(["run", str(EXP / "hosts-parasites-mean.toml"), "--out", str(co),
                     "--set", "epochs=2", "--set", "critters.pool_size=60",
                     "--set", "layouts.pool_size=12"]) == 0
        assert main(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(sg),
                     "--set", "pool_size=20", "--set", "individuals=90",
                     "--set", "summary_every=20", "--set", "batch_size=7"]) == 0
    finally:
        mp.undo()
    return kept, co, sg


def test_a_runs_rows_write_the_same_files(written):
    kept, _, _ = written
    names = {(t.kind, t.name) for t, _, _ in kept}
    assert names == {("coevolve", n) for n in coevolve.TABLES} | {("evolve", "births"),
                                                                   ("evolve", "summary")}
    for tab, rows, n_cases in kept:
        assert_same_file(tab, rows, n_cases)


def test_a_runs_rows_take_the_direct_path(written, monkeypatch):
    kept, _, _ = written

    def no_frame(*a, **k):
        raise AssertionError("went through Table.frame")

    monkeypatch.setattr(Table, "frame", no_frame)
    for tab, rows, n_cases in kept:
        if len(rows):
            tab.arrow(rows, n_cases)


def test_written_tables_read_back_as_through_pandas(written, tmp_path):
    """Each run's tables, written again from the same rows through the pandas path, read
    back (read_table) to the same frames."""
    kept, co, sg = written
    old = tmp_path / "old"
    counts: dict = {}
    for tab, rows, n_cases in kept:
        i = counts[tab.kind, tab.name] = counts.get((tab.kind, tab.name), -1) + 1
        folder = old / tab.kind
        if tab.kind == "evolve" and tab.name == "summary":  # one file, rewritten each flush
            target = folder / "summary.parquet"
        else:
            target = folder / f"{tab.name}.parquet" / f"part-{i:05d}.parquet"
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(old_bytes(tab, rows, n_cases))
    for kind, folder, names in (("coevolve", co, coevolve.TABLES),
                                ("evolve", sg, ("births", "summary"))):
        for name in names:
            a, b = read_table(old / kind, name), read_table(folder, name)
            assert a.dtypes.to_dict() == b.dtypes.to_dict()
            pd.testing.assert_frame_equal(a, b, check_exact=True)


REJ = table("coevolve", "rejections")
GOOD = {"pool": "layout", "epoch": 1, "reason": "material", "count": 3}


def _same_outcome(tab: Table, rows, n_cases: int = 0) -> None:
    """Either both paths refuse ``rows`` with the same error (SchemaError: the same
    message), or both write the same file."""
    try:
        old = old_bytes(tab, rows, n_cases)
    except Exception as e:
        with pytest.raises(type(e)) as new:
            tab.arrow(rows, n_cases)
        if isinstance(e, SchemaError):
            assert str(new.value) == str(e)
        return
    assert new_bytes(tab, rows, n_cases) == old
    assert_same_file(tab, rows, n_cases)


@pytest.mark.parametrize("rows", [
    [GOOD],
    [GOOD, {**GOOD, "count": np.int64(4)}],
    [],
    {},
    [{**GOOD, "extra": 1}],
    [{k: v for k, v in GOOD.items() if k != "count"}],
    [{**GOOD, "count": 2.5}],
    [{**GOOD, "count": True}],
    [GOOD, {**GOOD, "count": True}],
    [{**GOOD, "count": 2**64}],
    [{**GOOD, "count": None}],
    [{**GOOD, "reason": None}],
    [{**GOOD, "reason": 3}],
    [GOOD, {k: v for k, v in GOOD.items() if k != "count"}],  # keys differ between rows
    [GOOD, {"count": 1, "reason": "x", "epoch": 2, "pool": "critter"}],  # another order
    {"pool": np.array(["a", "b"], dtype=object), "epoch": np.array([1, 2]),
     "reason": ["x", "y"], "count": np.array([1, 2], dtype=np.int32)},
    {"pool": np.array(["a", "b"]), "epoch": np.array([1, 2]),
     "reason": ["x", "y"], "count": np.array([1, 2])},
    {"pool": np.array(["a", None], dtype=object), "epoch": np.array([1, 2]),
     "reason": ["x", "y"], "count": np.array([1, 2])},
    {"pool": np.array([], dtype=object), "epoch": np.array([], dtype=np.int64),
     "reason": [], "count": np.array([], dtype=np.float64)},
    {"pool": ["a"], "epoch": [1], "reason": ["x"], "count": [1, 2]},
    pd.DataFrame([GOOD]),
], ids=lambda r: repr(r)[:40])
def test_mismatched_rows_fail_as_before(rows):
    _same_outcome(REJ, rows)


def test_floats_ints_and_bools_as_the_pandas_path_has_them():
    tab = table("coevolve", "epochs")
    row = {"pool": "critter", "epoch": 0, "best": 1.0, "median": 0.5, "mean": 1,
           "diversity": math.nan, "champion_id": 3, "births": 10, "mean_encounters": 5.0,
           "mean_size": np.float64(2.5), "mean_material": math.inf, "rejections": 0}
    _same_outcome(tab, [row])  # "mean" an int in a float column: refused by both
    _same_outcome(tab, [row, {**row, "mean": 0.5}])  # ints and floats: float64
    _same_outcome(tab, [{**row, "mean": 0.5}, {**row, "mean": -0.0, "best": math.nan}])
    births = table("evolve", "births")
    n = 3
    cols = {"id": np.arange(n), "parent_a": np.full(n, -1), "parent_b": np.full(n, -1),
            "birth": np.arange(n), "size": np.array([1, 2, 3]),
            "program": ["(a)", "(b)", "(c)"],
            "case0_score": np.array([0.5, math.nan, 1.0])[::1],
            "case0_steps": np.arange(6)[::2],  # strided
            "case0_cause": np.array(["a", "b", "c"], dtype=object),
            "case0_cells": np.arange(n), "fitness": np.zeros(n),
            "inserted": np.array([True, False, True]), "replaced": np.full(n, -1)}
    _same_outcome(births, cols, 1)
    _same_outcome(births, {**cols, "inserted": np.array([1, 0, 1])}, 1)
    _same_outcome(births, {**cols, "inserted": [True, False, np.True_]}, 1)
    _same_outcome(births, {**cols, "fitness": np.zeros(n, dtype=np.float32)}, 1)


def test_write_part_and_write_rows(tmp_path):
    write_part(tmp_path, REJ, 3, [GOOD])
    f = tmp_path / "rejections.parquet" / "part-00003.parquet"
    assert f.read_bytes() == old_bytes(REJ, [GOOD])
    write_rows(tmp_path / "x.parquet", REJ, [])
    assert (tmp_path / "x.parquet").read_bytes() == old_bytes(REJ, [])
    with pytest.raises(SchemaError, match="'count' is float64, declared int64"):
        write_part(tmp_path, REJ, 4, [{**GOOD, "count": 2.5}])
    assert not (tmp_path / "rejections.parquet" / "part-00004.parquet").exists()
    assert [p.name for p in (tmp_path / "rejections.parquet").iterdir()] == ["part-00003.parquet"]
