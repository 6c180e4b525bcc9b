"""Tables written in parts: ``<run>/<name>.parquet/part-<epoch>.parquet``, one per epoch.

Each part is written atomically, and a resumed run first deletes the parts its checkpoint
does not cover, so rows are never duplicated; :func:`read_table` reads the parts in order
(``pandas.read_parquet`` on the folder works too). Every part is checked against its
declared schema (:mod:`coevo.runs.schema`) before it is written.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

from coevo.runs.folder import RunFolder
from coevo.runs.io import atomic_write
from coevo.runs.schema import Table


def part_path(run_dir: Path, name: str, index: int) -> Path:
    return RunFolder(run_dir).table(name) / f"part-{index:05d}.parquet"


def write_rows(path: str | Path, table: Table, rows: list[dict] | dict | pd.DataFrame,
               n_cases: int = 0) -> None:
    """Write ``rows`` (row dicts, columns or a frame) as ``table`` atomically: the file
    ``write_parquet(path, table.frame(rows, n_cases))`` writes, built without the frame
    where the columns allow (:meth:`Table.arrow`; SchemaError as ``frame``)."""
    data = table.arrow(rows, n_cases)
    # what DataFrame.to_parquet passes (pandas' default compression)
    atomic_write(Path(path), lambda f: pq.write_table(data, f, compression="snappy"))


def write_part(run_dir: Path, table: Table, index: int, rows: list[dict] | dict | pd.DataFrame
               ) -> None:
    write_rows(part_path(run_dir, table.name, index), table, rows)


def parts(run_dir: Path, name: str) -> list[Path]:
    folder = RunFolder(run_dir).table(name)
    return sorted(folder.glob("part-*.parquet")) if folder.is_dir() else []


def read_table(run_dir: str | Path, name: str) -> pd.DataFrame:
    """A table of a run folder as one DataFrame: its parts in order, or a single Parquet
    file of that name (single-pool runs, and the consolidated reference results)."""
    single = RunFolder(run_dir).table(name)
    if single.is_file():
        return pd.read_parquet(single)
    files = parts(Path(run_dir), name)
    if not files:
        raise FileNotFoundError(f"{run_dir}: no table {name!r}")
    frames = [pd.read_parquet(f) for f in files]
    frames = [f for f in frames if len(f)] or frames[:1]
    return pd.concat(frames, ignore_index=True)


def drop_parts_after(run_dir: Path, name: str, index: int) -> None:
    """Delete the parts after ``index`` (and any temporary file a kill left behind)."""
    folder = RunFolder(run_dir).table(name)
    if not folder.is_dir():
        return
    for f in folder.iterdir():
        stale_tmp = f.name.startswith(".") and f.name.endswith(".tmp")
        later = f.name.startswith("part-") and int(f.stem.split("-")[1]) > index
        if stale_tmp or later:
            f.unlink()
