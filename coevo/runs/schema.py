"""Declared tables: every table a run writes, its columns, their dtypes and meanings.

Writers build their frames through :meth:`Table.frame` (which checks the rows against the
declaration) so that what a run writes and what this module says cannot drift apart; the
README's table section is :func:`markdown` (a test holds it equal). A column whose name
holds ``{k}`` is repeated per fitness case, ``k = 0, 1, ...``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pandas as pd
import pyarrow as pa


class SchemaError(ValueError):
    """Rows that do not match their table's declaration."""


@dataclass(frozen=True)
class Column:
    name: str
    dtype: str  # "int64", "float64", "bool" or "str"
    meaning: str


@dataclass(frozen=True)
class Table:
    """One table of a run kind: its name, what one row is, and its columns in order."""

    kind: str
    name: str
    row: str
    columns: tuple[Column, ...]

    def names(self, n_cases: int = 0) -> list[str]:
        out = []
        for c in self.columns:
            if "{k}" in c.name:
                out += [c.name.format(k=k) for k in range(n_cases)]
            else:
                out.append(c.name)
        return out

    def dtypes(self, n_cases: int = 0) -> dict[str, str]:
        out = {}
        for c in self.columns:
            names = [c.name.format(k=k) for k in range(n_cases)] if "{k}" in c.name \
                else [c.name]
            out.update(dict.fromkeys(names, c.dtype))
        return out

    def frame(self, data: list[dict] | dict | pd.DataFrame, n_cases: int = 0) -> pd.DataFrame:
        """A DataFrame of ``data`` (rows, columns or a frame) in declared order and dtypes;
        SchemaError if a column is missing, extra or of another type."""
        df = data if isinstance(data, pd.DataFrame) else pd.DataFrame(data)
        want = self.dtypes(n_cases)
        if df.empty and not len(df.columns):
            df = pd.DataFrame({c: pd.Series(dtype=_PANDAS[t]) for c, t in want.items()})
        missing = [c for c in want if c not in df.columns]
        extra = [c for c in df.columns if c not in want]
        if missing or extra:
            raise SchemaError(f"table {self.kind}/{self.name}: missing columns {missing}, "
                              f"undeclared columns {extra}")
        df = df[list(want)]
        for c, t in want.items():
            if not _matches(df[c], t):
                if df.empty:
                    df = df.astype({c: _PANDAS[t]})
                    continue
                raise SchemaError(f"table {self.kind}/{self.name}: column {c!r} is "
                                  f"{df[c].dtype}, declared {t}")
        return df

    def arrow(self, data: list[dict] | dict | pd.DataFrame, n_cases: int = 0) -> pa.Table:
        """``data`` as the Arrow table ``frame(data).to_parquet`` writes (the same schema,
        pandas metadata included, and values), built straight from the columns where they
        are plainly of the declared types (numpy arrays of the declared dtype, lists or
        object arrays of one kind of scalar), and through :meth:`frame` otherwise (a
        DataFrame, rows with differing keys, a column of mixed or unexpected types, no
        rows but columns): so the same SchemaError for the same rows."""
        cols = _columns(data)
        if cols is not None and not cols:  # no rows, no columns: the declared empty table
            return _schema(self, n_cases).empty_table()
        want = self.dtypes(n_cases)
        if cols is not None:
            missing = [c for c in want if c not in cols]
            extra = [c for c in cols if c not in want]
            if missing or extra:
                raise SchemaError(f"table {self.kind}/{self.name}: missing columns "
                                  f"{missing}, undeclared columns {extra}")
            arrays = _arrays(cols, want)
            if arrays is not None:
                return pa.Table.from_arrays(arrays, schema=_schema(self, n_cases))
        return pa.Table.from_pandas(self.frame(data, n_cases), preserve_index=False)

    def check(self, df: pd.DataFrame, n_cases: int = 0) -> None:
        """SchemaError unless ``df`` has exactly the declared columns, in order, typed."""
        if list(df.columns) != self.names(n_cases):
            raise SchemaError(f"table {self.kind}/{self.name}: columns {list(df.columns)} are "
                              f"not the declared {self.names(n_cases)}")
        self.frame(df, n_cases)


_PANDAS = {"int64": "int64", "float64": "float64", "bool": "bool", "str": "str"}


def _matches(series: pd.Series, dtype: str) -> bool:
    if dtype == "str":
        textual = series.dtype == object or isinstance(series.dtype, pd.StringDtype)
        return textual and all(isinstance(v, str) for v in series.head(50))
    return str(series.dtype) == dtype


@lru_cache(maxsize=64)
def _schema(table: Table, n_cases: int) -> pa.Schema:
    """The Arrow schema (with its pandas metadata) of ``table``'s frames, as ``to_parquet``
    makes it: the same for any rows of the declared dtypes (a test holds it so)."""
    return pa.Schema.from_pandas(table.frame([], n_cases), preserve_index=False)


_ARROW = {"int64": pa.int64(), "float64": pa.float64(), "bool": pa.bool_(),
          "str": pa.large_string()}
#: what ``pandas.api.types.infer_dtype`` says of a list or object array that pandas turns
#: into a column of the declared dtype (anything else goes through Table.frame)
_INFERRED = {"int64": ("integer",), "float64": ("floating", "mixed-integer-float"),
             "bool": ("boolean",), "str": ("string",)}


def _columns(data) -> dict | None:
    """``data``'s columns by name, in the order a DataFrame of it has them; None when
    Table.frame must decide (a DataFrame, rows with differing keys, columns of differing
    lengths, no rows but columns)."""
    if isinstance(data, dict):
        lengths = {len(v) if isinstance(v, (list, np.ndarray)) else -1 for v in data.values()}
        if not data or (len(lengths) == 1 and min(lengths) > 0):
            return data
        return None
    if isinstance(data, list):
        if not data:
            return {}
        if not all(type(r) is dict for r in data):
            return None
        keys = list(data[0])
        if any(len(r) != len(keys) or r.keys() != data[0].keys() for r in data):
            return None
        return {k: [r[k] for r in data] for k in keys}
    return None


def _arrays(cols: dict, want: dict[str, str]) -> list[pa.Array] | None:
    """The Arrow arrays of ``cols`` in declared order, or None unless each column is
    plainly of its declared type (then Table.frame decides, and raises)."""
    out = []
    for c, t in want.items():
        v = cols[c]
        if isinstance(v, np.ndarray):
            if v.ndim != 1:
                return None
            if t != "str":
                if str(v.dtype) != t:
                    return None
                out.append(pa.array(v, type=_ARROW[t], from_pandas=True))
                continue
            if v.dtype != object:
                return None
        if pd.api.types.infer_dtype(v, skipna=False) not in _INFERRED[t]:
            return None
        if t != "str":
            try:
                v = np.asarray(v, dtype=t)
            except (OverflowError, ValueError, TypeError):  # an int beyond int64
                return None
        # from_pandas: NaN as null, as Table.from_pandas (what to_parquet calls) has it
        out.append(pa.array(v, type=_ARROW[t], from_pandas=True))
    return out


def _cols(*spec: tuple[str, str, str]) -> tuple[Column, ...]:
    return tuple(Column(*s) for s in spec)


#: an elite's cell in a MAP-Elites archive (both kinds' ``archive`` tables)
_ELITE_CELL = (("cell", "int64", "the archive's cell index (pyribs' integer index)"),
               ("index_0", "int64", "the cell's index along the first measure"),
               ("index_1", "int64", "the cell's index along the second measure"),
               ("measure_0", "float64", "the elite's first measure (map_elites.measures[0])"),
               ("measure_1", "float64",
                "the elite's second measure (map_elites.measures[1])"))
#: a diversity pool's archive at one moment (both kinds' ``archive_history`` tables)
_ARCHIVE_STATE = (("members", "int64", "archive members: elites (MAP-Elites) or archived "
                   "descriptors (novelty)"),
                  ("coverage", "float64", "share of the archive's cells filled (NaN for "
                   "novelty)"),
                  ("qd_score", "float64", "sum of the elites' fitness (NaN for novelty)"),
                  ("best_fitness", "float64", "the best fitness in the pool (the elites)"),
                  ("mean_fitness", "float64", "the pool's mean fitness"),
                  ("mean_novelty", "float64", "the pool's mean novelty (NaN for MAP-Elites)"))

_GENOME_STATS = (("mean_size", "float64", "mean genome size: program nodes (critters), "
                  "segments (layouts)"),
                 ("mean_material", "float64", "mean total segment length (layouts; NaN for "
                  "critters)"))

TABLES: dict[tuple[str, str], Table] = {(t.kind, t.name): t for t in (
    Table("evolve", "births", "one individual evaluated (the initial pool included)", _cols(
        ("id", "int64", "individual id, in birth order from 0"),
        ("parent_a", "int64", "id of the first parent (-1: initial pool)"),
        ("parent_b", "int64", "id of the second parent (-1: initial pool)"),
        ("birth", "int64", "birth index (equal to id in a single pool)"),
        ("size", "int64", "program nodes"),
        ("program", "str", "the program, Lisp text"),
        ("case{k}_score", "float64", "score of the trial on fitness case k"),
        ("case{k}_steps", "int64", "steps survived on fitness case k"),
        ("case{k}_cause", "str", "how the trial on case k ended: survived, collision, "
         "whiplash, error"),
        ("case{k}_cells", "int64", "coverage grid cells the trail on case k visited"),
        ("fitness", "float64", "the configured aggregate of the case scores"),
        ("inserted", "bool", "whether it entered the pool"),
        ("replaced", "int64", "id of the individual it replaced (-1: none)"))),
    Table("evolve", "summary", "the pool every summary_every individuals", _cols(
        ("individuals", "int64", "individuals evaluated so far"),
        ("best_fitness", "float64", "the best fitness in the pool"),
        ("mean_fitness", "float64", "the pool's mean fitness"),
        ("median_fitness", "float64", "the pool's median fitness"),
        ("best_id", "int64", "id of the best (the earliest-born among equals)"),
        ("best_size", "int64", "program nodes of the best"),
        ("mean_size", "float64", "mean program nodes in the pool"),
        ("best_program", "str", "the best program, Lisp text"),
        ("best_case{k}_score", "float64", "the best's score on fitness case k"))),
    Table("evolve", "archive", "one elite of a MAP-Elites run's archive (pool = "
          "\"map_elites\"), at the last checkpoint", _cols(
        *_ELITE_CELL,
        ("fitness", "float64", "the elite's fitness"),
        ("id", "int64", "the elite's individual id (the births table's)"),
        ("program", "str", "the elite's program, Lisp text"))),
    Table("evolve", "archive_history", "a novelty or MAP-Elites run's archive every "
          "summary_every individuals", _cols(
        ("individuals", "int64", "individuals evaluated so far"),
        *_ARCHIVE_STATE)),
    Table("coevolve", "births", "one newborn of either pool (epoch 0: the initial pools)",
          _cols(
        ("pool", "str", "critter or layout"),
        ("id", "int64", "individual id within its pool, in birth order from 0"),
        ("epoch", "int64", "epoch of birth (0: initial pool)"),
        ("birth", "int64", "birth index within its pool"),
        ("parent_a", "int64", "id of the first parent (-1: initial pool)"),
        ("parent_b", "int64", "id of the second parent (-1: initial pool)"),
        ("genome", "str", "program as Lisp text, or layout segments as JSON"),
        ("size", "int64", "program nodes, or layout segments"),
        ("material", "float64", "layout: total segment length (NaN for critters)"),
        ("encounters", "int64", "encounters played at birth"),
        ("fitness", "float64", "aggregate of the newborn's first encounters' scores"),
        ("replaced", "int64", "id of the individual it replaced (-1: none)"))),
    Table("coevolve", "encounters", "one trial: a critter on a layout from one start", _cols(
        ("encounter", "int64", "encounter index, from 0"),
        ("epoch", "int64", "epoch it was played in"),
        ("initiator", "str", "whose newborn it was played for: initial, critter, layout"),
        ("critter_id", "int64", "the critter"),
        ("layout_id", "int64", "the layout"),
        ("start_x", "float64", "start pose x"),
        ("start_y", "float64", "start pose y"),
        ("start_heading", "float64", "start heading, revolutions"),
        ("steps", "int64", "steps survived"),
        ("cause", "str", "survived, collision, whiplash or error"),
        ("cells", "int64", "coverage grid cells the critter's trail visited"),
        ("score", "float64", "the critter's score"),
        ("layout_score", "float64", "the layout's score (1 - score, or reduced virulence)"))),
    Table("coevolve", "epochs", "one pool at the end of one epoch", _cols(
        ("pool", "str", "critter or layout"),
        ("epoch", "int64", "epoch (0: the initial pools)"),
        ("best", "float64", "best fitness"),
        ("median", "float64", "median fitness"),
        ("mean", "float64", "mean fitness"),
        ("diversity", "float64", "Rosca's fitness entropy, bits over 100 classes"),
        ("champion_id", "int64", "id of the best (the earliest-born among equals)"),
        ("births", "int64", "births so far, initial pool included"),
        ("mean_encounters", "float64", "mean encounters recorded per member"),
        *_GENOME_STATS,
        ("rejections", "int64", "offspring rejected this epoch (invalid or duplicate)"))),
    Table("coevolve", "rejections", "offspring rejected in one epoch for one reason", _cols(
        ("pool", "str", "critter or layout"),
        ("epoch", "int64", "epoch"),
        ("reason", "str", "validity rule broken, or duplicate"),
        ("count", "int64", "how many"))),
    Table("coevolve", "archive", "one elite of a MAP-Elites critter pool's archive "
          "(critters.pool = \"map_elites\"), at the last epoch written", _cols(
        ("pool", "str", "the critter pool"),
        ("epoch", "int64", "the epoch at whose end the archive was taken"),
        *_ELITE_CELL,
        ("fitness", "float64", "the elite's fitness (the aggregate of its record then)"),
        ("id", "int64", "the elite's individual id (the births table's)"),
        ("program", "str", "the elite's program, Lisp text"))),
    Table("coevolve", "archive_history", "a novelty or MAP-Elites critter pool's archive at "
          "the end of one epoch", _cols(
        ("pool", "str", "the critter pool"),
        ("epoch", "int64", "epoch (0: the initial pools)"),
        ("individuals", "int64", "the pool's births so far, initial pool included"),
        *_ARCHIVE_STATE)),
)}


#: The encounters table of a run with more than one pool of a role (``[pools.NAME]``): the
#: coevolution's columns, then the two pools of each encounter (ids are ids within a pool).
ENCOUNTERS_OF_POOLS = Table(
    "coevolve", "encounters", "one trial: a critter of one pool on a layout of another",
    TABLES[("coevolve", "encounters")].columns + _cols(
        ("critter_pool", "str", "the critter's pool"),
        ("layout_pool", "str", "the layout's pool")))


def table(kind: str, name: str) -> Table:
    try:
        return TABLES[(kind, name)]
    except KeyError:
        raise SchemaError(f"no table {name!r} is declared for runs of kind {kind!r}") from None


def tables_of(kind: str) -> list[Table]:
    return [t for (k, _), t in TABLES.items() if k == kind]


def markdown() -> str:
    """The README's table section: every declared table and column."""
    out = []
    for t in TABLES.values():
        out.append(f"**`{t.name}`** ({t.kind} runs): {t.row}.\n")
        out.append("| column | dtype | meaning |")
        out.append("|---|---|---|")
        out += [f"| `{c.name}` | {c.dtype} | {c.meaning} |" for c in t.columns]
        out.append("")
    return "\n".join(out).rstrip() + "\n"
