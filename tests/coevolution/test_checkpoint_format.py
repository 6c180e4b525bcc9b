"""The checkpoint's packed records and fitness: exact, and the nested lists of a checkpoint
written by an earlier version still load (to the same state) and resume a run folder."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
from test_coevolution import EXP, TABLES, TINY, _logs_equal, run_engine, tiny_config

from coevo.cli import main
from coevo.driver.compose import Coevolution
from coevo.runs.checkpoint import (
    pack_array,
    pack_driver,
    pack_records,
    unpack_array,
    unpack_driver,
    unpack_records,
)
from coevo.runs.folder import write_checkpoint
from coevo.runs.io import read_json
from coevo.runs.tables import read_table


def old_state(loop: Coevolution) -> dict:
    """A checkpoint's loop state as the version before packed arrays wrote it: nested lists
    of records and a list of fitness values."""
    def side_state(side) -> dict:
        enc = side.species.encode
        return {"genomes": [enc(g) for g in side.pool.genomes], "ids": list(side.pool.ids),
                "fitness": side.pool.fitness.tolist(),
                "records": [list(rec) for rec in side.records],
                "hof": [dict(h) for h in side.hof],
                "hof_genomes": [enc(g) for g in side.hof_genomes],
                "next_id": side.next_id, "births": side.births}
    return {"epochs_done": loop.epochs_done, "encounter_count": loop.encounters.count,
            "sides": {side.name: side_state(side) for side in loop.sides},
            "rng": {k: r.bit_generator.state for k, r in loop.rng.items()}}


def through_json(state: dict) -> dict:
    return json.loads(json.dumps(state, separators=(",", ":")))


def assert_same_loops(a: Coevolution, b: Coevolution) -> None:
    assert a.epochs_done == b.epochs_done
    assert a.encounters.count == b.encounters.count
    for sa, sb in zip(a.sides, b.sides, strict=True):
        assert sa.pool.ids == sb.pool.ids
        assert sa.pool.keys == sb.pool.keys
        assert sa.pool.fitness.dtype == sb.pool.fitness.dtype
        assert sa.pool.fitness.tobytes() == sb.pool.fitness.tobytes()
        assert sa.records == sb.records
        for ra, rb in zip(sa.records, sb.records, strict=True):  # the types too
            assert [(type(o), type(s)) for o, s in ra] == [(type(o), type(s)) for o, s in rb]
        assert sa.slot_of == sb.slot_of
        assert sa.hof == sb.hof
        assert sa.next_id == sb.next_id and sa.births == sb.births
    assert ({k: r.bit_generator.state for k, r in a.rng.items()}
            == {k: r.bit_generator.state for k, r in b.rng.items()})


def test_pack_array_is_exact():
    x = np.array([0.0, -0.0, 5e-324, 1 / 3, math.inf, -math.inf, math.nan, 1e308])
    y = unpack_array(pack_array(x, "<f8"), "<f8")
    assert x.tobytes() == y.tobytes()
    i = np.array([0, -1, 2**62, -(2**63)], dtype=np.int64)
    assert unpack_array(pack_array(i, "<i8"), "<i8").tolist() == i.tolist()


def test_pack_records_round_trip():
    records = [[(3, 0.25), (7, -0.0), (2**40, 1 / 3)], [], [(0, 5e-324)], []]
    back, values = unpack_records(through_json(pack_records(records)))
    assert back == records
    assert [[math.copysign(1, s) for _, s in r] for r in back] == \
        [[math.copysign(1, s) for _, s in r] for r in records]
    assert values == [[s for _, s in r] for r in records]
    assert unpack_records(pack_records([])) == ([], [])
    assert unpack_records(pack_records([[], []])) == ([[], []], [[], []])
    # the nested lists of an earlier version
    assert unpack_records(through_json([list(r) for r in records])) == (back, values)


def test_damaged_records_are_refused():
    packed = pack_records([[(1, 0.5), (2, 0.5)]])
    packed["lengths"] = pack_array([3], "<i8")
    with pytest.raises(ValueError, match="do not agree"):
        unpack_records(packed)


def test_state_is_packed_and_round_trips_exactly():
    cfg = tiny_config(epochs=4)
    first = Coevolution(cfg)
    first.step(), first.step()
    state = through_json(pack_driver(first.snapshot()))
    for name in ("critter", "layout"):
        side = state["sides"][name]
        assert isinstance(side["fitness"], str)
        assert set(side["records"]) == {"lengths", "opponents", "scores"}
    again = Coevolution(cfg)
    again.load(unpack_driver(state))
    assert_same_loops(first, again)
    assert through_json(pack_driver(again.snapshot())) == state


def test_a_previous_versions_state_loads_to_the_same_loop_and_continues_exactly():
    cfg = tiny_config(epochs=4)
    _, whole = run_engine(cfg)
    first = Coevolution(cfg)
    logs = [first.step(), first.step()]
    new, old = Coevolution(cfg), Coevolution(cfg)
    new.load(unpack_driver(through_json(pack_driver(first.snapshot()))))
    old.load(unpack_driver(through_json(old_state(first))))
    assert_same_loops(first, old)
    assert_same_loops(new, old)
    while not old.done:
        logs.append(old.step())
    _logs_equal(whole, logs)


def test_a_run_folder_checkpointed_by_a_previous_version_resumes(tmp_path):
    whole, part = tmp_path / "whole", tmp_path / "part"
    assert main(["run", str(EXP), "--out", str(whole), *TINY]) == 0
    # the first epochs, then the checkpoint rewritten as the previous version wrote it
    assert main(["run", str(EXP), "--out", str(part), *TINY, "--set", "epochs=1"]) == 0
    ck = part / "checkpoint" / "state.json"
    state = read_json(ck)
    loop = Coevolution(tiny_config())  # the species are all load_state needs
    loop.load(unpack_driver(state["loop"]))
    state["loop"] = old_state(loop)
    write_checkpoint(ck, state)
    assert isinstance(read_json(ck)["loop"]["sides"]["critter"]["records"], list)
    (part / "run.json").unlink()
    config = (part / "config.toml").read_text().replace("epochs = 1", "epochs = 3")
    assert config != (part / "config.toml").read_text()
    (part / "config.toml").write_text(config)
    assert main(["resume", str(part)]) == 0
    for t in TABLES:
        pd.testing.assert_frame_equal(read_table(whole, t), read_table(part, t),
                                      check_exact=True)


def test_records_flat_is_every_record_in_slot_order():
    from coevo.coevolution.records import Records

    store = Records(width=2)
    recs = [[(1, 0.5), (2, 0.25), (3, 1.0)], [], [(4, -0.0)]]
    for r in recs:
        store.append(r)
    store.set(1, [(9, 0.75)])
    n, opp, val = store.flat()
    want = [recs[0], [(9, 0.75)], recs[2]]
    assert n.tolist() == [3, 1, 1]
    assert list(zip(opp.tolist(), val.tolist(), strict=True)) == [p for r in want for p in r]
    opp[0] = 99  # a copy
    assert store.record(0) == recs[0]
    assert Records().flat()[0].tolist() == []
