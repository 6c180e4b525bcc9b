"""Declared tables: what a run writes is what coevo.runs.schema declares, and the README's
table section is the declaration."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from coevo.cli import main
from coevo.runs.schema import TABLES, SchemaError, markdown, table, tables_of
from coevo.runs.tables import read_table

ROOT = Path(__file__).resolve().parents[2]
EXP = ROOT / "coevo" / "experiments"


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, tuple[Path, int]]:
    """A quick run of each kind: folder and number of fitness cases."""
    tmp = tmp_path_factory.mktemp("schema")
    single = tmp / "single"
    assert main(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(single),
                 "--set", "pool_size=20", "--set", "individuals=60",
                 "--set", "summary_every=20"]) == 0
    co = tmp / "co"
    assert main(["run", str(EXP / "hosts-parasites-mean.toml"), "--out", str(co),
                 "--set", "critters.pool_size=20", "--set", "layouts.pool_size=6",
                 "--set", "epochs=2", "--set", "critters.batch_size=7"]) == 0
    elites = tmp / "elites"  # a MAP-Elites pool writes the archive's tables too
    assert main(["run", str(EXP / "bilat-repeat-1.toml"), "--out", str(elites),
                 "--set", "pool_size=20", "--set", "individuals=60",
                 "--set", "summary_every=20", "--set", "pool=map_elites"]) == 0
    co_elites = tmp / "co_elites"  # and a coevolution's MAP-Elites critter pool
    assert main(["run", str(EXP / "hosts-parasites-map-elites.toml"), "--out",
                 str(co_elites), "--set", "critters.pool_size=20", "--set",
                 "layouts.pool_size=6", "--set", "epochs=2", "--set",
                 "critters.batch_size=7"]) == 0
    return {"evolve": (single, 3), "coevolve": (co, 0), "map_elites": (elites, 3),
            "co_map_elites": (co_elites, 0)}


#: tables that only some runs of a kind write, and the run of the fixture that does
ONLY = {("evolve", "archive"): "map_elites", ("evolve", "archive_history"): "map_elites",
        ("coevolve", "archive"): "co_map_elites",
        ("coevolve", "archive_history"): "co_map_elites"}


@pytest.mark.parametrize("key", sorted(TABLES), ids=lambda k: "/".join(k))
def test_declared_columns_are_what_a_run_writes(runs, key):
    kind, name = key
    folder, n_cases = runs[ONLY.get(key, kind)]
    df = read_table(folder, name)
    t = table(kind, name)
    assert list(df.columns) == t.names(n_cases)
    t.check(df, n_cases)  # dtypes too
    assert len(df) > 0


def test_every_kind_declares_the_tables_it_writes(runs):
    from coevo.runs.kinds import RUN_KINDS, run_kind

    for name in RUN_KINDS.names() or ["evolve", "coevolve"]:
        kind = run_kind(name)
        assert sorted(kind.tables) == sorted(t.name for t in tables_of(name))
        folder, _ = runs[name]
        written = sorted(p.name.removesuffix(".parquet") for p in folder.glob("*.parquet"))
        assert written == sorted(t for t in kind.tables if (name, t) not in ONLY)
        for (k, t), run in ONLY.items():
            if k == name:
                assert runs[run][0].joinpath(f"{t}.parquet").exists(), t


def test_writer_refuses_rows_that_do_not_match():
    t = table("coevolve", "rejections")
    good = [{"pool": "layout", "epoch": 1, "reason": "material", "count": 3}]
    assert list(t.frame(good).columns) == ["pool", "epoch", "reason", "count"]
    with pytest.raises(SchemaError, match="undeclared columns \\['extra'\\]"):
        t.frame([{**good[0], "extra": 1}])
    with pytest.raises(SchemaError, match="missing columns \\['count'\\]"):
        t.frame([{k: v for k, v in good[0].items() if k != "count"}])
    with pytest.raises(SchemaError, match="'count' is float64"):
        t.frame([{**good[0], "count": 2.5}])
    empty = t.frame([])
    assert len(empty) == 0 and str(empty["count"].dtype) == "int64"


def test_per_case_columns_expand():
    t = table("evolve", "births")
    names = t.names(2)
    assert "case0_score" in names and "case1_cause" in names and "case2_score" not in names


def test_readme_table_section_is_the_declaration():
    text = (ROOT / "README.md").read_text()
    start, end = "<!-- tables:start -->\n", "<!-- tables:end -->"
    assert start in text and end in text
    section = text.split(start, 1)[1].split(end, 1)[0]
    assert section.strip() == markdown().strip(), \
        "README table section is stale: python -c 'import coevo.runs.schema as s; " \
        "print(s.markdown())'"


def test_table_frames_have_declared_dtypes(runs):
    folder, _ = runs["coevolve"]
    enc = read_table(folder, "encounters")
    assert enc["steps"].dtype == "int64" and enc["score"].dtype == "float64"
    assert pd.api.types.is_string_dtype(enc["cause"])
