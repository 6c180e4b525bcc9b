"""The checkpoint codec: a pool's state (one dataclass,
:class:`~coevo.pools.contract.PoolState`) as JSON-ready data (exact little-endian arrays in
base64), and back, from this form or from the nested lists an earlier version wrote.

A pool of the driver (:mod:`coevo.driver`) gives its state as a ``PoolState`` (a cheap
snapshot, genomes already encoded by its species) and loads one; this module is the one
place that turns it into a checkpoint's data and back (see ``docs/driver.md``).
"""

from __future__ import annotations

import base64
from itertools import chain

import numpy as np

from coevo.pools.contract import PoolState


def pack_array(a, dtype: str) -> str:
    """``a`` as ``dtype`` (little-endian, e.g. ``"<f8"``), its bytes in base64: exact."""
    return base64.b64encode(np.ascontiguousarray(a, dtype=dtype).tobytes()).decode("ascii")


def unpack_array(text: str, dtype: str) -> np.ndarray:
    """The array :func:`pack_array` packed as ``dtype`` (read-only)."""
    return np.frombuffer(base64.b64decode(text, validate=True), dtype=dtype)


def pack_flat(lengths, opponents, scores) -> dict:
    """Members' records, one after another (``lengths``: each member's), as
    ``{"lengths", "opponents", "scores"}``: int64, int64 and float64 (:func:`pack_array`)."""
    return {"lengths": pack_array(lengths, "<i8"), "opponents": pack_array(opponents, "<i8"),
            "scores": pack_array(scores, "<f8")}


def pack_records(records: list[list[tuple[int, float]]]) -> dict:
    """:func:`pack_flat` of members' records given as lists of ``(opponent id, score)``."""
    lengths = np.fromiter(map(len, records), dtype=np.int64, count=len(records))
    flat = list(chain.from_iterable(records))
    opponents, scores = zip(*flat, strict=True) if flat else ((), ())
    return pack_flat(lengths, np.array(opponents, dtype=np.int64),
                     np.array(scores, dtype=np.float64))


def unpack_records(data) -> tuple[list[list[tuple[int, float]]], list[list[float]]]:
    """The records and their scores alone, from :func:`pack_records`'s form or from a list
    per member of ``[opponent, score]`` pairs (the checkpoint of an earlier version)."""
    if not isinstance(data, dict):
        records = [[(int(o), float(s)) for o, s in rec] for rec in data]
        return records, [[s for _, s in rec] for rec in records]
    lengths = unpack_array(data["lengths"], "<i8")
    opponents = unpack_array(data["opponents"], "<i8").tolist()
    scores = unpack_array(data["scores"], "<f8").tolist()
    if len(opponents) != len(scores) or int(lengths.sum()) != len(scores) \
            or (lengths < 0).any():
        raise ValueError(f"records: {len(opponents)} opponents, {len(scores)} scores and "
                         f"lengths summing to {int(lengths.sum())} do not agree")
    ends = np.cumsum(lengths).tolist()
    starts = [0, *ends[:-1]] if ends else []
    values = [scores[a:b] for a, b in zip(starts, ends, strict=True)]
    records = [list(zip(opponents[a:b], v, strict=True))
               for a, b, v in zip(starts, ends, values, strict=True)]
    return records, values


def pack_pool(st: PoolState) -> dict:
    """A pool's state as the checkpoint's JSON-ready data: fitness and records as exact
    arrays in base64 (not nested lists of decimal floats, which cost most of a checkpoint's
    encoding); the genomes as the species encoded them."""
    records = st.records
    packed = pack_flat(*records) if isinstance(records, tuple) else pack_records(records)
    out = {"genomes": list(st.genomes), "ids": list(st.ids),
           "fitness": pack_array(st.fitness, "<f8"), "records": packed,
           "hof": [dict(h) for h in st.hof], "hof_genomes": list(st.hof_genomes),
           "next_id": st.next_id, "births": st.births}
    if st.extra:  # a pool of its own kind (novelty, MAP-Elites): only then, so the
        out["extra"] = pack_extra(st.extra)  # others' checkpoints read as before
    return out


_DTYPES = {"f": "<f8", "i": "<i8"}


def pack_extra(extra: dict) -> dict:
    """A pool's own state (:attr:`PoolState.extra`): each array as ``{"dtype", "shape",
    "data"}`` (:func:`pack_array`, exact), anything else as it is (JSON-ready)."""
    out = {}
    for k, v in extra.items():
        if isinstance(v, np.ndarray):
            dtype = _DTYPES[v.dtype.kind if v.dtype.kind in _DTYPES else "f"]
            out[k] = {"dtype": dtype, "shape": list(v.shape), "data": pack_array(v, dtype)}
        else:
            out[k] = v
    return out


def unpack_extra(data: dict) -> dict:
    """:func:`pack_extra`'s data back (arrays writable copies)."""
    out = {}
    for k, v in data.items():
        if isinstance(v, dict) and set(v) == {"dtype", "shape", "data"}:
            out[k] = unpack_array(v["data"], v["dtype"]).reshape(v["shape"]).copy()
        else:
            out[k] = v
    return out


def unpack_pool(data: dict) -> PoolState:
    """:func:`pack_pool`'s data back (or the nested lists of records and fitness a
    checkpoint of an earlier version holds); records as lists of ``(opponent, score)``."""
    fitness = data["fitness"]
    fitness = (unpack_array(fitness, "<f8").tolist() if isinstance(fitness, str)
               else [float(f) for f in fitness])
    records, _ = unpack_records(data["records"])
    return PoolState(genomes=list(data["genomes"]), ids=[int(i) for i in data["ids"]],
                     fitness=fitness, records=records, hof=[dict(h) for h in data["hof"]],
                     hof_genomes=list(data["hof_genomes"]), next_id=int(data["next_id"]),
                     births=int(data["births"]), extra=unpack_extra(data.get("extra", {})))


def pack_driver(snapshot: dict) -> dict:
    """A driver's snapshot (``{"sides": {name: PoolState}, ...}``) as JSON-ready data: each
    pool's state packed (:func:`pack_pool`), the rest (counters, random streams' states) as
    it is. The key ``sides`` is the two-pool loop's checkpoint format, kept so that its
    checkpoints load and new ones read the same."""
    return {**snapshot, "sides": {name: pack_pool(st) if isinstance(st, PoolState) else st
                                  for name, st in snapshot["sides"].items()}}


def unpack_driver(data: dict) -> dict:
    """:func:`pack_driver`'s data back as a snapshot a driver loads
    (:meth:`~coevo.driver.driver.Driver.load`), from this version's checkpoint or an earlier
    one."""
    return {**data, "sides": {name: unpack_pool(st) for name, st in data["sides"].items()}}
